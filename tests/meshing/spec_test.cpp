// TOML space files: shipped specs parse and generate; bad specs name the key.
#include <gtest/gtest.h>

#include <filesystem>

#include "spacemesh/meshing/spaces.h"
#include "spacemesh/util/error.h"

namespace spacemesh {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_spec_text(text, "test.toml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Spec, RoundTripsThroughToml) {
  SpaceSpec s;
  s.space = "expr";
  s.domain = "ball:2";
  s.w_expression = "a*r";
  s.parameters = {{"a", 0.25}};
  s.resolution.max_volume = 0.125;
  s.resolution.tolerance = 0.01;
  const SpaceSpec t = parse_spec_text(spec_to_toml(s), "roundtrip");
  EXPECT_EQ(t.space, "expr");
  EXPECT_EQ(t.domain, "ball:2");
  EXPECT_EQ(t.w_expression, "a*r");
  EXPECT_EQ(t.parameters, s.parameters);
  EXPECT_EQ(t.resolution.max_volume, 0.125);
  EXPECT_EQ(t.resolution.tolerance, 0.01);
}

TEST(Spec, UnknownKeyIsNamed) {
  EXPECT_NE(error_of("space = \"flat\"\ncolour = 3\n").find("key 'colour'"), std::string::npos);
  EXPECT_NE(error_of("space = \"flat\"\n[resolution]\nmax_vol = 1\n").find("resolution.max_vol"),
            std::string::npos);
}

TEST(Spec, WrongTypeIsNamed) {
  const std::string m = error_of("space = \"flat\"\n[resolution]\nmax_volume = \"big\"\n");
  EXPECT_NE(m.find("resolution.max_volume"), std::string::npos) << m;
  EXPECT_NE(m.find("must be a number"), std::string::npos) << m;
}

TEST(Spec, MissingSpaceIsNamed) {
  EXPECT_NE(error_of("[parameters]\nrs = 1\n").find("key 'space'"), std::string::npos);
}

TEST(Spec, SyntaxErrorGivesLine) {
  EXPECT_NE(error_of("space = \"flat\"\n[resolution\n").find("test.toml:2"), std::string::npos);
}

TEST(Spec, EveryShippedSpecParsesAndNamesAKnownSpace) {
  size_t count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(SPACEMESH_DATA_DIR "/spaces")) {
    if (entry.path().extension() != ".toml") continue;
    const SpaceSpec s = parse_spec_file(entry.path().string());
    EXPECT_NO_THROW(space_info(s.space)) << entry.path();
    EXPECT_EQ(entry.path().stem().string(), s.space) << "one spec file per space, named after it";
    ++count;
  }
  // One per built-in space at least.
  for (const char* name : {"flat", "blackhole", "wormhole", "hypercone", "expr", "surfaces"})
    EXPECT_TRUE(
        std::filesystem::exists(std::string(SPACEMESH_DATA_DIR "/spaces/") + name + ".toml"))
        << name;
  EXPECT_GE(count, 6u);
}

}  // namespace
}  // namespace spacemesh
