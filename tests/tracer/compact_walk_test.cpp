// The compact layout (walk_compact.h: one record per tet, frames derived on the fly) against the
// twelve-record layout: every derived frame and cpair is the record's, and the flat walk on it
// gives the record walk's hits to float tolerance in float and to 1e-9 in double.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "space_fixtures.h"
#include "tracer_test_util.h"
#include "walk_compact_host.h"

namespace spacemesh::test {
namespace {

template <typename NS_base, typename NS_compact, typename Frame, typename Cpair>
void expect_frames_match(const PackedMesh& mesh, const std::vector<NS_compact>& tets,
                         double tolerance, const Frame& frame, const Cpair& cpair) {
  size_t far = 0, wrong_cpair = 0;
  for (size_t n = 0; n < mesh.bases.size(); ++n) {
    const PackedBase& b = mesh.bases[n];
    const auto f = frame(&tets[n / kBasesPerTet], static_cast<int32_t>(n % kBasesPerTet));
    const double scale = std::max({b.d, std::abs(b.g), b.h, std::abs(b.i), std::abs(b.j), b.k});
    const double expected[8] = {b.d, b.g, b.h, b.i, b.j, b.k, 1 / b.d, 1 / b.h};
    const double got[8] = {f.d, f.g, f.h, f.i, f.j, f.k, f.inv_d, f.inv_h};
    for (int k = 0; k < 8; ++k) {
      const double s = k < 6 ? scale : std::abs(expected[k]);
      if (std::abs(got[k] - expected[k]) > tolerance * s) {
        if (far == 0)
          ADD_FAILURE() << "base " << n << " field " << k << ": " << got[k] << " vs "
                        << expected[k];
        ++far;
      }
    }
    if (cpair(tets.data(), static_cast<int32_t>(n)) != b.cpair) ++wrong_cpair;
  }
  EXPECT_EQ(far, 0u);
  EXPECT_EQ(wrong_cpair, 0u);
}

TEST(CompactWalk, DerivedFramesAndLinksAreTheRecords) {
  for (const PackedMesh* mesh : {&wormhole_mesh()}) {
    const auto d = make_compact_tets<kernel_double::sm_tet_compact>(mesh->bases);
    expect_frames_match<kernel_double::sm_base>(
        *mesh, d, 1e-9, [](auto* t, int32_t s) { return kernel_double::sm_compact_frame(t, s); },
        [](auto* t, int32_t b) { return kernel_double::sm_compact_cpair(t, b); });
    const auto f = make_compact_tets<kernel_float::sm_tet_compact>(mesh->bases);
    expect_frames_match<kernel_float::sm_base>(
        *mesh, f, 2e-5, [](auto* t, int32_t s) { return kernel_float::sm_compact_frame(t, s); },
        [](auto* t, int32_t b) { return kernel_float::sm_compact_cpair(t, b); });
  }
}

// Hits of the record walk and the compact walk of one precision (K: KernelDouble/KernelFloat
// style namespace wrappers below) on the same rays.
template <typename Start, typename Hit, typename WalkRecords, typename WalkCompact>
void expect_same_hits(const PackedMesh& mesh, const std::vector<RayStart>& rays, double tolerance,
                      size_t allowed_mismatches, const WalkRecords& walk_records,
                      const WalkCompact& walk_compact) {
  using R = decltype(Start{}.u);
  size_t mismatches = 0, far = 0, boundary = 0;
  for (const RayStart& r : rays) {
    const Start s{static_cast<R>(r.position[0]),
                  static_cast<R>(r.position[1]),
                  static_cast<R>(r.position[2]),
                  static_cast<R>(r.direction[0]),
                  static_cast<R>(r.direction[1]),
                  static_cast<R>(r.direction[2]),
                  r.base,
                  0};
    const Hit a = walk_records(s);
    const Hit b = walk_compact(s);
    if (a.status != b.status || a.boundary != b.boundary) {
      ++mismatches;
      continue;
    }
    if (a.status != SM_STATUS_BOUNDARY) continue;
    ++boundary;
    const Vec4 pa = embedding_point(mesh, a.base, {a.u, a.v, a.w});
    const Vec4 pb = embedding_point(mesh, b.base, {b.u, b.v, b.w});
    if (distance(pa, pb) > tolerance || std::abs(a.length - b.length) > tolerance) ++far;
  }
  std::printf("compact vs records: %zu of %zu rays mismatched, %zu boundary hits, %zu far\n",
              mismatches, rays.size(), boundary, far);
  EXPECT_LE(mismatches, allowed_mismatches);
  EXPECT_EQ(far, 0u);
  EXPECT_GT(boundary, rays.size() * 9 / 10);
}

TEST(CompactWalk, WalksGiveTheRecordWalksHits) {
  const PackedMesh& mesh = wormhole_mesh();
  const std::vector<RayStart> rays = seeded_rays(mesh, 600, 0.3, 9.0, 47);
  const auto count = static_cast<int32_t>(mesh.bases.size());
  const int32_t* fb = mesh.face_boundary.data();
  {
    namespace k = kernel_double;
    const auto records = make_kernel_bases<k::sm_base>(mesh.bases);
    const auto tets = make_compact_tets<k::sm_tet_compact>(mesh.bases);
    expect_same_hits<k::sm_ray_start, k::sm_ray_hit>(
        mesh, rays, 1e-9, 0,
        [&](k::sm_ray_start s) { return k::sm_walk_ray(records.data(), fb, count, s, 20000); },
        [&](k::sm_ray_start s) {
          return k::sm_walk_ray_compact(tets.data(), fb, count, s, 20000);
        });
  }
  {
    // Float rounds differently along the two paths, so a ray that grazes an edge may leave
    // through the other face there, as float and double do (opencl_test's tolerance).
    namespace k = kernel_float;
    const auto records = make_kernel_bases<k::sm_base>(mesh.bases);
    const auto tets = make_compact_tets<k::sm_tet_compact>(mesh.bases);
    expect_same_hits<k::sm_ray_start, k::sm_ray_hit>(
        mesh, rays, 1e-3, rays.size() / 100,
        [&](k::sm_ray_start s) { return k::sm_walk_ray(records.data(), fb, count, s, 20000); },
        [&](k::sm_ray_start s) {
          return k::sm_walk_ray_compact(tets.data(), fb, count, s, 20000);
        });
  }
}

}  // namespace
}  // namespace spacemesh::test
