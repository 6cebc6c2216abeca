// `spacetrace bench figure` as a library call: the exact panel agrees with both walks in flat
// space (straight lines), and in the black hole the smooth model agrees with it better than the
// flat walk does.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "spacemesh/bench/bench_cli.h"
#include "spacemesh/io/image_io.h"

namespace spacemesh::test {
namespace {

namespace fs = std::filesystem;

struct FigureRun {
  int code = -1;
  nlohmann::json report;
  std::string log;
};

FigureRun run_figure(const bench::FigureCommand& command) {
  std::ostringstream out, log;
  FigureRun run;
  run.code = bench::run_figure_command(command, out, log);
  run.log = log.str();
  if (run.code == 0) run.report = nlohmann::json::parse(out.str());
  return run;
}

fs::path temp_path(const std::string& name) {
  return fs::temp_directory_path() /
         ("spacemesh_figure_test_" + std::to_string(::getpid()) + "_" + name);
}

TEST(Figure, InFlatSpaceBothWalksMatchTheExactPanel) {
  const fs::path spec = temp_path("flat_ball.toml");
  std::ofstream(spec) << "space = \"flat\"\ndomain = \"ball:1\"\n[resolution]\nmax_volume = "
                         "0.003\n";
  bench::FigureCommand command;
  command.spec = spec.string();
  command.eye = {0, -0.5, 0};
  command.look = {0, 1, 0};
  command.up = {0, 0, 1};
  command.width = 64;
  command.height = 48;
  command.output = temp_path("flat.png").string();
  command.json = true;
  const FigureRun run = run_figure(command);
  ASSERT_EQ(run.code, 0) << run.log;
  for (const char* panel : {"flat", "smooth", "smooth-quadratic"}) {
    const auto& r = run.report[panel];
    EXPECT_EQ(r["wrong_boundary"].get<int>(), 0) << panel;
    EXPECT_EQ(r["degenerate"].get<int>(), 0) << panel;
    // Straight lines: the exit differs from the sphere's only by the polyhedral boundary.
    EXPECT_GE(r["within_0_5_deg"].get<double>(), 0.99) << panel;
    EXPECT_GE(r["same_colour_as_exact"].get<double>(), 0.97) << panel;
  }
  const RgbImage image = read_image(command.output);
  EXPECT_EQ(image.width, 4 * 64 + 3 * 2);  // four panels, three 2-pixel gaps
  EXPECT_EQ(image.height, 48);
  fs::remove(spec);
  fs::remove(command.output);
}

TEST(Figure, InTheBlackHoleTheSmoothModelIsCloserToExactThanTheFlatWalk) {
  const fs::path spec = temp_path("blackhole.toml");
  std::ofstream(spec) << "space = \"blackhole\"\n[resolution]\nmax_edge = 2.5\n";
  bench::FigureCommand command;
  command.spec = spec.string();
  command.width = 80;
  command.height = 60;
  command.output = temp_path("blackhole.png").string();
  command.json = true;
  const FigureRun run = run_figure(command);
  ASSERT_EQ(run.code, 0) << run.log;
  const auto& flat = run.report["flat"];
  const auto& smooth = run.report["smooth"];
  EXPECT_GT(smooth["same_colour_as_exact"].get<double>(),
            flat["same_colour_as_exact"].get<double>());
  EXPECT_GT(smooth["within_0_5_deg"].get<double>(), flat["within_0_5_deg"].get<double>());
  EXPECT_LT(smooth["median_degrees"].get<double>(), flat["median_degrees"].get<double>());
  const auto& quadratic = run.report["smooth-quadratic"];
  EXPECT_LT(quadratic["median_degrees"].get<double>(), flat["median_degrees"].get<double>());
  EXPECT_GT(quadratic["within_0_5_deg"].get<double>(), flat["within_0_5_deg"].get<double>());
  fs::remove(spec);
  fs::remove(command.output);
}

// Where the connection is the space's default (the black hole in its isotropic chart), the
// figure gets a connection panel before the exact one, and it scores closest to exact. Its
// camera frame is orthonormal in the chart metric at the eye (Camera does that for a connection
// camera on an embedded mesh too); in the eye tet's flat metric the frame is O(h) off, and the
// panel's median exit error was 3x smooth-quadratic's.
TEST(Figure, WhereTheConnectionIsTheDefaultItHasAPanelAndIsClosestToExact) {
  const fs::path spec = temp_path("blackhole_isotropic.toml");
  std::ofstream(spec) << "space = \"blackhole-isotropic\"\n[resolution]\ntolerance = 0.03\n";
  bench::FigureCommand command;
  command.spec = spec.string();
  command.eye = {0, -6.49037034920393, 0};  // areal radius 7
  command.width = 80;
  command.height = 60;
  command.output = temp_path("blackhole_isotropic.png").string();
  command.json = true;
  const FigureRun run = run_figure(command);
  ASSERT_EQ(run.code, 0) << run.log;
  ASSERT_TRUE(run.report.contains("connection")) << run.report.dump();
  const auto& connection = run.report["connection"];
  const auto& quadratic = run.report["smooth-quadratic"];
  EXPECT_EQ(connection["degenerate"].get<int>(), 0);
  EXPECT_LT(connection["median_degrees"].get<double>(), quadratic["median_degrees"].get<double>());
  EXPECT_GE(connection["within_0_1_deg"].get<double>(), quadratic["within_0_1_deg"].get<double>());
  const RgbImage image = read_image(command.output);
  EXPECT_EQ(image.width, 5 * 80 + 4 * 2);  // five panels, four 2-pixel gaps
  fs::remove(spec);
  fs::remove(command.output);
}

TEST(Figure, ASpaceWithoutAnExactReferenceIsRefusedByName) {
  const fs::path spec = temp_path("wormhole_ref.toml");
  std::ofstream(spec) << "space = \"wormhole\"\n";
  bench::FigureCommand command;
  command.spec = spec.string();
  command.output = temp_path("never.png").string();
  const FigureRun run = run_figure(command);
  EXPECT_EQ(run.code, 1);
  EXPECT_NE(run.log.find("wormhole"), std::string::npos) << run.log;
  EXPECT_FALSE(fs::exists(command.output));
  fs::remove(spec);
}

}  // namespace
}  // namespace spacemesh::test
