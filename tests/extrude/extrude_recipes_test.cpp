// The recipes end to end: every check of check_mesh at two resolutions, and the geometry each
// recipe promises (Flamm heights, mouths and throat, the tesseract tunnel, the cone's apex).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <queue>

#include "spacemesh/meshing/checks.h"
#include "spacemesh/meshing/recipes.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/util/error.h"

namespace spacemesh {
namespace {

SpaceSpec recipe(const std::string& name, int steps, int subdivisions,
                 const std::string& spacing = "", std::map<std::string, double> parameters = {}) {
  SpaceSpec spec;
  spec.space = name;
  spec.steps = steps;
  spec.subdivisions = subdivisions;
  spec.spacing = spacing;
  spec.parameters = std::move(parameters);
  return spec;
}

double radius(const Vec4& p) {
  return std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
}
double max_norm(const Vec4& p) {
  return std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
}

size_t faces_on(const SpaceMesh& mesh, const std::string& name) {
  const int32_t id = boundary_id_of(mesh, name);
  return std::count_if(mesh.boundary_faces.begin(), mesh.boundary_faces.end(),
                       [&](const BoundaryFace& b) { return b.boundary_id == id; });
}

size_t tets_reached_from_first(const SpaceMesh& mesh) {
  std::vector<bool> seen(mesh.tet_count(), false);
  std::queue<int32_t> todo;
  todo.push(0);
  seen[0] = true;
  size_t reached = 1;
  while (!todo.empty()) {
    const int32_t t = todo.front();
    todo.pop();
    for (int32_t n : mesh.neighbors[t])
      if (n != kNoNeighbor && !seen[n]) {
        seen[n] = true;
        ++reached;
        todo.push(n);
      }
  }
  return reached;
}

void expect_all_checks_pass(const SpaceMesh& mesh) {
  const CheckReport report = check_mesh(mesh);
  EXPECT_TRUE(report.passed()) << report.summary();
  for (const CheckResult& r : report.results)
    if (r.name == "prism_splits") {
      EXPECT_TRUE(r.applicable) << "no prism record";
    }
}

TEST(Recipes, AreListedWithTheirParametersAndBoundaries) {
  std::map<std::string, std::vector<std::string>> expected = {
      {"blackhole-extruded", {"rs", "r_in", "r_out"}},
      {"wormhole-extruded", {"rs", "r_out"}},
      {"cubic-wormhole", {"throat", "mouth", "length"}},
      {"hypercone-extruded", {"k", "r_in", "r_out"}}};
  // The dissertation's recipes are there with their parameters; a new recipe needs no entry here.
  for (const auto& [name, parameters] : expected) {
    const SpaceInfo& info = space_info(name);
    EXPECT_TRUE(info.extrusion_recipe) << name;
    std::vector<std::string> names;
    for (const ParameterInfo& p : info.parameters) names.push_back(p.name);
    EXPECT_EQ(names, parameters) << name;
  }
  for (const SpaceInfo& info : extrusion_recipes()) {
    EXPECT_FALSE(info.chart.empty()) << info.name;
    EXPECT_FALSE(info.boundaries.empty()) << info.name;
  }
}

class EveryRecipe : public ::testing::TestWithParam<std::tuple<std::string, int, int>> {};

TEST_P(EveryRecipe, PassesEveryCheckAndRecordsHowToRebuildIt) {
  const auto& [name, steps, subdivisions] = GetParam();
  const SpaceMesh mesh = build_extrusion_recipe(recipe(name, steps, subdivisions), {});
  ASSERT_GT(mesh.tet_count(), 0u);
  expect_all_checks_pass(mesh);
  EXPECT_EQ(tets_reached_from_first(mesh), mesh.tet_count()) << "mesh is not connected";
  EXPECT_EQ(mesh.metadata.space, name);
  EXPECT_EQ(mesh.metadata.options.at("steps"), std::to_string(steps));
  EXPECT_EQ(mesh.metadata.options.at("subdivisions"), std::to_string(subdivisions));
  EXPECT_NE(mesh.metadata.spec_toml.find("[extrusion]"), std::string::npos);
  // The recorded spec rebuilds the same mesh.
  const SpaceSpec again = parse_spec_text(mesh.metadata.spec_toml, "metadata");
  const SpaceMesh rebuilt = build_extrusion_recipe(again, {});
  EXPECT_EQ(rebuilt.tets, mesh.tets);
  EXPECT_EQ(rebuilt.embedding, mesh.embedding);
}

INSTANTIATE_TEST_SUITE_P(TwoResolutions, EveryRecipe,
                         ::testing::Values(std::make_tuple("blackhole-extruded", 4, 1),
                                           std::make_tuple("blackhole-extruded", 12, 2),
                                           std::make_tuple("wormhole-extruded", 3, 1),
                                           std::make_tuple("wormhole-extruded", 8, 2),
                                           std::make_tuple("cubic-wormhole", 2, 1),
                                           std::make_tuple("cubic-wormhole", 4, 3),
                                           std::make_tuple("hypercone-extruded", 3, 1),
                                           std::make_tuple("hypercone-extruded", 8, 2)),
                         [](const auto& test) {
                           std::string n = std::get<0>(test.param) + "_" +
                                           std::to_string(std::get<1>(test.param)) + "_" +
                                           std::to_string(std::get<2>(test.param));
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST(BlackholeExtruded, EveryVertexLiesOnFlammWithTheXyzChart) {
  for (const std::string spacing : {"linear", "quadratic"}) {
    const double rs = 1.5, r_in = 2, r_out = 9;
    const SpaceMesh mesh =
        build_extrusion_recipe(recipe("blackhole-extruded", 10, 2, spacing,
                                      {{"rs", rs}, {"r_in", r_in}, {"r_out", r_out}}),
                               {});
    for (size_t v = 0; v < mesh.vertex_count(); ++v) {
      const Vec4& p = mesh.embedding[v];
      const double r = radius(p);
      ASSERT_GE(r, r_in - 1e-9);
      ASSERT_LE(r, r_out + 1e-9);
      EXPECT_NEAR(p[3], 2 * std::sqrt(rs * (r - rs)), 1e-9) << "vertex " << v;
      for (int c = 0; c < 3; ++c) EXPECT_EQ(mesh.chart[v][c], p[c]);
    }
    EXPECT_EQ(faces_on(mesh, "inner"), 320u);
    EXPECT_EQ(faces_on(mesh, "outer"), 320u);
    for (const BoundaryFace& b : mesh.boundary_faces)
      for (int32_t v : b.vertices)
        EXPECT_NEAR(radius(mesh.embedding[v]),
                    b.boundary_id == boundary_id_of(mesh, "inner") ? r_in : r_out, 1e-9);
  }
}

TEST(BlackholeExtruded, DefaultsFollowTheTetgenBlackhole) {
  const SpaceMesh mesh = build_extrusion_recipe(recipe("blackhole-extruded", 0, -1), {});
  EXPECT_EQ(mesh.metadata.parameters.at("rs"), 1);
  EXPECT_EQ(mesh.metadata.parameters.at("r_in"), 1);
  EXPECT_EQ(mesh.metadata.parameters.at("r_out"), 10);
  EXPECT_EQ(mesh.metadata.options.at("spacing"), "quadratic");
  const SpaceMesh scaled =
      build_extrusion_recipe(recipe("blackhole-extruded", 2, 0, "", {{"rs", 2}}), {});
  EXPECT_EQ(scaled.metadata.parameters.at("r_in"), 2);
  EXPECT_EQ(scaled.metadata.parameters.at("r_out"), 20);
  // The same boundary ids as the TetGen blackhole (outer 0, horizon 1), so that renders colour
  // the sky and the horizon alike in both (they were swapped).
  const std::vector<std::string> ids = {"outer", "inner"};
  EXPECT_EQ(mesh.boundary_names, ids);
  SpaceSpec tetgen;
  tetgen.space = "blackhole";
  tetgen.resolution.max_edge = 5;
  GenerateOptions quiet;
  quiet.quiet = true;
  quiet.run_checks = false;
  EXPECT_EQ(generate_space(tetgen, quiet).mesh.boundary_names, ids);
}

TEST(BlackholeExtruded, QuadraticSpacingCrowdsLayersAtTheHorizon) {
  auto second_layer_radius = [](const std::string& spacing) {
    const SpaceMesh m = build_extrusion_recipe(recipe("blackhole-extruded", 8, 0, spacing), {});
    double smallest_above_horizon = 1e9;
    for (const Vec4& p : m.embedding)
      if (radius(p) > 1 + 1e-9)
        smallest_above_horizon = std::min(smallest_above_horizon, radius(p));
    return smallest_above_horizon;
  };
  EXPECT_NEAR(second_layer_radius("linear"), 1 + 9.0 / 8, 1e-9);
  EXPECT_NEAR(second_layer_radius("quadratic"), 1 + 9.0 / 64, 1e-9);
}

TEST(WormholeExtruded, TwoMirroredSheetsJoinedAtTheThroat) {
  const double rs = 1, r_out = 6;
  const SpaceMesh mesh = build_extrusion_recipe(
      recipe("wormhole-extruded", 6, 1, "quadratic", {{"rs", rs}, {"r_out", r_out}}), {});
  size_t throat = 0, sheet_a = 0, sheet_b = 0;
  for (const Vec4& p : mesh.embedding) {
    const double r = radius(p);
    EXPECT_NEAR(std::abs(p[3]), 2 * std::sqrt(rs * std::max(0.0, r - rs)), 1e-9);
    if (std::abs(r - rs) < 1e-9)
      ++throat;
    else if (p[3] > 0)
      ++sheet_a;
    else
      ++sheet_b;
  }
  EXPECT_EQ(throat, 42u);  // one shared ring of throat vertices, not two
  EXPECT_EQ(sheet_a, sheet_b);
  EXPECT_EQ(boundary_id_of(mesh, "mouth_a") >= 0 && boundary_id_of(mesh, "mouth_b") >= 0, true);
  EXPECT_EQ(faces_on(mesh, "mouth_a"), 80u);
  EXPECT_EQ(faces_on(mesh, "mouth_b"), 80u);
  EXPECT_EQ(mesh.boundary_faces.size(), 160u);  // nothing at the throat
  const int32_t a = boundary_id_of(mesh, "mouth_a");
  for (const BoundaryFace& b : mesh.boundary_faces)
    for (int32_t v : b.vertices) {
      EXPECT_NEAR(radius(mesh.embedding[v]), r_out, 1e-9);
      EXPECT_EQ(mesh.embedding[v][3] > 0, b.boundary_id == a);
    }
  EXPECT_EQ(tets_reached_from_first(mesh), mesh.tet_count());
}

// One chart convention for both wormholes: chart radii above rs are sheet A (w > 0), so a chart
// point such as the demo's eye (0, -4, 0) lies on the same sheet in either mesh (it was on sheet
// B of the extruded one).
TEST(WormholeExtruded, SheetsAsTheTetgenWormhole) {
  auto w_near = [](const SpaceMesh& mesh, const Vec3& point) {
    size_t best = 0;
    double best_d = INFINITY;
    for (size_t v = 0; v < mesh.chart.size(); ++v) {
      double d = 0;
      for (int c = 0; c < 3; ++c)
        d += (mesh.chart[v][c] - point[c]) * (mesh.chart[v][c] - point[c]);
      if (d < best_d) {
        best_d = d;
        best = v;
      }
    }
    return mesh.embedding[best][3];
  };
  const SpaceMesh extruded = build_extrusion_recipe(recipe("wormhole-extruded", 0, -1), {});
  SpaceSpec tetgen;
  tetgen.space = "wormhole";
  GenerateOptions quiet;
  quiet.quiet = true;
  quiet.run_checks = false;
  const SpaceMesh mesh = generate_space(tetgen, quiet).mesh;
  for (const Vec3& p : {Vec3{0, -4, 0}, Vec3{3, 2, 1}}) {
    EXPECT_GT(w_near(mesh, p), 0);
    EXPECT_GT(w_near(extruded, p), 0);
  }
  // And inside the throat sphere, sheet B. The charts differ there (the TetGen wormhole's is
  // isotropic, its throat at chart radius rs/4; the extruded one's is areal on sheet A, inverted
  // on sheet B, its throat at rs), but the side is the same.
  EXPECT_LT(w_near(mesh, {0, -0.1, 0}), 0);
  EXPECT_LT(w_near(extruded, {0, -0.5, 0}), 0);
}

TEST(CubicWormhole, IsATesseractTunnelBetweenTwoFlatSheets) {
  const double throat = 0.5, mouth = 2, length = 3;
  const SpaceMesh mesh =
      build_extrusion_recipe(recipe("cubic-wormhole", 3, 2, "linear",
                                    {{"throat", throat}, {"mouth", mouth}, {"length", length}}),
                             {});
  expect_all_checks_pass(mesh);
  double tunnel_volume = 0, flat_volume = 0;
  for (size_t t = 0; t < mesh.tet_count(); ++t) {
    bool in_tunnel = true;
    for (int32_t v : mesh.tets[t])
      in_tunnel = in_tunnel && std::abs(max_norm(mesh.embedding[v]) - throat) < 1e-12;
    (in_tunnel ? tunnel_volume : flat_volume) += embedding_volume(mesh, static_cast<int32_t>(t));
  }
  // The tunnel is the throat cube's surface times the length: the tesseract's six side cells.
  EXPECT_NEAR(tunnel_volume, 6 * (2 * throat) * (2 * throat) * length, 1e-9);
  // Each flat sheet is the mouth cube minus the throat cube.
  const double sheet = std::pow(2 * mouth, 3) - std::pow(2 * throat, 3);
  EXPECT_NEAR(flat_volume, 2 * sheet, 1e-9);
  for (const Vec4& p : mesh.embedding) {
    const bool on_sheet = p[3] == 0 || p[3] == length;
    const bool in_tunnel = std::abs(max_norm(p) - throat) < 1e-12 && p[3] >= 0 && p[3] <= length;
    EXPECT_TRUE(on_sheet || in_tunnel);
  }
  const int32_t a = boundary_id_of(mesh, "mouth_a"), b = boundary_id_of(mesh, "mouth_b");
  ASSERT_GE(a, 0);
  ASSERT_GE(b, 0);
  EXPECT_EQ(faces_on(mesh, "mouth_a"), 6u * 4 * 2);
  EXPECT_EQ(faces_on(mesh, "mouth_b"), 6u * 4 * 2);
  EXPECT_EQ(mesh.boundary_faces.size(), 2u * 6 * 4 * 2);
  for (const BoundaryFace& f : mesh.boundary_faces)
    for (int32_t v : f.vertices) {
      EXPECT_NEAR(max_norm(mesh.embedding[v]), mouth, 1e-12);
      EXPECT_EQ(mesh.embedding[v][3], f.boundary_id == a ? 0 : length);
    }
  EXPECT_EQ(mesh.metadata.options.at("tunnel_steps"), "6");  // 3 steps * 3 / (2 - 0.5)
}

TEST(HyperconeExtruded, ConeWithOneApexOrAShell) {
  const double k = 0.75;
  const SpaceMesh ball = build_extrusion_recipe(
      recipe("hypercone-extruded", 5, 1, "linear", {{"k", k}, {"r_in", 0}}), {});
  // The welded core's tets come from no prism (tet_prism = -1); every other check must pass.
  const CheckReport report = check_mesh(ball);
  for (const CheckResult& r : report.results)
    if (r.name != "prism_splits") {
      EXPECT_TRUE(r.passed()) << report.summary();
    }
  size_t apexes = 0;
  for (size_t v = 0; v < ball.vertex_count(); ++v) {
    const Vec4& p = ball.embedding[v];
    EXPECT_NEAR(p[3], k * radius(p), 1e-12);
    apexes += radius(p) == 0;
  }
  EXPECT_EQ(apexes, 1u);
  EXPECT_EQ(ball.boundary_faces.size(), 80u);
  EXPECT_EQ(faces_on(ball, "outer"), 80u);
  EXPECT_EQ(ball.tet_count(), 80u * 4 * 3 + 80);  // four prism layers and the welded core

  const SpaceMesh shell = build_extrusion_recipe(
      recipe("hypercone-extruded", 5, 1, "quadratic", {{"k", k}, {"r_in", 0.25}}), {});
  expect_all_checks_pass(shell);
  EXPECT_EQ(faces_on(shell, "outer"), 80u);
  EXPECT_EQ(faces_on(shell, "inner"), 80u);
}

TEST(Recipes, ShippedSpecFilesBuildAndPass) {
  for (const SpaceInfo& info : extrusion_recipes()) {
    const std::string path = std::string(SPACEMESH_DATA_DIR) + "/spaces/" + info.name + ".toml";
    SCOPED_TRACE(path);
    const SpaceSpec spec = parse_spec_file(path);
    EXPECT_EQ(spec.space, info.name);
    EXPECT_GT(spec.steps, 0);
    EXPECT_FALSE(spec.spacing.empty());
    EXPECT_GE(spec.subdivisions, 0);
    const SpaceMesh mesh = build_extrusion_recipe(spec, {});
    expect_all_checks_pass(mesh);
    // The spec files spell out the documented defaults.
    for (const ParameterInfo& p : info.parameters)
      EXPECT_EQ(mesh.metadata.parameters.at(p.name), p.default_value) << p.name;
  }
}

TEST(Recipes, BadSettingsAreNamed) {
  auto message = [](const SpaceSpec& spec) {
    try {
      build_extrusion_recipe(spec, {});
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(recipe("blackhole-extruded", 2, 0, "", {{"r_inn", 2}})).find("r_inn"),
            std::string::npos);
  EXPECT_NE(message(recipe("blackhole-extruded", 2, 0, "cubic")).find("spacing"),
            std::string::npos);
  EXPECT_NE(message(recipe("blackhole-extruded", 2, 0, "", {{"r_in", 0.5}})).find("r_in"),
            std::string::npos);
  EXPECT_NE(message(recipe("wormhole-extruded", 2, 9)).find("subdivisions"), std::string::npos);
  EXPECT_NE(message(recipe("cubic-wormhole", 2, 1, "", {{"mouth", 0.5}})).find("mouth"),
            std::string::npos);
  EXPECT_NE(message(recipe("hypercone-extruded", -3, 1)).find("steps"), std::string::npos);
  EXPECT_NE(message(recipe("no-such-recipe", 2, 1)).find("no-such-recipe"), std::string::npos);
}

TEST(Recipes, GenerateSpaceDispatchesAndChecksThem) {
  SpaceSpec spec = recipe("cubic-wormhole", 2, 1);
  const GenerateResult result = generate_space(spec);
  EXPECT_TRUE(result.checks.passed()) << result.checks.summary();
  EXPECT_EQ(result.mesh.metadata.space, "cubic-wormhole");
}

}  // namespace
}  // namespace spacemesh
