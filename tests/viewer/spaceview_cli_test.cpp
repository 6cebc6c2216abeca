// spaceview without a display: the message that names the offscreen option, usage errors, and
// the headless --benchmark, --scene's space and its errors.
#include <fstream>
#include <nlohmann/json.hpp>

#include "spaceview_test_support.h"

namespace spacemesh::test {
namespace {

class SpaceviewCli : public SpaceviewFixture {};

TEST_F(SpaceviewCli, NoDisplayNamesTheOffscreenOption) {
  const CommandResult r =
      run_command("env -u DISPLAY -u WAYLAND_DISPLAY " + quoted(SPACEVIEW) + " " + quoted(mesh()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("cannot open a window"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("xvfb-run"), std::string::npos) << r.err;
}

TEST_F(SpaceviewCli, BenchmarkPrintsFramesPerSecondPerScale) {
  const CommandResult r =
      run_command("env -u DISPLAY " + quoted(SPACEVIEW) + " " + quoted(mesh()) +
                  " --eye 0,-4,0.3 --look 0,1,0 --size 64x36 --device cpu --benchmark "
                  "--benchmark-frames 2 --benchmark-scales 0.5,1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["scales"].size(), 2u);
  EXPECT_EQ(j["scales"][0]["width"], 32);
  EXPECT_EQ(j["scales"][1]["height"], 36);
  for (const auto& row : j["scales"]) EXPECT_GT(row["frames_per_second"].get<double>(), 0);
  EXPECT_GT(j["tets"].get<int>(), 1000);
}

TEST_F(SpaceviewCli, OpensASpecFileByMeshingIt) {
  const CommandResult r =
      run_command("env -u DISPLAY " + quoted(SPACEVIEW) + " " + quoted(file("small.toml")) +
                  " --eye 0,-4,0.3 --look 0,1,0 --size 32x18 --device cpu --benchmark "
                  "--benchmark-frames 1 --benchmark-scales 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("generating wormhole from"), std::string::npos) << r.err;
  EXPECT_GT(nlohmann::json::parse(r.out)["tets"].get<int>(), 1000);
  // A spec with an error names it, and nothing is opened.
  std::ofstream(file("bad.toml")) << "space = \"wormhole\"\n[parameters]\nbanana = 1\n";
  const CommandResult bad = run_command("env -u DISPLAY " + quoted(SPACEVIEW) + " " +
                                        quoted(file("bad.toml")) + " --benchmark");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("banana"), std::string::npos) << bad.err;
}

TEST_F(SpaceviewCli, BadOptionsAreUsageErrorsNamingTheFlag) {
  const std::string base = "env -u DISPLAY " + quoted(SPACEVIEW) + " " + quoted(mesh()) +
                           " --eye 0,-4,0.3 --look 0,1,0 --benchmark ";
  CommandResult r = run_command(base + "--size 0x10");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--size"), std::string::npos) << r.err;
  r = run_command(base + "--benchmark-scales 0.5,2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--benchmark-scales"), std::string::npos) << r.err;
  r = run_command(base + "--max-length -2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--max-length must be a finite length >= 0"), std::string::npos) << r.err;
  r = run_command(base + "--script " + quoted(file("missing.txt")));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("missing.txt: cannot read the script"), std::string::npos) << r.err;
  r = run_command(base + "--script " + quoted(script("bad.txt", "key w 1\nfly away\n")));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bad.txt:2: unknown command 'fly'"), std::string::npos) << r.err;
  r = run_command("env -u DISPLAY " + quoted(SPACEVIEW) + " " + quoted(mesh()) +
                  " --eye 0,-40,0 --look 0,1,0 --benchmark");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--eye 0,-40,0 is outside the mesh"), std::string::npos) << r.err;
}

// --samples takes what spacetrace render takes and refuses the rest with render's message and
// exit status (usage, 2); the benchmark traces its frames at that many rays a pixel.
TEST_F(SpaceviewCli, SamplesAreCheckedAsSpacetraceRenderChecksThem) {
  const std::string camera = " --eye 0,-4,0.3 --look 0,1,0 --size 32x18 --device cpu";
  for (const char* bad : {"0", "1025", "-4"}) {
    const CommandResult view =
        run_command("env -u DISPLAY " + quoted(SPACEVIEW) + " " + quoted(mesh()) + camera +
                    " --benchmark --samples " + bad);
    const CommandResult render =
        run_command(quoted(SPACETRACE) + " render " + quoted(mesh()) + camera + " --samples " +
                    bad + " -o " + quoted(file("never.png")));
    EXPECT_EQ(view.exit_code, 2) << bad;
    EXPECT_EQ(render.exit_code, 2) << bad;
    const std::string message = std::string("--samples must be 1..1024 rays per pixel, got ") + bad;
    EXPECT_NE(view.err.find(message), std::string::npos) << view.err;
    EXPECT_NE(render.err.find(message), std::string::npos) << render.err;
  }
  const CommandResult r =
      run_command("env -u DISPLAY " + quoted(SPACEVIEW) + " " + quoted(mesh()) + camera +
                  " --benchmark --benchmark-frames 1 --benchmark-scales 1 "
                  "--samples 9");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["samples"], 9);
}

// --scene: the file's space is meshed and its objects binned (the benchmark renders them); a MESH
// on the command line wins over the file's space; a file without a space and no MESH is a usage
// error; a bad object is named by file, object and key (exit 1).
TEST_F(SpaceviewCli, SceneGivesTheSpaceAndTheObjects) {
  std::ofstream(file("scene.toml")) << "[space]\nspec = \"small.toml\"\n"
                                       "[camera]\neye = [0.0, -4.0, 0.3]\nlook = [0.0, 1.0, 0.0]\n"
                                       "[[objects]]\nname = \"ball\"\nshape = \"sphere\"\n"
                                       "center = [0.0, -3.0, 0.3]\nradius = 0.3\n";
  const std::string bench =
      " --size 32x18 --device cpu --benchmark --benchmark-frames 1 --benchmark-scales 1";
  CommandResult r = run_command("env -u DISPLAY " + quoted(SPACEVIEW) + " --scene " +
                                quoted(file("scene.toml")) + bench);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("generating wormhole from"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1 objects"), std::string::npos) << r.err;
  r = run_command("env -u DISPLAY " + quoted(SPACEVIEW) + " " + quoted(mesh()) + " --scene " +
                  quoted(file("scene.toml")) + bench);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("generating"), std::string::npos) << "MESH overrides [space]: " << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["mesh"], mesh());

  std::ofstream(file("no_space.toml")) << "[[objects]]\nname = \"ball\"\nshape = \"sphere\"\n"
                                          "center = [0.0, -3.0, 0.3]\nradius = 0.3\n";
  r = run_command("env -u DISPLAY " + quoted(SPACEVIEW) + " --scene " +
                  quoted(file("no_space.toml")) + bench);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("spaceview needs MESH, or --scene FILE"), std::string::npos) << r.err;
  std::ofstream(file("bad_scene.toml")) << "[[objects]]\nname = \"ball\"\nshape = \"sphere\"\n"
                                           "center = [0.0, -3.0, 0.3]\nradius = -0.3\n";
  r = run_command("env -u DISPLAY " + quoted(SPACEVIEW) + " " + quoted(mesh()) + " --scene " +
                  quoted(file("bad_scene.toml")) + bench);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("'ball': key 'radius': must be > 0"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace spacemesh::test
