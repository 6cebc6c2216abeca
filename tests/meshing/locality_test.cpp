// reorder_tets_for_locality and parallel_for: what the speed work relies on.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <numeric>
#include <stdexcept>
#include <string>

#include "spacemesh/meshing/checks.h"
#include "spacemesh/meshing/recipes.h"
#include "spacemesh/meshing/space_mesh.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/util/parallel.h"

namespace spacemesh {
namespace {

GenerateResult unordered(const std::string& space) {
  SpaceSpec spec;
  spec.space = space;
  GenerateOptions options;
  options.quiet = true;
  options.run_checks = false;
  options.reorder_for_locality = false;
  return generate_space(spec, options);
}

// Mean |t - neighbour| over interior faces: small when neighbours are close in memory.
double mean_neighbour_distance(const SpaceMesh& m) {
  double sum = 0;
  size_t count = 0;
  for (size_t t = 0; t < m.tets.size(); ++t)
    for (int32_t n : m.neighbors[t])
      if (n >= 0) {
        sum += std::abs(static_cast<double>(n) - static_cast<double>(t));
        ++count;
      }
  return sum / static_cast<double>(count);
}

void expect_same_mesh_renumbered(const SpaceMesh& before, const SpaceMesh& after,
                                 const std::vector<int32_t>& order) {
  ASSERT_EQ(order.size(), before.tets.size());
  std::vector<int32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (size_t n = 0; n < sorted.size(); ++n) ASSERT_EQ(sorted[n], static_cast<int32_t>(n));
  std::vector<int32_t> new_index(order.size());
  for (size_t n = 0; n < order.size(); ++n) new_index[order[n]] = static_cast<int32_t>(n);
  for (size_t n = 0; n < order.size(); ++n) {
    EXPECT_EQ(after.tets[n], before.tets[order[n]]);
    for (int f = 0; f < 4; ++f) {
      const int32_t old_neighbour = before.neighbors[order[n]][f];
      EXPECT_EQ(after.neighbors[n][f],
                old_neighbour < 0 ? old_neighbour : new_index[old_neighbour]);
    }
  }
  // The stored neighbours are the ones a fresh computation finds.
  SpaceMesh recomputed = after;
  compute_neighbors(recomputed);
  EXPECT_EQ(recomputed.neighbors, after.neighbors);
  ASSERT_EQ(after.boundary_faces.size(), before.boundary_faces.size());
  for (const BoundaryFace& f : after.boundary_faces)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(f.vertices[k], after.tets[f.tet][kTetFaceVertices[f.local_face][k]]);
  EXPECT_EQ(after.chart, before.chart);  // vertices keep their numbers
}

TEST(Locality, MortonOrderRenumbersTetsConsistentlyAndBringsNeighboursCloser) {
  const GenerateResult r = unordered("blackhole");
  SpaceMesh m = r.mesh;
  const std::vector<int32_t> order = reorder_tets_for_locality(m);
  expect_same_mesh_renumbered(r.mesh, m, order);
  EXPECT_TRUE(check_mesh(m).passed()) << check_mesh(m).summary();
  // TetGen's own order is already partly local; the curve must still beat it clearly.
  EXPECT_LT(mean_neighbour_distance(m), 0.5 * mean_neighbour_distance(r.mesh));
}

TEST(Locality, PrismRecordFollowsTheTets) {
  const GenerateResult r = unordered("blackhole-extruded");
  ASSERT_EQ(r.mesh.prisms.tet_prism.size(), r.mesh.tets.size());
  SpaceMesh m = r.mesh;
  const std::vector<int32_t> order = reorder_tets_for_locality(m);
  expect_same_mesh_renumbered(r.mesh, m, order);
  for (size_t n = 0; n < order.size(); ++n)
    EXPECT_EQ(m.prisms.tet_prism[n], r.mesh.prisms.tet_prism[order[n]]);
  EXPECT_TRUE(check_mesh(m).passed()) << check_mesh(m).summary();
}

TEST(ParallelFor, VisitsEveryIndexOnce) {
  std::vector<std::atomic<int>> seen(100000);
  parallel_for(
      seen.size(), [&](size_t n) { ++seen[n]; }, 4, 1000);
  for (const auto& s : seen) ASSERT_EQ(s.load(), 1);
}

TEST(ParallelFor, ReportsTheErrorASerialLoopWouldReportFirst) {
  // Failures at 70000 and 20000 (in different blocks) and 20001: the serial first is 20000.
  for (unsigned threads : {1u, 2u, 4u, 7u}) {
    try {
      parallel_for(
          100000,
          [](size_t n) {
            if (n == 70000 || n == 20000 || n == 20001) throw std::runtime_error(std::to_string(n));
          },
          threads, 1000);
      FAIL() << "no error";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "20000") << threads << " threads";
    }
  }
}

}  // namespace
}  // namespace spacemesh
