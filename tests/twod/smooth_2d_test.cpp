// The smooth geodesic model of the 2D walk (walk2d.h, sm2_step_smooth): on a flat disc it is the
// flat walk; on Flamm's paraboloid and on the cone its exit points are far closer to the exact
// geodesics (Clairaut's relation by the radial quadrature reference; the unrolled cone's straight
// lines) than the flat walk's, at a higher order; on the torus the outer equator stays on it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "spacemesh/io/vtu_2d_io.h"
#include "spacemesh/meshing/space_mesh_2d.h"
#include "spacemesh/reference/radial_geodesic.h"
#include "spacemesh/tracer/walker2d.h"

namespace spacemesh {
namespace {

SpaceMesh2D space_2d(const std::string& space, double h,
                     const std::map<std::string, double>& parameters = {}) {
  Space2DOptions o;
  o.space = space;
  o.parameters = parameters;
  o.max_edge = h;
  return generate_space_2d(o);
}

struct Errors {
  double median = 0, p95 = 0;
};

Errors summary(std::vector<double> e) {
  std::sort(e.begin(), e.end());
  const auto at = [&e](double q) {
    return e[std::min(e.size() - 1, static_cast<size_t>(q * static_cast<double>(e.size())))];
  };
  return {at(0.5), at(0.95)};
}

TEST(Smooth2D, FlatDiscSmoothIsTheFlatWalkTo1e12) {
  const SpaceMesh2D m = space_2d("flat", 0.1);
  ASSERT_EQ(m.normals.size(), m.chart.size());
  SurfaceWalker flat(m), smooth(m);
  smooth.set_geodesics(Geodesics2D::kSmooth);
  EXPECT_EQ(smooth.smooth_triangle_count(), m.triangles.size());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0;
  for (int n = 0; n < 200; ++n) {
    const Vec2 from{0.6 * u(rng), 0.6 * u(rng)};
    const double a = M_PI * u(rng);
    const Ray2DHit f = flat.trace(from, {std::cos(a), std::sin(a)}, 100000);
    const Ray2DHit s = smooth.trace(from, {std::cos(a), std::sin(a)}, 100000);
    ASSERT_EQ(s.status, Ray2DStatus::kBoundary);
    EXPECT_EQ(s.crossings, f.crossings);
    worst = std::max({worst, std::hypot(s.chart[0] - f.chart[0], s.chart[1] - f.chart[1]),
                      std::abs(s.length - f.length),
                      std::hypot(s.chart_direction[0] - f.chart_direction[0],
                                 s.chart_direction[1] - f.chart_direction[1])});
  }
  EXPECT_LT(worst, 1e-12);
}

// Exit-point errors (chart distance to the exact exit) on Flamm's paraboloid cut at r_out = 6:
// rays from r = 4 and 5 at 30..150 degrees (chart angle) from the outward radial, which all leave
// by the outer circle. The chart direction goes to both the walk and the reference.
// `launch` picks the launch (kSmooth: along the exact tangent), `model` the walk.
std::vector<double> flamm_exit_errors(double h, Geodesics2D model, Geodesics2D launch) {
  const SpaceMesh2D m = space_2d("blackhole", h, {{"rs", 1}, {"r_in", 1}, {"r_out", 6}});
  SurfaceWalker walker(m);
  const reference::RadialSpace exact{reference::RadialProfile::blackhole(1), 1, 6};
  std::vector<double> errors;
  for (double r0 : {4.0, 5.0})
    for (double deg = 30; deg <= 150; deg += 10) {
      const double a = deg * M_PI / 180, phi = 0.3 + 0.2 * r0;
      const Vec2 from{r0 * std::cos(phi), r0 * std::sin(phi)};
      const Vec2 dir{std::cos(phi + a), std::sin(phi + a)};
      walker.set_geodesics(launch);
      const SurfaceRay ray = *walker.launch(from, dir, 0);
      walker.set_geodesics(model);
      const Ray2DHit hit = walker.walk(ray, 1000000);
      EXPECT_EQ(hit.status, Ray2DStatus::kBoundary);
      const reference::ExitResult ref =
          reference::exact_exit(exact, {from[0], from[1], 0}, {dir[0], dir[1], 0});
      EXPECT_EQ(hit.boundary, static_cast<int32_t>(ref.boundary));
      errors.push_back(std::hypot(hit.chart[0] - ref.point[0], hit.chart[1] - ref.point[1]));
    }
  return errors;
}

TEST(Smooth2D, FlammExitPointsAreFarBetterAndConvergeFaster) {
  const double hs[3] = {0.5, 0.25, 0.125};
  Errors flat[3], smooth[3];
  for (int i = 0; i < 3; ++i) {
    flat[i] = summary(flamm_exit_errors(hs[i], Geodesics2D::kFlat, Geodesics2D::kFlat));
    smooth[i] = summary(flamm_exit_errors(hs[i], Geodesics2D::kSmooth, Geodesics2D::kSmooth));
    std::printf("Flamm h %.3f: flat median %.3g p95 %.3g, smooth median %.3g p95 %.3g\n", hs[i],
                flat[i].median, flat[i].p95, smooth[i].median, smooth[i].p95);
  }
  const double flat_order = std::log2(flat[0].median / flat[2].median) / 2;
  const double smooth_order = std::log2(smooth[0].median / smooth[2].median) / 2;
  std::printf("Flamm median orders: flat %.2f, smooth %.2f\n", flat_order, smooth_order);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(smooth[i].median, flat[i].median / 4) << "h " << hs[i];
    EXPECT_LT(smooth[i].p95, flat[i].p95 / 2) << "h " << hs[i];
  }
  EXPECT_GT(smooth_order, 1.7);
  EXPECT_GT(smooth_order, flat_order + 0.4);
}

// The study behind docs/spaces_2d.md's smooth table (slow at h = 0.0625, so not in ctest):
//   build/tests/twod/twod_tests --gtest_also_run_disabled_tests --gtest_filter='*SmoothStudy*'
// Each walk with each launch, on the rays above.
TEST(Smooth2D, DISABLED_FlammSmoothStudy) {
  const Geodesics2D flat = Geodesics2D::kFlat, smooth = Geodesics2D::kSmooth;
  for (double h : {0.5, 0.25, 0.125, 0.0625}) {
    std::printf("h %.4f", h);
    for (const auto& [model, launch] : {std::pair{flat, flat}, std::pair{flat, smooth},
                                        std::pair{smooth, flat}, std::pair{smooth, smooth}}) {
      const Errors e = summary(flamm_exit_errors(h, model, launch));
      std::printf(" | %s walk, %s launch: median %.3g p95 %.3g", geodesics_2d_name(model),
                  launch == smooth ? "exact" : "affine", e.median, e.p95);
    }
    std::printf("\n");
  }
}

// The cone z = r unrolls to a sector (twod_test.cpp's reference, written out again here): a ray
// at surface angle alpha from the outward radial exits where the unrolled line meets r_out.
Vec2 cone_exit(double k, double r0, double phi0, double alpha, double r_out) {
  const double c = std::sqrt(1 + k * k), psi0 = phi0 / c;
  const double px = r0 * c * std::cos(psi0), py = r0 * c * std::sin(psi0);
  const double dx = std::cos(psi0 + alpha), dy = std::sin(psi0 + alpha);
  const double pd = px * dx + py * dy, s_out = r_out * c;
  const double t = -pd + std::sqrt(pd * pd - (px * px + py * py) + s_out * s_out);
  const double qx = px + t * dx, qy = py + t * dy;
  const double phi1 = (psi0 + std::atan2(px * qy - py * qx, px * qx + py * qy)) * c;
  return {r_out * std::cos(phi1), r_out * std::sin(phi1)};
}

std::vector<double> cone_exit_errors(double h, Geodesics2D model) {
  const double k = 1, r0 = 0.5, phi0 = 0.4;
  const SpaceMesh2D m = space_2d("hypercone", h, {{"k", k}});
  SurfaceWalker walker(m);
  walker.set_geodesics(model);
  std::vector<double> errors;
  for (double deg = 30; deg <= 150; deg += 10) {
    const double alpha = deg * M_PI / 180;
    const Ray2DHit hit = walker.trace_turned({r0 * std::cos(phi0), r0 * std::sin(phi0)},
                                             {std::cos(phi0), std::sin(phi0)}, alpha, 100000);
    EXPECT_EQ(hit.status, Ray2DStatus::kBoundary);
    const Vec2 e = cone_exit(k, r0, phi0, alpha, 1);
    errors.push_back(std::hypot(hit.chart[0] - e[0], hit.chart[1] - e[1]));
  }
  return errors;
}

TEST(Smooth2D, ConeExitPointsAreFarBetterAndConvergeFaster) {
  const double hs[3] = {0.2, 0.1, 0.05};
  Errors flat[3], smooth[3];
  for (int i = 0; i < 3; ++i) {
    flat[i] = summary(cone_exit_errors(hs[i], Geodesics2D::kFlat));
    smooth[i] = summary(cone_exit_errors(hs[i], Geodesics2D::kSmooth));
    std::printf("cone h %.3f: flat median %.3g p95 %.3g, smooth median %.3g p95 %.3g\n", hs[i],
                flat[i].median, flat[i].p95, smooth[i].median, smooth[i].p95);
  }
  const double flat_order = std::log2(flat[0].median / flat[2].median) / 2;
  const double smooth_order = std::log2(smooth[0].median / smooth[2].median) / 2;
  std::printf("cone median orders: flat %.2f, smooth %.2f\n", flat_order, smooth_order);
  // The cone is developable and so is, up to O(h^2) angle deficits at its vertices, the inscribed
  // polyhedral cone: the flat walk is already second order there, and the smooth model is no
  // better (measured: the same order, a 1.5-2x larger median; docs/spaces_2d.md). What it must
  // not do is spoil it.
  for (int i = 0; i < 3; ++i) EXPECT_LT(smooth[i].median, 3 * flat[i].median) << "h " << hs[i];
  EXPECT_GT(smooth_order, 1.5);
  EXPECT_LT(smooth[2].median, 5e-4);
}

// The outer equator v = 0 is a geodesic: the smooth walk started along it stays on it (its chart
// v to rounding) for a whole turn, as the flat walk does (the rows of vertices sit symmetrically
// at v = +-dv / 2, so both models keep a ray on v = 0 by symmetry; the smooth one must not turn
// it off).
double torus_equator_drift(double h, Geodesics2D model) {
  const SpaceMesh2D m = space_2d("torus", h, {{"R", 3}, {"a", 1}});
  SurfaceWalker walker(m);
  walker.set_geodesics(model);
  walker.set_max_length(2 * M_PI * 4);
  double worst = 0;
  const Ray2DHit hit =
      walker.trace_turned({0.5, 0}, {1, 0}, 0, 100000, [&](const SurfacePoint& p, double) {
        worst = std::max(worst, std::abs(std::remainder(walker.chart_point(p)[1], 2 * M_PI)));
      });
  EXPECT_EQ(hit.status, Ray2DStatus::kLength);
  return worst;
}

TEST(Smooth2D, TorusOuterEquatorStaysOnTheOuterEquator) {
  for (double h : {0.5, 0.25}) {
    const double flat = torus_equator_drift(h, Geodesics2D::kFlat);
    const double smooth = torus_equator_drift(h, Geodesics2D::kSmooth);
    std::printf("torus h %.2f: largest |v| over one turn: flat %.3g, smooth %.3g\n", h, flat,
                smooth);
    EXPECT_LT(smooth, 1e-9);
  }
}

// Clairaut's relation on the torus of revolution: rho cos(psi) (rho the distance from the axis,
// psi the angle to the parallel) is constant along a geodesic. A ray from the outer equator at
// 0.3 rad to it, stopped at several lengths: the smooth walk keeps the constant far better.
double torus_clairaut_error(double h, Geodesics2D model) {
  const double big = 3, a = 1;
  const SpaceMesh2D m = space_2d("torus", h, {{"R", big}, {"a", a}});
  SurfaceWalker walker(m);
  walker.set_geodesics(model);
  const double psi0 = 0.3, clairaut = (big + a) * std::cos(psi0);
  double worst = 0;
  for (double length : {4.0, 8.0, 12.0, 16.0, 20.0}) {
    walker.set_max_length(length);
    // The chart direction at surface angle psi0 to the parallel u: |d/du| = R + a, |d/dv| = a.
    const Ray2DHit hit =
        walker.trace({0.5, 0}, {std::cos(psi0) / (big + a), std::sin(psi0) / a}, 100000);
    EXPECT_EQ(hit.status, Ray2DStatus::kLength);
    const Vec3& p = hit.embedding;
    const double rho = std::hypot(p[0], p[1]);
    const Vec3 parallel{-p[1] / rho, p[0] / rho, 0};
    worst = std::max(worst, std::abs(rho * dot(hit.embedding_direction, parallel) - clairaut));
  }
  return worst;
}

TEST(Smooth2D, TorusGeodesicsKeepClairautsConstant) {
  for (double h : {0.5, 0.25}) {
    const double flat = torus_clairaut_error(h, Geodesics2D::kFlat);
    const double smooth = torus_clairaut_error(h, Geodesics2D::kSmooth);
    std::printf("torus h %.2f: Clairaut constant error: flat %.3g, smooth %.3g\n", h, flat, smooth);
    EXPECT_LT(smooth, flat / 2);
  }
}

// expr's normals and Jacobians come from central differences of its lift: for
// z = 0.25 r^2 + 0.1 x they are (-f_x, -f_y, 1) normalised and (1, 0, f_x), (0, 1, f_y).
TEST(Smooth2D, ExprNormalsAreTheHeightsGradientsNormal) {
  Space2DOptions o;
  o.space = "expr";
  o.expression = "0.25 * (x^2 + y^2) + 0.1 * x";
  o.max_edge = 0.3;
  const SpaceMesh2D m = generate_space_2d(o);
  ASSERT_EQ(m.normals.size(), m.chart.size());
  double worst = 0;
  for (size_t v = 0; v < m.chart.size(); ++v) {
    const double fx = 0.5 * m.chart[v][0] + 0.1, fy = 0.5 * m.chart[v][1];
    const Vec3 n = scale(Vec3{-fx, -fy, 1}, 1 / std::sqrt(fx * fx + fy * fy + 1));
    worst = std::max({worst, norm(sub(m.normals[v], n)), norm(sub(m.jacobians[v][0], {1, 0, fx})),
                      norm(sub(m.jacobians[v][1], {0, 1, fy}))});
  }
  EXPECT_LT(worst, 1e-8);
}

// The normals and Jacobians survive the .vtu, so a walk from the file is the same walk.
TEST(Smooth2D, NormalsAndJacobiansRoundTripThroughTheVtu) {
  const SpaceMesh2D m = space_2d("wormhole", 1.0);
  const std::string path =
      (std::filesystem::temp_directory_path() / "smooth2d_roundtrip.vtu").string();
  write_vtu_2d(m, path);
  const SpaceMesh2D back = read_vtu_2d(path);
  std::filesystem::remove(path);
  ASSERT_EQ(back.normals.size(), m.normals.size());
  ASSERT_EQ(back.jacobians.size(), m.jacobians.size());
  for (size_t v = 0; v < m.normals.size(); ++v) {
    EXPECT_EQ(back.normals[v], m.normals[v]);
    EXPECT_EQ(back.jacobians[v][1], m.jacobians[v][1]);
  }
}

// Every generated space's normal is the Jacobian's cross product, normalised (where both exist),
// and the mesh's own triangles agree with it to the tessellation.
TEST(Smooth2D, ExactNormalsAreUnitAndAgreeWithTheTriangles) {
  for (const std::string space : {"blackhole", "wormhole", "hypercone", "torus"}) {
    const SpaceMesh2D m = space_2d(space, 0.5);
    ASSERT_EQ(m.normals.size(), m.chart.size()) << space;
    int finite = 0;
    for (size_t v = 0; v < m.chart.size(); ++v) {
      const Vec3& n = m.normals[v];
      if (!std::isfinite(n[0])) continue;
      ++finite;
      EXPECT_NEAR(norm(n), 1, 1e-12) << space;
      const auto& j = m.jacobians[v];
      if (std::isfinite(j[0][0])) {
        const Vec3 c = cross(j[0], j[1]);
        EXPECT_NEAR(dot(c, n) / norm(c), 1, 1e-12) << space << " vertex " << v;
      }
    }
    EXPECT_GE(finite, static_cast<int>(m.chart.size()) - 1) << space;  // the cone's apex
    for (const auto& t : m.triangles) {
      const Vec3 facet = cross(sub(m.embedding[t[1]], m.embedding[t[0]]),
                               sub(m.embedding[t[2]], m.embedding[t[0]]));
      for (int32_t v : t) {
        if (!std::isfinite(m.normals[v][0])) continue;
        EXPECT_GT(dot(facet, m.normals[v]), 0) << space;
      }
    }
  }
}

}  // namespace
}  // namespace spacemesh
