// The space registry is the single source of what a space is: every entry has a shipped spec file
// that names it and spells out its defaults, `generate --help` states those defaults, generated
// meshes record them, and library errors name parameters rather than command-line flags.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "spacemesh/meshing/embedding.h"
#include "spacemesh/meshing/recipes.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/util/error.h"

namespace spacemesh {
namespace {

std::string spec_path(const std::string& space) {
  return std::string(SPACEMESH_DATA_DIR) + "/spaces/" + space + ".toml";
}

std::string error_of(const std::function<void()>& run) {
  try {
    run();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

bool is_expression_space(const std::string& name) {
  return name == "expr" || name == "surfaces" || name == "metric";
}

TEST(SpaceRegistry, EverySpaceHasASpecFileThatNamesIt) {
  ASSERT_FALSE(list_spaces().empty());
  for (const SpaceInfo& info : list_spaces()) {
    SCOPED_TRACE(info.name);
    ASSERT_TRUE(std::filesystem::is_regular_file(spec_path(info.name)));
    const SpaceSpec spec = parse_spec_file(spec_path(info.name));
    EXPECT_EQ(spec.space, info.name);
    EXPECT_EQ(&space_info(info.name), &info);
    // The spec file spells out the registry's defaults for the parameters it sets.
    if (!is_expression_space(info.name)) {
      const std::map<std::string, double> defaults = parameter_values(info.name);
      for (const auto& [name, value] : spec.parameters) EXPECT_EQ(value, defaults.at(name)) << name;
    }
  }
}

TEST(SpaceRegistry, SpecFilesAreCheckedAgainstIt) {
  auto error_of_text = [](const std::string& text) {
    return error_of([&] { parse_spec_text(text, "test.toml"); });
  };
  const std::string space = error_of_text("space = \"torus\"\n");
  EXPECT_NE(space.find("test.toml: key 'space': unknown space 'torus' (known: flat, "),
            std::string::npos)
      << space;
  const std::string parameter = error_of_text("space = \"wormhole\"\n[parameters]\nr_in = 2\n");
  EXPECT_NE(parameter.find("key 'parameters.r_in': space 'wormhole' has no parameter 'r_in' (it "
                           "takes rs, r_out)"),
            std::string::npos)
      << parameter;
  // Expression spaces take the names their expressions use.
  EXPECT_EQ(
      parse_spec_text("space = \"expr\"\n[parameters]\nbump = 2\n", "t").parameters.at("bump"),
      2.0);
}

TEST(SpaceRegistry, HelpTextStatesEveryDefaultOnce) {
  const std::string help = spaces_help_text();
  for (const SpaceInfo& info : list_spaces()) {
    SCOPED_TRACE(info.name);
    EXPECT_NE(help.find("  " + info.name + ": " + info.summary), std::string::npos);
    for (const ParameterInfo& p : info.parameters) {
      std::ostringstream line;
      line << "--param " << p.name << "=" << p.default_value << "  " << p.meaning << "\n";
      EXPECT_NE(help.find(line.str()), std::string::npos) << line.str();
    }
    if (!info.default_domain.empty()) {
      EXPECT_NE(help.find("default domain: " + info.default_domain), std::string::npos);
    }
  }
}

TEST(SpaceRegistry, RecipesAreTheEntriesMarkedAsRecipes) {
  std::vector<std::string> marked, listed;
  for (const SpaceInfo& info : list_spaces())
    if (info.extrusion_recipe) marked.push_back(info.name);
  for (const SpaceInfo& info : extrusion_recipes()) listed.push_back(info.name);
  EXPECT_EQ(marked, listed);
  EXPECT_FALSE(listed.empty());
}

TEST(SpaceRegistry, RelativeDefaultsFollowTheirParameter) {
  const auto bh = parameter_values("blackhole", {{"rs", 2.5}});
  EXPECT_EQ(bh.at("rs"), 2.5);
  EXPECT_EQ(bh.at("r_in"), 2.5);
  EXPECT_EQ(bh.at("r_out"), 25.0);
  const auto given = parameter_values("blackhole", {{"rs", 2.0}, {"r_out", 7.0}});
  EXPECT_EQ(given.at("r_out"), 7.0);
  EXPECT_EQ(given.at("r_in"), 2.0);
  EXPECT_EQ(parameter_values("wormhole-extruded", {{"rs", 0.5}}).at("r_out"), 5.0);
  // Without a relation the default stays put.
  EXPECT_EQ(parameter_values("hypercone-extruded", {{"k", 3.0}}).at("r_out"), 1.0);
  // Every parameter gets a value, and at the defaults each is its stated default.
  for (const SpaceInfo& info : list_spaces()) {
    if (is_expression_space(info.name)) continue;
    // A relative default scales with a parameter listed before it, which resolves first.
    for (size_t k = 0; k < info.parameters.size(); ++k) {
      const std::string& base = info.parameters[k].relative_to;
      if (base.empty()) continue;
      EXPECT_TRUE(std::any_of(info.parameters.begin(), info.parameters.begin() + k,
                              [&](const ParameterInfo& p) { return p.name == base; }))
          << info.name << " " << info.parameters[k].name;
    }
    const auto values = parameter_values(info.name);
    ASSERT_EQ(values.size(), info.parameters.size()) << info.name;
    for (const ParameterInfo& p : info.parameters)
      EXPECT_EQ(values.at(p.name), p.default_value) << info.name << " " << p.name;
  }
}

TEST(SpaceRegistry, BadParametersAreNamed) {
  const std::string unknown = error_of([] { parameter_values("wormhole", {{"mass", 1.0}}); });
  EXPECT_NE(unknown.find("'mass'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("rs, r_out"), std::string::npos) << unknown;
  const std::string infinite = error_of([] {
    parameter_values("hypercone", {{"k", std::numeric_limits<double>::infinity()}});
  });
  EXPECT_NE(infinite.find("parameter 'k' must be finite"), std::string::npos) << infinite;
  // The expression spaces take whatever names their expressions use.
  EXPECT_EQ(parameter_values("expr", {{"a", 0.5}}).at("a"), 0.5);
  EXPECT_NE(error_of([] { space_info("torus"); }).find("unknown space 'torus'"), std::string::npos);
}

TEST(SpaceRegistry, GeneratedMeshesRecordTheRegistryDefaults) {
  for (const char* name : {"blackhole", "wormhole", "cubic-wormhole"}) {
    SCOPED_TRACE(name);
    SpaceSpec spec;
    spec.space = name;
    if (!space_info(name).extrusion_recipe) spec.resolution.max_edge = 6;  // recipes take none
    GenerateOptions options;
    options.quiet = true;
    options.run_checks = false;
    const GenerateResult result = generate_space(spec, options);
    EXPECT_EQ(result.mesh.metadata.parameters, parameter_values(name));
    EXPECT_GT(result.mesh.tet_count(), 0u);
  }
}

// Library errors are read by other programs than the CLI: they name the parameter, never a flag.
TEST(SpaceRegistry, SpaceErrorsNameParametersNotFlags) {
  auto generate = [](SpaceSpec spec) {
    return error_of([&] {
      GenerateOptions options;
      options.quiet = true;
      options.run_checks = false;
      generate_space(spec, options);
    });
  };
  std::vector<std::pair<SpaceSpec, std::string>> cases;
  SpaceSpec s;
  s.space = "blackhole";
  s.domain = "ball:3";
  // Spaces that fix their own domain do not take one; the message lists what they take.
  cases.push_back({s, "does not take domain (it takes max_volume"});
  s.space = "wormhole";
  cases.push_back({s, "parameters rs, r_out"});
  s = {};
  s.space = "hypercone";
  s.domain = "box:-1,-1,-1,1,1,1";
  cases.push_back({s, "domain must be ball:R or shell:R0,R1"});
  s = {};
  s.space = "expr";
  cases.push_back({s, "needs an embedding: w"});
  s.map_expressions = {"x", "y", "z"};
  cases.push_back({s, "map needs four expressions"});
  s = {};
  s.space = "surfaces";
  cases.push_back({s, "outer surface"});
  s = {};
  s.space = "cubic-wormhole";
  s.subdivisions = 0;
  cases.push_back({s, "subdivisions (cells per cube side) must be in [1, 64]"});
  s = {};
  s.space = "blackhole-extruded";
  s.steps = 1000;
  s.subdivisions = 6;
  cases.push_back({s, "use fewer steps or a lower subdivisions level"});
  for (const auto& [spec, expected] : cases) {
    const std::string message = generate(spec);
    EXPECT_NE(message.find(expected), std::string::npos) << spec.space << ": " << message;
    // util's memory refusal adds how to raise the bound, in the CLI's terms; the space's part of
    // the message comes before it.
    const std::string own = message.substr(0, message.find(", or raise the bound"));
    EXPECT_EQ(own.find("--"), std::string::npos) << spec.space << ": " << message;
  }
}

}  // namespace
}  // namespace spacemesh

namespace spacemesh {
namespace {

// Settings a space would silently ignore are refused, naming the space, the setting and what
// the space takes (issue 12, item 9).
TEST(SpaceRegistry, SettingsASpaceDoesNotTakeAreRefused) {
  auto refused = [](const std::string& space, const std::function<void(SpaceSpec&)>& set) {
    SpaceSpec spec;
    spec.space = space;
    set(spec);
    return error_of([&] { require_applicable_settings(spec); });
  };
  const std::string outer =
      refused("hypercone", [](SpaceSpec& s) { s.outer_surface = "cube.off"; });
  EXPECT_NE(outer.find("space 'hypercone' does not take outer (it takes domain, max_volume"),
            std::string::npos)
      << outer;
  EXPECT_NE(outer.find("parameters k"), std::string::npos) << outer;
  EXPECT_NE(refused("hypercone", [](SpaceSpec& s) { s.steps = 3; }).find("does not take steps"),
            std::string::npos);
  EXPECT_NE(refused("hypercone",
                    [](SpaceSpec& s) {
                      s.map_expressions = {"x", "y", "z", "0"};
                    })
                .find("does not take map"),
            std::string::npos);
  EXPECT_NE(refused("blackhole-extruded", [](SpaceSpec& s) { s.resolution.max_volume = 1; })
                .find("does not take max_volume"),
            std::string::npos);
  EXPECT_NE(refused("blackhole-extruded", [](SpaceSpec& s) { s.resolution.tolerance = 0.1; })
                .find("does not take tolerance"),
            std::string::npos);
  EXPECT_NE(refused("flat", [](SpaceSpec& s) { s.w_expression = "x"; }).find("does not take w"),
            std::string::npos);
  // What a space takes passes, and so does every shipped spec file.
  EXPECT_EQ(refused("expr", [](SpaceSpec& s) { s.w_expression = "x"; }), "no error");
  for (const SpaceInfo& info : list_spaces()) {
    SCOPED_TRACE(info.name);
    EXPECT_FALSE(info.settings.empty());
    const SpaceSpec spec = parse_spec_file(spec_path(info.name));
    EXPECT_EQ(error_of([&] { require_applicable_settings(spec); }), "no error");
  }
  // A spec file names itself.
  const std::string file = error_of(
      [] { parse_spec_text("space = \"hypercone\"\n[extrusion]\nsteps = 4\n", "cone.toml"); });
  EXPECT_NE(file.find("cone.toml: space 'hypercone' does not take steps"), std::string::npos)
      << file;
}

}  // namespace
}  // namespace spacemesh

namespace spacemesh {
namespace {

// One set of defaults (issue 12, item 10): every shipped spec file of a TetGen space resolves to
// the resolution that the space uses when none is given, and the help states it.
TEST(SpaceRegistry, ShippedSpecsUseTheBuiltInDefaultResolution) {
  for (const SpaceInfo& info : list_spaces()) {
    if (info.extrusion_recipe || info.name == "surfaces") continue;  // surfaces: no default yet
    SCOPED_TRACE(info.name);
    const SpaceSpec shipped = parse_spec_file(spec_path(info.name));
    SpaceSpec plain;
    plain.space = shipped.space;
    plain.parameters = shipped.parameters;
    plain.domain = shipped.domain;
    plain.w_expression = shipped.w_expression;
    plain.metric_expressions = shipped.metric_expressions;
    GenerateOptions options;
    options.quiet = true;
    options.run_checks = false;
    const MeshMetadata a = generate_space(shipped, options).mesh.metadata;
    const SpaceMesh plain_mesh = generate_space(plain, options).mesh;
    const MeshMetadata& b = plain_mesh.metadata;
    if (info.name == "expr") {
      // The shipped bump is 0.5 high; the default resolution must find its peak (it found 0.454).
      double top = 0;
      for (const Vec4& e : plain_mesh.embedding) top = std::max(top, e[3]);
      EXPECT_NEAR(top, 0.5, 0.01);
    }
    for (const char* key : {"max_volume", "max_edge", "tolerance", "quality", "min_dihedral"}) {
      const auto ia = a.options.find(key), ib = b.options.find(key);
      EXPECT_EQ(ia == a.options.end() ? "" : ia->second, ib == b.options.end() ? "" : ib->second)
          << key;
    }
    EXPECT_FALSE(info.default_resolution.empty());
    EXPECT_NE(spaces_help_text().find("default resolution: " + info.default_resolution),
              std::string::npos);
  }
}

}  // namespace
}  // namespace spacemesh
