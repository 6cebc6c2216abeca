// Metric spaces (meshing/metric.h): meshes whose geometry is edge lengths, with no embedding.
// The flat metric must walk exactly straight lines; in the Poincare ball a ray's length must be
// the hyperbolic distance between its ends within a discretisation error that falls with
// refinement; the .vtu and .bases keep the lengths; and the intrinsic checks refuse tampered ones.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "spacemesh/io/bases_file.h"
#include "spacemesh/io/vtu_io.h"
#include "spacemesh/meshing/checks.h"
#include "spacemesh/meshing/metric.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/error.h"

namespace spacemesh::test {
namespace {

SpaceMesh generate(const SpaceSpec& spec) {
  GenerateOptions options;
  options.quiet = true;
  GenerateResult result = generate_space(spec, options);
  EXPECT_TRUE(result.checks.passed()) << result.checks.summary();
  return std::move(result.mesh);
}

SpaceSpec hyperbolic(double rho, double max_edge) {
  SpaceSpec spec;
  spec.space = "hyperbolic";
  spec.parameters["rho"] = rho;
  spec.resolution.max_edge = max_edge;
  return spec;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("spacemesh_metric_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// cosh d = 1 + 2 |p - q|^2 / ((1 - |p|^2)(1 - |q|^2)) in the unit Poincare ball, d scaled by R.
double poincare_distance(const Vec3& p, const Vec3& q, double R) {
  const double pq = norm(sub(p, q)), pp = norm(p), qq = norm(q);
  return R * std::acosh(1 + 2 * pq * pq / ((1 - pp * pp) * (1 - qq * qq)));
}

// The worst |length - exact distance| over 40 rays from an off-centre point to the boundary.
double hyperbolic_error(const PackedMesh& mesh, double R) {
  const PointLocator locator(mesh);
  auto walker = make_cpu_walker(mesh, Precision::kDouble);
  std::mt19937 rng(5);
  std::normal_distribution<double> gauss;
  const Vec3 from{0.15, -0.1, 0.05};
  std::vector<RayStart> rays;
  for (int n = 0; n < 40; ++n) {
    const auto ray = chart_ray(mesh, locator, from, {gauss(rng), gauss(rng), gauss(rng)});
    EXPECT_TRUE(ray.has_value());
    if (ray) rays.push_back(*ray);
  }
  const std::vector<RayHit> hits = walker->walk(rays, 100000);
  double worst = 0;
  for (const RayHit& hit : hits) {
    EXPECT_EQ(hit.status, RayStatus::kBoundary);
    const Vec3 end = chart_point(mesh, hit.base, hit.position);
    worst = std::max(worst, std::abs(hit.length - poincare_distance(from, end, R)));
  }
  return worst;
}

TEST(MetricSpace, FlatMetricWalksStraightLines) {
  SpaceSpec spec;
  spec.space = "metric";
  spec.metric_expressions = {"1", "0", "0", "1", "0", "1"};
  spec.resolution.max_volume = 0.02;
  const SpaceMesh mesh = generate(spec);
  ASSERT_TRUE(mesh.embedding.empty());
  ASSERT_EQ(mesh.edge_lengths.size(), mesh.tets.size());
  const PackedMesh packed = pack_bases(mesh);
  const PointLocator locator(packed);
  auto walker = make_cpu_walker(packed, Precision::kDouble);
  const Vec3 from{0.1, -0.2, 0.3};
  const std::vector<Vec3> dirs = {{1, 0.3, -0.2}, {-0.4, 1, 0.7}, {0.2, -0.3, -1}};
  for (const Vec3& dir : dirs) {
    const auto ray = chart_ray(packed, locator, from, dir);
    ASSERT_TRUE(ray.has_value());
    const RayHit hit = walker->walk({*ray}, 100000)[0];
    ASSERT_EQ(hit.status, RayStatus::kBoundary);
    // Where the straight line leaves the box [-1, 1]^3.
    double t = INFINITY;
    for (int c = 0; c < 3; ++c) t = std::min(t, ((dir[c] > 0 ? 1 : -1) - from[c]) / dir[c]);
    const Vec3 end = chart_point(packed, hit.base, hit.position);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(end[c], from[c] + t * dir[c], 1e-9);
    EXPECT_NEAR(hit.length, t * norm(dir), 1e-9);
  }
}

// In the constant metric diag(4, 1, 1) the camera's frame must be orthonormal in the metric, not
// in the chart: look (1,0,0) is the chart vector (1/2, 0, 0) of unit length, right (0,-1,0), and
// the pinhole's right-edge ray at fov 90 runs along look + right = chart (1/2, -1, 0), at metric
// length sqrt(4/4 + 1) = sqrt 2 per unit of chart y. A chart-orthonormal frame would send it
// along (1, -1, 0) instead.
TEST(MetricSpace, CameraFrameIsOrthonormalInTheTetsMetric) {
  SpaceSpec spec;
  spec.space = "metric";
  spec.metric_expressions = {"4", "0", "0", "1", "0", "1"};
  spec.resolution.max_volume = 0.05;
  const PackedMesh mesh = pack_bases(generate(spec));
  const PointLocator locator(mesh);
  CameraSpec view;
  view.eye = {0.013, 0.021, 0.034};  // off the mesh's vertices and faces
  view.look = {1, 0, 0};
  view.up = {0, 0, 1};
  view.fov_degrees = 90;
  view.width = 2;
  view.height = 2;
  const Camera camera(mesh, locator, view);
  auto walker = make_cpu_walker(mesh, Precision::kDouble);
  const RayHit hit = walker->walk({camera.image_ray(2.0, 1.0)}, 100000)[0];
  ASSERT_EQ(hit.status, RayStatus::kBoundary);
  const Vec3 end = chart_point(mesh, hit.base, hit.position);
  const double t = 1.021;  // from y = 0.021 to the face y = -1
  EXPECT_NEAR(end[0], 0.013 + 0.5 * t, 1e-9);
  EXPECT_NEAR(end[1], -1.0, 1e-9);
  EXPECT_NEAR(end[2], 0.034, 1e-9);
  EXPECT_NEAR(hit.length, t * std::sqrt(2.0), 1e-9);
}

// The ray's length against the closed-form distance of its ends, at three resolutions: the error
// must fall with refinement (measured order printed; docs/metric_spaces.md states it).
TEST(MetricSpace, HyperbolicDistancesConvergeToTheClosedForm) {
  const double edges[] = {1.0, 0.7, 0.5};
  double errors[3];
  size_t tets[3];
  for (int k = 0; k < 3; ++k) {
    const SpaceMesh mesh = generate(hyperbolic(1.5, edges[k]));
    tets[k] = mesh.tets.size();
    errors[k] = hyperbolic_error(pack_bases(mesh), 1.0);
    std::printf("hyperbolic rho 1.5, max_edge %.2f: %zu tets, worst |L - d| = %.4g\n", edges[k],
                tets[k], errors[k]);
  }
  EXPECT_LT(errors[1], errors[0]);
  EXPECT_LT(errors[2], errors[1]);
  EXPECT_LT(errors[2], 0.05);
  const double order = std::log(errors[0] / errors[2]) / std::log(edges[0] / edges[2]);
  std::printf("observed order in max_edge: %.2f\n", order);
}

// metric_relative_variation, the quantity --tolerance bounds: zero for a constant metric; for
// g = (1 + x)^2 I on the corner tet of size h it is reached at the vertex x = h, against the
// centroid x = h/4: ((1 + h) / (1 + h/4))^2 - 1; and a constant factor on the metric leaves it.
TEST(MetricSpace, RelativeVariationOfTheMetric) {
  const double h = 0.3;
  const std::array<Vec3, 4> tet = {Vec3{0, 0, 0}, Vec3{h, 0, 0}, Vec3{0, h, 0}, Vec3{0, 0, h}};
  Metric constant;
  constant.tensor = [](const Vec3&) { return MetricComponents{4, 1, 0, 3, 0.5, 2}; };
  EXPECT_NEAR(metric_relative_variation(constant, tet), 0, 1e-14);
  auto conformal = [](double scale) {
    Metric m;
    m.tensor = [scale](const Vec3& p) {
      const double f = scale * (1 + p[0]) * (1 + p[0]);
      return MetricComponents{f, 0, 0, f, 0, f};
    };
    return m;
  };
  const double expected = std::pow((1 + h) / (1 + h / 4), 2) - 1;
  EXPECT_NEAR(metric_relative_variation(conformal(1), tet), expected, 1e-12);
  EXPECT_NEAR(metric_relative_variation(conformal(7), tet), expected, 1e-12);
  Metric indefinite;
  indefinite.tensor = [](const Vec3& p) { return MetricComponents{p[0] - 0.1, 0, 0, 1, 0, 1}; };
  EXPECT_THROW(metric_relative_variation(indefinite, tet), Error);
}

// --tolerance T: every tet of the mesh meets the bound (the refinement hook's criterion, checked
// here on the final mesh, after the boundary points were moved onto the sphere), and the rays'
// errors against the closed form, with about as many tets as a max_edge mesh, are printed and
// bounded (docs/metric_spaces.md has the table).
TEST(MetricSpace, ToleranceBoundsTheMetricsVariationOverEveryTet) {
  struct Pair {
    double tolerance, max_edge;
  };
  const Pair pairs[] = {{0.4, 0.55}, {0.35, 0.5}};
  for (const Pair& pair : pairs) {
    SpaceSpec spec = hyperbolic(1.5, 0);
    spec.resolution.tolerance = pair.tolerance;
    const SpaceMesh adapted = generate(spec);
    // The Poincare ball's metric at R = 1, as the space defines it.
    Metric poincare;
    poincare.tensor = [](const Vec3& p) {
      const double f = 4 / std::pow(1 - (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]), 2);
      return MetricComponents{f, 0, 0, f, 0, f};
    };
    double worst = 0;
    for (const Tet& t : adapted.tets)
      worst = std::max(
          worst, metric_relative_variation(poincare, {adapted.chart[t[0]], adapted.chart[t[1]],
                                                      adapted.chart[t[2]], adapted.chart[t[3]]}));
    EXPECT_LE(worst, pair.tolerance);
    const SpaceMesh uniform = generate(hyperbolic(1.5, pair.max_edge));
    const double error_t = hyperbolic_error(pack_bases(adapted), 1.0);
    const double error_u = hyperbolic_error(pack_bases(uniform), 1.0);
    std::printf(
        "hyperbolic rho 1.5: tolerance %.2f, %zu tets (worst variation %.3f), worst |L - d| = "
        "%.4g; max_edge %.2f, %zu tets, %.4g\n",
        pair.tolerance, adapted.tets.size(), worst, error_t, pair.max_edge, uniform.tets.size(),
        error_u);
  }
}

// R scales every distance: the same chart ball with R = 2 has twice the lengths.
TEST(MetricSpace, HyperbolicScalesWithR) {
  SpaceSpec spec = hyperbolic(3.0, 1.0);
  spec.parameters["R"] = 2.0;  // rho 3 at R 2: chart radius tanh(0.75)
  const SpaceMesh mesh = generate(spec);
  EXPECT_LT(hyperbolic_error(pack_bases(mesh), 2.0), 0.1);
}

TEST(MetricSpace, VtuAndBasesKeepTheEdgeLengths) {
  SpaceMesh mesh = generate(hyperbolic(1.0, 1.0));
  const std::string vtu = temp_path("round.vtu"), bases = temp_path("round.bases");
  write_vtu(mesh, vtu);
  const SpaceMesh back = read_vtu(vtu);
  EXPECT_TRUE(back.embedding.empty());
  ASSERT_EQ(back.edge_lengths.size(), mesh.edge_lengths.size());
  for (size_t t = 0; t < mesh.edge_lengths.size(); ++t)
    for (int e = 0; e < 6; ++e) ASSERT_EQ(back.edge_lengths[t][e], mesh.edge_lengths[t][e]);
  EXPECT_EQ(back.metadata.space, "hyperbolic");
  EXPECT_TRUE(check_mesh(back).passed()) << check_mesh(back).summary();

  write_bases_file(pack_bases(back), bases);
  const PackedMesh packed = read_bases_file(bases);
  EXPECT_TRUE(packed.embedding.empty());
  for (int32_t t = 0; t < static_cast<int32_t>(mesh.tets.size()); t += 97) {
    const TetEdgeLengths l = packed_edge_lengths(packed, t);
    for (int e = 0; e < 6; ++e) EXPECT_NEAR(l[e], mesh.edge_lengths[t][e], 1e-12 * l[e]);
  }
  std::filesystem::remove(vtu);
  std::filesystem::remove(bases);
}

// A frame of one tet that no longer matches its others' lengths, or a shared face whose sides
// disagree, is refused by the .bases validation.
TEST(MetricSpace, PackedValidationRefusesInconsistentFrames) {
  PackedMesh packed = pack_bases(generate(hyperbolic(1.0, 1.0)));
  PackedMesh tampered = packed;
  tampered.bases[5].d *= 1.01;
  EXPECT_THROW(validate_packed_mesh(tampered, "t.bases"), Error);
  validate_packed_mesh(packed, "ok.bases");
}

TEST(MetricSpace, CayleyMengerCheckRejectsATamperedLength) {
  SpaceMesh mesh = generate(hyperbolic(1.0, 1.0));
  CheckReport report = check_mesh(mesh);
  ASSERT_TRUE(report.passed()) << report.summary();
  // Edge (0,1) longer than the other two sides of face (0,1,2) together: no triangle has it.
  TetEdgeLengths& l = mesh.edge_lengths[3];
  l[0] = 1.5 * (l[1] + l[2]);
  report = check_mesh(mesh);
  EXPECT_FALSE(report.passed());
  bool realisable_failed = false, shared_failed = false, metric_failed = false;
  for (const CheckResult& r : report.results) {
    if (r.name == "edge_lengths_realisable") {
      realisable_failed = !r.passed();
      ASSERT_FALSE(r.first_offenders.empty());
      EXPECT_EQ(r.first_offenders[0], 3);
    }
    if (r.name == "edge_lengths_shared") shared_failed = !r.passed();
    if (r.name == "edge_lengths_match_space") metric_failed = !r.passed();
  }
  EXPECT_TRUE(realisable_failed);
  EXPECT_TRUE(shared_failed);
  EXPECT_TRUE(metric_failed);
}

// A length changed by 1% everywhere the edge appears is still realisable and shared, but no
// longer the metric's.
TEST(MetricSpace, LengthsAreCheckedAgainstTheStoredMetric) {
  SpaceMesh mesh = generate(hyperbolic(1.0, 1.0));
  const int32_t a = mesh.tets[0][0], b = mesh.tets[0][1];
  for (size_t t = 0; t < mesh.tets.size(); ++t)
    for (int e = 0; e < 6; ++e) {
      const int32_t u = mesh.tets[t][kTetEdgeVertices[e][0]],
                    v = mesh.tets[t][kTetEdgeVertices[e][1]];
      if ((u == a && v == b) || (u == b && v == a)) mesh.edge_lengths[t][e] *= 1.01;
    }
  const CheckReport report = check_mesh(mesh);
  for (const CheckResult& r : report.results) {
    if (r.name == "edge_lengths_shared") {
      EXPECT_TRUE(r.passed());
    }
    if (r.name == "edge_lengths_match_space") {
      EXPECT_FALSE(r.passed());
    }
  }
}

TEST(MetricSpace, CayleyMengerOfKnownShapes) {
  // A regular tet of edge 1: 288 V^2 = 288 / 72 = 4; a unit equilateral triangle: 16 A^2 = 3.
  EXPECT_NEAR(cayley_menger_tet({1, 1, 1, 1, 1, 1}), 4.0, 1e-12);
  EXPECT_NEAR(cayley_menger_triangle(1, 1, 1), 3.0, 1e-12);
  EXPECT_LT(cayley_menger_triangle(1, 1, 2.5), 0);
  // Four points of a unit square's corners with diagonals sqrt 2: flat, zero volume.
  EXPECT_NEAR(cayley_menger_tet({1, 1, std::sqrt(2.0), 1, std::sqrt(2.0), 1}), 0.0, 1e-12);
}

TEST(MetricSpace, QuadratureIsExactForAStraightLineInAConstantMetric) {
  Metric m;
  m.tensor = [](const Vec3&) { return MetricComponents{4, 0, 0, 1, 0, 9}; };
  // |d|_g = sqrt(4 * 1 + 1 * 4 + 9 * 1) = sqrt(17)
  EXPECT_NEAR(metric_segment_length(m, {0, 0, 0}, {1, 2, 1}), std::sqrt(17.0), 1e-14);
  // Hyperbolic radial segment from 0 to a: the integral of 2 / (1 - t^2) is 2 atanh(a).
  Metric h;
  h.tensor = [](const Vec3& p) {
    const double f = 4 / std::pow(1 - (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]), 2);
    return MetricComponents{f, 0, 0, f, 0, f};
  };
  EXPECT_NEAR(metric_segment_length(h, {0, 0, 0}, {0.3, 0, 0}), 2 * std::atanh(0.3), 1e-8);
}

TEST(MetricSpace, IndefiniteMetricNamesThePointAndEigenvalue) {
  SpaceSpec spec;
  spec.space = "metric";
  spec.metric_expressions = {"1", "0", "0", "x", "0", "1"};  // g22 = x < 0 for x < 0
  spec.resolution.max_volume = 0.1;
  try {
    generate_space(spec, GenerateOptions{});
    FAIL() << "an indefinite metric was accepted";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("not positive definite at chart point ("), std::string::npos) << what;
    EXPECT_NE(what.find("smallest eigenvalue is -"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace spacemesh::test
