// The lane-group flat walk (walk_lanes.h: W rays in structure-of-arrays form, refilled from a
// queue) against the scalar walk (walk.h's sm_walk_ray): every hit equal in every bit, for 2, 4
// and 8 lanes, in double and float, in spaces whose rays end on a boundary (wormhole, black hole,
// slab), by length after many glued crossings (3-torus), by max_steps, and at a bad start.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>

#include "space_fixtures.h"
#include "spacemesh/tracer/backends.h"
#include "walk_lanes_host.h"

namespace spacemesh::test {
namespace {

struct StatusCounts {
  size_t boundary = 0, length = 0, max_steps = 0, degenerate = 0;
};

// Walks `rays` with W lanes and one by one in the instance NS (a traits struct below) and counts
// the hits that differ in any byte; `counts` gets the scalar walk's statuses.
template <typename NS, int W>
size_t differing_hits(const PackedMesh& mesh, const std::vector<RayStart>& rays, int32_t max_steps,
                      StatusCounts* counts) {
  using Start = typename NS::start;
  using Hit = typename NS::hit;
  const auto bases = make_kernel_bases<typename NS::base>(mesh.bases);
  const auto base_count = static_cast<int32_t>(bases.size());
  std::vector<Start> starts;
  for (const RayStart& r : rays) starts.push_back(make_kernel_start<Start>(r));
  std::vector<Hit> lanes(starts.size()), scalar(starts.size());
  NS::template walk_lanes<W>(bases.data(), mesh.face_boundary.data(), base_count, starts.data(),
                             lanes.data(), static_cast<int32_t>(starts.size()), max_steps);
  size_t differing = 0;
  for (size_t n = 0; n < starts.size(); ++n) {
    scalar[n] =
        NS::walk_ray(bases.data(), mesh.face_boundary.data(), base_count, starts[n], max_steps);
    if (std::memcmp(&lanes[n], &scalar[n], sizeof(Hit)) != 0) {
      if (differing == 0)
        ADD_FAILURE() << W << " lanes, ray " << n << ": status " << lanes[n].status << " vs "
                      << scalar[n].status << ", crossings " << lanes[n].crossings << " vs "
                      << scalar[n].crossings << ", length " << lanes[n].length << " vs "
                      << scalar[n].length;
      ++differing;
    }
    counts->boundary += scalar[n].status == SM_STATUS_BOUNDARY;
    counts->length += scalar[n].status == SM_STATUS_LENGTH;
    counts->max_steps += scalar[n].status == SM_STATUS_MAX_STEPS;
    counts->degenerate += scalar[n].status == SM_STATUS_DEGENERATE;
  }
  return differing;
}

#define SPACEMESH_LANES_NS(NAME, NS)                                                           \
  struct NAME {                                                                                \
    using base = NS::sm_base;                                                                  \
    using start = NS::sm_ray_start;                                                            \
    using hit = NS::sm_ray_hit;                                                                \
    template <int W>                                                                           \
    static void walk_lanes(const base* b, const int32_t* f, int32_t n, const start* s, hit* h, \
                           int32_t count, int32_t max_steps) {                                 \
      NS::sm_walk_rays_lanes<W>(b, f, n, s, h, count, max_steps);                              \
    }                                                                                          \
    static hit walk_ray(const base* b, const int32_t* f, int32_t n, start s, int32_t steps) {  \
      return NS::sm_walk_ray(b, f, n, s, steps);                                               \
    }                                                                                          \
  };
SPACEMESH_LANES_NS(Double, kernel_double)
SPACEMESH_LANES_NS(Float, kernel_float)
#undef SPACEMESH_LANES_NS

// Every lane count and precision on one ray set; returns the double walk's statuses.
StatusCounts expect_lanes_match(const PackedMesh& mesh, const std::vector<RayStart>& rays,
                                int32_t max_steps, const char* what) {
  StatusCounts counts, ignored;
  EXPECT_EQ((differing_hits<Double, 2>(mesh, rays, max_steps, &counts)), 0u) << what;
  EXPECT_EQ((differing_hits<Double, 4>(mesh, rays, max_steps, &ignored)), 0u) << what;
  EXPECT_EQ((differing_hits<Double, 8>(mesh, rays, max_steps, &ignored)), 0u) << what;
  EXPECT_EQ((differing_hits<Float, 4>(mesh, rays, max_steps, &ignored)), 0u) << what;
  EXPECT_EQ((differing_hits<Float, 8>(mesh, rays, max_steps, &ignored)), 0u) << what;
  std::printf(
      "%s, max_steps %d: %zu rays, %zu boundary, %zu length, %zu max_steps, %zu "
      "degenerate\n",
      what, max_steps, rays.size(), counts.boundary, counts.length, counts.max_steps,
      counts.degenerate);
  return counts;
}

TEST(LanesWalk, HitsAreTheScalarWalksBitForBit) {
  {
    std::vector<RayStart> rays = seeded_rays(wormhole_mesh(), 300, 0.3, 9.0, 11);
    // Rays that end at their start, in the queue between the others: a bad base.
    for (size_t n : {0, 7, 150}) rays[n].base = -3;
    ASSERT_GT(wormhole_mesh().bases.size(), 12u * 37u * 40u);
    // Rays from a tet's centroid straight at one of its vertices: their first exit selection
    // meets three faces at exactly the same parameter, a tie that the fixed face order breaks.
    for (int32_t tet = 0; tet < 40; ++tet) {
      RayStart at_vertex;
      at_vertex.base = 12 * 37 * tet + tet % 12;
      at_vertex.position = {0.25, 0.25, 0.25};
      at_vertex.direction =
          tet % 2 ? std::array<double, 3>{-1, -1, -1} : std::array<double, 3>{3, -1, -1};
      rays.insert(rays.begin() + 5 * tet, at_vertex);
    }
    const StatusCounts c = expect_lanes_match(wormhole_mesh(), rays, 20000, "wormhole");
    EXPECT_GT(c.boundary, 280u);
    EXPECT_EQ(c.degenerate, 3u);
    // max_steps cuts most rays short, so lanes end and refill at every few steps.
    const StatusCounts cut = expect_lanes_match(wormhole_mesh(), rays, 9, "wormhole");
    EXPECT_GT(cut.max_steps, 180u);
    // max_steps 0: every ray ends at its start.
    const StatusCounts none = expect_lanes_match(wormhole_mesh(), rays, 0, "wormhole");
    EXPECT_EQ(none.max_steps, 337u);
  }
  {
    const StatusCounts c = expect_lanes_match(
        blackhole_mesh(), seeded_rays(blackhole_mesh(), 300, 1.5, 9.0, 12), 20000, "black hole");
    EXPECT_GT(c.boundary, 250u);
  }
  {
    // Every face glued: each ray ends by length, inside a tet, after many crossings.
    const PackedMesh torus = periodic_packed("xyz");
    const StatusCounts c =
        expect_lanes_match(torus, box_rays(torus, 150, 3.5, 13), 100000, "3-torus");
    EXPECT_EQ(c.length, 150u);
  }
  {
    const PackedMesh slab = periodic_packed("x");
    const StatusCounts c = expect_lanes_match(slab, box_rays(slab, 150, 0, 14), 100000, "slab");
    EXPECT_EQ(c.boundary, 150u);
  }
}

// Queues shorter than a group, as long, and one longer: the lanes that never fill, the tail that
// finishes one ray at a time, and an empty queue.
TEST(LanesWalk, EveryQueueLengthAroundTheGroupSize) {
  const std::vector<RayStart> all = seeded_rays(wormhole_mesh(), 20, 0.3, 9.0, 15);
  for (size_t count = 0; count <= 17; ++count) {
    const std::vector<RayStart> rays(all.begin(), all.begin() + static_cast<long>(count));
    StatusCounts counts;
    EXPECT_EQ((differing_hits<Double, 8>(wormhole_mesh(), rays, 20000, &counts)), 0u) << count;
    EXPECT_EQ((differing_hits<Double, 4>(wormhole_mesh(), rays, 20000, &counts)), 0u) << count;
  }
}

// The CPU walker with its SIMD lane groups (CpuSimd::kAuto, where the CPU has a target) against
// the same walker kept scalar: every RayHit field equal, on one thread and on all, in a space with
// boundary exits and one whose rays end by length. Where the CPU has no target the two walkers
// are the same scalar walk, and the test says so.
TEST(LanesWalk, CpuWalkerSimdLanesGiveTheScalarHits) {
  const PackedMesh torus = periodic_packed("xyz");
  const std::pair<const PackedMesh*, std::vector<RayStart>> cases[] = {
      {&wormhole_mesh(), seeded_rays(wormhole_mesh(), 1500, 0.3, 9.0, 21)},
      {&torus, box_rays(torus, 600, 3.5, 22)}};
  for (const auto& [mesh, rays] : cases) {
    for (unsigned threads : {1u, 0u}) {
      const auto scalar = make_cpu_walker(*mesh, Precision::kDouble, threads, GeodesicModel::kFlat,
                                          0, WalkLayout::kBases, CpuSimd::kOff);
      const auto lanes = make_cpu_walker(*mesh, Precision::kDouble, threads);
      EXPECT_EQ(scalar->description().find("SIMD"), std::string::npos);
      if (lanes->description().find("SIMD lanes") == std::string::npos)
        std::printf("no SIMD target on this CPU: %s\n", lanes->description().c_str());
      const std::vector<RayHit> a = scalar->walk(rays, 100000);
      const std::vector<RayHit> b = lanes->walk(rays, 100000);
      size_t differing = 0;
      for (size_t n = 0; n < rays.size(); ++n) {
        const RayHit& x = a[n];
        const RayHit& y = b[n];
        if (x.status != y.status || x.base != y.base || x.position != y.position ||
            x.direction != y.direction || x.length != y.length || x.crossings != y.crossings ||
            x.steps != y.steps || x.boundary_id != y.boundary_id || x.object != y.object)
          ++differing;
      }
      EXPECT_EQ(differing, 0u) << lanes->description();
    }
  }
  // The float walker and the smooth model stay scalar, and say nothing of lanes.
  EXPECT_EQ(make_cpu_walker(wormhole_mesh(), Precision::kFloat, 1)->description().find("SIMD"),
            std::string::npos);
  EXPECT_EQ(make_cpu_walker(wormhole_mesh(), Precision::kDouble, 1, GeodesicModel::kSmooth)
                ->description()
                .find("SIMD"),
            std::string::npos);
}

}  // namespace
}  // namespace spacemesh::test
