// The generate pipeline: spec -> chart domain (PLC) -> TetGen -> lift to R^4 -> refinement driven
// by R^4 edge length and embedding deviation -> checks.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "builtin_spaces.h"
#include "spacemesh/meshing/error.h"
#include "spacemesh/meshing/quality.h"
#include "spacemesh/meshing/recipes.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/meshing/tetrahedralize.h"

namespace spacemesh {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void append_surface(Plc& plc, const TriangleSurface& s, int32_t boundary_id) {
  const auto offset = static_cast<int32_t>(plc.points.size());
  plc.points.insert(plc.points.end(), s.vertices.begin(), s.vertices.end());
  for (const Tri& f : s.faces) {
    plc.facets.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
    plc.facet_boundary.push_back(boundary_id);
  }
}

// Icosphere level whose edge (about 1.05 R / 2^level) is at most the target edge.
int sphere_level(double radius, double target_edge) {
  if (!(target_edge > 0)) return 3;
  const int level = static_cast<int>(std::ceil(std::log2(1.0515 * radius / target_edge)));
  return std::clamp(level, 2, 6);
}

double regular_edge_for_volume(double volume) {
  return std::cbrt(6.0 * std::sqrt(2.0) * volume);
}

Plc build_plc(const BuiltinSpace& space, const SurfaceLoader& load_surface) {
  Plc plc;
  const Domain& d = space.domain;
  const Resolution& r = space.resolution;
  switch (d.kind) {
    case Domain::Kind::kBox:
      append_surface(plc, make_box_surface(d.box_min, d.box_max, 1), 0);
      break;
    case Domain::Kind::kBall:
    case Domain::Kind::kShell:
      for (const SpherePlan& s : space.spheres) {
        int level = r.sphere_subdivisions;
        if (level < 0) {
          if (r.max_edge > 0)
            level = sphere_level(s.areal_radius, r.max_edge);
          else if (r.max_volume > 0)
            level = sphere_level(s.chart_radius, regular_edge_for_volume(r.max_volume));
          else
            level = 3;
        }
        append_surface(plc, make_icosphere(s.chart_radius, level), s.boundary_id);
      }
      if (d.kind == Domain::Kind::kShell) plc.holes.push_back({0, 0, 0});
      break;
    case Domain::Kind::kSurfaces: {
      if (!load_surface) throw Error("space 'surfaces' needs a surface reader (io library)");
      std::vector<TriangleSurface> surfaces;
      for (const std::string& file : d.surface_files) {
        TriangleSurface s = load_surface(file);
        const SurfaceReport report = check_surface(s);
        if (!report.ok()) throw Error(file + ": " + report.describe());
        surfaces.push_back(std::move(s));
      }
      for (size_t i = 1; i < surfaces.size(); ++i) {
        if (!surface_inside(surfaces[i], surfaces[0]))
          throw Error(d.surface_files[i] +
                      ": the inner surface is not strictly inside the outer "
                      "surface " +
                      d.surface_files[0] + " (it pokes out or touches it)");
        for (size_t j = 1; j < i; ++j)
          if (surface_inside(surfaces[i], surfaces[j]) || surface_inside(surfaces[j], surfaces[i]))
            throw Error(d.surface_files[i] + " and " + d.surface_files[j] +
                        ": inner surfaces must not be nested");
        plc.holes.push_back(interior_point(surfaces[i]));
      }
      for (size_t i = 0; i < surfaces.size(); ++i)
        append_surface(plc, surfaces[i], static_cast<int32_t>(i));
      break;
    }
  }
  return plc;
}

// The inscribed polyhedral spheres leave thin caps between their facets and the true spheres.
// A point in the cap of a hole sphere (|p| < R) is moved radially onto it; this is what happens to
// TetGen's Steiner points on that sphere's facets, and the refinement hook sees the same map.
Vec3 clamp_to_hole_spheres(const Vec3& p, const std::vector<SpherePlan>& spheres) {
  const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  for (const SpherePlan& s : spheres)
    if (s.hole && n < s.chart_radius && n > 0)
      return {p[0] * s.chart_radius / n, p[1] * s.chart_radius / n, p[2] * s.chart_radius / n};
  return p;
}

// Steiner points that TetGen put on a sphere's flat facets are moved onto the true sphere.
void project_sphere_boundaries(SpaceMesh& mesh, const std::vector<SpherePlan>& spheres) {
  if (spheres.empty()) return;
  for (Vec3& p : mesh.chart) p = clamp_to_hole_spheres(p, spheres);
  for (const BoundaryFace& f : mesh.boundary_faces) {
    for (const SpherePlan& s : spheres) {
      if (s.boundary_id != f.boundary_id) continue;
      for (int32_t v : f.vertices) {
        Vec3& p = mesh.chart[v];
        const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        for (double& c : p) c *= s.chart_radius / n;
      }
    }
  }
}

// Barycentric sample points of the order-4 lattice, vertices excluded (31 points).
const std::vector<std::array<double, 4>>& deviation_samples() {
  static const std::vector<std::array<double, 4>> samples = [] {
    std::vector<std::array<double, 4>> s;
    const int n = 4;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j)
        for (int k = 0; i + j + k <= n; ++k) {
          const int l = n - i - j - k;
          if (std::max({i, j, k, l}) == n) continue;
          s.push_back({double(i) / n, double(j) / n, double(k) / n, double(l) / n});
        }
    return s;
  }();
  return samples;
}

// Largest |embedding(x) - linear interpolation(x)| over the lattice samples of one tet; stops
// early once `stop_above` is exceeded.
double sampled_deviation(const std::array<Vec3, 4>& corners, const Vec4 (&e)[4],
                         const Embedding& embedding, double stop_above = INFINITY) {
  double worst_sq = 0;
  for (const auto& lambda : deviation_samples()) {
    Vec3 x{0, 0, 0};
    Vec4 linear{0, 0, 0, 0};
    for (int k = 0; k < 4; ++k) {
      for (int c = 0; c < 3; ++c) x[c] += lambda[k] * corners[k][c];
      for (int c = 0; c < 4; ++c) linear[c] += lambda[k] * e[k][c];
    }
    const Vec4 exact = embedding.map(x);
    double sq = 0;
    for (int c = 0; c < 4; ++c) sq += (exact[c] - linear[c]) * (exact[c] - linear[c]);
    worst_sq = std::max(worst_sq, sq);
    if (worst_sq > stop_above * stop_above) break;
  }
  return std::sqrt(worst_sq);
}

// The refinement criterion, shared by TetGen's hook and the checks after it: a tet is split if
// an R^4 edge is longer than max_edge or the embedding leaves the tet's linear interpolation by
// more than the tolerance at any lattice sample.
bool tet_needs_refinement(const std::array<Vec3, 4>& corners, const Embedding& embedding,
                          const Resolution& res) {
  Vec4 e[4];
  for (int k = 0; k < 4; ++k) e[k] = embedding.map(corners[k]);
  if (res.max_edge > 0) {
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) {
        double sq = 0;
        for (int c = 0; c < 4; ++c) sq += (e[a][c] - e[b][c]) * (e[a][c] - e[b][c]);
        if (sq > res.max_edge * res.max_edge) return true;
      }
  }
  if (res.tolerance > 0 && !embedding.linear)
    return sampled_deviation(corners, e, embedding, res.tolerance) > res.tolerance;
  return false;
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

}  // namespace

std::vector<double> tet_deviations(const SpaceMesh& mesh, const Embedding& embedding) {
  std::vector<double> dev(mesh.tets.size(), 0.0);
  if (embedding.linear) return dev;
  for (size_t t = 0; t < mesh.tets.size(); ++t) {
    const Tet& v = mesh.tets[t];
    const std::array<Vec3, 4> corners{mesh.chart[v[0]], mesh.chart[v[1]], mesh.chart[v[2]],
                                      mesh.chart[v[3]]};
    const Vec4 e[4] = {mesh.embedding[v[0]], mesh.embedding[v[1]], mesh.embedding[v[2]],
                       mesh.embedding[v[3]]};
    dev[t] = sampled_deviation(corners, e, embedding);
  }
  return dev;
}

Embedding space_embedding(const SpaceSpec& spec) {
  return resolve_builtin_space(spec).embedding;
}

GenerateResult generate_space(const SpaceSpec& spec, const GenerateOptions& options,
                              const SurfaceLoader& load_surface) {
  const auto start = Clock::now();
  auto progress = [&](const std::string& message) {
    if (!options.quiet && options.progress) options.progress(message);
  };
  GenerateResult result;
  const auto& recipes = extrusion_recipes();
  const bool is_recipe = std::any_of(recipes.begin(), recipes.end(),
                                     [&](const SpaceInfo& r) { return r.name == spec.space; });
  if (is_recipe) {
    progress("building extrusion recipe " + spec.space);
    result.mesh = build_extrusion_recipe(spec, options);
  } else {
    const BuiltinSpace space = resolve_builtin_space(spec);
    const Resolution& res = space.resolution;
    const Plc plc = build_plc(space, load_surface);
    const bool by_edge = res.max_edge > 0;
    const bool by_deviation = res.tolerance > 0 && !space.embedding.linear;
    TetgenOptions tg;
    tg.quality = res.quality;
    tg.min_dihedral = res.min_dihedral;
    tg.max_volume = res.max_volume;
    if (by_edge || by_deviation)
      tg.unsuitable = [&](const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
        const auto& sp = space.spheres;
        return tet_needs_refinement({clamp_to_hole_spheres(a, sp), clamp_to_hole_spheres(b, sp),
                                     clamp_to_hole_spheres(c, sp), clamp_to_hole_spheres(d, sp)},
                                    space.embedding, res);
      };
    progress("tetrahedralizing " + spec.space + " (" + std::to_string(plc.facets.size()) +
             " boundary facets)");
    SpaceMesh mesh = tetrahedralize_plc(plc, tg, &result.tetgen_seconds);
    mesh.boundary_names = space.boundary_names;
    project_sphere_boundaries(mesh, space.spheres);
    lift_vertices(mesh, space.embedding);
    progress("mesh: " + std::to_string(mesh.tets.size()) + " tets");

    // Moving Steiner points onto the true spheres can push a few boundary tets back over the
    // bounds; re-refine (TetGen -r with the same hook) until every tet meets them.
    for (int pass = 0; (by_edge || by_deviation) && pass < res.max_refine_passes; ++pass) {
      size_t flagged = 0;
      for (const Tet& t : mesh.tets)
        if (tet_needs_refinement(
                {mesh.chart[t[0]], mesh.chart[t[1]], mesh.chart[t[2]], mesh.chart[t[3]]},
                space.embedding, res))
          ++flagged;
      if (flagged == 0) break;
      const size_t before = mesh.tets.size();
      mesh = refine_mesh(mesh, {}, tg, &result.tetgen_seconds);
      project_sphere_boundaries(mesh, space.spheres);
      lift_vertices(mesh, space.embedding);
      result.refine_passes = pass + 1;
      progress("refine pass " + std::to_string(pass + 1) + ": " + std::to_string(flagged) +
               " tets over the bounds; now " + std::to_string(mesh.tets.size()) + " tets");
      if (mesh.tets.size() == before) break;  // TetGen can do no more
    }
    const std::vector<double> dev = tet_deviations(mesh, space.embedding);
    result.max_deviation = dev.empty() ? 0.0 : *std::max_element(dev.begin(), dev.end());
    if (by_deviation && result.max_deviation > res.tolerance)
      progress("warning: tolerance " + fmt(res.tolerance) + " not met after " +
               std::to_string(res.max_refine_passes) + " passes (max deviation " +
               fmt(result.max_deviation) + ")");

    MeshMetadata& meta = mesh.metadata;
    meta.space = spec.space;
    meta.parameters = space.parameters;
    meta.options["chart"] = space.chart;
    meta.options["domain"] = format_domain(space.domain);
    auto opt = [&](const char* key, double v) {
      if (v > 0) meta.options[key] = fmt(v);
    };
    opt("max_volume", res.max_volume);
    opt("max_edge", res.max_edge);
    opt("tolerance", res.tolerance);
    opt("quality", res.quality);
    opt("min_dihedral", res.min_dihedral);
    meta.options["max_deviation"] = fmt(result.max_deviation);
    result.mesh = std::move(mesh);
  }
  SpaceSpec reproducible = spec;
  result.mesh.metadata.spec_toml = spec_to_toml(reproducible);
  if (result.mesh.metadata.space.empty()) result.mesh.metadata.space = spec.space;
  const double before_checks = seconds_since(start);
  if (options.run_checks) {
    progress("checking " + std::to_string(result.mesh.tets.size()) + " tets");
    result.checks = check_mesh(result.mesh, options.check_options);
  }
  result.overhead_seconds = before_checks - result.tetgen_seconds;
  return result;
}

}  // namespace spacemesh
