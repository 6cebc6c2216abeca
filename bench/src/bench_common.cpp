#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "bench_internal.h"
#include "spacemesh/meshing/domain.h"
#include "spacemesh/meshing/embedding.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/util/parallel.h"

namespace spacemesh::bench {

std::string machine_description() {
  std::string model = "unknown CPU";
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) model = line.substr(colon + 2);
      break;
    }
  }
  return model + ", " + std::to_string(std::thread::hardware_concurrency()) + " hardware threads";
}

reference::RadialSpace radial_reference(const std::string& space) {
  SpaceSpec spec;
  spec.space = space;
  return radial_reference(spec);
}

reference::RadialSpace radial_reference(const SpaceSpec& spec) {
  const SpaceInfo& info = space_info(spec.space);
  // Flat space is its own exact reference (straight lines) over a ball or shell; the registry
  // leaves it out of the fidelity study, whose default domain for it is a box.
  const std::string reference_name =
      spec.space == "flat" ? std::string("flat") : info.fidelity.radial_reference;
  if (reference_name.empty())
    throw std::invalid_argument("bench: space '" + spec.space + "' has no exact radial reference");
  // Relative defaults follow the given parameters (blackhole's r_out scales with rs).
  std::map<std::string, double> parameters = parameter_values(spec.space, spec.parameters);
  // A space meshed over a shell or ball passes its radii; the others (blackhole) fix their shell
  // by their parameters.
  const std::string domain_text = spec.domain.empty() ? info.default_domain : spec.domain;
  if (!domain_text.empty()) {
    const Domain domain = parse_domain(domain_text, "domain");
    if (domain.kind != Domain::Kind::kShell && domain.kind != Domain::Kind::kBall)
      throw std::invalid_argument("bench: space '" + spec.space + "' needs a shell or ball domain");
    parameters["r_in"] = domain.kind == Domain::Kind::kShell ? domain.inner_radius : 0.0;
    parameters["r_out"] = domain.outer_radius;
  }
  return reference::radial_space(reference_name, parameters);
}

reference::ChartMap reference_chart(const SpaceSpec& spec) {
  const std::string& chart = space_info(spec.space).fidelity.reference_chart;
  if (chart.empty()) return reference::ChartMap::areal();
  if (chart == "isotropic")
    return reference::ChartMap::isotropic(parameter_values(spec.space, spec.parameters).at("rs"));
  throw std::invalid_argument("bench: space '" + spec.space +
                              "' names an unknown reference chart '" + chart + "'");
}

namespace ref = reference;

double angle3(const Vec3& a, const Vec3& b) {
  return ref::angle_between(a, b);
}

// The mesh's boundary is polyhedral, its faces inside the true spheres, so a mesh ray stops
// short of (outer) or past (inner) the sphere where the exact geodesic ends; at 1e5 tets that
// alone moves the exit by ~1e-3 rad for an oblique exit. The exit point moved along the ray's
// exit direction (in the chart) onto the true sphere removes that boundary error and leaves the
// walk's.
Vec3 exit_on_true_sphere(const PackedMesh& packed, const RayHit& exit, double radius) {
  const Vec3 p = chart_point(packed, exit.base, exit.position);
  const BaseVertices v = base_vertices(exit.base % kBasesPerTet);
  const Tet& tet = packed.tets[exit.base / kBasesPerTet];
  const int others[3] = {v.b, v.c, v.e};
  Vec3 d{0, 0, 0};
  for (int k = 0; k < 3; ++k)
    d = add(d, scale(sub(packed.chart[tet[others[k]]], packed.chart[tet[v.a]]), exit.direction[k]));
  // |p + t d| = radius, the root nearest t = 0.
  const double a = dot(d, d), b = dot(p, d), c = dot(p, p) - radius * radius;
  const double disc = b * b - a * c;
  if (!(a > 0) || !(disc >= 0)) return p;
  const double root = std::sqrt(disc);
  const double t1 = (-b + root) / a, t2 = (-b - root) / a;
  return add(p, scale(d, std::abs(t1) < std::abs(t2) ? t1 : t2));
}

std::vector<ref::ExitResult> exact_view(const SpaceSpec& spec, const ref::RadialSpace& radial,
                                        const CameraSpec& camera) {
  const std::array<Vec4, 3> j = embedding_jacobian(space_embedding(spec), camera.eye);
  const ref::ChartMap chart = reference_chart(spec);
  auto image = [&](const Vec3& v) {
    Vec4 out{0, 0, 0, 0};
    for (int axis = 0; axis < 3; ++axis) out = add(out, scale(j[axis], v[axis]));
    return out;
  };
  auto g = [&](const Vec3& a, const Vec3& b) { return dot(image(a), image(b)); };
  const Vec3 f = scale(camera.look, 1 / std::sqrt(g(camera.look, camera.look)));
  Vec3 u = sub(camera.up, scale(f, g(camera.up, f)));
  u = scale(u, 1 / std::sqrt(g(u, u)));
  const Vec3 side = cross(camera.look, camera.up);
  Vec3 r = sub(sub(side, scale(f, g(side, f))), scale(u, g(side, u)));
  r = scale(r, 1 / std::sqrt(g(r, r)));
  const double t = std::tan(camera.fov_degrees * M_PI / 360.0);
  const int width = camera.width, height = camera.height;
  std::vector<ref::ExitResult> exact(static_cast<size_t>(width) * static_cast<size_t>(height));
  parallel_for(exact.size(), [&](size_t n) {
    const int x = static_cast<int>(n % static_cast<size_t>(width));
    const int y = static_cast<int>(n / static_cast<size_t>(width));
    const double sx = (2.0 * (x + 0.5) / width - 1.0) * t;
    const double sy = (1.0 - 2.0 * (y + 0.5) / height) * t * height / width;
    const Vec3 v = add(add(f, scale(r, sx)), scale(u, sy));
    exact[n] = ref::exact_exit(radial, chart.areal_point(camera.eye),
                               chart.areal_direction(camera.eye, v));
  });
  return exact;
}

ViewScore score_view(const PackedMesh& packed, const ref::RadialSpace& radial,
                     const ref::ChartMap& chart, const std::vector<ref::ExitResult>& exact,
                     const std::vector<RayHit>& hits) {
  if (exact.size() != hits.size())
    throw std::invalid_argument("score_view: " + std::to_string(hits.size()) + " hits for " +
                                std::to_string(exact.size()) + " exact exits");
  ViewScore score;
  size_t within[2][2] = {{0, 0}, {0, 0}};
  std::vector<double> degrees_on_mesh;
  for (size_t n = 0; n < hits.size(); ++n) {
    if (exact[n].boundary == ref::ExitBoundary::kNoExit) continue;
    ++score.pixels;
    if (hits[n].status != RayStatus::kBoundary) {
      ++score.not_boundary;
      continue;
    }
    if (hits[n].boundary_id != static_cast<int32_t>(exact[n].boundary)) {
      ++score.wrong_boundary;
      continue;
    }
    const double radius = chart.chart_radius(
        exact[n].boundary == ref::ExitBoundary::kOuter ? radial.r_out : radial.r_in);
    const Vec3 points[2] = {chart_point(packed, hits[n].base, hits[n].position),
                            exit_on_true_sphere(packed, hits[n], radius)};
    for (int k = 0; k < 2; ++k) {
      const double degrees = angle3(points[k], exact[n].point) * 180 / M_PI;
      if (k == 0) degrees_on_mesh.push_back(degrees);
      within[k][0] += degrees <= 0.1;
      within[k][1] += degrees <= 0.5;
    }
  }
  const double pixels = static_cast<double>(std::max<size_t>(1, score.pixels));
  score.within_0_1_deg = static_cast<double>(within[0][0]) / pixels;
  score.within_0_5_deg = static_cast<double>(within[0][1]) / pixels;
  score.sphere_within_0_1_deg = static_cast<double>(within[1][0]) / pixels;
  score.sphere_within_0_5_deg = static_cast<double>(within[1][1]) / pixels;
  if (!degrees_on_mesh.empty()) {
    auto middle = degrees_on_mesh.begin() + static_cast<long>(degrees_on_mesh.size() / 2);
    std::nth_element(degrees_on_mesh.begin(), middle, degrees_on_mesh.end());
    score.median_degrees = *middle;
  }
  return score;
}

}  // namespace spacemesh::bench
