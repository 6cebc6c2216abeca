// The fidelity study on coarse meshes: the mesh tracer's error against the exact reference must
// fall with refinement, at an observed order above 0.5, and the OpenCL path must reproduce the
// CPU table. The documented run (docs/fidelity.md) uses finer meshes and more rays.
#include "spacemesh/bench/fidelity.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "spacemesh/bench/bench_cli.h"
#include "spacemesh/meshing/spaces.h"

namespace bench = spacemesh::bench;

namespace {

class Fidelity : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    bench::FidelityOptions o;
    o.rays = 300;
    o.picture_width = 32;  // the picture row, small: the exact pixels cost a quadrature each
    o.picture_height = 24;
    o.variants = false;  // the two measured variants are for the documented run
    for (const std::string& s : o.spaces) {
      o.uniform[s] = bench::quick_uniform_series(s);
      o.tolerance[s] = {};
    }
    table_ = new bench::FidelityTable(bench::run_fidelity_study(o));
  }
  static void TearDownTestSuite() {
    delete table_;
    table_ = nullptr;
  }
  static std::vector<const bench::FidelityRow*> rows(const std::string& space) {
    std::vector<const bench::FidelityRow*> out;
    for (const bench::FidelityRow& r : table_->rows)
      if (r.space == space) out.push_back(&r);
    return out;
  }
  static bench::FidelityTable* table_;
};
bench::FidelityTable* Fidelity::table_ = nullptr;

}  // namespace

// Rays cut off by the step cap are reported as max_steps, not compared and not called failed.
TEST(FidelityStepCap, CappedRaysAreReportedAsMaxSteps) {
  bench::FidelityOptions o;
  o.spaces = {"blackhole"};
  o.rays = 40;
  o.uniform["blackhole"] = {10.0};
  o.tolerance["blackhole"] = {};
  o.opencl = false;
  o.cpu_float = false;
  o.max_steps = 2;  // nearly every ray crosses more faces than this before it leaves the shell
  const bench::FidelityTable table = bench::run_fidelity_study(o);
  ASSERT_EQ(table.rows.size(), 1u);
  const bench::ErrorStats& e = table.rows[0].engines.at("cpu-double");
  EXPECT_EQ(e.failed, 0u);
  EXPECT_GT(e.max_steps, 30u);
  EXPECT_EQ(e.rays + e.failed + e.mismatched + e.max_steps, 40u);
  EXPECT_NE(bench::fidelity_json(table).find("\"max_steps\""), std::string::npos);
}

TEST_F(Fidelity, ErrorFallsWithRefinementAtOrderAboveOneHalf) {
  // blackhole-isotropic is measured against blackhole's exact reference through its chart map.
  for (const std::string space : {"blackhole", "blackhole-isotropic", "hypercone"}) {
    SCOPED_TRACE(space);
    const auto series = rows(space);
    ASSERT_GE(series.size(), 4u);
    for (size_t n = 0; n < series.size(); ++n) {
      const bench::ErrorStats& e = series[n]->engines.at("cpu-double");
      EXPECT_GE(e.rays, 240u);  // nearly every ray started and left by the right boundary
      EXPECT_EQ(e.failed, 0u);
      EXPECT_EQ(e.max_steps, 0u);  // counted apart from failed; none in these open shells
      if (n == 0) continue;
      const bench::ErrorStats& p = series[n - 1]->engines.at("cpu-double");
      EXPECT_GT(series[n]->tets, series[n - 1]->tets);
      EXPECT_LT(e.position_median, p.position_median) << "row " << n;
      EXPECT_LT(e.direction_median, p.direction_median) << "row " << n;
      EXPECT_LT(e.length_median, p.length_median) << "row " << n;
    }
    const bench::ErrorStats& first = series.front()->engines.at("cpu-double");
    const bench::ErrorStats& last = series.back()->engines.at("cpu-double");
    const double h_ratio = std::cbrt(static_cast<double>(series.back()->tets) /
                                     static_cast<double>(series.front()->tets));
    const double order = std::log(first.position_median / last.position_median) / std::log(h_ratio);
    EXPECT_GT(order, 0.5);
    // Errors are real numbers of the right scale, not zeros from a comparison that never ran.
    EXPECT_GT(last.position_median, 1e-5);
    EXPECT_LT(last.position_median, 0.1);
  }
}

// The smooth model on the same rays and meshes: at the finest quick mesh its median exit error is
// less than half the flat walk's in both spaces, and it converges faster over the series.
TEST_F(Fidelity, SmoothGeodesicsBeatTheFlatWalkOnTheSameRays) {
  for (const std::string space : {"blackhole", "blackhole-isotropic", "hypercone"}) {
    SCOPED_TRACE(space);
    const auto series = rows(space);
    ASSERT_GE(series.size(), 4u);
    const auto& last = series.back()->engines;
    const auto& first = series.front()->engines;
    const double flat = last.at("cpu-double").position_median;
    const double smooth = last.at("smooth").position_median;
    EXPECT_LT(smooth, flat / 2);
    EXPECT_GT(smooth, 1e-5);  // a real error, not a comparison that never ran
    const double h_ratio = std::cbrt(static_cast<double>(series.back()->tets) /
                                     static_cast<double>(series.front()->tets));
    auto order = [&](const char* engine) {
      return std::log(first.at(engine).position_median / last.at(engine).position_median) /
             std::log(h_ratio);
    };
    EXPECT_GT(order("smooth"), order("cpu-double"));
    // The picture row ran and counted pixels.
    EXPECT_GT(last.at("smooth").picture_pixels, 600u);
    EXPECT_GE(last.at("smooth").picture_within_0_5_deg, 0.0);
  }
}

TEST_F(Fidelity, OpenClReproducesTheCpuTable) {
  if (table_->opencl_device.empty()) GTEST_SKIP() << "no OpenCL platform";
  for (const bench::FidelityRow& r : table_->rows) {
    SCOPED_TRACE(r.space + " " + std::to_string(r.parameter));
    const bench::ErrorStats& cl = r.engines.at("opencl-float");
    const bench::ErrorStats& cf = r.engines.at("cpu-float");
    const bench::ErrorStats& cd = r.engines.at("cpu-double");
    // The same float arithmetic (no FMA contraction on either side): equal to rounding noise.
    EXPECT_NEAR(cl.position_median, cf.position_median, 1e-4 * cf.position_median);
    EXPECT_NEAR(cl.length_median, cf.length_median, 1e-4 * cf.length_median);
    EXPECT_EQ(cl.rays, cf.rays);
    // Against double: float noise (1e-7 relative per step) is far below the discretisation error.
    EXPECT_NEAR(cl.position_median, cd.position_median, 0.02 * cd.position_median);
    EXPECT_NEAR(cl.position_p95, cd.position_p95, 0.05 * cd.position_p95);
    EXPECT_NEAR(cl.length_median, cd.length_median, 0.02 * cd.length_median);
  }
}

TEST(FidelityTables, CarryEveryRowAndEngine) {
  // Its own tiny study (2 meshes, 40 rays), so this test does not pay for the fixture's.
  bench::FidelityOptions o;
  o.spaces = {"hypercone"};
  o.rays = 40;
  o.uniform["hypercone"] = {0.6, 0.35};
  o.tolerance["hypercone"] = {0.03};
  const bench::FidelityTable table = bench::run_fidelity_study(o);
  ASSERT_EQ(table.rows.size(), 3u);
  const nlohmann::json j = nlohmann::json::parse(bench::fidelity_json(table));
  ASSERT_EQ(j["rows"].size(), 3u);
  EXPECT_EQ(j["rows"][2]["series"], "tolerance");
  EXPECT_TRUE(j["rows"][0]["engines"]["cpu-double"].contains("direction_median_rad"));
  EXPECT_TRUE(j["rows"][0]["engines"].contains("cpu-double-matched-start"));
  EXPECT_GT(j["rows"][1]["order_position"].get<double>(), 0.0);
  const std::string md = bench::fidelity_markdown(table);
  EXPECT_NE(md.find("| hypercone | uniform | 0.6 |"), std::string::npos);
  EXPECT_NE(md.find("| hypercone | tolerance | 0.03 |"), std::string::npos);
}

TEST(FidelityDocs, GeneratedSectionIsReplacedAndTheRestKept) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "spacemesh_fidelity_section_test.md").string();
  std::filesystem::remove(path);
  bench::update_generated_section(path, "t", "# Title", "one\n");
  {
    std::ofstream add(path, std::ios::app);
    add << "hand-written notes\n";
  }
  bench::update_generated_section(path, "t", "# Title", "two\n");
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  EXPECT_NE(text.find("# Title"), std::string::npos);
  EXPECT_NE(text.find("two\n"), std::string::npos);
  EXPECT_EQ(text.find("one\n"), std::string::npos);
  EXPECT_NE(text.find("hand-written notes"), std::string::npos);
  std::filesystem::remove(path);
}

// The study's spaces and series are the registry's (meshing/spaces.h), not a list of its own.
TEST(FidelityRegistry, SpacesAndSeriesComeFromTheSpaceTable) {
  const std::vector<std::string> spaces = bench::FidelityOptions{}.spaces;
  EXPECT_EQ(spaces, spacemesh::spaces_with_radial_reference());
  ASSERT_FALSE(spaces.empty());
  for (const spacemesh::SpaceInfo& info : spacemesh::list_spaces()) {
    SCOPED_TRACE(info.name);
    const bool listed = std::find(spaces.begin(), spaces.end(), info.name) != spaces.end();
    EXPECT_EQ(listed, !info.fidelity.radial_reference.empty());
    if (!listed) {
      EXPECT_THROW(bench::default_uniform_series(info.name), std::invalid_argument);
      continue;
    }
    EXPECT_EQ(bench::default_uniform_series(info.name), info.fidelity.uniform_max_edges);
    EXPECT_EQ(bench::default_tolerance_series(info.name), info.fidelity.tolerances);
    EXPECT_EQ(bench::quick_uniform_series(info.name), info.fidelity.quick_uniform_max_edges);
    // Coarse to fine, with at least four resolutions, as the order estimate needs.
    for (const auto* series : {&info.fidelity.uniform_max_edges, &info.fidelity.tolerances,
                               &info.fidelity.quick_uniform_max_edges}) {
      EXPECT_GE(series->size(), 4u);
      EXPECT_TRUE(std::is_sorted(series->rbegin(), series->rend()));
    }
  }
}
