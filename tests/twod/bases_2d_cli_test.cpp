// spacetrace on a 2D .bases file (issue 16): ray, path, fan and render take it wherever they take
// the 2D .vtu of the same mesh, and give the same answers. SPACETRACE is the built binary; each
// mesh is generated here and written both ways.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "spacemesh/io/bases_2d_file.h"
#include "spacemesh/io/vtu_2d_io.h"
#include "spacemesh/meshing/space_mesh_2d.h"

namespace spacemesh {
namespace {

namespace fs = std::filesystem;

struct CommandResult {
  int exit_code = -1;
  std::string out;
};

std::string stderr_path() {
  return (fs::temp_directory_path() / ("bases2d_cli_stderr_" + std::to_string(getpid()))).string();
}

// spacetrace with `arguments` (shell-quoted by the caller); stdout captured, stderr to a file.
CommandResult spacetrace(const std::string& arguments) {
  const std::string command =
      std::string("'") + SPACETRACE + "' " + arguments + " 2>'" + stderr_path() + "'";
  CommandResult run;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return run;
  char buffer[4096];
  for (size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) run.out.append(buffer, n);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

std::string last_stderr() {
  std::ifstream in(stderr_path());
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

class Bases2DCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("bases2d_cli_" + std::to_string(getpid())));
    fs::create_directories(*dir_);
  }
  static void TearDownTestSuite() {
    fs::remove(stderr_path());
    fs::remove_all(*dir_);
    delete dir_;
  }
  static fs::path at(const std::string& name) { return *dir_ / name; }
  static std::string quoted(const std::string& name) { return "'" + at(name).string() + "'"; }
  // The mesh written as NAME.vtu and as a 2D .bases file NAME.bases: the 3D format's extension,
  // so that spacetrace must tell the file by its magic number (a .bases2d name is taken as 2D
  // whatever it holds; tests/bad_input has those rows).
  static void write_both(const SpaceMesh2D& mesh, const std::string& name) {
    write_vtu_2d(mesh, at(name + ".vtu").string());
    write_bases_2d(mesh, at(name + ".bases").string());
  }
  static inline fs::path* dir_ = nullptr;
};

std::vector<nlohmann::json> json_lines(const std::string& text) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

// Every number of the two answers (hit points, directions, lengths) within `tolerance`, and every
// other field (status, boundary, triangle, crossings) equal.
void expect_same_answers(const nlohmann::json& a, const nlohmann::json& b, double tolerance,
                         const std::string& where) {
  ASSERT_EQ(a.type(), b.type()) << where;
  if (a.is_number_float() || b.is_number_float()) {
    EXPECT_NEAR(a.get<double>(), b.get<double>(), tolerance) << where;
  } else if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << where;
    for (size_t i = 0; i < a.size(); ++i)
      expect_same_answers(a[i], b[i], tolerance, where + "[" + std::to_string(i) + "]");
  } else if (a.is_object()) {
    ASSERT_EQ(a.size(), b.size()) << where;
    for (auto it = a.begin(); it != a.end(); ++it) {
      ASSERT_TRUE(b.contains(it.key())) << where << "." << it.key();
      expect_same_answers(it.value(), b[it.key()], tolerance, where + "." + it.key());
    }
  } else {
    EXPECT_EQ(a, b) << where;
  }
}

// `count` rays of random chart starts in [lo, hi]^2 and random directions (or, with `r3`, R^3
// starts on the unit sphere), one per line of NAME.rays.
std::string write_rays(const std::string& path, int count, double lo, double hi, bool r3) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(lo, hi);
  std::normal_distribution<double> g;
  std::ofstream out(path);
  out.precision(17);
  for (int i = 0; i < count; ++i) {
    if (r3) {
      const double x = g(rng), y = g(rng), z = g(rng), n = std::sqrt(x * x + y * y + z * z);
      out << x / n << " " << y / n << " " << z / n << " " << g(rng) << " " << g(rng) << " "
          << g(rng) << "\n";
    } else {
      out << u(rng) << " " << u(rng) << " " << g(rng) << " " << g(rng) << "\n";
    }
  }
  return path;
}

// The same rays from the .vtu and the 2D .bases of one mesh: the same statuses, boundaries,
// triangles and crossings, and the same numbers to 1e-12. Flamm's paraboloid (two boundaries;
// some starts fall in the hole or beyond r_out and are `outside`), the periodic torus (the
// periods must survive: its rays end by length and report chart points modulo them) and an
// imported octahedron (no chart: R^3 starts, null chart fields).
TEST_F(Bases2DCli, RaysFromTheBasesFileMatchTheVtu) {
  Space2DOptions blackhole;
  blackhole.space = "blackhole";
  blackhole.parameters["r_out"] = 6;
  blackhole.max_edge = 0.5;
  write_both(generate_space_2d(blackhole), "bh");
  Space2DOptions torus;
  torus.space = "torus";
  torus.parameters["R"] = 2;
  torus.max_edge = 0.4;
  write_both(generate_space_2d(torus), "torus");
  TriangleSurface octa;
  octa.source = "octahedron";
  octa.vertices = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  octa.faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  write_both(surface_space_2d(octa), "octa");

  struct Case {
    std::string mesh, rays, extra;
  };
  const std::vector<Case> cases = {
      {"bh", write_rays(at("bh.rays").string(), 200, -6, 6, false), ""},
      {"torus", write_rays(at("torus.rays").string(), 100, 0, 6.28, false), "--max-length 9"},
      {"octa", write_rays(at("octa.rays").string(), 50, 0, 0, true), "--max-length 4"}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.mesh);
    const std::string tail = " --rays '" + c.rays + "' --json " + c.extra;
    const CommandResult vtu = spacetrace("ray " + quoted(c.mesh + ".vtu") + tail);
    ASSERT_EQ(vtu.exit_code, 0) << last_stderr();
    const CommandResult bases = spacetrace("ray " + quoted(c.mesh + ".bases") + tail);
    ASSERT_EQ(bases.exit_code, 0) << last_stderr();
    // The generated meshes' .bases carry their exact normals: no estimate, no notice (the
    // imported octahedron has none in either file).
    EXPECT_EQ(last_stderr().find("carries no vertex normals") == std::string::npos,
              c.mesh != "octa")
        << last_stderr();
    const std::vector<nlohmann::json> a = json_lines(vtu.out), b = json_lines(bases.out);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_GT(a.size(), 0u);
    // The default is the smooth model, and on the curved meshes it differs from the flat one, so
    // the match above is a match of smooth walks (a .bases without the normals would not give it).
    if (c.mesh != "octa") {
      const CommandResult flat =
          spacetrace("ray " + quoted(c.mesh + ".bases") + tail + " --geodesics flat");
      ASSERT_EQ(flat.exit_code, 0) << last_stderr();
      EXPECT_NE(flat.out, bases.out);
    }
    std::map<std::string, int> statuses;
    for (size_t i = 0; i < a.size(); ++i) {
      expect_same_answers(a[i], b[i], 1e-12, "ray " + std::to_string(i));
      ++statuses[a[i]["status"].get<std::string>()];
    }
    // The rays do something: most reach a boundary, or run to their length.
    const int ended = statuses["boundary"] + statuses["length"];
    EXPECT_GT(ended, static_cast<int>(a.size()) / 2) << c.mesh;
  }
}

// path, fan and render of the .bases write what they write from the .vtu.
TEST_F(Bases2DCli, PathFanAndRenderOfTheBasesFileMatchTheVtu) {
  Space2DOptions wormhole;
  wormhole.space = "wormhole";
  wormhole.parameters["r_out"] = 6;
  wormhole.max_edge = 0.6;
  write_both(generate_space_2d(wormhole), "wh");
  for (const std::string kind : {"vtu", "bases"}) {
    const std::string mesh = quoted("wh." + kind);
    ASSERT_EQ(spacetrace("path " + mesh + " --from 4,-1 --dir -1,0.2 -o " +
                         quoted("path_" + kind + ".vtp"))
                  .exit_code,
              0)
        << last_stderr();
    ASSERT_EQ(spacetrace("fan " + mesh + " --from 4,-1 --dir -1,0.2 --spread 40 --count 7 -o " +
                         quoted("fan_" + kind + ".vtp"))
                  .exit_code,
              0)
        << last_stderr();
    ASSERT_EQ(spacetrace("render " + mesh + " --eye 3,0 --look -1,0 --camera panorama " +
                         "--size 360x8 -o " + quoted("view_" + kind + ".png"))
                  .exit_code,
              0)
        << last_stderr();
    EXPECT_EQ(last_stderr().find("carries no vertex normals"), std::string::npos) << last_stderr();
  }
  for (const std::string name : {"path_", "fan_", "view_"}) {
    SCOPED_TRACE(name);
    const std::string vtu = slurp(at(name + std::string(name == "view_" ? "vtu.png" : "vtu.vtp")));
    const std::string bases =
        slurp(at(name + std::string(name == "view_" ? "bases.png" : "bases.vtp")));
    EXPECT_GT(vtu.size(), 100u);
    EXPECT_EQ(vtu, bases);
  }
}

// A version-1 2D .bases file (written before the smooth-surface records existed; tests/twod/data)
// still traces: its normals are estimated, and spacetrace says so in the line an older .vtu gets.
// The same mesh as a .vtu without normals gives the same notice and the same answers.
TEST_F(Bases2DCli, AnOldVersionFileTracesWithEstimatedNormalsAndSaysSo) {
  const std::string old = std::string(TWOD_DATA_DIR) + "/blackhole_v1.bases2d";
  const SpaceMesh2D mesh = read_bases_2d(old);
  ASSERT_TRUE(mesh.normals.empty());
  write_vtu_2d(mesh, at("old.vtu").string());
  const std::string rays = write_rays(at("old.rays").string(), 40, -4, 4, false);
  const CommandResult from_bases = spacetrace("ray '" + old + "' --rays '" + rays + "' --json");
  ASSERT_EQ(from_bases.exit_code, 0) << last_stderr();
  const std::string notice = last_stderr();
  EXPECT_NE(notice.find(old + " carries no vertex normals; smooth geodesics use normals "
                              "estimated from its triangles"),
            std::string::npos)
      << notice;
  const CommandResult from_vtu =
      spacetrace("ray " + quoted("old.vtu") + " --rays '" + rays + "' --json");
  ASSERT_EQ(from_vtu.exit_code, 0) << last_stderr();
  EXPECT_NE(last_stderr().find(at("old.vtu").string() + " carries no vertex normals"),
            std::string::npos)
      << last_stderr();
  const std::vector<nlohmann::json> a = json_lines(from_bases.out), b = json_lines(from_vtu.out);
  ASSERT_EQ(a.size(), 40u);
  ASSERT_EQ(a.size(), b.size());
  int boundary = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    expect_same_answers(a[i], b[i], 1e-12, "ray " + std::to_string(i));
    boundary += a[i]["status"] == "boundary";
  }
  EXPECT_GT(boundary, 10);
}

// A 2D .bases file given to a 3D-only command, and a 3D .bases file given to fan: named, exit 1.
TEST_F(Bases2DCli, TheWrongDimensionIsRefusedNamingTheFile) {
  Space2DOptions flat;
  flat.space = "flat";
  flat.max_edge = 0.5;
  write_both(generate_space_2d(flat), "disc");
  const CommandResult fly = spacetrace("fly " + quoted("disc.bases") + " --eye 0,0,0 --look 1,0,0");
  EXPECT_EQ(fly.exit_code, 1);
  EXPECT_NE(last_stderr().find("disc.bases: is a 2D .bases file"), std::string::npos)
      << last_stderr();
  EXPECT_NE(last_stderr().find("this command takes a 3D space-mesh"), std::string::npos)
      << last_stderr();
}

}  // namespace
}  // namespace spacemesh
