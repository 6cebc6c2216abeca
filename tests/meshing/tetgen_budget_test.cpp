// TetGen's point budget (-S): a refinement that would pass a memory bound ends with the mesh it
// has, and says so, instead of growing without limit.
#include <gtest/gtest.h>

#include "spacemesh/meshing/tetrahedralize.h"

namespace spacemesh {
namespace {

Plc unit_cube() {
  Plc plc;
  for (int n = 0; n < 8; ++n)
    plc.points.push_back({double(n & 1), double(n >> 1 & 1), double(n >> 2)});
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    plc.facets.push_back({q[0], q[1], q[2]});
    plc.facets.push_back({q[0], q[2], q[3]});
  }
  plc.facet_boundary.assign(plc.facets.size(), 0);
  return plc;
}

TEST(TetgenBudget, RefinementStopsAtThePointBudget) {
  // max_volume 1e-7 alone would ask for about 2e7 tets.
  TetgenOptions options;
  options.max_volume = 1e-7;
  options.max_added_points = 2000;
  TetgenStats stats;
  const SpaceMesh mesh = tetrahedralize_plc(unit_cube(), options, &stats);
  EXPECT_TRUE(stats.point_budget_reached);
  EXPECT_LE(mesh.chart.size(), 8u + 2000u);
  EXPECT_GT(stats.seconds, 0);
}

TEST(TetgenBudget, AMeshWithinItsBudgetIsNotFlagged) {
  TetgenOptions options;
  options.max_volume = 0.01;
  options.max_added_points = 100000;
  TetgenStats stats;
  const SpaceMesh mesh = tetrahedralize_plc(unit_cube(), options, &stats);
  EXPECT_FALSE(stats.point_budget_reached);
  EXPECT_GT(mesh.tets.size(), 100u);
}

TEST(TetgenBudget, RefineMeshKeepsTheBudget) {
  TetgenOptions coarse;
  coarse.max_volume = 0.1;
  const SpaceMesh start = tetrahedralize_plc(unit_cube(), coarse, nullptr);
  TetgenOptions options;
  options.max_volume = 1e-7;
  options.max_added_points = 500;
  TetgenStats stats;
  const SpaceMesh refined = refine_mesh(start, {}, options, &stats);
  EXPECT_TRUE(stats.point_budget_reached);
  // TetGen may add a few more than asked (up to the input's boundary points; see refine_mesh).
  EXPECT_LE(refined.chart.size(), 2 * start.chart.size() + 500u);
  // Within a generous budget the refinement finishes and is not flagged.
  options.max_added_points = 1000000;
  options.max_volume = 0.001;
  const SpaceMesh finished = refine_mesh(start, {}, options, &stats);
  EXPECT_FALSE(stats.point_budget_reached);
  EXPECT_GT(finished.tets.size(), start.tets.size());
}

}  // namespace
}  // namespace spacemesh
