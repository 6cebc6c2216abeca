// Every built-in TetGen space generates at two resolutions and passes every check; each space's
// defining property holds at every vertex.
#include "spacemesh/meshing/spaces.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <queue>

#include "spacemesh/meshing/embedding.h"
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

INSTANTIATE_TEST_SUITE_P(Spaces, BuiltinSpaces,
                         ::testing::Values(Case{"flat", 0.05, 0.01, false},
                                           Case{"blackhole", 3.0, 1.8, true},
                                           Case{"wormhole", 3.0, 1.8, true},
                                           Case{"hypercone", 0.02, 0.005, false},
                                           Case{"expr", 0.05, 0.01, false}),
                         [](const auto& param_info) { return std::string(param_info.param.space); });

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
