// The Ellis drainhole as a metric space (space `ellis`, meshing/src/builtin_spaces.cpp): ds^2 =
// dl^2 + (l^2 + b^2) dOmega^2 in the conformally flat chart l = (rho - b^2/rho) / 2, ds^2 =
// (1 + b^2/|p|^2)^2 |dp|^2 / 4, meshed by edge lengths between the mouths l = +-l_max. Its
// geodesics keep the angular momentum L = (l^2 + b^2) dphi/ds: radial ones (L = 0) cross from
// mouth to mouth in 2 l_max, those with L < b pass the throat, those with L > b turn back at
// l^2 + b^2 = L^2. The walked exits must agree with quadratures of those equations within a
// discretisation error that falls with refinement.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>

#include "chart_walk_fixtures.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/walker.h"

namespace spacemesh::test {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kB = 1.0;
constexpr double kLMax = 6.0;
constexpr int32_t kMouthA = 0;  // rho > b, l = +l_max
constexpr int32_t kMouthB = 1;  // rho < b, l = -l_max

// The chart radius of proper distance l from the throat: rho - b^2/rho = 2 l.
double chart_radius(double l) {
  return l + std::sqrt(l * l + kB * kB);
}

// A mesh, and where its tets are small in the metric: the mean metric edge length of the tets
// whose chart centroid lies within b of the throat (|l| < b) and of those beyond 4 b (|l| > 4 b).
struct EllisMesh {
  PackedMesh packed;
  size_t tets = 0;
  double throat_edge = 0;
  double far_edge = 0;
};

EllisMesh ellis_mesh(double max_edge, double tolerance = 0) {
  SpaceSpec spec;
  spec.space = "ellis";
  spec.parameters["b"] = kB;
  spec.parameters["l_max"] = kLMax;
  spec.resolution.max_edge = max_edge;
  spec.resolution.tolerance = tolerance;
  GenerateOptions options;
  options.quiet = true;
  GenerateResult result = generate_space(spec, options);
  EXPECT_TRUE(result.checks.passed()) << result.checks.summary();
  const SpaceMesh& m = result.mesh;
  EXPECT_TRUE(m.embedding.empty());
  EllisMesh out;
  out.tets = m.tets.size();
  double sum[2] = {0, 0};
  size_t count[2] = {0, 0};
  for (size_t t = 0; t < m.tets.size(); ++t) {
    Vec3 c{0, 0, 0};
    for (int k = 0; k < 4; ++k)
      for (int a = 0; a < 3; ++a) c[a] += 0.25 * m.chart[m.tets[t][k]][a];
    const double rho = norm(c);
    const double l = std::abs(rho - kB * kB / rho) / 2;
    const int zone = l < kB ? 0 : (l > 4 * kB ? 1 : -1);
    if (zone < 0) continue;
    for (double e : m.edge_lengths[t]) sum[zone] += e / 6;
    ++count[zone];
  }
  out.throat_edge = sum[0] / std::max<size_t>(count[0], 1);
  out.far_edge = sum[1] / std::max<size_t>(count[1], 1);
  std::printf(
      "ellis b %g, l_max %g, max_edge %g, tolerance %g: %zu tets; mean metric edge %.3g at the "
      "throat (|l| < b), %.3g beyond 4 b\n",
      kB, kLMax, max_edge, tolerance, out.tets, out.throat_edge, out.far_edge);
  out.packed = pack_bases(m);
  return out;
}

// The two resolutions every test compares, meshed once, and a tolerance mesh of about the fine
// one's tet count.
constexpr double kEdges[2] = {3.0, 1.5};
constexpr double kTolerance = 1.0;
const EllisMesh& ellis_at(int k) {
  static const EllisMesh coarse = ellis_mesh(kEdges[0]);
  static const EllisMesh fine = ellis_mesh(kEdges[1]);
  static const EllisMesh by_tolerance = ellis_mesh(0, kTolerance);
  return k == 0 ? coarse : k == 1 ? fine : by_tolerance;
}
const PackedMesh& mesh_at(int k) {
  return ellis_at(k).packed;
}

double dot(const Vec3& a, const Vec3& c) {
  return a[0] * c[0] + a[1] * c[1] + a[2] * c[2];
}
Vec3 unit(const Vec3& v) {
  const double n = std::sqrt(dot(v, v));
  return {v[0] / n, v[1] / n, v[2] / n};
}

// Composite Simpson on [a, c] with n (even) intervals.
double simpson(const std::function<double(double)>& f, double a, double c, int n = 2000) {
  const double h = (c - a) / n;
  double sum = f(a) + f(c);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4 : 2) * f(a + i * h);
  return sum * h / 3;
}

// The swept angle and the length of the geodesic of angular momentum L from l0 (moving inward)
// to the mouth it leaves by: dphi/dl = L / ((l^2 + b^2) sqrt(1 - L^2 / (l^2 + b^2))) and
// ds/dl = 1 / sqrt(1 - L^2 / (l^2 + b^2)). L < b: from l0 down to -l_max. L > b: in to the
// turning point l_t = sqrt(L^2 - b^2) and out to +l_max, integrated in u = sqrt(l^2 + b^2 - L^2)
// (l dl = u du), where both integrands are smooth at the turning point.
struct Quadrature {
  double phi = 0;
  double length = 0;
};
Quadrature closed_form(double L, double l0) {
  Quadrature q;
  if (L < kB) {
    const auto k = [L](double l) { return std::sqrt(1 - L * L / (l * l + kB * kB)); };
    q.phi = simpson([&](double l) { return L / ((l * l + kB * kB) * k(l)); }, -kLMax, l0);
    q.length = simpson([&](double l) { return 1 / k(l); }, -kLMax, l0);
  } else {
    const auto u_of = [L](double l) { return std::sqrt(l * l + kB * kB - L * L); };
    const auto dphi = [L](double u) {
      return L / (std::sqrt(u * u + L * L) * std::sqrt(u * u + L * L - kB * kB));
    };
    const auto ds = [L](double u) {
      return std::sqrt(u * u + L * L) / std::sqrt(u * u + L * L - kB * kB);
    };
    q.phi = simpson(dphi, 0, u_of(l0)) + simpson(dphi, 0, u_of(kLMax));
    q.length = simpson(ds, 0, u_of(l0)) + simpson(ds, 0, u_of(kLMax));
  }
  return q;
}

std::vector<Vec3> random_directions(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss;
  std::vector<Vec3> dirs;
  for (int i = 0; i < n; ++i) dirs.push_back(unit({gauss(rng), gauss(rng), gauss(rng)}));
  return dirs;
}

// Rays from just inside mouth A (l = l_max - 1, inside the coarse mesh's polyhedral mouth) aimed at
// the chart centre, in 16 directions: each passes the throat and leaves by mouth B after l0 +
// l_max, at the point rho_b p / |p| of the inner sphere (a radial geodesic stays on its chart ray;
// the chart centre is not in the space). The worst |length - (l0 + l_max)| and exit angle.
struct Errors {
  double first = 0;   // radial: length; angular: swept angle phi
  double second = 0;  // radial: exit angle; angular: length
};
Errors radial_errors(const PackedMesh& mesh, const char* label) {
  const double l0 = kLMax - 1;
  const std::vector<Vec3> normals = random_directions(16, 5);
  std::vector<Vec3> from, dirs;
  for (const Vec3& n : normals) {
    const double rho = chart_radius(l0);
    from.push_back({rho * n[0], rho * n[1], rho * n[2]});
    dirs.push_back({-n[0], -n[1], -n[2]});
  }
  Errors worst;
  const std::vector<ChartExit> exits = walk_chart_rays(mesh, from, dirs);
  EXPECT_EQ(exits.size(), from.size());
  for (size_t i = 0; i < exits.size(); ++i) {
    EXPECT_EQ(exits[i].hit.status, RayStatus::kBoundary) << "ray " << i;
    EXPECT_EQ(exits[i].hit.boundary_id, kMouthB) << "ray " << i;
    worst.first = std::max(worst.first, std::abs(exits[i].hit.length - (l0 + kLMax)));
    // The exit point's direction from the chart centre: the start's.
    const double c = dot(unit(exits[i].chart), normals[i]);
    worst.second = std::max(worst.second, std::acos(std::min(1.0, c)));
  }
  std::printf("ellis radial, %s: worst |length - %.2f| %.4g, worst exit angle %.4g\n", label,
              l0 + kLMax, worst.first, worst.second);
  return worst;
}

// Rays from l = l_max / 2 on sheet A with angular momentum L = 0.5 b (through the throat, out by
// mouth B) and L = 1.5 b (turned back at l = sqrt(L^2 - b^2), out by mouth A): the mouth, the
// swept angle in the plane of the ray and the length must match the quadrature.
struct Case {
  double L;
  int32_t mouth;
};
const Case kCases[2] = {{0.5 * kB, kMouthB}, {1.5 * kB, kMouthA}};

Errors angular_errors(const PackedMesh& mesh, const Case& c, const char* label) {
  const double l0 = kLMax / 2;
  const double areal0 = std::sqrt(l0 * l0 + kB * kB);
  // Several start points and ray planes, off the mesh's symmetry planes.
  const std::vector<Vec3> normals = random_directions(6, 17);
  const std::vector<Vec3> others = random_directions(6, 23);
  const Quadrature expected = closed_form(c.L, l0);
  EXPECT_LT(expected.phi, kPi);
  // The chart is conformal, so the chart angle from the inward radial is the metric angle:
  // L = areal radius * sin(alpha).
  const double alpha = std::asin(c.L / areal0);
  std::vector<Vec3> from, dirs, e1s, e2s;
  for (size_t i = 0; i < normals.size(); ++i) {
    const Vec3 e1 = normals[i];
    const double along = dot(others[i], e1);
    const Vec3 e2 = unit(
        {others[i][0] - along * e1[0], others[i][1] - along * e1[1], others[i][2] - along * e1[2]});
    const double rho = chart_radius(l0);
    from.push_back({rho * e1[0], rho * e1[1], rho * e1[2]});
    Vec3 d{};
    for (int a = 0; a < 3; ++a) d[a] = -std::cos(alpha) * e1[a] + std::sin(alpha) * e2[a];
    dirs.push_back(d);
    e1s.push_back(e1);
    e2s.push_back(e2);
  }
  Errors worst;
  const std::vector<ChartExit> exits = walk_chart_rays(mesh, from, dirs);
  EXPECT_EQ(exits.size(), from.size());
  for (size_t i = 0; i < exits.size(); ++i) {
    EXPECT_EQ(exits[i].hit.status, RayStatus::kBoundary) << "L " << c.L << " ray " << i;
    EXPECT_EQ(exits[i].hit.boundary_id, c.mouth) << "L " << c.L << " ray " << i;
    const double phi = std::atan2(dot(exits[i].chart, e2s[i]), dot(exits[i].chart, e1s[i]));
    // Both swept angles are under pi (checked above), so atan2's range holds them.
    worst.first = std::max(worst.first, std::abs(phi - expected.phi));
    worst.second = std::max(worst.second, std::abs(exits[i].hit.length - expected.length));
  }
  std::printf(
      "ellis L %.2f b, %s: quadrature phi %.4f, length %.4f; worst |dphi| %.4g, worst |dlength| "
      "%.4g\n",
      c.L, label, expected.phi, expected.length, worst.first, worst.second);
  return worst;
}

std::string edge_label(int k) {
  return "max_edge " + std::to_string(kEdges[k]).substr(0, 4);
}

TEST(EllisSpace, RadialRaysCrossTheThroatInTwiceLMax) {
  const Errors coarse = radial_errors(mesh_at(0), edge_label(0).c_str());
  const Errors fine = radial_errors(mesh_at(1), edge_label(1).c_str());
  EXPECT_LT(fine.first, coarse.first);
  EXPECT_LT(fine.second, coarse.second);
  // Measured 0.452 -> 0.130 in length and 0.88 -> 0.41 rad in exit angle (mouth B is tiny in the
  // chart: 0.41 rad is 2.5 b on its sphere of areal radius 6.1 b, the throat's defocusing having
  // grown the walk's small angular momentum).
  EXPECT_LT(fine.first, 0.2);
  EXPECT_LT(fine.second, 0.6);
}

TEST(EllisSpace, AngularMomentumDecidesTheMouth) {
  for (const Case& c : kCases) {
    const Errors coarse = angular_errors(mesh_at(0), c, edge_label(0).c_str());
    const Errors fine = angular_errors(mesh_at(1), c, edge_label(1).c_str());
    EXPECT_LT(fine.first, coarse.first) << "L " << c.L;
    EXPECT_LT(fine.second, coarse.second) << "L " << c.L;
    // Measured: L = 0.5 b, |dphi| 0.486 -> 0.135, |dlength| 0.493 -> 0.103; L = 1.5 b, |dphi|
    // 0.226 -> 0.109, |dlength| 0.304 -> 0.162.
    EXPECT_LT(fine.first, 0.2) << "L " << c.L;
    EXPECT_LT(fine.second, 0.25) << "L " << c.L;
  }
}

// Refinement by tolerance alone (the metric's relative variation over a tet at most 1, no
// max_edge): the tets gather at the throat, where the conformal factor (1 + b^2/rho^2)^2 / 4
// changes fastest, and with about as many tets as max_edge 1.5 the radial crossing, which spends
// the most length near the throat, is more accurate. The rays with angular momentum are not: the
// far field is left coarser than max_edge 1.5 makes it (docs/metric_spaces.md has the numbers).
TEST(EllisSpace, ToleranceMeshIsFinerAtTheThroat) {
  const EllisMesh& uniform = ellis_at(1);
  const EllisMesh& adapted = ellis_at(2);
  // Measured 24634 tets against 25524.
  EXPECT_LT(std::abs(double(adapted.tets) - double(uniform.tets)), 0.1 * double(uniform.tets));
  // Measured: mean metric edge 0.406 at the throat and 1.17 beyond 4 b (ratio 0.35), against
  // 0.571 and 0.953 (0.60) with max_edge 1.5.
  EXPECT_LT(adapted.throat_edge / adapted.far_edge, 0.7 * uniform.throat_edge / uniform.far_edge);
  const std::string label = "tolerance " + std::to_string(kTolerance).substr(0, 4);
  const Errors radial_u = radial_errors(uniform.packed, edge_label(1).c_str());
  const Errors radial_t = radial_errors(adapted.packed, label.c_str());
  // Measured: length 0.068 against 0.130; exit angle 0.4079 against 0.4077.
  EXPECT_LT(radial_t.first, 0.75 * radial_u.first);
  EXPECT_LT(radial_t.second, 1.05 * radial_u.second);
  for (const Case& c : kCases) {
    // Measured |dphi|, |dlength|: L = 0.5 b 0.64, 0.29 (max_edge 1.5: 0.135, 0.103); L = 1.5 b
    // 0.23, 0.36 (0.109, 0.162). Only the mouths (checked inside) and a loose bound are asserted.
    const Errors t = angular_errors(adapted.packed, c, label.c_str());
    EXPECT_LT(t.first, 0.8) << "L " << c.L;
    EXPECT_LT(t.second, 0.5) << "L " << c.L;
  }
}

// The quadrature itself: with L -> 0 it is the radial crossing (phi 0, length l0 + l_max), and
// just under and over b both branches give finite angles that grow toward the throat's circular
// orbit L = b.
TEST(EllisSpace, QuadratureLimits) {
  const Quadrature radial = closed_form(1e-9, 3.0);
  EXPECT_NEAR(radial.phi, 0, 1e-8);
  EXPECT_NEAR(radial.length, 3.0 + kLMax, 1e-8);
  EXPECT_GT(closed_form(0.9, 3.0).phi, closed_form(0.5, 3.0).phi);
  EXPECT_GT(closed_form(1.1, 3.0).phi, closed_form(1.5, 3.0).phi);
}

}  // namespace
}  // namespace spacemesh::test
