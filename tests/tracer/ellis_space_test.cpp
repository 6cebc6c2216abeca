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

PackedMesh ellis_mesh(double max_edge) {
  SpaceSpec spec;
  spec.space = "ellis";
  spec.parameters["b"] = kB;
  spec.parameters["l_max"] = kLMax;
  spec.resolution.max_edge = max_edge;
  GenerateOptions options;
  options.quiet = true;
  GenerateResult result = generate_space(spec, options);
  EXPECT_TRUE(result.checks.passed()) << result.checks.summary();
  EXPECT_TRUE(result.mesh.embedding.empty());
  std::printf("ellis b %g, l_max %g, max_edge %g: %zu tets\n", kB, kLMax, max_edge,
              result.mesh.tets.size());
  return pack_bases(result.mesh);
}

// The two resolutions every test compares, meshed once.
constexpr double kEdges[2] = {3.0, 1.5};
const PackedMesh& mesh_at(int k) {
  static const PackedMesh coarse = ellis_mesh(kEdges[0]);
  static const PackedMesh fine = ellis_mesh(kEdges[1]);
  return k == 0 ? coarse : fine;
}

// The chart radius of proper distance l from the throat: rho - b^2/rho = 2 l.
double chart_radius(double l) {
  return l + std::sqrt(l * l + kB * kB);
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

struct Exit {
  RayHit hit;
  Vec3 chart{};
};
std::vector<Exit> walk(const PackedMesh& mesh, const std::vector<Vec3>& from,
                       const std::vector<Vec3>& dirs) {
  const PointLocator locator(mesh);
  auto walker = make_cpu_walker(mesh, Precision::kDouble);
  std::vector<RayStart> rays;
  for (size_t i = 0; i < from.size(); ++i) {
    auto ray = chart_ray(mesh, locator, from[i], dirs[i]);
    EXPECT_TRUE(ray.has_value()) << "ray " << i;
    if (!ray) return {};
    rays.push_back(*ray);
  }
  std::vector<Exit> exits;
  for (const RayHit& hit : walker->walk(rays, 1000000))
    exits.push_back({hit, chart_point(mesh, hit.base, hit.position)});
  return exits;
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
// the chart centre is not in the space).
TEST(EllisSpace, RadialRaysCrossTheThroatInTwiceLMax) {
  const double l0 = kLMax - 1;
  const std::vector<Vec3> normals = random_directions(16, 5);
  std::vector<Vec3> from, dirs;
  for (const Vec3& n : normals) {
    const double rho = chart_radius(l0);
    from.push_back({rho * n[0], rho * n[1], rho * n[2]});
    dirs.push_back({-n[0], -n[1], -n[2]});
  }
  double worst_length[2] = {0, 0}, worst_angle[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    const std::vector<Exit> exits = walk(mesh_at(k), from, dirs);
    ASSERT_EQ(exits.size(), from.size());
    for (size_t i = 0; i < exits.size(); ++i) {
      EXPECT_EQ(exits[i].hit.status, RayStatus::kBoundary) << "ray " << i;
      EXPECT_EQ(exits[i].hit.boundary_id, kMouthB) << "ray " << i;
      worst_length[k] = std::max(worst_length[k], std::abs(exits[i].hit.length - (l0 + kLMax)));
      // The exit point's direction from the chart centre: the start's.
      const double c = dot(unit(exits[i].chart), normals[i]);
      worst_angle[k] = std::max(worst_angle[k], std::acos(std::min(1.0, c)));
    }
    std::printf("ellis radial, max_edge %.2f: worst |length - %.2f| %.4g, worst exit angle %.4g\n",
                kEdges[k], l0 + kLMax, worst_length[k], worst_angle[k]);
  }
  EXPECT_LT(worst_length[1], worst_length[0]);
  EXPECT_LT(worst_angle[1], worst_angle[0]);
  // Measured 0.452 -> 0.130 in length and 0.88 -> 0.41 rad in exit angle (mouth B is tiny in the
  // chart: 0.41 rad is 2.5 b on its sphere of areal radius 6.1 b, the throat's defocusing having
  // grown the walk's small angular momentum).
  EXPECT_LT(worst_length[1], 0.2);
  EXPECT_LT(worst_angle[1], 0.6);
}

// Rays from l = l_max / 2 on sheet A with angular momentum L = 0.5 b (through the throat, out by
// mouth B) and L = 1.5 b (turned back at l = sqrt(L^2 - b^2), out by mouth A): the mouth, the
// swept angle in the plane of the ray and the length must match the quadrature.
TEST(EllisSpace, AngularMomentumDecidesTheMouth) {
  const double l0 = kLMax / 2;
  const double areal0 = std::sqrt(l0 * l0 + kB * kB);
  struct Case {
    double L;
    int32_t mouth;
  };
  const Case cases[2] = {{0.5 * kB, kMouthB}, {1.5 * kB, kMouthA}};
  // Several start points and ray planes, off the mesh's symmetry planes.
  const std::vector<Vec3> normals = random_directions(6, 17);
  const std::vector<Vec3> others = random_directions(6, 23);
  for (const Case& c : cases) {
    const Quadrature expected = closed_form(c.L, l0);
    // The chart is conformal, so the chart angle from the inward radial is the metric angle:
    // L = areal radius * sin(alpha).
    const double alpha = std::asin(c.L / areal0);
    std::vector<Vec3> from, dirs, e1s, e2s;
    for (size_t i = 0; i < normals.size(); ++i) {
      const Vec3 e1 = normals[i];
      const double along = dot(others[i], e1);
      const Vec3 e2 = unit({others[i][0] - along * e1[0], others[i][1] - along * e1[1],
                            others[i][2] - along * e1[2]});
      const double rho = chart_radius(l0);
      from.push_back({rho * e1[0], rho * e1[1], rho * e1[2]});
      Vec3 d{};
      for (int a = 0; a < 3; ++a) d[a] = -std::cos(alpha) * e1[a] + std::sin(alpha) * e2[a];
      dirs.push_back(d);
      e1s.push_back(e1);
      e2s.push_back(e2);
    }
    double worst_phi[2] = {0, 0}, worst_length[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      const std::vector<Exit> exits = walk(mesh_at(k), from, dirs);
      ASSERT_EQ(exits.size(), from.size());
      for (size_t i = 0; i < exits.size(); ++i) {
        EXPECT_EQ(exits[i].hit.status, RayStatus::kBoundary) << "L " << c.L << " ray " << i;
        EXPECT_EQ(exits[i].hit.boundary_id, c.mouth) << "L " << c.L << " ray " << i;
        const double phi = std::atan2(dot(exits[i].chart, e2s[i]), dot(exits[i].chart, e1s[i]));
        // Both swept angles are under pi (printed below), so atan2's range holds them.
        worst_phi[k] = std::max(worst_phi[k], std::abs(phi - expected.phi));
        worst_length[k] =
            std::max(worst_length[k], std::abs(exits[i].hit.length - expected.length));
      }
      std::printf(
          "ellis L %.2f b, max_edge %.2f: quadrature phi %.4f, length %.4f; worst |dphi| %.4g, "
          "worst |dlength| %.4g\n",
          c.L, kEdges[k], expected.phi, expected.length, worst_phi[k], worst_length[k]);
    }
    EXPECT_LT(expected.phi, kPi);
    EXPECT_LT(worst_phi[1], worst_phi[0]) << "L " << c.L;
    EXPECT_LT(worst_length[1], worst_length[0]) << "L " << c.L;
    // Measured: L = 0.5 b, |dphi| 0.486 -> 0.135, |dlength| 0.493 -> 0.103; L = 1.5 b, |dphi|
    // 0.226 -> 0.109, |dlength| 0.304 -> 0.162.
    EXPECT_LT(worst_phi[1], 0.2) << "L " << c.L;
    EXPECT_LT(worst_length[1], 0.25) << "L " << c.L;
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
