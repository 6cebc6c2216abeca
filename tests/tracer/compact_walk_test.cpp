// The compact layout (walk_compact.h: one record per tet, frames derived on the fly) against the
// twelve-record layout: every derived frame and cpair is the record's, and the flat walk on it
// gives the record walk's hits to float tolerance in float and to 1e-9 in double.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "space_fixtures.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/tracer/backends.h"
#include "spacemesh/tracer/footprint.h"
#include "spacemesh/util/error.h"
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
                  0,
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

// The CPU walker in both layouts (WalkLayout, make_cpu_walker): the same hit for every ray, to
// 1e-12 in double, in the black hole, the wormhole (boundary exits), the flat 3-torus (every face
// glued, rays ended by length) and the periodic slab (glued along x, boundary elsewhere;
// space_fixtures.h's periodic_packed and box_rays).
struct LayoutCounts {
  size_t boundary = 0, length = 0, crossings = 0;
};

LayoutCounts expect_layouts_agree(const PackedMesh& mesh, const std::vector<RayStart>& rays,
                                  const char* what) {
  const auto bases = make_cpu_walker(mesh, Precision::kDouble, 0);
  const auto compact =
      make_cpu_walker(mesh, Precision::kDouble, 0, GeodesicModel::kFlat, 0, WalkLayout::kCompact);
  EXPECT_NE(compact->description().find("compact layout"), std::string::npos);
  const std::vector<RayHit> a = bases->walk(rays, 100000);
  const std::vector<RayHit> b = compact->walk(rays, 100000);
  LayoutCounts counts;
  size_t wrong = 0;
  double worst = 0;
  for (size_t n = 0; n < rays.size(); ++n) {
    const RayHit& x = a[n];
    const RayHit& y = b[n];
    // The exit point in R^4, the unit exit tangent and the length: what a caller reads off a hit.
    double far = distance(embedding_point(mesh, x.base, x.position),
                          embedding_point(mesh, y.base, y.position));
    far = std::max(far,
                   distance(exit_direction(mesh, x).embedding, exit_direction(mesh, y).embedding));
    far = std::max(far, std::abs(x.length - y.length) / std::max(1.0, x.length));
    worst = std::max(worst, far);
    if (x.status != y.status || x.base != y.base || x.boundary_id != y.boundary_id ||
        x.crossings != y.crossings || x.steps != y.steps || !(far <= 1e-12)) {
      if (wrong == 0)
        ADD_FAILURE() << what << " ray " << n << ": bases " << ray_status_name(x.status) << " base "
                      << x.base << " length " << x.length << ", compact "
                      << ray_status_name(y.status) << " base " << y.base << " length " << y.length
                      << " (largest difference " << far << ")";
      ++wrong;
    }
    counts.boundary += x.status == RayStatus::kBoundary;
    counts.length += x.status == RayStatus::kLength;
    counts.crossings += static_cast<size_t>(x.crossings);
  }
  std::printf("%s: %zu rays, %zu boundary, %zu by length, %zu crossings, worst difference %.3g\n",
              what, rays.size(), counts.boundary, counts.length, counts.crossings, worst);
  EXPECT_EQ(wrong, 0u) << what;
  return counts;
}

TEST(CompactLayout, CpuWalkerGivesTheBasesWalkersHitsInEverySpace) {
  {
    const LayoutCounts c = expect_layouts_agree(
        wormhole_mesh(), seeded_rays(wormhole_mesh(), 250, 0.3, 9.0, 5), "wormhole");
    EXPECT_GT(c.boundary, 225u);  // the rays leave through the mouths
  }
  {
    const LayoutCounts c = expect_layouts_agree(
        blackhole_mesh(), seeded_rays(blackhole_mesh(), 250, 1.5, 9.0, 6), "black hole");
    EXPECT_GT(c.boundary, 225u);
  }
  {
    // Every face glued: no boundary, so each ray ends by length after many glued crossings.
    const PackedMesh torus = periodic_packed("xyz");
    const LayoutCounts c = expect_layouts_agree(torus, box_rays(torus, 200, 3.5, 7), "3-torus");
    EXPECT_EQ(c.length, 200u);
    EXPECT_GT(c.crossings, 200u * 20u);
  }
  {
    const PackedMesh slab = periodic_packed("x");
    const LayoutCounts c = expect_layouts_agree(slab, box_rays(slab, 200, 0, 8), "slab");
    EXPECT_EQ(c.boundary, 200u);
  }
}

TEST(CompactLayout, RefusesWhatItCannotWalk) {
  const PackedMesh& mesh = wormhole_mesh();
  for (GeodesicModel model : {GeodesicModel::kSmooth, GeodesicModel::kSmoothUnlifted}) {
    try {
      make_cpu_walker(mesh, Precision::kDouble, 1, model, 0, WalkLayout::kCompact);
      ADD_FAILURE() << "the compact layout took a smooth model";
    } catch (const Error& e) {
      const std::string message = e.what();
      EXPECT_EQ(e.kind(), ErrorKind::kUsage);
      EXPECT_NE(message.find("layout compact"), std::string::npos) << message;
      EXPECT_NE(message.find(std::string("geodesics ") + geodesic_model_name(model)),
                std::string::npos)
          << message;
    }
  }
  EXPECT_THROW(
      walk_footprint(mesh, Precision::kDouble, GeodesicModel::kSmooth, WalkLayout::kCompact),
      Error);
  // Objects: the object walk reads the bases records.
  const auto compact =
      make_cpu_walker(mesh, Precision::kDouble, 1, GeodesicModel::kFlat, 0, WalkLayout::kCompact);
  SceneObject ball;
  ball.name = "ball";
  ball.center = {5, 0, 0};
  ball.radius = 0.5;
  const auto index = std::make_shared<const ObjectIndex>(index_objects(mesh, {ball}));
  try {
    compact->set_objects(index);
    ADD_FAILURE() << "the compact layout took objects";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("layout compact"), std::string::npos) << e.what();
  }
  compact->set_objects(nullptr);  // none is fine
  // OpenCL has the compact layout too (opencl_test checks its hits), so auto picks a device as
  // for the bases, and either backend says which layout it walks.
  DeviceSpec opencl;
  opencl.kind = DeviceSpec::Kind::kOpenCl;
  if (walker_backend("opencl").built && !list_opencl_devices().empty()) {
    const auto device =
        make_walker(mesh, opencl, std::nullopt, {}, GeodesicModel::kFlat, WalkLayout::kCompact);
    EXPECT_NE(device->description().find("OpenCL"), std::string::npos) << device->description();
    EXPECT_NE(device->description().find("compact layout"), std::string::npos)
        << device->description();
    EXPECT_THROW(
        make_walker(mesh, opencl, std::nullopt, {}, GeodesicModel::kSmooth, WalkLayout::kCompact),
        Error);
  }
  const auto automatic =
      make_walker(mesh, DeviceSpec{}, std::nullopt, {}, GeodesicModel::kFlat, WalkLayout::kCompact);
  EXPECT_NE(automatic->description().find("compact layout"), std::string::npos);
  // A mesh whose face links do not follow cpair(next(s)) = prev(cpair(s)) cannot be held by one
  // link per face, and is refused by name rather than walked wrong.
  PackedMesh odd = mesh;
  for (size_t n = 0; n < odd.bases.size(); ++n)
    if (n % 3 == 1 && odd.bases[n].cpair >= 0) {
      odd.bases[n].cpair = kernel_double::sm_next(odd.bases[n].cpair);
      try {
        make_cpu_walker(odd, Precision::kDouble, 1, GeodesicModel::kFlat, 0, WalkLayout::kCompact);
        ADD_FAILURE() << "the compact layout took a mesh it cannot hold";
      } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("base " + std::to_string(n) + " links"),
                  std::string::npos)
            << e.what();
      }
      break;
    }
  EXPECT_EQ(parse_walk_layout("compact"), WalkLayout::kCompact);
  EXPECT_EQ(parse_walk_layout("bases"), WalkLayout::kBases);
  EXPECT_THROW(parse_walk_layout("records"), Error);
}

TEST(CompactLayout, FootprintIsOneRecordPerTet) {
  const PackedMesh& mesh = wormhole_mesh();
  EXPECT_EQ(
      walk_footprint(mesh, Precision::kDouble, GeodesicModel::kFlat, WalkLayout::kCompact).total(),
      176.0 + 16.0);
  EXPECT_EQ(
      walk_footprint(mesh, Precision::kFloat, GeodesicModel::kFlat, WalkLayout::kCompact).total(),
      96.0 + 16.0);
  EXPECT_EQ(walk_footprint(mesh, Precision::kDouble).total(), 12 * 80.0 + 16.0);
}

}  // namespace
}  // namespace spacemesh::test
