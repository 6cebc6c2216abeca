// Every built-in TetGen space generates at two resolutions and passes every check; each space's
// defining property holds at every vertex.
#include "spacemesh/meshing/spaces.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <queue>

#include "spacemesh/meshing/checks.h"
#include "spacemesh/meshing/embedding.h"
#include "spacemesh/meshing/smooth_data.h"
#include "spacemesh/util/error.h"

namespace spacemesh {
namespace {

double norm3(const Vec3& p) {
  return std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
}

GenerateResult generate(SpaceSpec spec) {
  GenerateOptions options;
  options.quiet = true;
  return generate_space(spec, options);
}

void expect_all_checks_pass(const GenerateResult& r) {
  EXPECT_TRUE(r.checks.passed()) << r.checks.summary();
  EXPECT_GT(r.mesh.tets.size(), 0u);
}

bool connected(const SpaceMesh& m) {
  std::vector<char> seen(m.tets.size(), 0);
  std::queue<int32_t> q;
  q.push(0);
  seen[0] = 1;
  size_t count = 1;
  while (!q.empty()) {
    const int32_t t = q.front();
    q.pop();
    for (int32_t n : m.neighbors[t])
      if (n >= 0 && !seen[n]) {
        seen[n] = 1;
        ++count;
        q.push(n);
      }
  }
  return count == m.tets.size();
}

struct Case {
  const char* space;
  double coarse, fine;  // max_edge in R^4 (or max_volume for flat/hypercone/expr)
  bool by_edge;
};

class BuiltinSpaces : public ::testing::TestWithParam<Case> {};

TEST_P(BuiltinSpaces, GenerateAndPassEveryCheckAtTwoResolutions) {
  const Case c = GetParam();
  size_t previous = 0;
  for (double size : {c.coarse, c.fine}) {
    SpaceSpec spec;
    spec.space = c.space;
    if (std::string(c.space) == "expr") spec.w_expression = "0.3*sin(2*x)*cos(y) + 0.1*z*z";
    (c.by_edge ? spec.resolution.max_edge : spec.resolution.max_volume) = size;
    const GenerateResult r = generate(spec);
    expect_all_checks_pass(r);
    EXPECT_GT(r.mesh.tets.size(), previous) << "finer resolution must give more tets";
    previous = r.mesh.tets.size();
    EXPECT_TRUE(connected(r.mesh));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Spaces, BuiltinSpaces,
    ::testing::Values(Case{"flat", 0.05, 0.01, false}, Case{"blackhole", 3.0, 1.8, true},
                      Case{"wormhole", 3.0, 1.8, true}, Case{"blackhole-isotropic", 3.0, 1.8, true},
                      Case{"hypercone", 0.02, 0.005, false}, Case{"expr", 0.05, 0.01, false}),
    [](const auto& param_info) {
      std::string name = param_info.param.space;
      std::replace(name.begin(), name.end(), '-', '_');
      return name;
    });

TEST(Flat, EveryWIsZeroAndBoxIsCovered) {
  SpaceSpec spec;
  spec.space = "flat";
  spec.resolution.max_volume = 0.02;
  const GenerateResult r = generate(spec);
  double volume = 0;
  for (const Vec4& e : r.mesh.embedding) EXPECT_EQ(e[3], 0.0);
  for (size_t t = 0; t < r.mesh.tets.size(); ++t) volume += chart_volume(r.mesh, int32_t(t));
  EXPECT_NEAR(volume, 8.0, 1e-9);
  EXPECT_EQ(r.max_deviation, 0.0);
}

TEST(Blackhole, EveryVertexMatchesFlammAndBoundariesAreSpheres) {
  SpaceSpec spec;
  spec.space = "blackhole";
  spec.parameters = {{"rs", 2.0}, {"r_out", 12.0}};
  spec.resolution.max_edge = 3.0;
  const GenerateResult r = generate(spec);
  expect_all_checks_pass(r);
  const double rs = 2.0;
  for (size_t v = 0; v < r.mesh.chart.size(); ++v) {
    const Vec3& p = r.mesh.chart[v];
    const double radius = norm3(p);
    ASSERT_GE(radius, rs * (1 - 1e-12));
    ASSERT_LE(radius, 12.0 * (1 + 1e-12));
    const Vec4& e = r.mesh.embedding[v];
    EXPECT_NEAR(e[3], 2.0 * std::sqrt(rs * std::max(0.0, radius - rs)), 1e-12);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(e[c], p[c]);
  }
  ASSERT_EQ(r.mesh.boundary_names, (std::vector<std::string>{"outer", "inner"}));
  for (const BoundaryFace& f : r.mesh.boundary_faces)
    for (int32_t v : f.vertices)
      EXPECT_NEAR(norm3(r.mesh.chart[v]), f.boundary_id == 1 ? rs : 12.0, 1e-9);
}

TEST(Wormhole, BothMouthsNoThroatBoundaryConnected) {
  SpaceSpec spec;
  spec.space = "wormhole";
  spec.resolution.max_edge = 2.5;
  const GenerateResult r = generate(spec);
  expect_all_checks_pass(r);
  ASSERT_EQ(r.mesh.boundary_names, (std::vector<std::string>{"mouth_a", "mouth_b"}));
  size_t faces[2] = {0, 0};
  for (const BoundaryFace& f : r.mesh.boundary_faces) {
    ASSERT_TRUE(f.boundary_id == 0 || f.boundary_id == 1);
    ++faces[f.boundary_id];
    // Both mouths sit at areal radius r_out = 10, on opposite sheets (w > 0 and w < 0); no
    // boundary face lies near the throat (areal radius rs = 1).
    for (int32_t v : f.vertices) {
      const Vec4& e = r.mesh.embedding[v];
      EXPECT_NEAR(std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]), 10.0, 1e-9);
      EXPECT_EQ(e[3] > 0, f.boundary_id == 0);
    }
  }
  EXPECT_GT(faces[0], 0u);
  EXPECT_GT(faces[1], 0u);
  EXPECT_TRUE(connected(r.mesh));
  // Both sheets are meshed: vertices exist on both sides of the throat and near it.
  size_t near_throat_a = 0, near_throat_b = 0;
  for (const Vec4& e : r.mesh.embedding) {
    const double areal = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    if (areal < 1.5) (e[3] > 0 ? near_throat_a : near_throat_b)++;
  }
  EXPECT_GT(near_throat_a, 10u);
  EXPECT_GT(near_throat_b, 10u);
}

// blackhole-isotropic is the black hole's own space in another chart: every vertex lies on
// Flamm's paraboloid w = 2 sqrt(rs (r - rs)) at the areal radius r = rho (1 + rs/(4 rho))^2 of its
// chart radius, in the direction of its chart point, and the boundaries are the areal spheres
// r_in and r_out (the horizon r = rs is rho = rs/4).
TEST(BlackholeIsotropic, EveryVertexIsOnFlammsParaboloidAtItsArealRadius) {
  for (const double r_in : {2.0, 3.0}) {  // the horizon (default), and a sphere outside it
    SCOPED_TRACE(r_in);
    SpaceSpec spec;
    spec.space = "blackhole-isotropic";
    spec.parameters = {{"rs", 2.0}, {"r_out", 12.0}};
    if (r_in != 2.0) spec.parameters["r_in"] = r_in;
    spec.resolution.max_edge = 3.0;
    const GenerateResult r = generate(spec);
    expect_all_checks_pass(r);
    const double rs = 2.0;
    size_t near_horizon = 0;
    for (size_t v = 0; v < r.mesh.chart.size(); ++v) {
      const Vec3& p = r.mesh.chart[v];
      const double rho = norm3(p);
      const double areal = rho * std::pow(1 + rs / (4 * rho), 2);
      const Vec4& e = r.mesh.embedding[v];
      const double x_norm = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
      ASSERT_GE(areal, r_in * (1 - 1e-9));
      ASSERT_LE(areal, 12.0 * (1 + 1e-9));
      EXPECT_NEAR(x_norm, areal, 1e-9 * areal);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(e[c] / x_norm, p[c] / rho, 1e-12);
      EXPECT_NEAR(e[3], 2.0 * std::sqrt(rs * std::max(0.0, x_norm - rs)), 1e-6);
      near_horizon += areal < r_in + 0.1;
    }
    EXPECT_GT(near_horizon, 10u);
    ASSERT_EQ(r.mesh.boundary_names, (std::vector<std::string>{"outer", "inner"}));
    for (const BoundaryFace& f : r.mesh.boundary_faces)
      for (int32_t v : f.vertices) {
        const Vec4& e = r.mesh.embedding[v];
        EXPECT_NEAR(std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]),
                    f.boundary_id == 1 ? r_in : 12.0, 1e-9);
      }
  }
}

// The space's normal formula, against the normal of its exact Jacobian and against Flamm's
// normal (-sqrt(rs/r) rhat, sqrt(1 - rs/r)) at the same areal radius; on the horizon it is the
// horizontal -rhat, where the areal chart's Jacobian is infinite.
TEST(BlackholeIsotropic, NormalIsTheJacobiansAndFlammsUpToTheHorizon) {
  SpaceSpec spec;
  spec.space = "blackhole-isotropic";
  spec.parameters = {{"rs", 2.0}};
  const Embedding embedding = space_embedding(spec);
  ASSERT_TRUE(embedding.normal);
  const double rs = 2.0;
  for (const double rho : {rs / 4, rs / 4 * 1.001, rs / 4 * 1.3, 1.7, 6.0, 11.0}) {
    for (const Vec3& direction : {Vec3{1, 0, 0}, Vec3{0.6, -0.8, 0}, Vec3{0.36, 0.48, -0.8}}) {
      const Vec3 p{rho * direction[0], rho * direction[1], rho * direction[2]};
      const Vec4 n = embedding.normal(p);
      const Vec4 from_jacobian = normal_of_jacobian(embedding_jacobian(embedding, p));
      const double r = rho * std::pow(1 + rs / (4 * rho), 2);
      const Vec4 flamm{-std::sqrt(rs / r) * direction[0], -std::sqrt(rs / r) * direction[1],
                       -std::sqrt(rs / r) * direction[2], std::sqrt(std::max(0.0, 1 - rs / r))};
      for (int c = 0; c < 4; ++c) {
        EXPECT_NEAR(n[c], from_jacobian[c], 1e-12) << "rho " << rho << " component " << c;
        EXPECT_NEAR(n[c], flamm[c], 1e-7) << "rho " << rho << " component " << c;
      }
    }
  }
}

TEST(Tolerance, MeetsItsBoundWithFewerTetsThanUniformRefinement) {
  const double tolerance = 0.2;
  SpaceSpec adaptive;
  adaptive.space = "blackhole";
  adaptive.resolution.tolerance = tolerance;
  const GenerateResult a = generate(adaptive);
  expect_all_checks_pass(a);
  EXPECT_LE(a.max_deviation, tolerance);
  // Re-measure independently of the generator's own report.
  const std::vector<double> dev = tet_deviations(a.mesh, space_embedding(adaptive));
  EXPECT_LE(*std::max_element(dev.begin(), dev.end()), tolerance);
  // A uniform mesh with twice as many tets still misses the bound: uniform refinement needs more.
  SpaceSpec uniform;
  uniform.space = "blackhole";
  const double shell_volume = 4.0 / 3.0 * M_PI * (1000.0 - 1.0);
  uniform.resolution.max_volume = shell_volume / (2.0 * a.mesh.tets.size());
  const GenerateResult u = generate(uniform);
  EXPECT_GE(u.mesh.tets.size(), a.mesh.tets.size());
  EXPECT_GT(u.max_deviation, tolerance);
}

// The distance from a point (rho, w) of a meridian half-plane to the Flamm paraboloid
// r = rs + w^2 / (4 rs), w >= 0 (rs = 1), by direct minimisation of the squared distance
// D(t) = (1 + t^2/4 - rho)^2 + (t - w)^2 over the curve's height t: a scan in steps of 0.1 (the
// shell reaches t = 6), then Newton steps on D'. Independent of the generator's formula.
double distance_to_flamm(double rho, double w) {
  auto squared = [&](double t) {
    const double dr = 1 + t * t / 4 - rho, dw = t - w;
    return dr * dr + dw * dw;
  };
  double t = 0;
  for (double scan = 0; scan <= 8; scan += 0.1)
    if (squared(scan) < squared(t)) t = scan;
  for (int step = 0; step < 30; ++step) {
    const double dr = 1 + t * t / 4 - rho;
    const double half_slope = dr * t / 2 + (t - w);        // D'(t) / 2
    const double half_curvature = t * t / 4 + dr / 2 + 1;  // D''(t) / 2
    if (half_curvature <= 0) break;
    t = std::max(0.0, t - half_slope / half_curvature);
  }
  return std::sqrt(squared(t));
}

// The tolerance bounds the first-order normal distance |(X(p) - L(p)) . n(p)| at 31 lattice
// samples per tet. On the black hole that tracks the true distance from the linear tet to the
// embedded space (the Flamm paraboloid, smooth at the horizon where w's slope is infinite),
// measured here at the same samples: at tolerance 0.2 the first-order figure is never more than
// 6e-4 below the true distance (and up to 0.012 above it), so the bound holds as stated.
TEST(Tolerance, NormalDistanceTracksTheTrueDistanceOnTheBlackHole) {
  SpaceSpec spec;
  spec.space = "blackhole";
  spec.resolution.tolerance = 0.2;
  const GenerateResult a = generate(spec);
  const std::vector<double> first_order = tet_deviations(a.mesh, space_embedding(spec));
  double worst_excess = 0, worst_shortfall = 0, largest_true = 0;
  for (size_t t = 0; t < a.mesh.tets.size(); ++t) {
    const Tet& tet = a.mesh.tets[t];
    double true_distance = 0;
    for (int i = 0; i <= 4; ++i)
      for (int j = 0; i + j <= 4; ++j)
        for (int k = 0; i + j + k <= 4; ++k) {
          const int l = 4 - i - j - k;
          if (std::max({i, j, k, l}) == 4) continue;
          const double weight[4] = {i / 4.0, j / 4.0, k / 4.0, l / 4.0};
          Vec4 linear{0, 0, 0, 0};
          for (int n = 0; n < 4; ++n)
            for (int c = 0; c < 4; ++c) linear[c] += weight[n] * a.mesh.embedding[tet[n]][c];
          const double rho =
              std::sqrt(linear[0] * linear[0] + linear[1] * linear[1] + linear[2] * linear[2]);
          true_distance = std::max(true_distance, distance_to_flamm(rho, linear[3]));
        }
    largest_true = std::max(largest_true, true_distance);
    worst_excess = std::max(worst_excess, true_distance - first_order[t]);
    worst_shortfall = std::max(worst_shortfall, first_order[t] - true_distance);
  }
  std::printf(
      "tolerance 0.2: %zu tets; largest true distance %.4f; true - first order up to "
      "%.4f, first order - true up to %.4f\n",
      a.mesh.tets.size(), largest_true, worst_excess, worst_shortfall);
  EXPECT_LE(largest_true, 0.2 * 1.1);
  EXPECT_LE(worst_excess, 0.02);
}

// The vertex_normals check on the built-in curved spaces with their exact normals: for the graphs
// w = f(r) n = (-f'(r) r^, 1) / sqrt(1 + f'^2), which for the black hole (rs = 1) is
// (-sqrt(1/r) r^, sqrt((r - 1)/r)), finite at the horizon where f' is not (so no Jacobian there);
// for the wormhole the normal of the Jacobian by central differences. Exact data must pass, and
// the printed angle shows how far below the 30 degree bound valid meshes stay. Coarse meshes
// here; SPACEMESH_NORMALS_AT_DEFAULT_RESOLUTION=1 measures the default resolutions instead (the
// figures in README's "Checks").
TEST(VertexNormals, BuiltinSpacesWithTheirOwnNormalsPassTheCheck) {
  const bool default_resolution = std::getenv("SPACEMESH_NORMALS_AT_DEFAULT_RESOLUTION") != nullptr;
  for (const std::string name : {"blackhole", "wormhole", "blackhole-isotropic", "hypercone"}) {
    SpaceSpec spec;
    spec.space = name;
    if (!default_resolution) spec.resolution.max_edge = 4.0;
    GenerateOptions options;
    options.quiet = true;
    options.run_checks = false;
    SpaceMesh mesh = generate_space(spec, options).mesh;
    const Embedding embedding = space_embedding(spec);
    mesh.vertex_normals.clear();
    mesh.vertex_jacobians.clear();
    for (const Vec3& p : mesh.chart) {
      const double r = norm3(p);
      const Vec3 radial{p[0] / r, p[1] / r, p[2] / r};
      if (name == "blackhole") {
        const double at = std::max(r, 1.0);  // points TetGen left inside the horizon sphere
        const double a = std::sqrt(1 / at), b = std::sqrt((at - 1) / at);
        mesh.vertex_normals.push_back({-a * radial[0], -a * radial[1], -a * radial[2], b});
      } else if (name == "hypercone") {  // w = k r, k = 1
        const double c = 1 / std::sqrt(2.0);
        mesh.vertex_normals.push_back({-c * radial[0], -c * radial[1], -c * radial[2], c});
      } else {
        const std::array<Vec4, 3> j = embedding_jacobian(embedding, p);
        mesh.vertex_jacobians.push_back(j);
        mesh.vertex_normals.push_back(hyperplane_normal(j[0], j[1], j[2]));
      }
    }
    const CheckReport report = check_mesh(mesh);
    for (const CheckResult& r : report.results)
      if (r.name == "vertex_normals") {
        std::printf("%s, %zu tets: %s\n", name.c_str(), mesh.tets.size(), r.note.c_str());
        EXPECT_TRUE(r.applicable && r.passed()) << name << ": " << r.note;
      }
    EXPECT_TRUE(report.passed()) << name << "\n" << report.summary();
  }
}

TEST(Expr, FullMapAndParameters) {
  SpaceSpec spec;
  spec.space = "expr";
  spec.domain = "ball:1";
  spec.map_expressions = {"x", "y", "z", "a*r*r"};
  spec.parameters = {{"a", 0.5}};
  spec.resolution.max_volume = 0.05;
  const GenerateResult r = generate(spec);
  expect_all_checks_pass(r);
  for (size_t v = 0; v < r.mesh.chart.size(); ++v) {
    const double rr = norm3(r.mesh.chart[v]);
    EXPECT_NEAR(r.mesh.embedding[v][3], 0.5 * rr * rr, 1e-12);
  }
}

TEST(Expr, ParseErrorNamesExpressionAndPosition) {
  SpaceSpec spec;
  spec.space = "expr";
  spec.w_expression = "x + (y * ";
  try {
    generate(spec);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("w = \"x + (y * \""), std::string::npos) << m;
    EXPECT_NE(m.find("position"), std::string::npos) << m;
  }
}

TEST(Expr, UnknownVariableIsNamed) {
  SpaceSpec spec;
  spec.space = "expr";
  spec.w_expression = "x + q";
  try {
    generate(spec);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'q'"), std::string::npos) << e.what();
  }
}

TEST(Expr, NaNNamesVertexAndChartPoint) {
  SpaceSpec spec;
  spec.space = "expr";
  spec.w_expression = "sqrt(x)";  // negative for x < 0 inside the default box
  try {
    generate(spec);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("NaN"), std::string::npos) << m;
    EXPECT_NE(m.find("at vertex "), std::string::npos) << m;
    EXPECT_NE(m.find("chart point ("), std::string::npos) << m;
  }
}

TEST(Spaces, UnknownSpaceAndParameterAreNamed) {
  SpaceSpec spec;
  spec.space = "torus";
  EXPECT_THROW(generate(spec), Error);
  spec.space = "blackhole";
  spec.parameters = {{"mass", 1.0}};
  try {
    generate(spec);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'mass'"), std::string::npos);
  }
}

}  // namespace
}  // namespace spacemesh
