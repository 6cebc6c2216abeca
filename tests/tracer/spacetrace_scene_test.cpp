// spacetrace render and ray with --scene: the object status and hit in the ray JSON, the
// camera, size and space taken from the scene file, and the command line overriding each.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkXMLPolyDataReader.h>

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

// What spacetrace says on stderr (its stdout dropped).
std::string spacetrace_log(const std::string& arguments) {
  const std::string command = std::string("'") + SPACETRACE + "' " + arguments + " 2>&1 >/dev/null";
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  if (!pipe) return out;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  pclose(pipe);
  return out;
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
    // A unit cube (quads, fanned by OpenMesh) placed as a mesh object, an inner ball and one
    // across the box's boundary.
    std::ofstream(*dir_ / "cube.off")
        << "OFF\n8 6 0\n"
           "-0.5 -0.5 -0.5\n0.5 -0.5 -0.5\n0.5 0.5 -0.5\n-0.5 0.5 -0.5\n"
           "-0.5 -0.5 0.5\n0.5 -0.5 0.5\n0.5 0.5 0.5\n-0.5 0.5 0.5\n"
           "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 2 3 7 6\n"
           "4 1 2 6 5\n4 0 4 7 3\n";
    std::ofstream(*dir_ / "cube.toml") << R"([space]
mesh = "box.vtu"

[[objects]]
name = "cube"
shape = "mesh"
file = "cube.off"
center = [0.5, 0.0, 0.0]
scale = 0.4

[[objects]]
name = "inner"
shape = "sphere"
center = [0.0, 0.6, 0.0]
radius = 0.2

[[objects]]
name = "edge_ball"
shape = "sphere"
center = [0.0, 0.0, 0.9]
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

// A mesh object from an OFF file (a unit cube scaled to 0.4 and moved to x = 0.5) is hit where
// the cube's face is; a ball across the box's boundary is warned of by name, an inner one not.
TEST_F(SpacetraceScene, AMeshObjectIsHitAndAnObjectAcrossTheBoundaryIsWarnedOf) {
  const std::string args =
      "ray --scene " + file("cube.toml") + " --from -0.5,0.05,0.02 --dir 1,0,0";
  const CommandResult run = spacetrace(args + " --json");
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["status"], "object");
  EXPECT_EQ(j["hit"]["object"], "cube");
  EXPECT_NEAR(j["hit"]["chart"][0].get<double>(), 0.3, 1e-9);
  EXPECT_NEAR(j["hit"]["normal"][0].get<double>(), -1, 1e-9);
  EXPECT_NEAR(j["length"].get<double>(), 0.8, 1e-9);
  const std::string log = spacetrace_log(args);
  EXPECT_NE(log.find("warning: object 'edge_ball' overlaps the boundary"), std::string::npos)
      << log;
  EXPECT_EQ(log.find("'inner' overlaps"), std::string::npos) << log;
  EXPECT_EQ(log.find("'cube' overlaps"), std::string::npos) << log;
}

// frame = "local" through the CLI: in flat space with the identity chart a local ball is the chart
// ball of the same radius; one that leaves the tet holding its centre is warned of, naming it,
// and one that fits (a tiny ball) is not.
TEST_F(SpacetraceScene, ALocalObjectThatOverflowsItsTetIsWarnedOfAndOneThatFitsIsNot) {
  std::ofstream(*dir_ / "local.toml") << R"([space]
mesh = "box.vtu"

[[objects]]
name = "big"
shape = "sphere"
frame = "local"
center = [0.5, 0.0, 0.0]
radius = 0.3

[[objects]]
name = "tiny"
shape = "sphere"
frame = "local"
center = [0.123, 0.457, -0.311]
radius = 1e-5
)";
  const std::string args =
      "ray --scene " + file("local.toml") + " --from -0.5,0.01,0.02 --dir 1,0,0";
  const CommandResult run = spacetrace(args + " --json");
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["hit"]["object"], "big");
  EXPECT_NEAR(j["hit"]["chart"][0].get<double>(),
              0.5 - std::sqrt(0.3 * 0.3 - 0.01 * 0.01 - 0.02 * 0.02), 1e-9);
  const std::string log = spacetrace_log(args);
  EXPECT_NE(log.find("warning: object 'big' (frame = \"local\") overflows tet "), std::string::npos)
      << log;
  EXPECT_EQ(log.find("'tiny' (frame"), std::string::npos) << log;
}

// scene-export writes every object as triangles in chart coordinates: read back with VTK, the
// counts (1280 for the ball's icosphere, 12 for the cube) and each object's bounds are right,
// the embedding is the chart point with w = 0 in flat space, and nothing is written on error.
TEST_F(SpacetraceScene, SceneExportWritesTheObjectsAsTriangles) {
  const fs::path out = *dir_ / "objects.vtp";
  const CommandResult run = spacetrace("scene-export " + file("cube.toml") + " --mesh " +
                                       file("box.vtu") + " -o '" + out.string() + "'");
  ASSERT_EQ(run.exit_code, 0);
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  reader->SetFileName(out.c_str());
  reader->Update();
  vtkPolyData* poly = reader->GetOutput();
  ASSERT_EQ(poly->GetNumberOfPolys(), 12 + 1280 + 1280);
  vtkDataArray* object = poly->GetCellData()->GetArray("object");
  vtkDataArray* color = poly->GetCellData()->GetArray("color");
  vtkDataArray* embedding = poly->GetPointData()->GetArray("embedding");
  ASSERT_TRUE(object && color && embedding);
  EXPECT_EQ(embedding->GetNumberOfComponents(), 4);
  auto* names =
      vtkStringArray::SafeDownCast(poly->GetFieldData()->GetAbstractArray("object_names"));
  ASSERT_TRUE(names);
  ASSERT_EQ(names->GetNumberOfValues(), 3);
  EXPECT_EQ(names->GetValue(0), "cube");
  EXPECT_EQ(names->GetValue(2), "edge_ball");
  // Per object: its triangle count and the chart box of its points.
  int count[3] = {0, 0, 0};
  double lo[3][3], hi[3][3];
  for (auto& l : lo) std::fill(l, l + 3, INFINITY);
  for (auto& h : hi) std::fill(h, h + 3, -INFINITY);
  for (vtkIdType c = 0; c < poly->GetNumberOfCells(); ++c) {
    const int k = static_cast<int>(object->GetTuple1(c));
    ASSERT_GE(k, 0);
    ASSERT_LT(k, 3);
    ++count[k];
    const vtkIdType* ids;
    vtkIdType n;
    poly->GetCellPoints(c, n, ids);
    ASSERT_EQ(n, 3);
    for (int v = 0; v < 3; ++v) {
      double p[3];
      poly->GetPoint(ids[v], p);
      for (int a = 0; a < 3; ++a) {
        lo[k][a] = std::min(lo[k][a], p[a]);
        hi[k][a] = std::max(hi[k][a], p[a]);
      }
    }
  }
  EXPECT_EQ(count[0], 12);
  EXPECT_EQ(count[1], 1280);
  const double cube_lo[3] = {0.3, -0.2, -0.2}, cube_hi[3] = {0.7, 0.2, 0.2};
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(lo[0][a], cube_lo[a], 1e-12);
    EXPECT_NEAR(hi[0][a], cube_hi[a], 1e-12);
    const double centre = a == 1 ? 0.6 : 0.0;
    EXPECT_NEAR(lo[1][a], centre - 0.2, 1e-9);
    EXPECT_NEAR(hi[1][a], centre + 0.2, 1e-9);
  }
  EXPECT_NEAR(color->GetComponent(0, 0), 204, 0.5);  // default grey 0.8
  // In flat space a point inside the box embeds as (x, y, z, 0).
  double p[3], e[4];
  poly->GetPoint(0, p);
  embedding->GetTuple(0, e);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(e[a], p[a], 1e-9);
  EXPECT_NEAR(e[3], 0, 1e-12);
  // A bad output name is a usage error and writes nothing.
  const fs::path bad = *dir_ / "objects.vtu";
  EXPECT_EQ(
      spacetrace("scene-export " + file("cube.toml") + " -o '" + bad.string() + "'").exit_code, 2);
  EXPECT_FALSE(fs::exists(bad));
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
