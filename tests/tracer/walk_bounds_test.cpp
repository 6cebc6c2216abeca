// The walk kernel's debug bounds assertions (SM_BOUNDS_CHECKS, walk_common.h), on a corrupt but
// plausible mesh: every number finite and every index an int, one cpair pointing past the end.
// This file instantiates walk.h itself, in its own namespace and with the assertions on, so the
// test does not depend on how the library was configured (SPACEMESH_KERNEL_BOUNDS_CHECKS).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

#include "spacemesh/io/bases_file.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/util/error.h"
#include "test_meshes.h"

#ifndef SM_BOUNDS_CHECKS
#define SM_BOUNDS_CHECKS
#endif
#include "kernel_records.h"
#include "walk_common.h"
namespace spacemesh::test::checked {
#define SM_REAL double
#include "walk.h"
#undef SM_REAL
}  // namespace spacemesh::test::checked

namespace spacemesh::test {
namespace {

namespace C = checked;

std::vector<C::sm_base> checked_bases(const PackedMesh& mesh) {
  return make_kernel_bases<C::sm_base>(mesh.bases);
}

struct CorruptSlab {
  PackedMesh mesh = pack_bases(grid_mesh({0, 0, 0}, {8, 1, 1}, {8, 1, 1}));
  C::sm_ray_start start{};
  int32_t crossed_base = -1;  // a base whose face the ray below crosses

  CorruptSlab() {
    // A ray along +x from the first cell; its path crosses the face between cells 0 and 1.
    const PointLocator locator(mesh);
    const RayStart ray = chart_ray(mesh, locator, {0.5, 0.41, 0.37}, {1, 0.01, 0.02}).value();
    start = {ray.position[0],
             ray.position[1],
             ray.position[2],
             ray.direction[0],
             ray.direction[1],
             ray.direction[2],
             ray.base,
             0,
             0};
    auto bases = checked_bases(mesh);
    C::sm_ray walk;
    C::sm_ray_init(&walk, start, static_cast<int32_t>(bases.size()));
    // The first interior face the ray crosses: the base it stands in right after the passage,
    // seen from the side it came from, is the cpair of the base it just left.
    C::sm_walk_step(bases.data(), mesh.face_boundary.data(), &walk);
    while (walk.status == SM_STATUS_RUNNING && walk.crossings == 0)
      C::sm_walk_step(bases.data(), mesh.face_boundary.data(), &walk);
    if (walk.crossings == 1) crossed_base = bases[walk.base].cpair;
  }
};

TEST(WalkBoundsChecks, UncorruptedMeshWalksToTheFarEnd) {
  CorruptSlab slab;
  ASSERT_GE(slab.crossed_base, 0);
  const auto bases = checked_bases(slab.mesh);
  const C::sm_ray_hit hit = C::sm_walk_ray(bases.data(), slab.mesh.face_boundary.data(),
                                           static_cast<int32_t>(bases.size()), slab.start, 1000);
  EXPECT_EQ(hit.status, SM_STATUS_BOUNDARY);
  EXPECT_GE(hit.crossings, 7);  // eight cells along x
}

TEST(WalkBoundsChecks, CpairPastTheEndAbortsAtTheRead) {
  CorruptSlab slab;
  ASSERT_GE(slab.crossed_base, 0);
  auto bases = checked_bases(slab.mesh);
  const int32_t count = static_cast<int32_t>(bases.size());
  bases[slab.crossed_base].cpair = count + 12;  // plausible: a tet index just past the end
  EXPECT_DEATH(
      C::sm_walk_ray(bases.data(), slab.mesh.face_boundary.data(), count, slab.start, 1000),
      "walk kernel bounds check: cpair " + std::to_string(count + 12) + " outside \\[0, " +
          std::to_string(count) + "\\)");
}

TEST(WalkBoundsChecks, NegativeStartIsDegenerateNotARead) {
  CorruptSlab slab;
  const auto bases = checked_bases(slab.mesh);
  C::sm_ray_start start = slab.start;
  start.base = -3;
  const C::sm_ray_hit hit = C::sm_walk_ray(bases.data(), slab.mesh.face_boundary.data(),
                                           static_cast<int32_t>(bases.size()), start, 1000);
  EXPECT_EQ(hit.status, SM_STATUS_DEGENERATE);
  EXPECT_EQ(hit.steps, 0);
}

// The same corruption never reaches a kernel through the loader: the file is refused.
TEST(WalkBoundsChecks, TheLoaderRefusesTheSameCorruption) {
  CorruptSlab slab;
  ASSERT_GE(slab.crossed_base, 0);
  PackedMesh corrupt = slab.mesh;
  corrupt.bases[slab.crossed_base].cpair = static_cast<int32_t>(corrupt.bases.size()) + 12;
  try {
    validate_packed_mesh(corrupt, "corrupt.bases");
    FAIL() << "validate_packed_mesh accepted a cpair past the end";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("corrupt.bases"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cpair"), std::string::npos) << e.what();
  }
  const auto path = std::filesystem::temp_directory_path() / "spacemesh_corrupt_cpair.bases";
  write_bases_file(slab.mesh, path.string());  // the valid mesh round-trips
  EXPECT_NO_THROW(read_bases_file(path.string()));
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace spacemesh::test
