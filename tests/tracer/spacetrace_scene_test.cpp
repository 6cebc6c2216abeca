// spacetrace render and ray with --scene: the object status and hit in the ray JSON, the
// camera, size and space taken from the scene file, and the command line overriding each.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "spacemesh/io/image_io.h"
#include "spacemesh/io/vtu_io.h"
#include "spacemesh/meshing/spaces.h"

namespace spacemesh::test {
namespace {

namespace fs = std::filesystem;

struct CommandResult {
  int exit_code;
  std::string out;
};

CommandResult spacetrace(const std::string& arguments) {
  const std::string command = std::string("'") + SPACETRACE + "' " + arguments + " 2>/dev/null";
  FILE* pipe = popen(command.c_str(), "r");
  CommandResult run{-1, ""};
  if (!pipe) return run;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) run.out.append(buffer, n);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

class SpacetraceScene : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ =
        new fs::path(fs::temp_directory_path() / ("spacetrace_scene_" + std::to_string(getpid())));
    fs::create_directories(*dir_);
    SpaceSpec spec;
    spec.space = "flat";
    spec.resolution.max_volume = 0.01;
    GenerateOptions options;
    options.quiet = true;
    write_vtu(generate_space(spec, options).mesh, (*dir_ / "box.vtu").string());
    // A red ball ahead of the eye, and the camera looking at it from x = -0.8.
    std::ofstream(*dir_ / "ball.toml") << R"([space]
mesh = "box.vtu"

[camera]
eye = [-0.8, 0.0, 0.0]
look = [1.0, 0.0, 0.0]
fov = 60
size = [16, 12]

[sky]
shade = "boundary"

[[objects]]
name = "ball"
shape = "sphere"
center = [0.5, 0.0, 0.0]
radius = 0.2
color = [1.0, 0.0, 0.0]
)";
    // The same objects in a scene whose space is a spec file, generated on load.
    std::ofstream(*dir_ / "flat.toml") << "space = \"flat\"\n[resolution]\nmax_volume = 0.05\n";
    std::ofstream(*dir_ / "from_spec.toml") << R"([space]
spec = "flat.toml"

[[objects]]
name = "ball"
shape = "sphere"
center = [0.5, 0.0, 0.0]
radius = 0.2
)";
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static std::string file(const std::string& name) { return "'" + (*dir_ / name).string() + "'"; }
  static inline fs::path* dir_ = nullptr;
};

TEST_F(SpacetraceScene, RayReportsTheObjectItsHitPointAndNormal) {
  const CommandResult run = spacetrace("ray " + file("box.vtu") + " --scene " + file("ball.toml") +
                                       " --from -0.5,0.05,0 --dir 1,0,0 --json");
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["status"], "object");
  EXPECT_EQ(j["hit"]["object"], "ball");
  EXPECT_TRUE(j["hit"]["boundary"].is_null());
  // The line y = 0.05 meets the ball at x = 0.5 - sqrt(0.04 - 0.0025).
  const double x = 0.5 - std::sqrt(0.04 - 0.0025);
  EXPECT_NEAR(j["hit"]["chart"][0].get<double>(), x, 1e-9);
  EXPECT_NEAR(j["hit"]["chart"][1].get<double>(), 0.05, 1e-9);
  EXPECT_NEAR(j["hit"]["embedding"][3].get<double>(), 0, 1e-12);
  EXPECT_NEAR(j["hit"]["normal"][0].get<double>(), (x - 0.5) / 0.2, 1e-9);
  EXPECT_NEAR(j["hit"]["normal"][1].get<double>(), 0.05 / 0.2, 1e-9);
  EXPECT_NEAR(j["length"].get<double>(), x + 0.5, 1e-9);
  // Without the scene the same ray reaches the boundary.
  const CommandResult plain =
      spacetrace("ray " + file("box.vtu") + " --from -0.5,0.05,0 --dir 1,0,0 --json");
  EXPECT_EQ(nlohmann::json::parse(plain.out)["status"], "boundary");
}

TEST_F(SpacetraceScene, RayTakesTheScenesSpaceWhenNoMeshIsGiven) {
  for (const char* scene : {"ball.toml", "from_spec.toml"}) {
    const CommandResult run =
        spacetrace("ray --scene " + file(scene) + " --from -0.5,0,0 --dir 1,0,0 --json");
    ASSERT_EQ(run.exit_code, 0) << scene;
    const auto j = nlohmann::json::parse(run.out);
    EXPECT_EQ(j["status"], "object") << scene;
    EXPECT_NEAR(j["hit"]["chart"][0].get<double>(), 0.3, 1e-9) << scene;
  }
}

TEST_F(SpacetraceScene, RenderTakesTheCameraFromTheSceneAndTheCommandLineOverridesIt) {
  const fs::path out = *dir_ / "ball.png";
  ASSERT_EQ(
      spacetrace("render --scene " + file("ball.toml") + " -o '" + out.string() + "'").exit_code,
      0);
  RgbImage image = read_image(out.string());
  ASSERT_EQ(image.width, 16);
  ASSERT_EQ(image.height, 12);
  // The centre looks straight at the red ball (full headlight), a corner at the boundary.
  EXPECT_GT(image.at(8, 6)[0], 240);
  EXPECT_EQ(image.at(8, 6)[1], 0);
  EXPECT_LT(image.at(0, 0)[0], 240);
  // --size and --look override the file; MESH overrides its space (the same box here).
  ASSERT_EQ(spacetrace("render " + file("box.vtu") + " --scene " + file("ball.toml") +
                       " --size 8x6 --look -1,0,0 -o '" + out.string() + "'")
                .exit_code,
            0);
  image = read_image(out.string());
  ASSERT_EQ(image.width, 8);
  EXPECT_NE(image.at(4, 3)[1], 0);  // looking away from the ball: the boundary's colour
  // A scene without a camera needs --eye and --look (usage error).
  EXPECT_EQ(spacetrace("render --scene " + file("from_spec.toml") + " -o '" + out.string() + "'")
                .exit_code,
            2);
}

TEST_F(SpacetraceScene, PathEndsOnTheFirstObject) {
  const fs::path out = *dir_ / "path.vtp";
  ASSERT_EQ(spacetrace("path --scene " + file("ball.toml") + " --from -0.5,0,0 --dir 1,0,0 -o '" +
                       out.string() + "'")
                .exit_code,
            0);
  std::ifstream vtp(out);
  const std::string text((std::istreambuf_iterator<char>(vtp)), std::istreambuf_iterator<char>());
  // The path's largest length is the distance to the ball's near side, 0.8 (not 1.5 to the wall).
  const size_t at = text.find("Name=\"length\"");
  ASSERT_NE(at, std::string::npos);
  const size_t range = text.find("RangeMax=\"", at);
  ASSERT_NE(range, std::string::npos);
  EXPECT_NEAR(std::stod(text.substr(range + 10, 24)), 0.8, 1e-9) << text.substr(at, 200);
}

TEST_F(SpacetraceScene, HitsExrCarriesTheObjectStatusPointAndIndex) {
  ASSERT_EQ(spacetrace("render --scene " + file("ball.toml") + " -o " + file("exr.png") +
                       " --hits " + file("exr.exr") + " --device cpu")
                .exit_code,
            0);
  Imf::InputFile hits((*dir_ / "exr.exr").string().c_str());
  std::vector<float> status(16 * 12), object(16 * 12), chart_x(16 * 12), boundary(16 * 12);
  Imf::FrameBuffer frame;
  const std::pair<const char*, std::vector<float>*> layers[] = {
      {"status", &status}, {"object", &object}, {"chart.x", &chart_x}, {"boundary", &boundary}};
  for (const auto& [name, values] : layers)
    frame.insert(name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(values->data()), 4, 4 * 16));
  hits.setFrameBuffer(frame);
  hits.readPixels(0, 11);
  const size_t centre = 6 * 16 + 8, corner = 0;
  EXPECT_EQ(status[centre], 5.0f);
  EXPECT_EQ(object[centre], 0.0f);
  EXPECT_NEAR(chart_x[centre], 0.3f, 0.01f);  // the ball's near side
  EXPECT_TRUE(std::isnan(boundary[centre]));
  EXPECT_EQ(status[corner], 1.0f);
  EXPECT_TRUE(std::isnan(object[corner]));
}

}  // namespace
}  // namespace spacemesh::test
