// `spacetrace fly` and `spacetrace animate` end to end: the printed camera parsed as JSON and
// checked against straight lines in a flat box, the order of the moves, exit codes (invalid input
// 1, usage 2), and the animation's frames against `render` of the cameras `fly` prints, resuming
// and refusing another flight's directory. SPACETRACE is the path of the built binary.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "spacemesh/io/bases_file.h"
#include "spacemesh/meshing/spaces.h"
#include "test_meshes.h"

namespace spacemesh::test {
namespace {

namespace fs = std::filesystem;

struct CommandResult {
  int exit_code;
  std::string out;
};

// stderr goes to one file per test process (ctest -j runs these tests in parallel).
std::string stderr_path() {
  return (fs::temp_directory_path() / ("spacetrace_fly_stderr_" + std::to_string(getpid())))
      .string();
}

// `environment` is prepended to the command line (e.g. "PATH=/nowhere").
CommandResult spacetrace(const std::string& arguments, const std::string& environment = "") {
  const std::string command = environment + (environment.empty() ? "" : " ") + "'" + SPACETRACE +
                              "' " + arguments + " 2>'" + stderr_path() + "'";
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

std::string last_stderr() {
  std::ifstream in(stderr_path());
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

std::string vec_text(const nlohmann::json& v) {
  char text[128];
  std::snprintf(text, sizeof text, "%.17g,%.17g,%.17g", v[0].get<double>(), v[1].get<double>(),
                v[2].get<double>());
  return text;
}

class SpacetraceFly : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("spacetrace_fly_" + std::to_string(getpid())));
    fs::create_directories(*dir_);
    // A flat box [0,4] x [0,3] x [0,2], chart = R^3: flights are straight chart lines.
    write_bases_file(grid_mesh({0, 0, 0}, {4, 3, 2}, {5, 4, 3}), (*dir_ / "box.bases").string());
  }
  static void TearDownTestSuite() {
    fs::remove(stderr_path());
    fs::remove_all(*dir_);
    delete dir_;
  }
  static std::string file(const std::string& name) { return "'" + (*dir_ / name).string() + "'"; }
  static nlohmann::json fly(const std::string& arguments) {
    const CommandResult r = spacetrace("fly " + file("box.bases") + " " + arguments + " --json");
    EXPECT_EQ(r.exit_code, 0) << last_stderr();
    return nlohmann::json::parse(r.out);
  }
  static inline fs::path* dir_ = nullptr;
};

TEST_F(SpacetraceFly, ForwardMovesTheEyeAlongLookAndPrintsTheCamera) {
  const nlohmann::json j = fly("--eye 0.5,1,0.7 --look 3,4,0 --up 0,0,1 --forward 2");
  EXPECT_EQ(j["status"], "ok");
  EXPECT_NEAR(j["distance"].get<double>(), 2, 1e-12);
  EXPECT_GE(j["tet"].get<int>(), 0);
  EXPECT_GT(j["crossings"].get<int>(), 0);
  const double expected_eye[3] = {0.5 + 2 * 0.6, 1 + 2 * 0.8, 0.7};
  const double expected_look[3] = {0.6, 0.8, 0};
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(j["eye"][c].get<double>(), expected_eye[c], 1e-12);
    EXPECT_NEAR(j["look"][c].get<double>(), expected_look[c], 1e-12);
    EXPECT_NEAR(j["up"][c].get<double>(), c == 2 ? 1 : 0, 1e-12);
  }
}

// Without --geodesics a flight in a built-in space takes smooth-quadratic, as render does: the
// same camera as asking for it, not smooth's (the flight passes beside the horizon).
TEST_F(SpacetraceFly, DefaultGeodesicsAreSmoothQuadraticOnABuiltInSpace) {
  SpaceSpec spec;
  spec.space = "blackhole";
  spec.resolution.max_edge = 1.5;
  GenerateOptions options;
  options.quiet = true;
  write_bases_file(generate_space(spec, options).mesh, (*dir_ / "hole.bases").string());
  auto camera = [&](const std::string& flags) {
    const CommandResult r = spacetrace("fly " + file("hole.bases") +
                                       " --eye 0,-7,0.5 --look 0.3,1,0 --forward 8 --json" + flags);
    EXPECT_EQ(r.exit_code, 0) << flags << ": " << last_stderr();
    return r.out;
  };
  const std::string by_default = camera("");
  EXPECT_EQ(by_default, camera(" --geodesics smooth-quadratic"));
  EXPECT_NE(by_default, camera(" --geodesics smooth"));
}

// Turns come first, then forward, strafe and vertical: a quarter yaw makes forward go right.
TEST_F(SpacetraceFly, TurnsComeFirstThenForwardStrafeVertical) {
  const nlohmann::json j =
      fly("--eye 2,1.5,1 --look 1,0,0 --up 0,0,1 --yaw 90 --forward 0.5 --strafe 0.25 "
          "--vertical -0.5");
  EXPECT_EQ(j["status"], "ok");
  EXPECT_NEAR(j["distance"].get<double>(), 1.25, 1e-12);
  // after the yaw, look = old right = (1,0,0) x (0,0,1) = (0,-1,0) and right = (-1,0,0)
  const double expected_eye[3] = {2 - 0.25, 1.5 - 0.5, 1 - 0.5};
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(j["eye"][c].get<double>(), expected_eye[c], 1e-12);
  EXPECT_NEAR(j["look"][1].get<double>(), -1, 1e-12);
}

TEST_F(SpacetraceFly, StopsAtTheBoundaryWithStatusBoundary) {
  const nlohmann::json j = fly("--eye 1,1,1 --look 1,0,0 --forward 10 --strafe 1");
  EXPECT_EQ(j["status"], "boundary");
  EXPECT_EQ(j["boundary"], "outer");
  EXPECT_NEAR(j["distance"].get<double>(), 3, 1e-12);  // the strafe never ran
  EXPECT_NEAR(j["eye"][0].get<double>(), 4, 1e-12);
  EXPECT_NEAR(j["eye"][1].get<double>(), 1, 1e-12);
}

TEST_F(SpacetraceFly, ReadableLineWithoutJson) {
  const CommandResult r = spacetrace("fly " + file("box.bases") + " --eye 1,1,1 --look 1,0,0");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("eye 1,1,1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" ok"), std::string::npos) << r.out;
  // The mesh is checked on load as for render; --no-check skips that.
  EXPECT_EQ(
      spacetrace("fly " + file("box.bases") + " --eye 1,1,1 --look 1,0,0 --no-check").exit_code, 0);
}

TEST_F(SpacetraceFly, BadInputExitsOneAndBadFlagsTwo) {
  const std::string mesh = file("box.bases");
  EXPECT_EQ(spacetrace("fly " + mesh + " --eye 9,9,9 --look 1,0,0 --forward 1").exit_code, 1);
  EXPECT_NE(last_stderr().find("--eye 9,9,9 is outside the mesh"), std::string::npos)
      << last_stderr();
  EXPECT_EQ(spacetrace("fly " + file("missing.bases") + " --eye 1,1,1 --look 1,0,0").exit_code, 1);
  for (const char* bad :
       {"--eye 1,1,1 --look 1,0,0 --up 2,0,0", "--eye 1,1,1 --look 0,0,0",
        "--eye 1,1,1 --look 1,0,0 --forward nan", "--eye 1,1,1 --look 1,0,0 --forward x",
        "--eye 1,1 --look 1,0,0", "--look 1,0,0", "--eye 1,1,1 --look 1,0,0 --geodesics curly",
        "--eye 1,1,1 --look 1,0,0 --max-steps 0", "--eye 1,1,1 --look 1,0,0 --bogus"})
    EXPECT_EQ(spacetrace("fly " + mesh + " " + bad).exit_code, 2) << bad << ": " << last_stderr();
  // Smooth geodesics need normals, which a version-1 .bases file lacks: invalid input; without
  // --geodesics it flies flat with a notice.
  const std::string old = "'" + std::string(SPACEMESH_VERSION1_BASES) + "'";
  EXPECT_EQ(
      spacetrace("fly " + old + " --eye 0.5,0.5,0.5 --look 1,0,0 --geodesics smooth").exit_code, 1);
  EXPECT_NE(last_stderr().find("needs vertex normals"), std::string::npos) << last_stderr();
  EXPECT_EQ(spacetrace("fly " + old + " --eye 0.5,0.5,0.5 --look 1,0,0 --forward 0.1").exit_code, 0)
      << last_stderr();
  EXPECT_NE(last_stderr().find("flat geodesics will be used"), std::string::npos);
}

// On a metric mesh whose metric the connection model could take (the hyperbolic ball, default
// parameters), fly without --geodesics flies flat with a notice (navigation does not fly the
// connection yet); --geodesics connection is a usage error saying so.
TEST_F(SpacetraceFly, MetricMeshFliesFlatWithANotice) {
  SpaceSpec spec;
  spec.space = "hyperbolic";
  spec.parameters["rho"] = 1.5;
  spec.resolution.max_edge = 1;
  GenerateOptions options;
  options.quiet = true;
  write_bases_file(generate_space(spec, options).mesh, (*dir_ / "hyp.bases").string());
  const std::string fly = "fly " + file("hyp.bases") + " --eye 0.1,0,0 --look 0,1,0 --forward 0.2";
  EXPECT_EQ(spacetrace(fly).exit_code, 0) << last_stderr();
  EXPECT_NE(last_stderr().find("does not walk the camera's navigation yet: flat geodesics"),
            std::string::npos)
      << last_stderr();
  EXPECT_EQ(spacetrace(fly + " --geodesics connection").exit_code, 2) << last_stderr();
  EXPECT_NE(last_stderr().find("navigation does not fly the connection model"), std::string::npos)
      << last_stderr();
}

// Frame k of an animation is `render` of the camera `fly --forward k*V/N` prints; a rerun
// resumes (writes nothing new), another flight into the same directory is refused.
TEST_F(SpacetraceFly, AnimateRendersTheFlownCamerasAndResumes) {
  const std::string mesh = file("box.bases");
  const fs::path out = *dir_ / "frames";
  auto flight_at = [](const std::string& speed) {
    return "--eye 0.5,1.2,0.9 --look 1,0.2,0.1 --up 0,0,1 --speed " + speed +
           " --duration 1 --fps 3 --size 24x16 --fov 80 --shade position --device cpu";
  };
  const std::string flight = flight_at("1.5");
  ASSERT_EQ(spacetrace("animate " + mesh + " " + flight + " -o '" + out.string() + "'").exit_code,
            0)
      << last_stderr();
  for (int k = 0; k < 3; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.png", k);
    ASSERT_TRUE(fs::exists(out / name)) << name;
    const nlohmann::json cam = fly("--eye 0.5,1.2,0.9 --look 1,0.2,0.1 --up 0,0,1 --forward " +
                                   std::to_string(k * 1.5 / 3));
    const fs::path single = *dir_ / ("single_" + std::to_string(k) + ".png");
    ASSERT_EQ(spacetrace("render " + mesh + " --eye " + vec_text(cam["eye"]) + " --look " +
                         vec_text(cam["look"]) + " --up " + vec_text(cam["up"]) +
                         " --size 24x16 --fov 80 --shade position --device cpu -o '" +
                         single.string() + "'")
                  .exit_code,
              0)
        << last_stderr();
    EXPECT_EQ(read_bytes(out / name), read_bytes(single)) << "frame " << k;
  }
  EXPECT_FALSE(fs::exists(out / "frame_0003.png"));
  // A rerun after losing the last frame writes only that one.
  fs::remove(out / "frame_0002.png");
  ASSERT_EQ(spacetrace("animate " + mesh + " " + flight + " -o '" + out.string() + "'").exit_code,
            0);
  EXPECT_NE(last_stderr().find("wrote 1 frames"), std::string::npos) << last_stderr();
  EXPECT_NE(last_stderr().find("2 were already there"), std::string::npos) << last_stderr();
  EXPECT_TRUE(fs::exists(out / "frame_0002.png"));
  // Another flight into the same directory would mix frames: refused.
  EXPECT_EQ(
      spacetrace("animate " + mesh + " " + flight_at("2") + " -o '" + out.string() + "'").exit_code,
      1);
  EXPECT_NE(last_stderr().find("another flight"), std::string::npos) << last_stderr();
  // Usage errors: no frames, bad fps.
  EXPECT_EQ(spacetrace("animate " + mesh + " --eye 1,1,1 --look 1,0,0 --fps 0 -o '" +
                       (*dir_ / "none").string() + "'")
                .exit_code,
            2);
  EXPECT_FALSE(fs::exists(*dir_ / "none"));
}

// Writes `text` to a file in the test directory and returns its quoted path.
std::string write_text(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return "'" + (dir / name).string() + "'";
}

std::string frame_file(int k) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%04d.png", k);
  return name;
}

// A [flight] in a path file is the command line's straight flight, frame for frame.
// animate --scene: the scene's objects are in the frames. Frame 0 is the picture render --scene
// makes from the same camera, and it differs from the frame without the scene.
TEST_F(SpacetraceFly, AnimateWithASceneDrawsItsObjects) {
  std::ofstream(*dir_ / "ball.toml") << "[[objects]]\nname = \"ball\"\nshape = \"sphere\"\n"
                                        "center = [2.5, 1.4, 1.0]\nradius = 0.4\n"
                                        "color = [1.0, 0.0, 0.0]\n";
  const std::string mesh = file("box.bases");
  const std::string camera = " --eye 0.5,1.2,0.9 --look 1,0.2,0.1 --up 0,0,1 --fov 80";
  const std::string flight =
      camera + " --speed 1 --duration 1 --fps 1 --size 24x16 --shade position --device cpu";
  const fs::path with = *dir_ / "with_scene", without = *dir_ / "without_scene";
  ASSERT_EQ(spacetrace("animate " + mesh + flight + " --scene " + file("ball.toml") + " -o '" +
                       with.string() + "'")
                .exit_code,
            0)
      << last_stderr();
  ASSERT_EQ(spacetrace("animate " + mesh + flight + " -o '" + without.string() + "'").exit_code, 0)
      << last_stderr();
  // The flight's frame 0 camera, as fly gives it (the frame's look and up are orthonormalized).
  const nlohmann::json cam = fly("--eye 0.5,1.2,0.9 --look 1,0.2,0.1 --up 0,0,1 --forward 0");
  const fs::path single = *dir_ / "scene_single.png";
  ASSERT_EQ(spacetrace("render " + mesh + " --eye " + vec_text(cam["eye"]) + " --look " +
                       vec_text(cam["look"]) + " --up " + vec_text(cam["up"]) +
                       " --fov 80 --scene " + file("ball.toml") +
                       " --size 24x16 --shade position --device cpu -o '" + single.string() + "'")
                .exit_code,
            0)
      << last_stderr();
  EXPECT_EQ(read_bytes(with / "frame_0000.png"), read_bytes(single));
  EXPECT_NE(read_bytes(with / "frame_0000.png"), read_bytes(without / "frame_0000.png"));
  // The scene is part of what the frames depend on: resuming without it is refused.
  EXPECT_EQ(spacetrace("animate " + mesh + flight + " -o '" + with.string() + "'").exit_code, 1);
}

TEST_F(SpacetraceFly, AnimatePathFlightIsTheCommandLineFlight) {
  const std::string mesh = file("box.bases");
  const std::string common = " --fps 3 --size 24x16 --shade position --device cpu";
  const fs::path cli = *dir_ / "cli_frames", from_file = *dir_ / "path_frames";
  ASSERT_EQ(spacetrace("animate " + mesh +
                       " --eye 0.5,1.2,0.9 --look 1,0.2,0.1 --up 0,0,1 --speed 1.5 --duration 1"
                       " --fov 80" +
                       common + " -o '" + cli.string() + "'")
                .exit_code,
            0)
      << last_stderr();
  const std::string path = write_text(*dir_, "flight.toml",
                                      "[flight]\neye = [0.5, 1.2, 0.9]\nlook = [1, 0.2, 0.1]\n"
                                      "up = [0, 0, 1]\nspeed = 1.5\nduration = 1\nfov = 80\n");
  ASSERT_EQ(spacetrace("animate " + mesh + " --path " + path + common + " -o '" +
                       from_file.string() + "'")
                .exit_code,
            0)
      << last_stderr();
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(read_bytes(cli / frame_file(k)), read_bytes(from_file / frame_file(k))) << k;
  EXPECT_FALSE(fs::exists(from_file / frame_file(3)));
  // --path and --eye together, or --fov beside a path: usage errors.
  EXPECT_EQ(spacetrace("animate " + mesh + " --path " + path + " --eye 1,1,1 -o '" +
                       (*dir_ / "none").string() + "'")
                .exit_code,
            2);
  EXPECT_EQ(spacetrace("animate " + mesh + " --path " + path + " --fov 50 -o '" +
                       (*dir_ / "none").string() + "'")
                .exit_code,
            2);
  EXPECT_NE(last_stderr().find("--fov"), std::string::npos) << last_stderr();
  EXPECT_FALSE(fs::exists(*dir_ / "none"));
}

// Keyframed paths show each keyframe's camera at its time, first and last included.
TEST_F(SpacetraceFly, AnimateKeyframesRenderEachKeyframeCameraAtItsTime) {
  const std::string mesh = file("box.bases");
  const std::string path = write_text(*dir_, "keys.toml",
                                      "[[keyframe]]\ntime = 0\neye = [0.5, 1.2, 0.9]\n"
                                      "look = [1, 0.2, 0.1]\nfov = 70\n\n"
                                      "[[keyframe]]\ntime = 1\neye = [2.5, 1.5, 1.1]\n"
                                      "look = [1, -0.3, 0]\nup = [0, 0.1, 1]\nfov = 90\n");
  const fs::path out = *dir_ / "key_frames";
  const std::string common = " --size 24x16 --shade position --device cpu";
  ASSERT_EQ(spacetrace("animate " + mesh + " --path " + path + " --fps 2" + common + " -o '" +
                       out.string() + "'")
                .exit_code,
            0)
      << last_stderr();
  EXPECT_TRUE(fs::exists(out / frame_file(1)));  // t = 0.5
  EXPECT_FALSE(fs::exists(out / frame_file(3)));
  const std::pair<int, std::string> cameras[] = {
      {0, "--eye 0.5,1.2,0.9 --look 1,0.2,0.1 --up 0,0,1 --fov 70"},
      {2, "--eye 2.5,1.5,1.1 --look 1,-0.3,0 --up 0,0.1,1 --fov 90"}};
  for (const auto& [k, camera] : cameras) {
    const fs::path single = *dir_ / ("key_single_" + std::to_string(k) + ".png");
    ASSERT_EQ(spacetrace("render " + mesh + " " + camera + common + " -o '" + single.string() + "'")
                  .exit_code,
              0)
        << last_stderr();
    EXPECT_EQ(read_bytes(out / frame_file(k)), read_bytes(single)) << "frame " << k;
  }
  // A path file with an error names its line and key; nothing is written.
  const std::string bad = write_text(*dir_, "bad.toml",
                                     "[[keyframe]]\ntime = 0\neye = [0.5, 1.2, 0.9]\n"
                                     "look = [1, 0.2, 0.1]\n\n[[keyframe]]\ntime = 1\n"
                                     "eye = [2.5, 1.5]\nlook = [1, 0, 0]\n");
  EXPECT_EQ(
      spacetrace("animate " + mesh + " --path " + bad + " -o '" + (*dir_ / "none").string() + "'")
          .exit_code,
      1);
  EXPECT_NE(last_stderr().find("bad.toml:8: key 'keyframe[2].eye'"), std::string::npos)
      << last_stderr();
  EXPECT_FALSE(fs::exists(*dir_ / "none"));
}

// A turning flight turns and moves one frame's worth at a time: frame 1 is `fly --yaw r/N
// --forward V/N` from the start.
TEST_F(SpacetraceFly, AnimateTurningFlightStepsOneFrameAtATime) {
  const std::string mesh = file("box.bases");
  const std::string path = write_text(*dir_, "turning.toml",
                                      "[flight]\neye = [0.5, 1.2, 0.9]\nlook = [1, 0.2, 0.1]\n"
                                      "speed = 1\nduration = 1\nfov = 80\nyaw_rate = 40\n");
  const fs::path out = *dir_ / "turn_frames";
  const std::string common = " --size 24x16 --shade position --device cpu";
  ASSERT_EQ(spacetrace("animate " + mesh + " --path " + path + " --fps 4" + common + " -o '" +
                       out.string() + "'")
                .exit_code,
            0)
      << last_stderr();
  const nlohmann::json cam =
      fly("--eye 0.5,1.2,0.9 --look 1,0.2,0.1 --up 0,0,1 --yaw 10 --forward 0.25");
  const fs::path single = *dir_ / "turn_single.png";
  ASSERT_EQ(spacetrace("render " + mesh + " --eye " + vec_text(cam["eye"]) + " --look " +
                       vec_text(cam["look"]) + " --up " + vec_text(cam["up"]) + " --fov 80" +
                       common + " -o '" + single.string() + "'")
                .exit_code,
            0)
      << last_stderr();
  EXPECT_EQ(read_bytes(out / frame_file(1)), read_bytes(single));
  EXPECT_NE(read_bytes(out / frame_file(1)), read_bytes(out / frame_file(2)));
}

// --video needs ffmpeg: without it on PATH the command says so before rendering anything; with
// it, the .mp4 holds every frame.
TEST_F(SpacetraceFly, AnimateVideoNeedsFfmpegAndHoldsEveryFrame) {
  const std::string mesh = file("box.bases");
  const std::string flight =
      " --eye 0.5,1.2,0.9 --look 1,0.2,0.1 --speed 1 --duration 1 --fps 5 --size 24x16"
      " --device cpu";
  const fs::path none = *dir_ / "no_ffmpeg";
  EXPECT_EQ(spacetrace("animate " + mesh + flight + " -o '" + none.string() + "' --video '" +
                           (*dir_ / "none.mp4").string() + "'",
                       "PATH=/nonexistent")
                .exit_code,
            1);
  EXPECT_NE(last_stderr().find("ffmpeg is not on PATH"), std::string::npos) << last_stderr();
  EXPECT_FALSE(fs::exists(none));
  if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "ffmpeg is not installed (scripts/install_deps.sh installs it)";
  const fs::path video = *dir_ / "flight.mp4";
  ASSERT_EQ(spacetrace("animate " + mesh + flight + " -o '" + (*dir_ / "video_frames").string() +
                       "' --video '" + video.string() + "'")
                .exit_code,
            0)
      << last_stderr();
  ASSERT_TRUE(fs::exists(video));
  EXPECT_FALSE(fs::exists(video.string() + ".partial"));
  if (std::system("command -v ffprobe >/dev/null 2>&1") != 0) return;
  const std::string probe =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames -of csv=p=0 '" +
      video.string() + "'";
  FILE* pipe = popen(probe.c_str(), "r");
  ASSERT_TRUE(pipe);
  char text[64] = {};
  const size_t n = fread(text, 1, sizeof text - 1, pipe);
  pclose(pipe);
  EXPECT_EQ(std::atoi(std::string(text, n).c_str()), 5) << text;
}

// The cameras and supersampling of render apply to every frame: frame 0 of a fisheye flight at 4
// samples a pixel is render's picture of the start camera; the manifest records them, so that a
// rerun with another camera is refused rather than resumed.
TEST_F(SpacetraceFly, AnimateFramesUseTheCameraAndSamplesOfRender) {
  const std::string mesh = file("box.bases");
  const fs::path out = *dir_ / "fisheye_frames";
  const std::string view =
      "--eye 0.5,1.2,0.9 --look 1,0.2,0.1 --up 0,0,1 --size 24x16 --device cpu";
  const std::string flight =
      view + " --speed 1 --duration 1 --fps 2 --camera fisheye --fov 250 --samples 4";
  ASSERT_EQ(spacetrace("animate " + mesh + " " + flight + " -o '" + out.string() + "'").exit_code,
            0)
      << last_stderr();
  const fs::path single = *dir_ / "fisheye_single.png";
  ASSERT_EQ(spacetrace("render " + mesh + " " + view +
                       " --camera fisheye --fov 250 --samples 4 -o '" + single.string() + "'")
                .exit_code,
            0)
      << last_stderr();
  EXPECT_EQ(read_bytes(out / "frame_0000.png"), read_bytes(single));
  const fs::path pinhole = *dir_ / "pinhole_single.png";
  ASSERT_EQ(spacetrace("render " + mesh + " " + view + " --fov 80 -o '" + pinhole.string() + "'")
                .exit_code,
            0);
  EXPECT_NE(read_bytes(single), read_bytes(pinhole));
  std::ifstream manifest(out / "flight.json");
  const nlohmann::json j = nlohmann::json::parse(manifest);
  EXPECT_EQ(j["camera"], "fisheye");
  EXPECT_EQ(j["samples"], 4);
  const std::string panorama = view + " --speed 1 --duration 1 --fps 2 --camera panorama";
  EXPECT_EQ(spacetrace("animate " + mesh + " " + panorama + " -o '" + out.string() + "'").exit_code,
            1);
  EXPECT_NE(last_stderr().find("another flight"), std::string::npos) << last_stderr();
}

// animate --max-length ends every ray of every frame at that length, as render's does: frame 0
// is render's picture with the same bound, which differs from the unbounded one (no ray of this
// view meets a wall within 1.3, so the bounded frame is the length colour throughout); the
// manifest keeps the bound, and a bad one is a usage error.
TEST_F(SpacetraceFly, AnimateMaxLengthIsRendersMaxLength) {
  const std::string mesh = file("box.bases");
  const fs::path out = *dir_ / "length_frames";
  const std::string view =
      "--eye 0.5,1.2,0.9 --look 1,0.2,0.1 --up 0,0,1 --size 24x16 --fov 80 --shade position "
      "--device cpu";
  const std::string flight = view + " --speed 1 --duration 1 --fps 2";
  ASSERT_EQ(
      spacetrace("animate " + mesh + " " + flight + " --max-length 1.3 -o '" + out.string() + "'")
          .exit_code,
      0)
      << last_stderr();
  const fs::path bounded = *dir_ / "length_single.png", unbounded = *dir_ / "free_single.png";
  ASSERT_EQ(
      spacetrace("render " + mesh + " " + view + " --max-length 1.3 -o '" + bounded.string() + "'")
          .exit_code,
      0)
      << last_stderr();
  ASSERT_EQ(
      spacetrace("render " + mesh + " " + view + " -o '" + unbounded.string() + "'").exit_code, 0)
      << last_stderr();
  EXPECT_EQ(read_bytes(out / "frame_0000.png"), read_bytes(bounded));
  EXPECT_NE(read_bytes(bounded), read_bytes(unbounded));
  std::ifstream manifest(out / "flight.json");
  EXPECT_EQ(nlohmann::json::parse(manifest)["max_length"], 1.3);
  EXPECT_EQ(spacetrace("animate " + mesh + " " + flight + " --max-length -1 -o '" +
                       (*dir_ / "never_length").string() + "'")
                .exit_code,
            2);
  EXPECT_NE(last_stderr().find("--max-length must be a finite length >= 0"), std::string::npos)
      << last_stderr();
  EXPECT_FALSE(fs::exists(*dir_ / "never_length"));
}

}  // namespace
}  // namespace spacemesh::test
