// The round 3-sphere as a metric space (space `spherical`, meshing/src/builtin_spaces.cpp): a cap
// of S^3 of radius R in the stereographic chart, ds^2 = 4 R^2 |dp|^2 / (1 + |p|^2)^2, meshed by
// edge lengths. Its geodesics are great circles, which the closed form gives: map the chart point
// and direction to R^4, rotate in their plane by L / R, map back. The walked end points and
// lengths must agree with it within a discretisation error that falls with refinement.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>

#include "spacemesh/meshing/metric.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/walker.h"

namespace spacemesh::test {
namespace {

constexpr double kPi = 3.14159265358979323846;
using Vec4d = std::array<double, 4>;

PackedMesh spherical_mesh(double R, double rho, double max_edge) {
  SpaceSpec spec;
  spec.space = "spherical";
  spec.parameters["R"] = R;
  spec.parameters["rho"] = rho;
  spec.resolution.max_edge = max_edge;
  GenerateOptions options;
  options.quiet = true;
  GenerateResult result = generate_space(spec, options);
  EXPECT_TRUE(result.checks.passed()) << result.checks.summary();
  EXPECT_TRUE(result.mesh.embedding.empty());
  std::printf("spherical R %g, rho %g, max_edge %g: %zu tets\n", R, rho, max_edge,
              result.mesh.tets.size());
  return pack_bases(result.mesh);
}

// Inverse stereographic projection onto the unit S^3 (chart origin -> (0, 0, 0, 1)).
Vec4d to_sphere(const Vec3& p) {
  const double s = 1 + p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
  return {2 * p[0] / s, 2 * p[1] / s, 2 * p[2] / s, 2 / s - 1};
}

// Its derivative at p along chart vector d, normalised to a unit tangent of S^3.
Vec4d unit_tangent(const Vec3& p, const Vec3& d) {
  const double s = 1 + p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
  const double pd = p[0] * d[0] + p[1] * d[1] + p[2] * d[2];
  Vec4d t{};
  for (int c = 0; c < 3; ++c) t[c] = 2 * d[c] / s - 4 * p[c] * pd / (s * s);
  t[3] = -4 * pd / (s * s);
  const double n = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2] + t[3] * t[3]);
  for (double& c : t) c /= n;
  return t;
}

// Stereographic projection from (0, 0, 0, -1) back to the chart.
Vec3 to_chart(const Vec4d& y) {
  return {y[0] / (1 + y[3]), y[1] / (1 + y[3]), y[2] / (1 + y[3])};
}

// The closed form: the great circle from p along d, at arc length L on the sphere of radius R.
Vec3 great_circle_point(const Vec3& p, const Vec3& d, double L, double R) {
  const Vec4d P = to_sphere(p), V = unit_tangent(p, d);
  Vec4d y{};
  for (int c = 0; c < 4; ++c) y[c] = std::cos(L / R) * P[c] + std::sin(L / R) * V[c];
  return to_chart(y);
}

// R acos(P . Q): the distance on S^3 of radius R.
double spherical_distance(const Vec3& p, const Vec3& q, double R) {
  const Vec4d P = to_sphere(p), Q = to_sphere(q);
  double dot = 0;
  for (int c = 0; c < 4; ++c) dot += P[c] * Q[c];
  return R * std::acos(std::max(-1.0, std::min(1.0, dot)));
}

struct RayErrors {
  double end = 0;       // worst distance on S^3 from the walked end to the closed form's
  double distance = 0;  // worst |L - d(start, end)| (L < pi R: the arc is the shortest path)
};

// Rays of length L from `from` along `dirs`, each ended by max_length.
RayErrors walk_errors(const PackedMesh& mesh, double R, const Vec3& from,
                      const std::vector<Vec3>& dirs, double L) {
  const PointLocator locator(mesh);
  auto walker = make_cpu_walker(mesh, Precision::kDouble);
  std::vector<RayStart> rays;
  for (const Vec3& d : dirs) {
    auto ray = chart_ray(mesh, locator, from, d);
    EXPECT_TRUE(ray.has_value());
    if (!ray) return {INFINITY, INFINITY};
    ray->max_length = L;
    rays.push_back(*ray);
  }
  const std::vector<RayHit> hits = walker->walk(rays, 1000000);
  RayErrors errors;
  for (size_t i = 0; i < hits.size(); ++i) {
    EXPECT_EQ(hits[i].status, RayStatus::kLength) << "ray " << i;
    EXPECT_NEAR(hits[i].length, L, 1e-9);
    const Vec3 end = chart_point(mesh, hits[i].base, hits[i].position);
    errors.end =
        std::max(errors.end, spherical_distance(end, great_circle_point(from, dirs[i], L, R), R));
    if (L < kPi * R)
      errors.distance = std::max(errors.distance, std::abs(L - spherical_distance(from, end, R)));
  }
  return errors;
}

std::vector<Vec3> random_directions(int n) {
  std::mt19937 rng(11);
  std::normal_distribution<double> gauss;
  std::vector<Vec3> dirs;
  for (int i = 0; i < n; ++i) dirs.push_back({gauss(rng), gauss(rng), gauss(rng)});
  return dirs;
}

// The two resolutions every test below compares, meshed once: max_edge 0.6 (3138 tets) and 0.3
// (26587 tets), both with the default level-2 boundary sphere. (max_edge 0.5 and 0.4 give more
// tets than 0.3: TetGen's quality refinement of the stretched chart cascades there.)
constexpr double kEdges[2] = {0.6, 0.3};
const PackedMesh& unit_mesh(int k) {
  static const PackedMesh coarse = spherical_mesh(1.0, 2.0, kEdges[0]);
  static const PackedMesh fine = spherical_mesh(1.0, 2.0, kEdges[1]);
  return k == 0 ? coarse : fine;
}

const Vec3 kFrom{0.2, -0.1, 0.15};  // 2 atan 0.269 = 0.53 from the centre

// 24 rays of length 1.2 from an off-centre point in the cap of radius 2 (they stay inside it):
// the end points must follow the great circles and the lengths must be the spherical distances,
// within an error that falls from max_edge 0.6 to 0.3.
TEST(SphericalSpace, RaysFollowGreatCircles) {
  const std::vector<Vec3> dirs = random_directions(24);
  RayErrors errors[2];
  for (int k = 0; k < 2; ++k) {
    errors[k] = walk_errors(unit_mesh(k), 1.0, kFrom, dirs, 1.2);
    std::printf("spherical rho 2, max_edge %.2f: worst end error %.4g, worst |L - d| %.4g\n",
                kEdges[k], errors[k].end, errors[k].distance);
  }
  EXPECT_LT(errors[1].end, errors[0].end);
  EXPECT_LT(errors[1].distance, errors[0].distance);
  EXPECT_LT(errors[1].end, 0.06);
  EXPECT_LT(errors[1].distance, 0.012);
}

// A great circle through the chart's unit sphere (the equator of the cap's centre) has length
// 2 pi R: walked that far it must return to its start, and half as far reach the antipode -p.
TEST(SphericalSpace, GreatCircleCloses) {
  const Vec3 from{0.28, 0.96, 0.0};  // |p| = 1, off the mesh's symmetry planes
  const Vec3 along{0.0, 0.0, 1.0};   // tangent to |p| = 1: the circle stays on it
  double closing[2], antipode[2];
  for (int k = 0; k < 2; ++k) {
    closing[k] = walk_errors(unit_mesh(k), 1.0, from, {along}, 2 * kPi).end;
    antipode[k] = walk_errors(unit_mesh(k), 1.0, from, {along}, kPi).end;
    std::printf("spherical great circle, max_edge %.2f: closes within %.4g, antipode within %.4g\n",
                kEdges[k], closing[k], antipode[k]);
  }
  EXPECT_LT(closing[1], closing[0]);
  EXPECT_LT(closing[1], 0.1);
  EXPECT_LT(antipode[1], antipode[0]);
  EXPECT_LT(antipode[1], 0.08);
  // The closed form itself: 2 pi returns to the start, pi reaches -p.
  const Vec3 back = great_circle_point(from, along, 2 * kPi, 1.0);
  const Vec3 half = great_circle_point(from, along, kPi, 1.0);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(back[c], from[c], 1e-12);
    EXPECT_NEAR(half[c], -from[c], 1e-12);
  }
}

// R scales every length and nothing else: R = 2 with rho = 4 and max_edge 1.2 is the same chart
// mesh as R = 1, rho = 2, max_edge 0.6, so the same rays scaled by 2 end at the same chart points
// and every error doubles (to rounding).
TEST(SphericalSpace, EveryLengthScalesWithR) {
  const PackedMesh big = spherical_mesh(2.0, 4.0, 1.2);
  const std::vector<Vec3> dirs = random_directions(8);
  const RayErrors unit = walk_errors(unit_mesh(0), 1.0, kFrom, dirs, 1.2);
  const RayErrors scaled = walk_errors(big, 2.0, kFrom, dirs, 2.4);
  EXPECT_NEAR(scaled.end, 2 * unit.end, 1e-9);
  EXPECT_NEAR(scaled.distance, 2 * unit.distance, 1e-9);
}

}  // namespace
}  // namespace spacemesh::test
