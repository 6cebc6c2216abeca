// The spacetrace executable end to end: JSON output parsed, files written, exit codes (usage 2,
// invalid input 1). SPACETRACE is the path of the built binary.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "spacemesh/io/bases_file.h"
#include "spacemesh/io/image_io.h"
#include "spacemesh/io/vtu_io.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/reference/radial_geodesic.h"
#include "spacemesh/tracer/walker.h"

namespace spacemesh::test {
namespace {

namespace fs = std::filesystem;

struct CommandResult {
  int exit_code;
  std::string out;
};

// Where spacetrace's stderr goes: one file per test process, since ctest -j runs several of
// these tests at once and a shared file let one test read another's stderr.
std::string stderr_path() {
  return (fs::temp_directory_path() / ("spacetrace_cli_stderr_" + std::to_string(getpid())))
      .string();
}

// Runs spacetrace with `arguments` (already shell-quoted), capturing stdout; stderr goes to a
// file so that it can be shown on failure.
CommandResult spacetrace(const std::string& arguments) {
  const std::string command =
      std::string("'") + SPACETRACE + "' " + arguments + " 2>'" + stderr_path() + "'";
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

class SpacetraceCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("spacetrace_cli_" + std::to_string(getpid())));
    fs::create_directories(*dir_);
    SpaceSpec spec;
    spec.space = "flat";
    spec.resolution.max_volume = 0.01;
    GenerateOptions options;
    options.quiet = true;
    const SpaceMesh mesh = generate_space(spec, options).mesh;
    write_vtu(mesh, (*dir_ / "box.vtu").string());
    write_bases_file(mesh, (*dir_ / "box.bases").string());
  }
  static void TearDownTestSuite() {
    fs::remove(stderr_path());
    fs::remove_all(*dir_);
    delete dir_;
  }
  static std::string file(const std::string& name) { return "'" + (*dir_ / name).string() + "'"; }
  static inline fs::path* dir_ = nullptr;
};

std::string last_stderr() {
  std::ifstream in(stderr_path());
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A mesh without vertex normals (a version-1 .bases file) still traces, with a one-line notice
// that flat geodesics will be used; a version-2 file that carries them gets no notice.
TEST_F(SpacetraceCli, MeshWithoutNormalsTracesWithANoticeOfFlatGeodesics) {
  const std::string notice = "carries no vertex normals";
  ASSERT_EQ(spacetrace("ray '" + std::string(SPACEMESH_VERSION1_BASES) +
                       "' --from 0.5,0.5,0.5 --dir 1,0,0 --json")
                .exit_code,
            0);
  const std::string err = last_stderr();
  EXPECT_NE(err.find(notice), std::string::npos) << err;
  EXPECT_NE(err.find("flat geodesics will be used"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;

  SpaceSpec spec;
  spec.space = "flat";
  spec.resolution.max_volume = 0.05;
  GenerateOptions options;
  options.quiet = true;
  SpaceMesh mesh = generate_space(spec, options).mesh;
  mesh.vertex_normals.assign(mesh.chart.size(), Vec4{0, 0, 0, 1});
  mesh.vertex_jacobians.assign(mesh.chart.size(),
                               {Vec4{1, 0, 0, 0}, Vec4{0, 1, 0, 0}, Vec4{0, 0, 1, 0}});
  write_bases_file(mesh, (*dir_ / "smooth.bases").string());
  ASSERT_EQ(spacetrace("ray " + file("smooth.bases") + " --from 0.5,0.5,0.5 --dir 1,0,0 --json")
                .exit_code,
            0);
  EXPECT_EQ(last_stderr().find(notice), std::string::npos) << last_stderr();
}

// Without --geodesics a ray takes smooth-quadratic where the mesh is a built-in space (no
// notice; the same answer as asking for it, not smooth's), and smooth on a mesh whose space is
// not known (one notice line saying why; smooth's answer). Asking for smooth-quadratic there is
// invalid input naming the file.
TEST_F(SpacetraceCli, DefaultGeodesicsAreSmoothQuadraticOnABuiltInSpaceElseSmoothWithANotice) {
  SpaceSpec spec;
  spec.space = "blackhole";
  spec.resolution.max_edge = 1.5;
  GenerateOptions options;
  options.quiet = true;
  SpaceMesh mesh = generate_space(spec, options).mesh;
  write_bases_file(mesh, (*dir_ / "hole.bases").string());
  mesh.metadata.space.clear();  // the same mesh, its space unknown (as an imported one's)
  write_bases_file(mesh, (*dir_ / "unnamed.bases").string());
  const std::string ray = " --from 0,-7,0.5 --dir 0.3,1,0 --json";
  auto answer = [&](const std::string& mesh_file, const std::string& flags) {
    const CommandResult run = spacetrace("ray " + file(mesh_file) + ray + flags);
    EXPECT_EQ(run.exit_code, 0) << flags << ": " << last_stderr();
    return run.out;
  };
  const std::string by_default = answer("hole.bases", "");
  EXPECT_EQ(last_stderr().find("geodesics"), std::string::npos) << last_stderr();
  EXPECT_EQ(by_default, answer("hole.bases", " --geodesics smooth-quadratic"));
  const std::string smooth = answer("hole.bases", " --geodesics smooth");
  EXPECT_NE(by_default, smooth);

  EXPECT_EQ(answer("unnamed.bases", ""), smooth);
  const std::string err = last_stderr();
  EXPECT_NE(err.find("smooth-quadratic needs the space's exact definition"), std::string::npos)
      << err;
  EXPECT_NE(err.find("smooth geodesics (linear normals) will be used"), std::string::npos) << err;
  // One notice (a slow load under load adds progress lines, which name no model).
  size_t notices = 0;
  for (size_t at = err.find("will be used"); at != std::string::npos;
       at = err.find("will be used", at + 1))
    ++notices;
  EXPECT_EQ(notices, 1u) << err;
  EXPECT_EQ(
      spacetrace("ray " + file("unnamed.bases") + ray + " --geodesics smooth-quadratic").exit_code,
      1);
  EXPECT_NE(last_stderr().find("unnamed.bases: --geodesics: smooth-quadratic needs"),
            std::string::npos)
      << last_stderr();
}

TEST_F(SpacetraceCli, RayJsonReportsTheStraightLineAnswer) {
  for (const char* mesh : {"box.bases", "box.vtu"}) {
    const CommandResult run =
        spacetrace("ray " + file(mesh) + " --from 0.1,0.2,0.3 --dir 1,0.5,0.25 --json");
    ASSERT_EQ(run.exit_code, 0) << run.out;
    const auto j = nlohmann::json::parse(run.out);
    EXPECT_EQ(j["status"], "boundary");
    EXPECT_EQ(j["hit"]["boundary"], "outer");
    // x reaches 1 after t = 0.9: (1, 0.65, 0.525), length 0.9 * |(1, 0.5, 0.25)|.
    EXPECT_NEAR(j["hit"]["chart"][0].get<double>(), 1.0, 1e-9);
    EXPECT_NEAR(j["hit"]["chart"][1].get<double>(), 0.65, 1e-9);
    EXPECT_NEAR(j["hit"]["chart"][2].get<double>(), 0.525, 1e-9);
    EXPECT_NEAR(j["hit"]["embedding"][3].get<double>(), 0.0, 1e-12);
    EXPECT_NEAR(j["length"].get<double>(), 0.9 * std::sqrt(1 + 0.25 + 0.0625), 1e-9);
    EXPECT_GT(j["crossings"].get<int>(), 0);
    EXPECT_GE(j["hit"]["tet"].get<int>(), 0);
    // Flat space: the exit direction is the launch direction, unit in the chart and in R^4
    // (the flat generator embeds the chart as w = 0).
    const double launch = std::sqrt(1 + 0.25 + 0.0625);
    const double expected[3] = {1 / launch, 0.5 / launch, 0.25 / launch};
    ASSERT_TRUE(j["direction"].is_object()) << run.out;
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(j["direction"]["chart"][c].get<double>(), expected[c], 1e-12);
      EXPECT_NEAR(j["direction"]["embedding"][c].get<double>(), expected[c], 1e-12);
    }
    EXPECT_NEAR(j["direction"]["embedding"][3].get<double>(), 0.0, 1e-12);
  }
}

TEST_F(SpacetraceCli, RaysFileGivesOneJsonObjectPerLine) {
  {
    std::ofstream rays((*dir_ / "rays.txt").string());
    rays << "0 0 0 1 0 0\n0 0 0 0 -1 0\n5 5 5 1 0 0\n0 0 0 0 0 0\n";
  }
  const CommandResult run =
      spacetrace("ray " + file("box.bases") + " --rays " + file("rays.txt") + " --json");
  ASSERT_EQ(run.exit_code, 0);
  std::istringstream lines(run.out);
  std::vector<nlohmann::json> objects;
  for (std::string line; std::getline(lines, line);) objects.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(objects.size(), 4u);
  EXPECT_NEAR(objects[0]["hit"]["chart"][0].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(objects[1]["hit"]["chart"][1].get<double>(), -1.0, 1e-9);
  EXPECT_EQ(objects[2]["status"], "outside");
  EXPECT_TRUE(objects[2]["hit"].is_null());
  EXPECT_TRUE(objects[2]["direction"].is_null());
  EXPECT_EQ(objects[3]["status"], "degenerate");
  EXPECT_TRUE(objects[3]["direction"].is_null());
  EXPECT_NEAR(objects[1]["direction"]["chart"][1].get<double>(), -1.0, 1e-12);
}

// Without --json, --rays gives one plain line per ray, in order, with the same statuses.
TEST_F(SpacetraceCli, RaysFileGivesOnePlainLinePerRayWithoutJson) {
  {
    std::ofstream rays((*dir_ / "plain_rays.txt").string());
    rays << "0 0 0 1 0 0\n5 5 5 1 0 0\n0 0 0 0 0 0\n";
  }
  const CommandResult run =
      spacetrace("ray " + file("box.bases") + " --rays " + file("plain_rays.txt"));
  ASSERT_EQ(run.exit_code, 0) << last_stderr();
  std::istringstream lines(run.out);
  std::vector<std::string> text;
  for (std::string line; std::getline(lines, line);) text.push_back(line);
  ASSERT_EQ(text.size(), 3u) << run.out;
  EXPECT_EQ(text[0].rfind("boundary \"outer\" at chart (1, ", 0), 0u) << text[0];
  EXPECT_EQ(text[1], "outside: the start point is outside the mesh");
  EXPECT_EQ(text[2], "degenerate: the direction is the zero vector");
}

// One ray from a point outside the mesh is invalid input (exit 1), as for path and render, and
// prints no answer; in a --rays batch it is that line's answer.
TEST_F(SpacetraceCli, OneRayFromOutsideTheMeshExitsOne) {
  for (const char* json : {"", " --json"}) {
    const CommandResult run =
        spacetrace("ray " + file("box.bases") + " --from 5,5,5 --dir 1,0,0" + json);
    EXPECT_EQ(run.exit_code, 1) << run.out;
    EXPECT_EQ(run.out, "");
    EXPECT_NE(last_stderr().find("--from 5,5,5 is outside the mesh"), std::string::npos)
        << last_stderr();
  }
  EXPECT_EQ(
      spacetrace("path " + file("box.bases") + " --from 5,5,5 --dir 1,0,0 -o " + file("o.vtp"))
          .exit_code,
      1);
}

// -o names the picture's format: .jpg writes a JPEG (it used to write PNG bytes under any name),
// and a name of no known format is refused before the frame is traced.
TEST_F(SpacetraceCli, RenderWritesTheFormatTheOutputNameSays) {
  const std::string render =
      "render " + file("box.bases") + " --eye 0,0,0 --look 1,0,0 --size 16x12 --device cpu -o ";
  ASSERT_EQ(spacetrace(render + file("view.jpg")).exit_code, 0) << last_stderr();
  std::ifstream jpeg((*dir_ / "view.jpg").string(), std::ios::binary);
  char magic[3] = {};
  jpeg.read(magic, 3);
  EXPECT_EQ(std::string(magic, 3), "\xff\xd8\xff");
  EXPECT_EQ(read_image((*dir_ / "view.jpg").string()).width, 16);
  EXPECT_EQ(spacetrace(render + file("view.tiff")).exit_code, 2);
  EXPECT_NE(last_stderr().find("images are written as .png, .jpg or .jpeg"), std::string::npos)
      << last_stderr();
  EXPECT_EQ(last_stderr().find("rendering"), std::string::npos) << last_stderr();
  EXPECT_FALSE(fs::exists(*dir_ / "view.tiff"));
}

// The help says what a newcomer needs: the version, which options a ray needs, the defaults,
// and no CLI11 internals ("--no-opencl{false}").
TEST_F(SpacetraceCli, HelpShowsVersionRequiredOptionsAndDefaults) {
  const CommandResult version = spacetrace("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out, std::string("spacetrace ") + SPACEMESH_TEST_PROJECT_VERSION + "\n");
  const CommandResult ray = spacetrace("ray --help");
  EXPECT_NE(ray.out.find("REQUIRED (unless --rays): start"), std::string::npos) << ray.out;
  EXPECT_NE(ray.out.find("--device TEXT=cpu"), std::string::npos) << ray.out;
  EXPECT_EQ(ray.out.find("needs --json"), std::string::npos) << ray.out;
  EXPECT_NE(spacetrace("render --help").out.find("--device TEXT=auto"), std::string::npos);
  for (const char* command : {"bench --help", "bench fidelity --help"}) {
    const CommandResult help = spacetrace(command);
    EXPECT_NE(help.out.find("--no-opencl"), std::string::npos) << help.out;
    EXPECT_EQ(help.out.find("{false}"), std::string::npos) << help.out;
  }
}

// An edge-length mesh of the hyperbolic ball (default parameters): with no --geodesics the
// connection model walks it, with no notice; a scene with objects, which the connection does not
// walk yet, falls back to flat geodesics with a notice naming the objects (ray and render), while
// asking for --geodesics connection there is an error.
TEST_F(SpacetraceCli, MetricMeshDefaultsToTheConnectionAndFallsBackForObjects) {
  SpaceSpec spec;
  spec.space = "hyperbolic";
  spec.parameters["rho"] = 1.5;
  spec.resolution.max_edge = 1;
  GenerateOptions options;
  options.quiet = true;
  write_vtu(generate_space(spec, options).mesh, (*dir_ / "hyp.vtu").string());
  {
    std::ofstream scene(*dir_ / "ball.toml");
    scene << "[[objects]]\nname = \"ball\"\nshape = \"sphere\"\ncenter = [0.1, 0.3, 0.0]\n"
             "radius = 0.05\ncolor = [1.0, 0.0, 0.0]\n";
  }
  const std::string ray = "ray " + file("hyp.vtu") + " --from 0.1,0,0 --dir 0,1,0 --json";
  const CommandResult plain = spacetrace(ray);
  ASSERT_EQ(plain.exit_code, 0) << last_stderr();
  EXPECT_EQ(last_stderr().find("will be used"), std::string::npos) << last_stderr();
  const CommandResult connection = spacetrace(ray + " --geodesics connection");
  ASSERT_EQ(connection.exit_code, 0) << last_stderr();
  EXPECT_EQ(plain.out, connection.out);  // the same walk: the default is the connection
  const CommandResult flat = spacetrace(ray + " --geodesics flat");
  ASSERT_EQ(flat.exit_code, 0) << last_stderr();
  EXPECT_NE(plain.out, flat.out);

  const std::string notice =
      "the connection model (the default on this metric mesh) does not walk a scene with objects "
      "yet: flat geodesics";
  const std::string scene = " --scene " + file("ball.toml");
  const CommandResult with_objects = spacetrace(ray + scene);
  ASSERT_EQ(with_objects.exit_code, 0) << last_stderr();
  EXPECT_NE(last_stderr().find(notice), std::string::npos) << last_stderr();
  const CommandResult flat_objects = spacetrace(ray + scene + " --geodesics flat");
  ASSERT_EQ(flat_objects.exit_code, 0) << last_stderr();
  EXPECT_EQ(with_objects.out, flat_objects.out);
  EXPECT_EQ(last_stderr().find("will be used"), std::string::npos) << last_stderr();

  const std::string render = "render " + file("hyp.vtu") +
                             " --eye 0.1,0,0 --look 0,1,0 --size 32x24 --device cpu -o " +
                             file("hyp.png") + scene;
  ASSERT_EQ(spacetrace(render).exit_code, 0) << last_stderr();
  EXPECT_NE(last_stderr().find(notice), std::string::npos) << last_stderr();
  EXPECT_NE(spacetrace(render + " --geodesics connection").exit_code, 0);
  EXPECT_NE(last_stderr().find("connection does not walk scenes with objects"), std::string::npos)
      << last_stderr();
}

// A --quick study is a smoke run: it leaves docs/fidelity.md alone unless --markdown names a file
// (it once replaced the committed closed-form table with its two-row quick one).
TEST_F(SpacetraceCli, QuickStudiesRewriteNoDocsUnlessAsked) {
  const fs::path docs = *dir_ / "docs";
  fs::create_directories(docs);
  const std::string page =
      "# Fidelity\n<!-- closed-forms:begin -->\nthe committed table\n<!-- closed-forms:end -->\n";
  { std::ofstream(docs / "fidelity.md") << page; }
  auto read_page = [&] {
    std::ifstream in(docs / "fidelity.md");
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string in_dir = "cd '" + dir_->string() + "' && '" + SPACETRACE + "' ";
  auto run_in_dir = [&](const std::string& arguments) {
    return std::system((in_dir + arguments + " >/dev/null 2>'" + stderr_path() + "'").c_str());
  };
  ASSERT_EQ(run_in_dir("bench closed-forms --quick"), 0) << last_stderr();
  EXPECT_EQ(read_page(), page);
  ASSERT_EQ(run_in_dir("bench closed-forms --quick --markdown docs/fidelity.md"), 0)
      << last_stderr();
  EXPECT_NE(read_page().find("| torus3 |"), std::string::npos) << read_page();
}

// Device and precision errors from the library name parameters; the CLI shows its flags.
TEST_F(SpacetraceCli, DeviceErrorsNameTheFlags) {
  const std::string ray = "ray " + file("box.bases") + " --from 0,0,0 --dir 1,0,0";
  EXPECT_EQ(spacetrace(ray + " --device gpu").exit_code, 2);
  EXPECT_NE(last_stderr().find("--device must be auto, cpu, opencl or opencl:P:D, not 'gpu'"),
            std::string::npos)
      << last_stderr();
  EXPECT_EQ(spacetrace(ray + " --precision half").exit_code, 2);
  EXPECT_NE(last_stderr().find("--precision must be float or double, not 'half'"),
            std::string::npos)
      << last_stderr();
  if (!SPACEMESH_TEST_OPENCL_BUILT) {
    EXPECT_EQ(spacetrace(ray + " --device opencl").exit_code, 1);
    EXPECT_NE(last_stderr().find("opencl: not built"), std::string::npos) << last_stderr();
  }
}

// --layout compact (one record per tet, on the CPU walker or OpenCL) answers as the bases layout
// does, and the flags it cannot go with are refused by name before any work.
TEST_F(SpacetraceCli, LayoutCompactGivesTheSameRayAndRefusesSmoothGeodesics) {
  const std::string ray =
      "ray " + file("box.bases") + " --from 0.1,0.2,0.3 --dir 1,0.5,0.25 --json";
  const CommandResult bases = spacetrace(ray + " --layout bases");
  const CommandResult compact = spacetrace(ray + " --layout compact");
  ASSERT_EQ(bases.exit_code, 0) << last_stderr();
  ASSERT_EQ(compact.exit_code, 0) << last_stderr();
  const auto a = nlohmann::json::parse(bases.out);
  const auto b = nlohmann::json::parse(compact.out);
  EXPECT_EQ(b["status"], "boundary");
  EXPECT_EQ(a["crossings"], b["crossings"]);
  EXPECT_EQ(a["hit"]["tet"], b["hit"]["tet"]);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(a["hit"]["chart"][c].get<double>(), b["hit"]["chart"][c].get<double>(), 1e-12);
  EXPECT_NEAR(a["length"].get<double>(), b["length"].get<double>(), 1e-12);
  EXPECT_EQ(spacetrace(ray + " --layout compact --geodesics smooth").exit_code, 2);
  EXPECT_NE(
      last_stderr().find("--layout compact walks flat geodesics only, not --geodesics smooth"),
      std::string::npos)
      << last_stderr();
  // On an OpenCL device, in float: the same exit to float rounding.
  if (SPACEMESH_TEST_OPENCL_BUILT && !list_opencl_devices().empty()) {
    const CommandResult device = spacetrace(ray + " --layout compact --device opencl");
    ASSERT_EQ(device.exit_code, 0) << last_stderr();
    const auto c = nlohmann::json::parse(device.out);
    EXPECT_EQ(c["status"], "boundary");
    EXPECT_EQ(a["crossings"], c["crossings"]);
    EXPECT_EQ(a["hit"]["tet"], c["hit"]["tet"]);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(a["hit"]["chart"][k].get<double>(), c["hit"]["chart"][k].get<double>(), 1e-5);
    EXPECT_NEAR(a["length"].get<double>(), c["length"].get<double>(), 1e-5);
    EXPECT_EQ(spacetrace(ray + " --layout compact --device opencl --geodesics smooth").exit_code,
              2);
    EXPECT_NE(
        last_stderr().find("--layout compact walks flat geodesics only, not --geodesics smooth"),
        std::string::npos)
        << last_stderr();
  }
  EXPECT_EQ(spacetrace(ray + " --layout tets").exit_code, 2);
  EXPECT_NE(last_stderr().find("--layout must be bases or compact, not 'tets'"), std::string::npos)
      << last_stderr();
  const std::string png = file("compact.png");
  EXPECT_EQ(spacetrace("render " + file("box.bases") +
                       " --eye 0.5,0.5,0.5 --look 1,0,0 --size 16x12 --layout compact -o " + png)
                .exit_code,
            0)
      << last_stderr();
  EXPECT_NE(last_stderr().find("compact layout"), std::string::npos) << last_stderr();
}

TEST_F(SpacetraceCli, RenderAndPathWriteTheirFiles) {
  const CommandResult render = spacetrace(
      "render " + file("box.bases") + " --eye 0,0,0 --look 1,0,0 --size 40x30 --device cpu -o " +
      file("view.png") + " --hits " + file("view.exr"));
  ASSERT_EQ(render.exit_code, 0);
  const RgbImage image = read_image((*dir_ / "view.png").string());
  EXPECT_EQ(image.width, 40);
  EXPECT_EQ(image.height, 30);
  // Looking along +x from the centre with a 60 degree FOV, every pixel hits the face x = 1.
  Imf::InputFile hits((*dir_ / "view.exr").string().c_str());
  for (const char* name : {"embedding.x", "embedding.y", "embedding.z", "embedding.w", "chart.x",
                           "chart.y", "chart.z", "boundary", "length", "crossings", "status"})
    EXPECT_NE(hits.header().channels().findChannel(name), nullptr) << name;
  std::vector<float> chart_x(40 * 30), status(40 * 30);
  Imf::FrameBuffer frame;
  frame.insert("chart.x",
               Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(chart_x.data()), 4, 4 * 40));
  frame.insert("status", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(status.data()), 4, 4 * 40));
  hits.setFrameBuffer(frame);
  hits.readPixels(0, 29);
  for (size_t n = 0; n < chart_x.size(); ++n) {
    EXPECT_NEAR(chart_x[n], 1.0f, 1e-5f);
    EXPECT_EQ(status[n], 1.0f);
  }
  const CommandResult path =
      spacetrace("path " + file("box.vtu") + " --from 0,0,0 --dir 1,1,1 -o " + file("line.vtp"));
  ASSERT_EQ(path.exit_code, 0);
  std::ifstream vtp((*dir_ / "line.vtp").string());
  const std::string text((std::istreambuf_iterator<char>(vtp)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("Name=\"embedding\""), std::string::npos);
  EXPECT_NE(text.find("Name=\"length\""), std::string::npos);
  EXPECT_NE(text.find("<Lines>"), std::string::npos);
}

// With --samples the picture averages the samples, and the --hits layers stay those of each
// pixel's centre ray (the same file as without --samples); outside a fisheye's circle the status
// layer is 4 (outside) and the picture black.
TEST_F(SpacetraceCli, SupersampledFisheyeKeepsCentreRayLayers) {
  const std::string view = "render " + file("box.bases") +
                           " --eye 0.1,0.2,0 --look 1,0,0 --size 30x20 --camera fisheye --fov 300 "
                           "--device cpu";
  ASSERT_EQ(
      spacetrace(view + " -o " + file("fish1.png") + " --hits " + file("fish1.exr")).exit_code, 0);
  ASSERT_EQ(
      spacetrace(view + " --samples 9 -o " + file("fish9.png") + " --hits " + file("fish9.exr"))
          .exit_code,
      0);
  auto bytes = [&](const std::string& name) {
    std::ifstream in((*dir_ / name).string(), std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  EXPECT_EQ(bytes("fish1.exr"), bytes("fish9.exr"));
  EXPECT_NE(bytes("fish1.png"), bytes("fish9.png"));
  Imf::InputFile hits((*dir_ / "fish9.exr").string().c_str());
  std::vector<float> status(30 * 20);
  Imf::FrameBuffer frame;
  frame.insert("status", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(status.data()), 4, 4 * 30));
  hits.setFrameBuffer(frame);
  hits.readPixels(0, 19);
  EXPECT_EQ(status[0], 4.0f);             // a corner, outside the circle
  EXPECT_EQ(status[10 * 30 + 15], 1.0f);  // the centre
  const RgbImage image = read_image((*dir_ / "fish9.png").string());
  EXPECT_EQ(image.pixels[0] + image.pixels[1] + image.pixels[2], 0);
}

TEST_F(SpacetraceCli, ExitCodesSeparateUsageFromInvalidInput) {
  // Usage errors: 2.
  EXPECT_EQ(spacetrace("").exit_code, 2);
  EXPECT_EQ(spacetrace("frobnicate").exit_code, 2);
  EXPECT_EQ(spacetrace("ray " + file("box.bases") + " --from 0,0 --dir 1,0,0").exit_code, 2);
  EXPECT_EQ(spacetrace("ray " + file("box.bases") + " --from 0,0,0").exit_code, 2);
  EXPECT_EQ(spacetrace("render " + file("box.bases") + " --eye 0,0,0 --look 1,0,0 -o " +
                       file("x.png") + " --shade plaid")
                .exit_code,
            2);
  EXPECT_EQ(
      spacetrace("render " + file("box.bases") + " --eye 0,0,0 --look 0,0,1 -o " + file("x.png"))
          .exit_code,
      2);  // look parallel to the default up
  EXPECT_EQ(spacetrace("render " + file("box.bases") +
                       " --eye 0,0,0 --look 1,0,0 --device gpu -o " + file("x.png"))
                .exit_code,
            2);
  // Invalid input: 1.
  EXPECT_EQ(
      spacetrace("render " + file("box.bases") + " --eye 3,0,0 --look 1,0,0 -o " + file("x.png"))
          .exit_code,
      1);  // camera outside the mesh
  EXPECT_FALSE(fs::exists(*dir_ / "x.png"));
  EXPECT_EQ(spacetrace("ray " + file("missing.bases") + " --from 0,0,0 --dir 1,0,0").exit_code, 1);
  {
    std::ofstream junk((*dir_ / "junk.bases").string());
    junk << "not a bases file at all, but long enough to have a header and a trailer........";
  }
  EXPECT_EQ(spacetrace("ray " + file("junk.bases") + " --from 0,0,0 --dir 1,0,0").exit_code, 1);
  EXPECT_EQ(spacetrace("--help").exit_code, 0);
  const CommandResult help = spacetrace("render --help");
  EXPECT_NE(help.out.find("not light in spacetime"), std::string::npos);
}

// The embedded connection tests' set-up: a built-in space's mesh (its default parameters, the
// given resolution) written once per test process as DIR/NAME.bases, and `count` seeded rays
// (a random start direction scaled to a chart radius drawn from [r_min, r_max], a random chart
// direction) written to DIR/NAME_rays.txt for `spacetrace ray --rays`.
struct SeededRays {
  std::string mesh;  // shell-quoted paths
  std::string rays;
  std::vector<std::pair<Vec3, Vec3>> rays_asked;
};

class SpacetraceEmbeddedConnection : public SpacetraceCli {
 protected:
  static SeededRays seeded_rays(const SpaceSpec& spec, const std::string& name, uint64_t seed,
                                int count, double r_min, double r_max) {
    const fs::path mesh = *dir_ / (name + ".bases");
    if (!fs::exists(mesh)) {
      GenerateOptions options;
      options.quiet = true;
      write_bases_file(generate_space(spec, options).mesh, mesh.string());
    }
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> radius(r_min, r_max);
    std::normal_distribution<double> normal;
    auto random_vector = [&] { return Vec3{normal(rng), normal(rng), normal(rng)}; };
    SeededRays out{file(name + ".bases"), file(name + "_rays.txt"), {}};
    std::ofstream list(*dir_ / (name + "_rays.txt"));
    list.precision(17);
    for (int n = 0; n < count; ++n) {
      Vec3 start = random_vector();
      const double r = radius(rng) / norm(start);
      for (double& c : start) c *= r;
      const Vec3 direction = random_vector();
      out.rays_asked.emplace_back(start, direction);
      list << start[0] << " " << start[1] << " " << start[2] << " " << direction[0] << " "
           << direction[1] << " " << direction[2] << "\n";
    }
    return out;
  }
  // `spacetrace ray MESH --rays RAYS FLAGS --json`: its output, checked to exit 0.
  static std::string traced(const SeededRays& s, const std::string& flags) {
    const CommandResult run = spacetrace("ray " + s.mesh + " --rays " + s.rays + flags + " --json");
    EXPECT_EQ(run.exit_code, 0) << flags << ": " << last_stderr();
    return run.out;
  }
  // One parsed hit per line of `out`, as many as rays were asked.
  static std::vector<nlohmann::json> hits_of(const std::string& out, size_t rays) {
    std::vector<nlohmann::json> hits;
    std::istringstream lines(out);
    for (std::string line; std::getline(lines, line);) hits.push_back(nlohmann::json::parse(line));
    EXPECT_EQ(hits.size(), rays);
    return hits;
  }
  static Vec3 exit_chart(const nlohmann::json& hit) {
    return {hit["hit"]["chart"][0], hit["hit"]["chart"][1], hit["hit"]["chart"][2]};
  }
  static SeededRays cone_rays() {
    SpaceSpec spec;
    spec.space = "hypercone";  // k = 1 over the shell 0.2..1 (the reference's defaults)
    spec.resolution.quality = 1.5;
    return seeded_rays(spec, "cone", 11, 40, 0.4, 0.8);
  }
};

// The connection model on an embedded mesh (the hypercone, its metric the induced J^T J): seeded
// rays from `spacetrace ray --geodesics connection` exit where the exact geodesics do. The
// connection kernel reads the ray's direction as a chart velocity, so the launch must be the
// chart-linear (affine) one; the smooth launch that an embedded mesh otherwise gets (its
// direction projected onto the start tet's secant plane in R^4) put exits up to 0.1 rad off.
// Asking for both is a usage error naming the mesh and the flag.
TEST_F(SpacetraceEmbeddedConnection, OnTheHyperconeItExitsWhereTheExactGeodesicsDo) {
  const SeededRays cone = cone_rays();
  const reference::RadialSpace exact_cone = reference::radial_space("hypercone", {});
  const std::vector<nlohmann::json> hits =
      hits_of(traced(cone, " --geodesics connection"), cone.rays_asked.size());
  double worst = 0;
  int compared = 0;
  for (size_t n = 0; n < hits.size(); ++n) {
    const auto& [start, direction] = cone.rays_asked[n];
    const reference::ExitResult exact = reference::exact_exit(exact_cone, start, direction);
    if (exact.boundary == reference::ExitBoundary::kNoExit) continue;
    ASSERT_EQ(hits[n]["status"], "boundary") << hits[n];
    const std::string boundary =
        exact.boundary == reference::ExitBoundary::kOuter ? "outer" : "inner";
    ASSERT_EQ(hits[n]["hit"]["boundary"], boundary) << hits[n];
    // The exit's direction from the apex (the mesh's boundary is polyhedral, inside the sphere).
    worst = std::max(worst, reference::angle_between(exit_chart(hits[n]), exact.point));
    ++compared;
  }
  EXPECT_GE(compared, 30);
  // Measured: worst 0.0058 rad over these 40 rays; with the smooth launch 0.136.
  EXPECT_LT(worst, 0.02) << "worst " << worst << " over " << compared;

  const CommandResult smooth = spacetrace("ray " + cone.mesh +
                                          " --from 0.5,0.4,0.1 --dir 0.3,-1,0.1 --geodesics "
                                          "connection --launch smooth");
  EXPECT_EQ(smooth.exit_code, 2);
  EXPECT_NE(last_stderr().find("cone.bases: --launch smooth cannot start the connection model"),
            std::string::npos)
      << last_stderr();
}

// Without --geodesics the hypercone walks the connection, with no notice. Where the command
// cannot walk it (a scene with objects, --launch smooth) it walks smooth-quadratic, not flat,
// with a notice naming why: the same rays as asking for smooth-quadratic.
TEST_F(SpacetraceEmbeddedConnection, IsTheHyperconesDefaultElseSmoothQuadraticWithANotice) {
  const SeededRays cone = cone_rays();
  const std::string plain = traced(cone, "");
  EXPECT_EQ(last_stderr().find("will be used"), std::string::npos) << last_stderr();
  EXPECT_EQ(plain, traced(cone, " --geodesics connection"));
  const std::string quadratic = traced(cone, " --geodesics smooth-quadratic --launch affine");
  EXPECT_NE(plain, quadratic);

  const std::string notice = "cone.bases: the connection model (the default on hypercone) ";
  const std::string smooth_launch = traced(cone, " --launch smooth");
  EXPECT_NE(last_stderr().find(notice +
                               "does not start from --launch smooth (it launches along the chart "
                               "direction): smooth-quadratic geodesics will be used"),
            std::string::npos)
      << last_stderr();
  EXPECT_EQ(smooth_launch, traced(cone, " --geodesics smooth-quadratic --launch smooth"));

  {
    std::ofstream scene(*dir_ / "cone_ball.toml");
    scene << "[[objects]]\nname = \"ball\"\nshape = \"sphere\"\ncenter = [0.0, 0.6, 0.0]\n"
             "radius = 0.25\ncolor = [1.0, 0.0, 0.0]\n";
  }
  const std::string scene = " --scene " + file("cone_ball.toml");
  const std::string with_objects = traced(cone, scene);
  EXPECT_NE(last_stderr().find(notice + "does not walk a scene with objects yet: smooth-quadratic "
                                        "geodesics will be used"),
            std::string::npos)
      << last_stderr();
  EXPECT_EQ(with_objects, traced(cone, scene + " --geodesics smooth-quadratic"));
  EXPECT_NE(with_objects.find("\"object\""), std::string::npos) << "no ray meets the ball";
}

// The Schwarzschild wormhole in its isotropic chart (metric psi^4 delta, psi = 1 + rs/(4 rho),
// regular on the whole mesh, throat included): the exact exit of a start point and chart
// direction by fine RK4 of x'' = |v|^2 grad f - 2 (grad f . v) v (g = e^(2f) delta, f = 2 ln psi)
// in arclength, stopped where rho leaves [rho_b, rho_a]; {exit point, sheet: 0 = a, 1 = b}.
std::pair<Vec3, int> wormhole_exact_exit(const Vec3& start, const Vec3& direction, double rho_a,
                                         double rho_b) {
  const double rs = 1;
  using State = std::array<double, 6>;
  auto rate = [&](const State& y) {
    const Vec3 x{y[0], y[1], y[2]}, v{y[3], y[4], y[5]};
    const double r = norm(x), psi = 1 + rs / (4 * r);
    const double scale = 2 * (-rs / (4 * r * r)) / psi / r;  // grad f = scale x
    const double gv = scale * dot(x, v), vv = dot(v, v);
    State out{};
    for (int i = 0; i < 3; ++i) {
      out[i] = v[i];
      out[3 + i] = vv * scale * x[i] - 2 * gv * v[i];
    }
    return out;
  };
  const double psi = 1 + rs / (4 * norm(start));
  State y{};
  for (int i = 0; i < 3; ++i) {
    y[i] = start[i];
    y[3 + i] = direction[i] / (psi * psi * norm(direction));
  }
  const double h = 2e-3;
  for (;;) {
    auto shifted = [&](const State& k, double t) {
      State z;
      for (int i = 0; i < 6; ++i) z[i] = y[i] + t * k[i];
      return z;
    };
    const State k1 = rate(y), k2 = rate(shifted(k1, h / 2)), k3 = rate(shifted(k2, h / 2)),
                k4 = rate(shifted(k3, h));
    State next;
    for (int i = 0; i < 6; ++i) next[i] = y[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    const double r = norm(Vec3{next[0], next[1], next[2]});
    if (r >= rho_a || r <= rho_b) return {Vec3{next[0], next[1], next[2]}, r >= rho_a ? 0 : 1};
    y = next;
  }
}

// The same on the wormhole (embedded, isotropic chart, 26065 tets): the connection model's exits
// agree with the exact geodesics' over 12 seeded rays from sheet a, and it is the default there.
TEST_F(SpacetraceEmbeddedConnection, OnTheWormholeItExitsWhereTheExactGeodesicsDo) {
  SpaceSpec spec;
  spec.space = "wormhole";  // rs = 1, r_out = 10, as wormhole.toml
  spec.resolution.tolerance = 0.05;
  const SeededRays wormhole = seeded_rays(spec, "wormhole", 5, 12, 0.5, 4);
  const double rho_a = 0.5 * (9.5 + std::sqrt(9.5 * 9.5 - 0.25)), rho_b = 1 / (16 * rho_a);
  const std::string connection = traced(wormhole, " --geodesics connection");
  EXPECT_EQ(traced(wormhole, ""), connection);  // the default
  const std::vector<nlohmann::json> hits = hits_of(connection, wormhole.rays_asked.size());
  std::vector<double> errors;
  for (size_t n = 0; n < hits.size(); ++n) {
    const auto& [start, direction] = wormhole.rays_asked[n];
    const auto [exact, sheet] = wormhole_exact_exit(start, direction, rho_a, rho_b);
    ASSERT_EQ(hits[n]["status"], "boundary") << hits[n];
    ASSERT_EQ(hits[n]["hit"]["boundary"], sheet == 0 ? "mouth_a" : "mouth_b") << hits[n];
    errors.push_back(reference::angle_between(exit_chart(hits[n]), exact));
  }
  ASSERT_EQ(errors.size(), 12u);
  std::sort(errors.begin(), errors.end());
  const double median = 0.5 * (errors[5] + errors[6]), worst = errors.back();
  // Measured: median 0.0012 rad, worst 0.039 (a ray of length 19.6 that winds near the throat,
  // where the exit is most sensitive); with the smooth launch 0.043 and 1.81.
  EXPECT_LT(median, 0.005) << "median " << median;
  EXPECT_LT(worst, 0.1) << "worst " << worst;

  // Why it is the default: smooth-quadratic (the default before) on the same rays, scored the
  // same way (its exit point against the exact one, whichever mouth it reached).
  const std::vector<nlohmann::json> quadratic =
      hits_of(traced(wormhole, " --geodesics smooth-quadratic"), wormhole.rays_asked.size());
  std::vector<double> quadratic_errors;
  for (size_t n = 0; n < quadratic.size(); ++n) {
    const auto& [start, direction] = wormhole.rays_asked[n];
    const Vec3 exact = wormhole_exact_exit(start, direction, rho_a, rho_b).first;
    quadratic_errors.push_back(reference::angle_between(exit_chart(quadratic[n]), exact));
  }
  ASSERT_EQ(quadratic_errors.size(), 12u);
  std::sort(quadratic_errors.begin(), quadratic_errors.end());
  const double quadratic_median = 0.5 * (quadratic_errors[5] + quadratic_errors[6]);
  // Measured: median 0.0067 rad, worst 2.04 (connection: 0.0012 and 0.039).
  std::printf(
      "wormhole, 12 rays: exit error median / worst: connection %.3g / %.3g rad, "
      "smooth-quadratic %.3g / %.3g\n",
      median, worst, quadratic_median, quadratic_errors.back());
  EXPECT_LT(median, quadratic_median);
  EXPECT_LT(worst, quadratic_errors.back());
}

}  // namespace
}  // namespace spacemesh::test
