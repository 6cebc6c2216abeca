// `spacetrace bench closed-forms` on its quick series (one mesh per space): every ray starts and
// ends as it should, the flat 3-torus walks its straight lines to rounding, the curved spaces are
// within their documented coarse-mesh errors, and the table and JSON name every row.
#include "spacemesh/bench/closed_forms.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace spacemesh::test {
namespace {

TEST(ClosedForms, QuickStudyMeetsTheClosedForms) {
  bench::ClosedFormOptions options;
  options.quick = true;
  const bench::ClosedFormTable table = bench::run_closed_form_study(options);
  ASSERT_EQ(table.rows.size(), 4u);  // hyperbolic, spherical arcs, great circles, torus
  for (const bench::ClosedFormRow& row : table.rows) {
    EXPECT_EQ(row.failed, 0u) << row.space << " " << row.rays_kind;
    EXPECT_GT(row.rays, 0u);
  }
  const bench::ClosedFormRow &hyperbolic = table.rows[0], &arcs = table.rows[1],
                             &circles = table.rows[2], &torus = table.rows[3];
  EXPECT_EQ(hyperbolic.space, "hyperbolic");
  EXPECT_LT(hyperbolic.length_worst, 0.15);  // 0.117 at max_edge 1 (docs/fidelity.md)
  EXPECT_GT(hyperbolic.length_worst, 0);     // a coarse mesh is not exact
  EXPECT_EQ(arcs.space, "spherical");
  EXPECT_LT(arcs.end_worst, 0.25);  // 0.186 at max_edge 0.6
  EXPECT_LT(arcs.length_worst, 0.04);
  EXPECT_LT(circles.end_worst, 0.5);  // 0.374
  EXPECT_EQ(circles.length_worst, -1);
  EXPECT_EQ(torus.space, "torus3");
  EXPECT_LT(torus.end_worst, 1e-9);
  const std::string md = bench::closed_form_markdown(table);
  for (const char* name : {"| hyperbolic |", "| spherical |", "| torus3 |"})
    EXPECT_NE(md.find(name), std::string::npos) << name;
  const nlohmann::json j = nlohmann::json::parse(bench::closed_form_json(table));
  EXPECT_EQ(j["rows"].size(), 4u);
  EXPECT_TRUE(j["rows"][0]["end_worst"].is_null());
}

}  // namespace
}  // namespace spacemesh::test
