// TetGen's internal assertions (abort) become a clear message and exit status 1.
#include <gtest/gtest.h>

#include <cstdlib>

#include "spacemesh/meshing/tetrahedralize.h"

namespace spacemesh {
namespace {

// The unit cube as a PLC: 8 corners, 12 triangles.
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

TEST(TetgenAbort, AnAssertionInsideTetgenExitsWithAMessage) {
  // The refinement hook runs inside TetGen's call, so an abort() there stands for one of
  // TetGen's own failed assertions.
  TetgenOptions options;
  options.max_volume = 0.01;
  options.unsuitable = [](const Vec3&, const Vec3&, const Vec3&, const Vec3&) -> bool {
    std::abort();
  };
  EXPECT_EXIT(tetrahedralize_plc(unit_cube(), options, nullptr), ::testing::ExitedWithCode(1),
              "TetGen stopped on an internal assertion");
}

TEST(TetgenAbort, AbortOutsideTetgenIsLeftAlone) {
  // The handler is only installed while TetGen runs.
  TetgenOptions options;
  options.max_volume = 0.01;
  const SpaceMesh mesh = tetrahedralize_plc(unit_cube(), options, nullptr);
  EXPECT_GT(mesh.tets.size(), 100u);
  EXPECT_DEATH(std::abort(), "");
}

}  // namespace
}  // namespace spacemesh
