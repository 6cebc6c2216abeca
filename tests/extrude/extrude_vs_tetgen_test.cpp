// The extruded black hole (blackhole-extruded, the dissertation's blackhole3d()) against the
// TetGen one (blackhole), at comparable tet counts. On the same seeded rays both must end on the
// same boundary and leave the outer sphere at the same place, within what the meshes can resolve,
// and both must agree with the smooth Flamm geometry, whose exact exits come from the reference
// library (tracer/reference).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "spacemesh/meshing/embedding.h"
#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/reference/radial_geodesic.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/walker.h"

namespace spacemesh {
namespace {

constexpr double kRs = 1;  // both recipes' defaults: rs = 1, r_in = rs, r_out = 10 rs
constexpr double kOuter = 10;
constexpr int kRayCount = 320;
constexpr int32_t kMaxSteps = 20000;

double length3(const Vec3& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}
double dot3(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec3 unit3(const Vec3& v) {
  const double n = length3(v);
  return {v[0] / n, v[1] / n, v[2] / n};
}
Vec3 combine(double s, const Vec3& a, double t, const Vec3& b) {
  return {s * a[0] + t * b[0], s * a[1] + t * b[1], s * a[2] + t * b[2]};
}
// The angle at the chart centre between two exit points. The outer sphere is |p| = r_out in both
// charts (xyz, with |p| the areal radius), so this says how far apart on it two rays came out.
double angle_between(const Vec3& a, const Vec3& b) {
  const Vec3 ua = unit3(a), ub = unit3(b);
  return 2 * std::atan2(length3(combine(1, ua, -1, ub)), length3(combine(1, ua, 1, ub)));
}

// How closely a mesh follows the smooth space at each radius. Per tet: its chart radius range,
// its longest chart edge and how far the smooth embedding strays from the tet's linear
// interpolation (tet_deviations, sampled inside the tet). Both charts are xyz, so that deviation
// is all in w. A surface that is off by dw in w at areal radius r sits where the smooth one has
// radius r + dw / w'(r), with w'(r) = sqrt(rs / (r - rs)) for Flamm; and a chord of length h
// across the sphere |p| = r sags inside it by h^2 / (8 r). Taking each tet's worst radius for
// either (the deviation may sit anywhere in it), the largest sum among the tets that reach r is
// how far the mesh may have moved a feature (a turning point, the horizon) at r.
struct MeshScale {
  std::vector<double> r_min, r_max, edge, deviation;
  double radius_error(double r) const {
    double worst = 0;
    for (size_t t = 0; t < edge.size(); ++t)
      if (r_min[t] <= r && r <= r_max[t])
        worst = std::max(worst, deviation[t] * std::sqrt((r_max[t] - kRs) / kRs) +
                                    edge[t] * edge[t] / (8 * r_min[t]));
    return worst;
  }
  // The longest edge of the tets with a face on the outer sphere: seen from the centre, the
  // angle one such tet spans, within which the two meshes cut the sphere differently.
  double outer_angle = 0;
};

struct BuiltMesh {
  PackedMesh packed;
  MeshScale scale;
};

BuiltMesh build(const SpaceSpec& spec) {
  GenerateOptions options;
  options.quiet = true;
  // Both recipes' checks are tested in the meshing and extrude suites; here they only cost time.
  options.run_checks = false;
  const SpaceMesh mesh = generate_space(spec, options).mesh;
  BuiltMesh out;
  out.packed = pack_bases(mesh);
  // The smooth embedding of both: the TetGen black hole's, (p, 2 sqrt(rs (|p| - rs))).
  SpaceSpec smooth;
  smooth.space = "blackhole";
  out.scale.deviation = tet_deviations(mesh, space_embedding(smooth));
  const PackedMesh& m = out.packed;
  const int32_t outer = boundary_id_of(mesh, "outer");
  for (size_t t = 0; t < m.tet_count(); ++t) {
    const Tet& tet = m.tets[t];
    double lo = 2 * kOuter, hi = 0, longest = 0;
    for (int a = 0; a < 4; ++a) {
      lo = std::min(lo, length3(m.chart[tet[a]]));
      hi = std::max(hi, length3(m.chart[tet[a]]));
      for (int b = a + 1; b < 4; ++b)
        longest = std::max(longest, length3(combine(1, m.chart[tet[a]], -1, m.chart[tet[b]])));
    }
    out.scale.r_min.push_back(lo);
    out.scale.r_max.push_back(hi);
    out.scale.edge.push_back(longest);
    for (int f = 0; f < 4; ++f)
      if (m.face_boundary[4 * t + f] == outer)
        out.scale.outer_angle = std::max(out.scale.outer_angle, longest / kOuter);
  }
  return out;
}

// TetGen with error-driven refinement: the embedding tolerance crowds tets at the horizon, where
// w = 2 sqrt(rs (r - rs)) has an infinite slope, much as the extrusion's quadratic spacing crowds
// its layers there.
const BuiltMesh& tetgen_blackhole() {
  static const BuiltMesh mesh = [] {
    SpaceSpec spec;
    spec.space = "blackhole";
    spec.resolution.max_edge = 2;
    spec.resolution.tolerance = 0.2;
    return build(spec);
  }();
  return mesh;
}

const BuiltMesh& extruded_blackhole() {
  static const BuiltMesh mesh = [] {
    SpaceSpec spec;
    spec.space = "blackhole-extruded";
    spec.steps = 18;
    spec.spacing = "quadratic";
    spec.subdivisions = 3;
    return build(spec);
  }();
  return mesh;
}

// Flamm's metric is dl^2 = dr^2 / (1 - rs/r) + r^2 dOmega^2. The chart direction
// s cos(beta) u + sin(beta) t (u the radial unit vector, t a unit tangent, s = -1 inward) makes
// the metric angle alpha with the radius where tan(beta) = tan(alpha) / sqrt(1 - rs/r), and its
// angular momentum is L = r sin(alpha). L is conserved and the geodesic turns at r = L, so an
// inward ray falls into the horizon exactly when L < rs.
Vec3 direction_with(const Vec3& from, const Vec3& tangent, double L, bool inward) {
  const double r = length3(from);
  const double alpha = std::asin(std::clamp(L / r, 0.0, 1.0));
  const double beta = std::atan(std::tan(alpha) / std::sqrt(1 - kRs / r));
  return combine((inward ? -1 : 1) * std::cos(beta), unit3(from), std::sin(beta), tangent);
}

struct ChartRay {
  Vec3 from;
  Vec3 tangent;  // unit, perpendicular to `from`: with it, the ray's orbital plane
  double L;
  bool inward;
  Vec3 dir() const { return direction_with(from, tangent, L, inward); }
};

Vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  return unit3({normal(rng), normal(rng), normal(rng)});
}

// Starts at chart radius 3..8, well inside both polyhedral spheres. Half the rays get uniformly
// random directions (L = r sin(alpha) with cos(alpha) uniform; most leave without coming near the
// hole). The other half aim inward with L spread evenly over [0, 2.5 rs], so that about a third
// of them fall in and the rest pass the hole at every distance, the strongly bent ones included.
std::vector<ChartRay> seeded_rays() {
  std::mt19937 rng(20240404);
  std::uniform_real_distribution<double> radius(3, 8), uniform(0, 1);
  std::vector<ChartRay> rays;
  for (int n = 0; n < kRayCount; ++n) {
    const Vec3 u = random_unit(rng);
    const double r = radius(rng);
    const Vec3 g = random_unit(rng);
    const Vec3 tangent = unit3(combine(1, g, -dot3(g, u), u));
    const double cos_alpha = 2 * uniform(rng) - 1;
    const double L =
        n % 2 == 0 ? r * std::sqrt(1 - cos_alpha * cos_alpha) : 2.5 * kRs * uniform(rng);
    const bool inward = n % 2 == 0 ? cos_alpha < 0 : true;
    rays.push_back({combine(r, u, 0, u), tangent, L, inward});
  }
  return rays;
}

// Where the smooth space sends a ray, and how much that depends on detail a mesh cannot
// resolve. A mesh that may have moved the ray's closest approach (r = L for an inward ray, the
// start for an outward one) by up to h cannot tell this ray from those with L' in [L - h, L + h]
// (same start, same plane), so any of their exits is a right answer. Near the horizon the exit
// winds round the sphere and is not monotonic in L, so the interval is sampled, not just its ends.
struct Expected {
  reference::ExitResult exit;
  bool decidable = true;  // every L' reaches the same boundary
  double spread = 0;      // the farthest of their exits from this one, as an angle
};

Expected expected_exit(const ChartRay& ray, double h) {
  constexpr int kSamples = 6;  // per side of L
  const reference::RadialSpace space = reference::radial_space("blackhole", {});
  Expected out;
  out.exit = reference::exact_exit(space, ray.from, ray.dir());
  const double r_max = length3(ray.from);
  for (int k = -kSamples; k <= kSamples; ++k) {
    if (k == 0) continue;
    ChartRay neighbour = ray;
    neighbour.L = std::clamp(ray.L + h * k / kSamples, 0.0, r_max);
    const reference::ExitResult e = reference::exact_exit(space, ray.from, neighbour.dir());
    if (e.boundary != out.exit.boundary) out.decidable = false;
    out.spread = std::max(out.spread, angle_between(e.point, out.exit.point));
  }
  return out;
}

std::vector<RayHit> trace(const PackedMesh& mesh, const std::vector<ChartRay>& rays) {
  const PointLocator locator(mesh);
  std::vector<RayStart> starts;
  for (const ChartRay& ray : rays) {
    const auto start = chart_ray(mesh, locator, ray.from, ray.dir());
    EXPECT_TRUE(start.has_value()) << "start (" << ray.from[0] << "," << ray.from[1] << ","
                                   << ray.from[2] << ") not in the mesh";
    starts.push_back(start.value_or(RayStart{}));
  }
  return make_cpu_walker(mesh, Precision::kDouble)->walk(starts, kMaxSteps);
}

std::string boundary_name(const PackedMesh& mesh, const RayHit& hit) {
  return hit.status == RayStatus::kBoundary ? mesh.boundary_names.at(hit.boundary_id)
                                            : ray_status_name(hit.status);
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  return values[static_cast<size_t>(q * (values.size() - 1))];
}

TEST(ExtrudedVsTetgenBlackhole, SeededRaysAgreeWithEachOtherAndWithTheSmoothSpace) {
  const BuiltMesh& tetgen = tetgen_blackhole();
  const BuiltMesh& extruded = extruded_blackhole();
  std::printf("tets: TetGen %zu, extruded %zu\n", tetgen.packed.tet_count(),
              extruded.packed.tet_count());
  // Comparable resolution is the premise of the comparison: within a factor of 1.25.
  const double tet_ratio = static_cast<double>(tetgen.packed.tet_count()) /
                           static_cast<double>(extruded.packed.tet_count());
  ASSERT_GT(tet_ratio, 0.8);
  ASSERT_LT(tet_ratio, 1.25);
  for (const auto* m : {&tetgen, &extruded})
    std::printf("%s: radius error at r = 1, 1.5, 2, 4: %.3f %.3f %.3f %.3f; outer tet %.3f rad\n",
                m == &tetgen ? "TetGen  " : "extruded", m->scale.radius_error(kRs),
                m->scale.radius_error(1.5 * kRs), m->scale.radius_error(2 * kRs),
                m->scale.radius_error(4 * kRs), m->scale.outer_angle);

  const std::vector<ChartRay> rays = seeded_rays();
  const std::vector<RayHit> hits_a = trace(tetgen.packed, rays);
  const std::vector<RayHit> hits_b = trace(extruded.packed, rays);

  int undecidable = 0, inner = 0, outer = 0;
  std::vector<double> a_vs_b, a_vs_exact, b_vs_exact, tolerances;
  double worst_ratio_a = 0, worst_ratio_b = 0, worst_ratio_ab = 0;  // error / tolerance
  for (size_t n = 0; n < rays.size(); ++n) {
    const ChartRay& ray = rays[n];
    // The ray construction and the reference must agree on what L is.
    ASSERT_NEAR(
        reference::angular_momentum(reference::RadialProfile::blackhole(kRs), ray.from, ray.dir()),
        ray.L, 1e-9);
    // No geodesic of the smooth slice stays in the shell forever (L = rs exactly aside), and the
    // meshes must not invent one: every ray ends on a boundary.
    ASSERT_EQ(hits_a[n].status, RayStatus::kBoundary) << "TetGen ray " << n;
    ASSERT_EQ(hits_b[n].status, RayStatus::kBoundary) << "extruded ray " << n;

    // Where the smooth ray comes closest to the hole, and how far each mesh may have moved it.
    const double closest = ray.inward ? std::max(ray.L, kRs) : length3(ray.from);
    // Twice the radius error: a ray that passes the hole crosses the bent region twice, on its
    // way in and on its way out, and may be shifted by the mesh's error each time.
    const double error_a = 2 * tetgen.scale.radius_error(closest);
    const double error_b = 2 * extruded.scale.radius_error(closest);
    const Expected expected_a = expected_exit(ray, error_a);
    const Expected expected_b = expected_exit(ray, error_b);
    if (!expected_a.decidable || !expected_b.decidable) {
      ++undecidable;  // a mesh's error reaches across the horizon's edge: either answer is right
      continue;
    }
    // The analytic rule and the reference agree, so the expectation does not hang on either.
    const reference::ExitResult& exact = expected_a.exit;
    const std::string name = exact.boundary == reference::ExitBoundary::kInner ? "inner" : "outer";
    ASSERT_EQ(name, ray.inward && ray.L < kRs ? "inner" : "outer") << "ray " << n;
    const std::string name_a = boundary_name(tetgen.packed, hits_a[n]);
    const std::string name_b = boundary_name(extruded.packed, hits_b[n]);
    EXPECT_EQ(name_a, name) << "TetGen ray " << n << ", L = " << ray.L;
    EXPECT_EQ(name_b, name) << "extruded ray " << n << ", L = " << ray.L;
    if (name == "inner") {
      ++inner;
      continue;
    }
    ++outer;
    if (name_a != "outer" || name_b != "outer") continue;
    const Vec3 exit_a = chart_point(tetgen.packed, hits_a[n].base, hits_a[n].position);
    const Vec3 exit_b = chart_point(extruded.packed, hits_b[n].base, hits_b[n].position);
    const Vec3 exact_point{exact.point[0], exact.point[1], exact.point[2]};
    // Each mesh may be off by the spread of the smooth rays it cannot tell apart, plus one outer
    // tet. The two meshes must agree within the coarser of the two tolerances.
    const double tolerance_a = expected_a.spread + tetgen.scale.outer_angle;
    const double tolerance_b = expected_b.spread + extruded.scale.outer_angle;
    const double tolerance = std::max(tolerance_a, tolerance_b);
    tolerances.push_back(tolerance);
    a_vs_b.push_back(angle_between(exit_a, exit_b));
    a_vs_exact.push_back(angle_between(exit_a, exact_point));
    b_vs_exact.push_back(angle_between(exit_b, exact_point));
    const std::string what = "ray " + std::to_string(n) + ", L = " + std::to_string(ray.L) +
                             (ray.inward ? " inward" : " outward");
    worst_ratio_a = std::max(worst_ratio_a, a_vs_exact.back() / tolerance_a);
    worst_ratio_b = std::max(worst_ratio_b, b_vs_exact.back() / tolerance_b);
    worst_ratio_ab = std::max(worst_ratio_ab, a_vs_b.back() / tolerance);
    EXPECT_LT(a_vs_b.back(), tolerance) << "TetGen vs extruded, " << what;
    EXPECT_LT(a_vs_exact.back(), tolerance_a) << "TetGen vs exact, " << what;
    EXPECT_LT(b_vs_exact.back(), tolerance_b) << "extruded vs exact, " << what;
  }
  std::printf("rays: %d inner, %d outer, %d at the horizon's edge (not compared)\n", inner, outer,
              undecidable);
  std::printf("exit angle (rad)       median     90%%      max\n");
  std::printf("  TetGen vs extruded  %.4f   %.4f   %.4f\n", percentile(a_vs_b, 0.5),
              percentile(a_vs_b, 0.9), percentile(a_vs_b, 1));
  std::printf("  TetGen vs exact     %.4f   %.4f   %.4f\n", percentile(a_vs_exact, 0.5),
              percentile(a_vs_exact, 0.9), percentile(a_vs_exact, 1));
  std::printf("  extruded vs exact   %.4f   %.4f   %.4f\n", percentile(b_vs_exact, 0.5),
              percentile(b_vs_exact, 0.9), percentile(b_vs_exact, 1));
  std::printf("  tolerance (coarser) %.4f   %.4f   %.4f\n", percentile(tolerances, 0.5),
              percentile(tolerances, 0.9), percentile(tolerances, 1));
  std::printf("worst error / tolerance: TetGen vs extruded %.2f, TetGen %.2f, extruded %.2f\n",
              worst_ratio_ab, worst_ratio_a, worst_ratio_b);
  // The seeded set must exercise both outcomes, and the horizon's edge must not swallow it: the
  // aimed rays put about 64 per unit of L near rs, and the TetGen band is about +-0.17 wide.
  EXPECT_GE(inner, 30);
  EXPECT_GE(outer, 200);
  EXPECT_LE(undecidable, kRayCount / 7);
  // Most rays pass far from the hole, where the tolerance is about one outer tet: there the
  // meshes must agree with each other and with the smooth space far better than that. This also
  // guards the per-ray tolerances, which grow with a mesh's deviation from the smooth embedding
  // and so would widen for a mesh that is wrong everywhere.
  const double quarter_tet = 0.25 * std::max(tetgen.scale.outer_angle, extruded.scale.outer_angle);
  EXPECT_LT(percentile(a_vs_b, 0.5), quarter_tet);
  EXPECT_LT(percentile(a_vs_exact, 0.5), quarter_tet);
  EXPECT_LT(percentile(b_vs_exact, 0.5), quarter_tet);
}

}  // namespace
}  // namespace spacemesh
