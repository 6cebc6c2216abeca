// The t = const slice of Kerr in Boyer-Lindquist coordinates (space `kerr-slice`,
// kerr_slice_metric in meshing/metric.h): the Cartesian-chart metric must be J^T g_BL J, reduce to
// the Schwarzschild slice in areal coordinates at a = 0 (and then mesh and trace as the black
// hole's metric given as expressions does), and its symmetric geodesics must come out of the
// walk: the polar axis (a geodesic by rotational symmetry) with the length of the closed-form
// quadrature, and equatorial rays (the plane is fixed by the reflection z -> -z) staying in it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>

#include "chart_walk_fixtures.h"
#include "spacemesh/meshing/metric.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/reference/radial_geodesic.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/vec.h"

namespace spacemesh::test {
namespace {

constexpr double kRs = 1.0;
constexpr double kM = kRs / 2;
constexpr double kSpin = 0.45;  // a = 0.9 M
constexpr int32_t kOuter = 0;
constexpr int32_t kInner = 1;

using Matrix = std::array<std::array<double, 3>, 3>;

Matrix as_matrix(const MetricComponents& g) {
  return {{{g[0], g[1], g[2]}, {g[1], g[3], g[4]}, {g[2], g[4], g[5]}}};
}

// The Boyer-Lindquist spatial metric diag(rho^2/Delta, rho^2, Sigma^2 sin^2/rho^2) in (r, theta,
// phi) pulled back to the chart by the Jacobian J = d(r, theta, phi)/d(x, y, z): J^T G J. An
// independent route to kerr_slice_metric: no frame, no identity for the azimuthal term.
Matrix boyer_lindquist_in_chart(double rs, double a, const Vec3& p) {
  const double x = p[0], y = p[1], z = p[2];
  const double s2 = x * x + y * y, s = std::sqrt(s2);
  const double r2 = s2 + z * z, r = std::sqrt(r2);
  const double cos_t = z / r, sin_t = s / r;
  const double rho2 = r2 + a * a * cos_t * cos_t;
  const double delta = r2 - rs * r + a * a;
  const double sigma2 = (r2 + a * a) * (r2 + a * a) - a * a * delta * sin_t * sin_t;
  const double G[3] = {rho2 / delta, rho2, sigma2 / rho2 * sin_t * sin_t};
  const double J[3][3] = {
      {x / r, y / r, z / r}, {x * z / (r2 * s), y * z / (r2 * s), -s / r2}, {-y / s2, x / s2, 0.0}};
  Matrix g{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) g[i][j] += J[k][i] * G[k] * J[k][j];
  return g;
}

double largest(const Matrix& m) {
  double v = 0;
  for (const auto& row : m)
    for (double e : row) v = std::max(v, std::abs(e));
  return v;
}

// Points of the shell 1.1 r_+ .. 10 rs in random directions, a few of them close to the axis.
std::vector<Vec3> shell_points(double a, int n, unsigned seed) {
  const double r_plus = kM + std::sqrt(kM * kM - a * a);
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> radius(1.1 * r_plus, 10 * kRs);
  std::vector<Vec3> points;
  for (int i = 0; i < n; ++i) {
    Vec3 d{gauss(rng), gauss(rng), gauss(rng)};
    if (i % 5 == 0) d[0] *= 1e-4, d[1] *= 1e-4;  // 1e-4 rad from the axis
    const double scale = radius(rng) / norm(d);
    points.push_back({d[0] * scale, d[1] * scale, d[2] * scale});
  }
  return points;
}

TEST(KerrSlice, MetricIsTheBoyerLindquistMetricInTheChart) {
  for (double a : {kSpin, -0.3, 0.1}) {
    double worst = 0;
    for (const Vec3& p : shell_points(a, 200, 3)) {
      const Matrix expected = boyer_lindquist_in_chart(kRs, a, p);
      const Matrix got = as_matrix(kerr_slice_metric(kRs, a, p));
      Matrix diff{};
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) diff[i][j] = got[i][j] - expected[i][j];
      worst = std::max(worst, largest(diff) / largest(expected));
    }
    std::printf("a %g: worst |g - J^T g_BL J| / |g| over 200 points %.3g\n", a, worst);
    // The Jacobian route loses digits near the axis (1/s2 against s2): 1e-9 there.
    EXPECT_LT(worst, 1e-9) << "a " << a;
  }
}

TEST(KerrSlice, MetricIsSmoothOnTheAxisAndEven) {
  // On the axis rho^2 = r^2 + a^2: g = (r^2 + a^2)/r^2 I + ((r^2 + a^2)/Delta - (r^2 + a^2)/r^2)
  // z^ z^T, finite, with no 0/0.
  for (double z : {-3.0, 0.9, 7.5}) {
    const double r = std::abs(z);
    const double rho2 = r * r + kSpin * kSpin, delta = r * r - kRs * r + kSpin * kSpin;
    const MetricComponents g = kerr_slice_metric(kRs, kSpin, {0, 0, z});
    EXPECT_NEAR(g[0], rho2 / (r * r), 1e-14);
    EXPECT_NEAR(g[3], rho2 / (r * r), 1e-14);
    EXPECT_NEAR(g[5], rho2 / delta, 1e-14);
    EXPECT_EQ(g[1], 0);
    EXPECT_EQ(g[2], 0);
    EXPECT_EQ(g[4], 0);
  }
  // Only a^2 enters a spatial slice.
  for (const Vec3& p : shell_points(kSpin, 20, 9))
    EXPECT_EQ(kerr_slice_metric(kRs, kSpin, p), kerr_slice_metric(kRs, -kSpin, p));
}

TEST(KerrSlice, NonSpinningSliceIsSchwarzschildInArealCoordinates) {
  double worst = 0;
  for (const Vec3& p : shell_points(0, 200, 4)) {
    const double r = norm(p);
    const double f = kRs / (r - kRs) / (r * r);  // delta + rs/(r - rs) p p^T / r^2
    const MetricComponents schwarzschild{1 + f * p[0] * p[0], f * p[0] * p[1], f * p[0] * p[2],
                                         1 + f * p[1] * p[1], f * p[1] * p[2], 1 + f * p[2] * p[2]};
    const MetricComponents g = kerr_slice_metric(kRs, 0, p);
    for (int k = 0; k < 6; ++k) worst = std::max(worst, std::abs(g[k] - schwarzschild[k]));
  }
  std::printf("a 0: worst |g - g_Schwarzschild| %.3g\n", worst);
  EXPECT_LT(worst, 1e-12);
}

SpaceMesh generate(const SpaceSpec& spec) {
  GenerateOptions options;
  options.quiet = true;
  GenerateResult result = generate_space(spec, options);
  EXPECT_TRUE(result.checks.passed()) << result.checks.summary();
  EXPECT_TRUE(result.mesh.embedding.empty());
  std::printf("%s max_edge %g: %zu tets\n", spec.space.c_str(), spec.resolution.max_edge,
              result.mesh.tets.size());
  return std::move(result.mesh);
}

Vec3 unit(const Vec3& v) {
  const double n = norm(v);
  return {v[0] / n, v[1] / n, v[2] / n};
}

// a = 0 on the shell 1.5 .. 4: kerr-slice and the black hole's spatial metric written out as
// --metric expressions are the same metric on the same shell with the same sphere levels, so
// TetGen gets the same input and the same refinement answers; the walked rays must agree far
// inside their discretisation error (measured here against Schwarzschild's radial closed form).
TEST(KerrSlice, NonSpinningMeshTracesAsTheBlackholeMetric) {
  SpaceSpec kerr;
  kerr.space = "kerr-slice";
  kerr.parameters = {{"rs", kRs}, {"a", 0.0}, {"r_in", 1.5}, {"r_out", 4.0}};
  kerr.resolution.max_edge = 1.6;
  SpaceSpec expressions;
  expressions.space = "metric";
  expressions.domain = "shell:1.5,4";
  expressions.parameters = {{"rs", kRs}};
  const std::string f = "rs/(r-rs)/r^2";
  expressions.metric_expressions = {"1+" + f + "*x*x", f + "*x*y", f + "*x*z",
                                    "1+" + f + "*y*y", f + "*y*z", "1+" + f + "*z*z"};
  expressions.resolution.max_edge = 1.6;
  const PackedMesh a = pack_bases(generate(kerr));
  const PackedMesh b = pack_bases(generate(expressions));
  EXPECT_EQ(a.tet_count(), b.tet_count());
  // Rays from r = 3.5 in 24 directions (half of them inward, to the inner sphere).
  std::mt19937 rng(11);
  std::normal_distribution<double> gauss;
  std::vector<Vec3> from, dirs;
  for (int i = 0; i < 24; ++i) {
    const Vec3 n = unit({gauss(rng), gauss(rng), gauss(rng)});
    from.push_back({3.5 * n[0], 3.5 * n[1], 3.5 * n[2]});
    const Vec3 d = unit({gauss(rng), gauss(rng), gauss(rng)});
    const double s = (i % 2 ? 1.0 : -1.0) * (dot(d, n) < 0 ? -1.0 : 1.0);
    dirs.push_back({s * d[0], s * d[1], s * d[2]});
  }
  const std::vector<ChartExit> ea = walk_chart_rays(a, from, dirs),
                               eb = walk_chart_rays(b, from, dirs);
  ASSERT_EQ(ea.size(), from.size());
  ASSERT_EQ(eb.size(), from.size());
  double worst_point = 0, worst_length = 0;
  for (size_t i = 0; i < ea.size(); ++i) {
    EXPECT_EQ(ea[i].hit.status, eb[i].hit.status) << "ray " << i;
    EXPECT_EQ(ea[i].hit.boundary_id, eb[i].hit.boundary_id) << "ray " << i;
    worst_point = std::max(worst_point, norm(sub(ea[i].chart, eb[i].chart)));
    worst_length = std::max(worst_length, std::abs(ea[i].hit.length - eb[i].hit.length));
  }
  // The discretisation error of the same mesh: radial rays from r = 3.5 in and out against
  // Schwarzschild's s(r) = sqrt(r (r - rs)) + rs ln(sqrt(r) + sqrt(r - rs)).
  const auto s = [](double r) {
    return std::sqrt(r * (r - kRs)) + kRs * std::log(std::sqrt(r) + std::sqrt(r - kRs));
  };
  std::vector<Vec3> radial_from, radial_dirs;
  for (int i = 0; i < 8; ++i) {
    const Vec3 n = unit({gauss(rng), gauss(rng), gauss(rng)});
    radial_from.push_back({3.5 * n[0], 3.5 * n[1], 3.5 * n[2]});
    const double sign = i % 2 ? 1.0 : -1.0;
    radial_dirs.push_back({sign * n[0], sign * n[1], sign * n[2]});
  }
  double worst_radial = 0;
  const std::vector<ChartExit> er = walk_chart_rays(a, radial_from, radial_dirs);
  ASSERT_EQ(er.size(), radial_from.size());
  for (size_t i = 0; i < er.size(); ++i) {
    const double expected = i % 2 ? s(4.0) - s(3.5) : s(3.5) - s(1.5);
    worst_radial = std::max(worst_radial, std::abs(er[i].hit.length - expected));
  }
  std::printf(
      "a 0, shell 1.5..4, max_edge 1.6: kerr-slice vs metric expressions, 24 rays: worst end "
      "point %.3g, worst length %.3g; radial lengths vs the closed form: worst %.3g\n",
      worst_point, worst_length, worst_radial);
  EXPECT_GT(worst_radial, 1e-3);  // the discretisation error is there ...
  EXPECT_LT(worst_point, 1e-6);   // ... and the two meshes agree far inside it
  EXPECT_LT(worst_length, 1e-6);
}

// The black hole given as a metric (kerr-slice at a = 0: the Schwarzschild slice in areal
// coordinates) against the embedded `blackhole` mesh (Flamm's paraboloid in R^4) on the shell
// 1.5 .. 4, both against the exact geodesics (tracer/reference: quadrature of the conserved
// angular momentum). Both meshes come from TetGen's first pass at max_edge 1.2 (the metric mesh's
// in metric length, the embedded one's in R^4, which is the induced metric's chord length), with
// no re-refinement passes: those passes cascade differently on the two (14190 against 41840 tets;
// docs/metric_spaces.md), while the first pass gives both the same PLC and about 7570 tets.
// The metric mesh must be as accurate as the embedded one and its rays close to them, and a
// metric with rs 10% too large (a wrong factor) must be clearly worse.
TEST(KerrSlice, BlackholeMetricTracesAsTheEmbeddedBlackhole) {
  const auto mesh_of = [](const std::string& space, double rs) {
    SpaceSpec spec;
    spec.space = space;
    spec.parameters = {{"rs", rs}, {"r_in", 1.5}, {"r_out", 4.0}};
    if (space == "kerr-slice") spec.parameters["a"] = 0.0;
    spec.resolution.max_edge = 1.2;
    spec.resolution.max_refine_passes = 0;
    GenerateOptions options;
    options.quiet = true;
    GenerateResult result = generate_space(spec, options);
    EXPECT_TRUE(result.checks.passed()) << space << ": " << result.checks.summary();
    std::printf("%s rs %g, shell 1.5..4, max_edge 1.2, no re-refinement: %zu tets\n", space.c_str(),
                rs, result.mesh.tets.size());
    return pack_bases(result.mesh);
  };
  const PackedMesh embedded = mesh_of("blackhole", kRs);
  const PackedMesh metric = mesh_of("kerr-slice", kRs);
  const PackedMesh wrong = mesh_of("kerr-slice", 1.1 * kRs);
  EXPECT_FALSE(embedded.embedding.empty());
  EXPECT_TRUE(metric.embedding.empty());
  // 32 rays from r = 3.5 in random directions (half of them turned inward).
  std::mt19937 rng(29);
  std::normal_distribution<double> gauss;
  std::vector<Vec3> from, dirs;
  for (int i = 0; i < 32; ++i) {
    const Vec3 n = unit({gauss(rng), gauss(rng), gauss(rng)});
    from.push_back({3.5 * n[0], 3.5 * n[1], 3.5 * n[2]});
    const Vec3 d = unit({gauss(rng), gauss(rng), gauss(rng)});
    const double s = (i % 2 ? 1.0 : -1.0) * (dot(d, n) < 0 ? -1.0 : 1.0);
    dirs.push_back({s * d[0], s * d[1], s * d[2]});
  }
  const reference::RadialSpace exact_space{reference::RadialProfile::blackhole(kRs), 1.5, 4.0};
  std::vector<reference::ExitResult> exact;
  for (size_t i = 0; i < from.size(); ++i)
    exact.push_back(reference::exact_exit(exact_space, from[i], dirs[i]));
  const std::vector<ChartExit> e_emb = walk_chart_rays(embedded, from, dirs),
                               e_met = walk_chart_rays(metric, from, dirs),
                               e_wrong = walk_chart_rays(wrong, from, dirs);
  ASSERT_EQ(e_emb.size(), from.size());
  ASSERT_EQ(e_met.size(), from.size());
  ASSERT_EQ(e_wrong.size(), from.size());
  struct Stats {
    double worst = 0, mean = 0;
    void add(double x, size_t n) {
      worst = std::max(worst, x);
      mean += x / double(n);
    }
  };
  Stats emb_point, met_point, wrong_point, between_point, wrong_between, emb_length, met_length,
      between_length;
  const size_t n = from.size();
  for (size_t i = 0; i < n; ++i) {
    const auto id = static_cast<int32_t>(exact[i].boundary);
    EXPECT_EQ(e_emb[i].hit.boundary_id, id) << "ray " << i;
    EXPECT_EQ(e_met[i].hit.boundary_id, id) << "ray " << i;
    emb_point.add(norm(sub(e_emb[i].chart, exact[i].point)), n);
    met_point.add(norm(sub(e_met[i].chart, exact[i].point)), n);
    wrong_point.add(norm(sub(e_wrong[i].chart, exact[i].point)), n);
    between_point.add(norm(sub(e_emb[i].chart, e_met[i].chart)), n);
    wrong_between.add(norm(sub(e_emb[i].chart, e_wrong[i].chart)), n);
    emb_length.add(std::abs(e_emb[i].hit.length - exact[i].length), n);
    met_length.add(std::abs(e_met[i].hit.length - exact[i].length), n);
    between_length.add(std::abs(e_emb[i].hit.length - e_met[i].hit.length), n);
  }
  std::printf(
      "32 rays, end point vs exact (worst / mean): embedded %.3g / %.3g, metric %.3g / %.3g, "
      "metric with rs 1.1 %.3g / %.3g; embedded vs metric %.3g / %.3g, vs rs 1.1 %.3g / %.3g\n"
      "length vs exact: embedded %.3g / %.3g, metric %.3g / %.3g; embedded vs metric %.3g / "
      "%.3g\n",
      emb_point.worst, emb_point.mean, met_point.worst, met_point.mean, wrong_point.worst,
      wrong_point.mean, between_point.worst, between_point.mean, wrong_between.worst,
      wrong_between.mean, emb_length.worst, emb_length.mean, met_length.worst, met_length.mean,
      between_length.worst, between_length.mean);
  // Within the discretisation error: the two meshes differ by no more than their errors add up
  // to (true ray by ray by the triangle inequality; asserted on the means as the issue words it),
  // and the metric mesh is as accurate as the embedded one (within a factor 1.5).
  EXPECT_LE(between_point.mean, emb_point.mean + met_point.mean);
  EXPECT_LE(between_length.mean, emb_length.mean + met_length.mean);
  EXPECT_LT(met_point.mean, 1.5 * emb_point.mean);
  EXPECT_LT(met_length.mean, 1.5 * emb_length.mean);
  // The two meshes share most of their error (the same PLC and nearly the same tets), so their
  // rays are closer to each other than either is to the exact ones; a 10% wrong rs is not: its
  // rays are farther from the embedded mesh's and from the exact ones.
  EXPECT_LT(between_point.mean, 0.6 * std::min(emb_point.mean, met_point.mean));
  EXPECT_GT(wrong_between.mean, 2.5 * between_point.mean);
  EXPECT_GT(wrong_point.mean, 1.5 * met_point.mean);
}

// Composite Simpson on [lo, hi] with n (even) intervals.
double simpson(const std::function<double(double)>& f, double lo, double hi, int n = 4000) {
  const double h = (hi - lo) / n;
  double sum = f(lo) + f(hi);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4 : 2) * f(lo + i * h);
  return sum * h / 3;
}

// The proper length along the polar axis: ds = sqrt(g_rr) dr with rho^2 = r^2 + a^2 there.
double axis_length(double r1, double r2) {
  return simpson(
      [](double r) {
        return std::sqrt((r * r + kSpin * kSpin) / (r * r - kRs * r + kSpin * kSpin));
      },
      r1, r2);
}

// Along the equator rho = r: ds = r dr / sqrt(Delta), whose antiderivative is sqrt(Delta) +
// M ln(r - M + sqrt(Delta)).
double equator_length(double r1, double r2) {
  const auto s = [](double r) {
    const double delta = r * r - kRs * r + kSpin * kSpin;
    return std::sqrt(delta) + kM * std::log(r - kM + std::sqrt(delta));
  };
  return s(r2) - s(r1);
}

constexpr double kROut = 4.0;
constexpr double kEdges[2] = {1.2, 0.7};
const PackedMesh& spinning_mesh(int k) {
  const auto make = [](double max_edge) {
    SpaceSpec spec;
    spec.space = "kerr-slice";
    spec.parameters = {{"rs", kRs}, {"a", kSpin}, {"r_out", kROut}};
    spec.resolution.max_edge = max_edge;
    return pack_bases(generate(spec));
  };
  static const PackedMesh coarse = make(kEdges[0]);
  static const PackedMesh fine = make(kEdges[1]);
  return k == 0 ? coarse : fine;
}

double r_in() {
  return 1.1 * (kM + std::sqrt(kM * kM - kSpin * kSpin));
}

// --tolerance (the metric's relative variation over a tet) puts the tets where g_rr = rho^2/Delta
// changes fastest, at the inner sphere r_in = 1.1 r_+: a larger share of the tets lies within
// r < 1 (a fifth of the radial range 0.79..4) than with max_edge, where the tet counts are of the
// same size.
TEST(KerrSlice, ToleranceGathersTetsAtTheInnerSphere) {
  const auto inner_share = [](const SpaceMesh& mesh) {
    size_t inner = 0;
    for (const Tet& t : mesh.tets) {
      Vec3 c{0, 0, 0};
      for (int k = 0; k < 4; ++k)
        for (int a = 0; a < 3; ++a) c[a] += 0.25 * mesh.chart[t[k]][a];
      inner += norm(c) < 1.0;
    }
    return double(inner) / double(mesh.tets.size());
  };
  SpaceSpec spec;
  spec.space = "kerr-slice";
  spec.parameters = {{"rs", kRs}, {"a", kSpin}, {"r_out", kROut}};
  spec.resolution.tolerance = 1.0;
  const SpaceMesh adapted = generate(spec);
  spec.resolution.tolerance = 0;
  spec.resolution.max_edge = 1.0;
  const SpaceMesh uniform = generate(spec);
  const double share_t = inner_share(adapted), share_u = inner_share(uniform);
  std::printf(
      "kerr-slice r_out 4: tolerance 1, %zu tets, %.3f of them at r < 1; max_edge 1, %zu "
      "tets, %.3f\n",
      adapted.tets.size(), share_t, uniform.tets.size(), share_u);
  EXPECT_GT(share_t, 0.5);
  EXPECT_GT(share_t, 5 * share_u);
}

TEST(KerrSlice, QuadraturesAgreeWithEachOther) {
  // Simpson against the equator's antiderivative (with a = 0 in g_rr's numerator the axis
  // integrand would differ; here both use their own closed forms on a smooth interval) and the
  // axis integral against itself at twice the intervals.
  EXPECT_NEAR(
      simpson([](double r) { return r / std::sqrt(r * r - kRs * r + kSpin * kSpin); }, 1.0, 4.0),
      equator_length(1.0, 4.0), 1e-11);
  EXPECT_NEAR(axis_length(r_in(), kROut),
              simpson(
                  [](double r) {
                    return std::sqrt((r * r + kSpin * kSpin) / (r * r - kRs * r + kSpin * kSpin));
                  },
                  r_in(), kROut, 8000),
              1e-9);
}

// Rays along the polar axis, both ways from r = 2.5 and on both halves of the axis: by symmetry
// each stays on the axis and leaves after the axis length.
void check_polar_axis() {
  const double r0 = 2.5;
  const std::vector<Vec3> from = {{0, 0, r0}, {0, 0, r0}, {0, 0, -r0}, {0, 0, -r0}};
  const std::vector<Vec3> dirs = {{0, 0, 1}, {0, 0, -1}, {0, 0, -1}, {0, 0, 1}};
  const double outward = axis_length(r0, kROut), inward = axis_length(r_in(), r0);
  double worst_length[2] = {0, 0}, worst_angle[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    const std::vector<ChartExit> exits = walk_chart_rays(spinning_mesh(k), from, dirs);
    ASSERT_EQ(exits.size(), from.size());
    for (size_t i = 0; i < exits.size(); ++i) {
      const bool out = i % 2 == 0;
      EXPECT_EQ(exits[i].hit.status, RayStatus::kBoundary) << "ray " << i;
      EXPECT_EQ(exits[i].hit.boundary_id, out ? kOuter : kInner) << "ray " << i;
      worst_length[k] =
          std::max(worst_length[k], std::abs(exits[i].hit.length - (out ? outward : inward)));
      const double c = std::abs(exits[i].chart[2]) / norm(exits[i].chart);
      worst_angle[k] = std::max(worst_angle[k], std::acos(std::min(1.0, c)));
    }
    std::printf(
        "kerr a 0.9 M, axis, max_edge %.2f: quadrature out %.6f, in %.6f; worst |dlength| "
        "%.4g, worst angle off the axis %.4g\n",
        kEdges[k], outward, inward, worst_length[k], worst_angle[k]);
  }
  EXPECT_LT(worst_length[1], worst_length[0]);
  // Measured 0.0095 -> 0.0052 in length and 0.094 -> 0.050 rad off the axis (4 rays).
  EXPECT_LT(worst_length[1], 0.015);
  EXPECT_LT(worst_angle[1], 0.08);
}

// Rays in the equatorial plane: radial ones (outward from r = 2.5 and inward) and tangent ones
// at 60 degrees to the radial; all must stay in the plane z = 0 (by the reflection z -> -z), and
// the radial ones on their meridian (phi -> -phi) with the closed-form equatorial length.
void check_equator() {
  const double r0 = 2.5;
  std::vector<Vec3> from, dirs;
  std::vector<double> expected;  // radial rays' lengths; < 0 for the tangent ones
  for (int i = 0; i < 12; ++i) {
    const double phi = 0.37 + i * 0.5236;
    const Vec3 n{std::cos(phi), std::sin(phi), 0};
    const Vec3 t{-std::sin(phi), std::cos(phi), 0};
    from.push_back({r0 * n[0], r0 * n[1], 0});
    if (i % 3 == 0) {
      dirs.push_back(n);
      expected.push_back(equator_length(r0, kROut));
    } else if (i % 3 == 1) {
      dirs.push_back({-n[0], -n[1], 0});
      expected.push_back(equator_length(r_in(), r0));
    } else {
      dirs.push_back({0.5 * n[0] + 0.866 * t[0], 0.5 * n[1] + 0.866 * t[1], 0});
      expected.push_back(-1);
    }
  }
  double worst_z[2] = {0, 0}, worst_length[2] = {0, 0}, worst_phi[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    const std::vector<ChartExit> exits = walk_chart_rays(spinning_mesh(k), from, dirs);
    ASSERT_EQ(exits.size(), from.size());
    for (size_t i = 0; i < exits.size(); ++i) {
      EXPECT_EQ(exits[i].hit.status, RayStatus::kBoundary) << "ray " << i;
      const Vec3& e = exits[i].chart;
      // The angle of the exit point out of the plane.
      worst_z[k] = std::max(worst_z[k], std::asin(std::abs(e[2]) / norm(e)));
      if (expected[i] < 0) continue;
      worst_length[k] = std::max(worst_length[k], std::abs(exits[i].hit.length - expected[i]));
      const double dphi =
          std::atan2(from[i][0] * e[1] - from[i][1] * e[0], from[i][0] * e[0] + from[i][1] * e[1]);
      worst_phi[k] = std::max(worst_phi[k], std::abs(dphi));
    }
    std::printf(
        "kerr a 0.9 M, equator, max_edge %.2f: worst angle out of the plane %.4g; radial: worst "
        "|dlength| %.4g (out %.6f, in %.6f), worst |dphi| %.4g\n",
        kEdges[k], worst_z[k], worst_length[k], equator_length(r0, kROut),
        equator_length(r_in(), r0), worst_phi[k]);
  }
  EXPECT_LT(worst_z[1], worst_z[0]);
  EXPECT_LT(worst_length[1], worst_length[0]);
  // Measured: out of the plane 0.46 -> 0.038 rad (12 rays), radial length 0.098 -> 0.0073,
  // radial |dphi| 0.113 -> 0.026.
  EXPECT_LT(worst_z[1], 0.06);
  EXPECT_LT(worst_length[1], 0.02);
  EXPECT_LT(worst_phi[1], 0.05);
}

// Both checks in one test: they walk the same two meshes, which take most of its time.
TEST(KerrSlice, AxisAndEquatorialRaysKeepTheirSymmetry) {
  {
    SCOPED_TRACE("polar axis");
    check_polar_axis();
  }
  {
    SCOPED_TRACE("equator");
    check_equator();
  }
}

TEST(KerrSlice, BadParametersAreRefused) {
  const auto error_of = [](const std::map<std::string, double>& parameters) {
    SpaceSpec spec;
    spec.space = "kerr-slice";
    spec.parameters = parameters;
    spec.resolution.max_edge = 5;
    try {
      GenerateOptions options;
      options.quiet = true;
      (void)generate_space(spec, options);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of({{"a", 0.5}}).find("kerr-slice: |a| must be < M = rs/2 = 0.5"),
            std::string::npos);
  EXPECT_NE(error_of({{"a", -0.7}}).find("got a = -0.7"), std::string::npos);
  EXPECT_NE(error_of({{"rs", 0}}).find("kerr-slice: rs (= 2M) must be > 0, got 0"),
            std::string::npos);
  // r_+ = 0.5 + sqrt(0.25 - 0.45^2) = 0.717944947.
  EXPECT_NE(error_of({{"r_in", 0.7}})
                .find("kerr-slice: r_in must be > r_+ = M + sqrt(M^2 - a^2) "
                      "= 0.717944947"),
            std::string::npos)
      << error_of({{"r_in", 0.7}});
  EXPECT_NE(error_of({{"r_out", 0.5}}).find("kerr-slice: r_out must be > r_in"), std::string::npos);
}

}  // namespace
}  // namespace spacemesh::test
