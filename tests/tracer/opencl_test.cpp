// The OpenCL kernel (PoCL here) against the CPU reference on 12k seeded rays each in the black
// hole and the wormhole: the same statuses and hits within 1e-4 (float device vs the host's float
// build of the same kernel, and double vs double to 1e-9), in the flat walk and the smooth and
// smooth-quadratic models (double: flat and smooth-quadratic). Skips only where no OpenCL platform
// exists at all.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "space_fixtures.h"
#include "spacemesh/tracer/backends.h"
#include "spacemesh/util/error.h"
#include "test_meshes.h"
#include "tracer_test_util.h"

namespace spacemesh::test {
namespace {

struct Comparison {
  size_t status_mismatches = 0;
  size_t far_hits = 0;  // boundary hits more than the tolerance apart in R^4 (10x for directions)
  double max_distance = 0;
};

Comparison compare(const PackedMesh& mesh, const std::vector<RayHit>& a,
                   const std::vector<RayHit>& b, double tolerance) {
  Comparison c;
  for (size_t n = 0; n < a.size(); ++n) {
    if (a[n].status != b[n].status) {
      ++c.status_mismatches;
      continue;
    }
    if (a[n].status != RayStatus::kBoundary) continue;
    EXPECT_EQ(a[n].boundary_id, b[n].boundary_id);
    const double d = distance(embedding_point(mesh, a[n].base, a[n].position),
                              embedding_point(mesh, b[n].base, b[n].position));
    const double dc = distance(chart_point(mesh, a[n].base, a[n].position),
                               chart_point(mesh, b[n].base, b[n].position));
    // The exit direction comes back from the device too (sm_ray_hit's du, dv, dw).
    const double dd =
        distance(exit_direction(mesh, a[n]).embedding, exit_direction(mesh, b[n]).embedding);
    c.max_distance = std::max({c.max_distance, d, dc, dd});
    if (d > tolerance || dc > tolerance || dd > 10 * tolerance ||
        std::abs(a[n].length - b[n].length) > tolerance)
      ++c.far_hits;
  }
  return c;
}

// Every walk here is cut off at this many steps, far more than any of the rays needs.
constexpr int32_t kMaxSteps = 20000;

// The walk kernel built for the first OpenCL device, and the host's build of the same walk, with
// the same settings.
std::unique_ptr<Walker> device_walker(const PackedMesh& mesh, Precision precision,
                                      GeodesicModel model = GeodesicModel::kFlat,
                                      WalkLayout layout = WalkLayout::kBases,
                                      int rays_in_flight = 0) {
  return make_opencl_walker(mesh, 0, 0, precision, std::nullopt, model, rays_in_flight, layout);
}

std::unique_ptr<Walker> host_walker(const PackedMesh& mesh, Precision precision,
                                    GeodesicModel model = GeodesicModel::kFlat,
                                    WalkLayout layout = WalkLayout::kBases) {
  return make_cpu_walker(mesh, precision, 0, model, 0, layout);
}

// Prints how the device's hits compare with the host's under `label`, and expects the same
// statuses and every hit within `tolerance` (see compare).
void expect_same_hits(const PackedMesh& mesh, const std::vector<RayHit>& device,
                      const std::vector<RayHit>& host, double tolerance, const std::string& label) {
  const Comparison c = compare(mesh, device, host, tolerance);
  std::printf("%s: %zu status mismatches, %zu far hits, max %.3g\n", label.c_str(),
              c.status_mismatches, c.far_hits, c.max_distance);
  EXPECT_EQ(c.status_mismatches, 0u) << label;
  EXPECT_EQ(c.far_hits, 0u) << label;
}

bool first_device_has_fp64() {
  return list_opencl_devices()[0].has_fp64;
}

// The unit cube in 2 x 2 x 2 cells, for the tests that need a mesh but walk no rays.
PackedMesh unit_cube_grid() {
  return pack_bases(grid_mesh({0, 0, 0}, {1, 1, 1}, {2, 2, 2}));
}

// The tests skip, rather than fail, where no OpenCL platform exists at all.
class OpenCl : public ::testing::Test {
 protected:
  void SetUp() override {
    if (list_opencl_devices().empty()) GTEST_SKIP() << "no OpenCL platform on this machine";
  }
};

// The black hole's and the wormhole's seeded rays, by the parameter.
class OpenClAgainstCpu : public OpenCl, public ::testing::WithParamInterface<std::string> {
 protected:
  const PackedMesh& mesh() const {
    return GetParam() == "blackhole" ? blackhole_mesh() : wormhole_mesh();
  }
  std::vector<RayStart> rays() const {
    return GetParam() == "blackhole" ? seeded_rays(mesh(), 12000, 1.2, 9.5, 41)
                                     : seeded_rays(mesh(), 12000, 0.3, 9.0, 43);
  }
  // The space's name, then what is compared, for the printed comparisons.
  std::string label(const std::string& what) const { return GetParam() + " " + what; }
};

TEST_P(OpenClAgainstCpu, FloatKernelMatchesTheFloatCpuBuild) {
  const auto starts = rays();
  expect_same_hits(mesh(), device_walker(mesh(), Precision::kFloat)->walk(starts, kMaxSteps),
                   host_walker(mesh(), Precision::kFloat)->walk(starts, kMaxSteps), 1e-4,
                   label("float OpenCL vs float CPU"));
}

// Float against double cannot agree on every ray: the mesh's curvature sits on its edges, so a
// ray that passes within float resolution (~1e-5 of a tet) of an edge may go round the other
// side in float and then diverge like any ray near a conical singularity. We measured 1-2 such
// rays in 12000; more than 0.2% would mean a real precision problem.
TEST_P(OpenClAgainstCpu, FloatKernelMatchesTheDoubleReferenceExceptNearEdges) {
  const auto starts = rays();
  const auto device = device_walker(mesh(), Precision::kFloat)->walk(starts, kMaxSteps);
  const auto reference = host_walker(mesh(), Precision::kDouble)->walk(starts, kMaxSteps);
  const Comparison c = compare(mesh(), device, reference, 1e-4);
  std::printf("%s float OpenCL vs double CPU: %zu status mismatches, %zu far hits, max %.3g\n",
              GetParam().c_str(), c.status_mismatches, c.far_hits, c.max_distance);
  EXPECT_EQ(c.status_mismatches, 0u);
  EXPECT_LE(c.far_hits, starts.size() / 500);
}

TEST_P(OpenClAgainstCpu, DoubleKernelMatchesTheDoubleReference) {
  if (!first_device_has_fp64()) GTEST_SKIP() << "device has no cl_khr_fp64";
  const auto starts = rays();
  expect_same_hits(mesh(), device_walker(mesh(), Precision::kDouble)->walk(starts, kMaxSteps),
                   host_walker(mesh(), Precision::kDouble)->walk(starts, kMaxSteps), 1e-9,
                   label("double OpenCL vs double CPU"));
}

// The compact layout (walk_compact.h, walk.cl's sm_walk_rays_compact) on the device in float:
// the host's float build of the same compact walk to 1e-4 with the same statuses (bit for bit on
// PoCL), and the double records walk with the same statuses and exits within 1e-3, as
// CompactWalk holds the host's float compact walk to. It fails when the kernel reverses the
// cpair turn (sm_compact_cpair) or the host packs a record field wrong.
TEST_P(OpenClAgainstCpu, CompactFloatKernelMatchesTheFloatCpuBuildAndTheDoubleRecords) {
  const auto starts = rays();
  const auto walker =
      device_walker(mesh(), Precision::kFloat, GeodesicModel::kFlat, WalkLayout::kCompact);
  EXPECT_NE(walker->description().find("compact layout"), std::string::npos)
      << walker->description();
  const auto device = walker->walk(starts, kMaxSteps);
  const auto host =
      host_walker(mesh(), Precision::kFloat, GeodesicModel::kFlat, WalkLayout::kCompact)
          ->walk(starts, kMaxSteps);
  const std::string compact_pair = label("compact float OpenCL vs compact float CPU");
  expect_same_hits(mesh(), device, host, 1e-4, compact_pair);
  size_t identical = 0;
  for (size_t n = 0; n < device.size(); ++n)
    identical += device[n].status == host[n].status && device[n].base == host[n].base &&
                 device[n].steps == host[n].steps && device[n].position == host[n].position &&
                 device[n].length == host[n].length;
  std::printf("%s: %zu of %zu hits bit-identical\n", compact_pair.c_str(), identical,
              device.size());
  // PoCL compiles the shared C subset as the host does (correctly rounded division and sqrt, no
  // contraction the host lacks), and every hit here is the host's bit for bit; another device may
  // fuse multiply-adds, which the 1e-4 above allows.
  if (list_opencl_devices()[0].platform_name.find("Portable Computing Language") !=
      std::string::npos) {
    EXPECT_EQ(identical, device.size());
  }
  const auto records = host_walker(mesh(), Precision::kDouble)->walk(starts, kMaxSteps);
  const Comparison reference = compare(mesh(), device, records, 1e-3);
  std::printf(
      "%s compact float OpenCL vs double records CPU: %zu status mismatches, %zu far hits "
      "at 1e-3, max %.3g\n",
      GetParam().c_str(), reference.status_mismatches, reference.far_hits, reference.max_distance);
  EXPECT_EQ(reference.status_mismatches, 0u);
  // As the records' float walk against double (above): a ray that grazes an edge may go round
  // the other side of it in float.
  EXPECT_LE(reference.far_hits, starts.size() / 500);
  const RayStatusCounts counts(device);
  EXPECT_GT(counts[RayStatus::kBoundary], starts.size() * 9 / 10);
}

// In double, where the device has cl_khr_fp64, the compact kernel gives the CPU walker's double
// compact hits to 1e-9 (the same code in the same precision).
TEST_P(OpenClAgainstCpu, CompactDoubleKernelMatchesTheDoubleCpuBuild) {
  if (!first_device_has_fp64()) GTEST_SKIP() << "device has no cl_khr_fp64";
  const auto starts = rays();
  const auto device =
      device_walker(mesh(), Precision::kDouble, GeodesicModel::kFlat, WalkLayout::kCompact)
          ->walk(starts, kMaxSteps);
  const auto host =
      host_walker(mesh(), Precision::kDouble, GeodesicModel::kFlat, WalkLayout::kCompact)
          ->walk(starts, kMaxSteps);
  expect_same_hits(mesh(), device, host, 1e-9,
                   label("compact double OpenCL vs compact double CPU"));
  EXPECT_GT(RayStatusCounts(device)[RayStatus::kBoundary], starts.size() * 9 / 10);
}

// The smooth models on the device against the host's builds of the same code: agreement to
// 1e-4 with the host's float build, and the float device within 1e-4 of the double reference on
// the rays whose exit float rounding cannot move (below).
void expect_float_device_matches_float_host(const PackedMesh& mesh,
                                            const std::vector<RayStart>& starts,
                                            GeodesicModel model, const std::string& space) {
  expect_same_hits(mesh, device_walker(mesh, Precision::kFloat, model)->walk(starts, kMaxSteps),
                   host_walker(mesh, Precision::kFloat, model)->walk(starts, kMaxSteps), 1e-4,
                   space + " " + geodesic_model_name(model) + " float OpenCL vs float CPU");
}

TEST_P(OpenClAgainstCpu, SmoothFloatKernelMatchesTheFloatCpuBuild) {
  expect_float_device_matches_float_host(mesh(), rays(), GeodesicModel::kSmooth, GetParam());
}

// The quadratic-normal model (walk_smooth_quadratic.h) runs the same code on the device.
TEST_P(OpenClAgainstCpu, SmoothQuadraticFloatKernelMatchesTheFloatCpuBuild) {
  expect_float_device_matches_float_host(mesh(), rays(), GeodesicModel::kSmoothQuadratic,
                                         GetParam());
}

// Smooth geodesics of the black hole and the wormhole diverge from their neighbours as the smooth
// space does (negative curvature near the throat), where the flat walk's neighbours stay together
// until they straddle an edge. So float rounding (1e-7 per step) is amplified on some rays as any
// start perturbation of that size would be. Rays whose double exit moves by more than 1e-5 when
// the start direction is changed by 1e-7 (in either of two directions: one alone let through a
// ray that float moved by 1.5e-2) are ill-conditioned and left out; on the others float must
// match double to 1e-4 as the flat walk does.
void expect_float_device_matches_double_on_well_conditioned_rays(
    const PackedMesh& mesh, const std::vector<RayStart>& starts, GeodesicModel model,
    const std::string& space) {
  auto nudged = starts;
  for (RayStart& r : nudged) r.direction[0] += 1e-7 * std::abs(r.direction[1]) + 1e-9;
  auto nudged_across = starts;
  for (RayStart& r : nudged_across) r.direction[2] += 1e-7 * std::abs(r.direction[0]) + 1e-9;
  const auto device = device_walker(mesh, Precision::kFloat, model)->walk(starts, kMaxSteps);
  auto reference_walker = host_walker(mesh, Precision::kDouble, model);
  const auto reference = reference_walker->walk(starts, kMaxSteps);
  const auto perturbed = reference_walker->walk(nudged, kMaxSteps);
  const auto perturbed_across = reference_walker->walk(nudged_across, kMaxSteps);
  auto stays = [&](const RayHit& a, const RayHit& b) {
    return a.status == b.status && (a.status != RayStatus::kBoundary ||
                                    distance(embedding_point(mesh, a.base, a.position),
                                             embedding_point(mesh, b.base, b.position)) < 1e-5);
  };
  std::vector<RayHit> device_kept, reference_kept;
  for (size_t n = 0; n < starts.size(); ++n) {
    const bool stable =
        stays(reference[n], perturbed[n]) && stays(reference[n], perturbed_across[n]);
    if (!stable) continue;
    device_kept.push_back(device[n]);
    reference_kept.push_back(reference[n]);
  }
  const Comparison all = compare(mesh, device, reference, 1e-4);
  const Comparison c = compare(mesh, device_kept, reference_kept, 1e-4);
  std::printf(
      "%s %s float OpenCL vs double CPU: all rays %zu status mismatches, %zu far hits "
      "(max %.3g); %zu well-conditioned rays: %zu status mismatches, %zu far hits (max %.3g)\n",
      space.c_str(), geodesic_model_name(model), all.status_mismatches, all.far_hits,
      all.max_distance, device_kept.size(), c.status_mismatches, c.far_hits, c.max_distance);
  // Measured, beyond 1e-4 among the well-conditioned rays: smooth 11 of 11847 (black hole) and
  // 3 of 11720 (wormhole), smooth-quadratic 10 of 11850 and 6 of 11720, none beyond 2.6e-4; the
  // flat walk has 1-2 in all rays.
  EXPECT_GT(device_kept.size(), starts.size() * 9 / 10);
  EXPECT_EQ(c.status_mismatches, 0u);
  EXPECT_LE(c.far_hits, starts.size() / 500);
  EXPECT_LT(c.max_distance, 1e-3);
}

TEST_P(OpenClAgainstCpu, SmoothFloatKernelMatchesTheDoubleReferenceOnWellConditionedRays) {
  expect_float_device_matches_double_on_well_conditioned_rays(mesh(), rays(),
                                                              GeodesicModel::kSmooth, GetParam());
}

// The same bounds for the quadratic-normal model (issue 11: float on PoCL agrees with double on
// the CPU, 1e-4 in hit position on the same rays).
TEST_P(OpenClAgainstCpu, SmoothQuadraticFloatKernelMatchesTheDoubleReferenceOnWellConditionedRays) {
  expect_float_device_matches_double_on_well_conditioned_rays(
      mesh(), rays(), GeodesicModel::kSmoothQuadratic, GetParam());
}

// In double the device runs the reference's arithmetic: 1e-9, as for the flat walk.
TEST_P(OpenClAgainstCpu, SmoothQuadraticDoubleKernelMatchesTheDoubleReference) {
  if (!first_device_has_fp64()) GTEST_SKIP() << "device has no cl_khr_fp64";
  const auto starts = rays();
  const GeodesicModel model = GeodesicModel::kSmoothQuadratic;
  expect_same_hits(mesh(),
                   device_walker(mesh(), Precision::kDouble, model)->walk(starts, kMaxSteps),
                   host_walker(mesh(), Precision::kDouble, model)->walk(starts, kMaxSteps), 1e-9,
                   label("smooth-quadratic double OpenCL vs double CPU"));
}

INSTANTIATE_TEST_SUITE_P(Spaces, OpenClAgainstCpu, ::testing::Values("blackhole", "wormhole"));

// Several rays in flight per work-item (sm_walk_rays_lanes) interleave the walks, not their
// arithmetic: every hit is the one-ray-per-work-item hit bit for bit, in both models, for rays
// that reach a boundary, rays cut off at max_steps and a ray that never starts (a bad base), with
// ray counts that leave the last work-item's range short.
size_t differing_hits(const std::vector<RayHit>& one, const std::vector<RayHit>& many) {
  size_t differing = 0;
  for (size_t n = 0; n < one.size(); ++n) {
    const RayHit& a = one[n];
    const RayHit& b = many[n];
    const bool differs = a.status != b.status || a.base != b.base || a.position != b.position ||
                         a.direction != b.direction || a.length != b.length ||
                         a.crossings != b.crossings || a.steps != b.steps ||
                         a.boundary_id != b.boundary_id;
    if (differs && differing == 0)
      ADD_FAILURE() << "ray " << n << ": status " << static_cast<int>(a.status) << " / "
                    << static_cast<int>(b.status) << ", base " << a.base << " / " << b.base
                    << ", steps " << a.steps << " / " << b.steps << ", length " << a.length << " / "
                    << b.length;
    differing += differs;
  }
  return differing;
}

TEST_F(OpenCl, RaysInFlightLeaveEveryHitUnchanged) {
  const PackedMesh& mesh = blackhole_mesh();
  std::vector<RayStart> rays = seeded_rays(mesh, 397, 1.05, 9.5, 29);
  RayStart bad = rays.front();
  bad.base = -5;
  rays.insert(rays.begin() + 50, bad);
  // Float only: each walker is a kernel build, and the lane loop does not depend on SM_REAL.
  for (const GeodesicModel model :
       {GeodesicModel::kFlat, GeodesicModel::kSmooth, GeodesicModel::kSmoothQuadratic})
    for (const Precision precision : {Precision::kFloat}) {
      const auto one_walker = device_walker(mesh, precision, model, WalkLayout::kBases, 1);
      std::vector<std::unique_ptr<Walker>> walkers;
      for (const int lanes : {3, kMaxOpenClRaysInFlight})  // 3: a range of 12 rays per item
        walkers.push_back(device_walker(mesh, precision, model, WalkLayout::kBases, lanes));
      for (const int32_t max_steps : {kMaxSteps, 9}) {
        const auto one = one_walker->walk(rays, max_steps);
        for (const auto& walker : walkers) {
          SCOPED_TRACE(walker->description() + ", max_steps " + std::to_string(max_steps));
          const auto many = walker->walk(rays, max_steps);
          ASSERT_EQ(many.size(), one.size());
          EXPECT_EQ(differing_hits(one, many), 0u);
        }
        const RayStatusCounts counts(one);
        EXPECT_EQ(counts[RayStatus::kDegenerate], 1u);  // the bad base
        if (max_steps == 9) {
          EXPECT_GT(counts[RayStatus::kMaxSteps], 50u);
        } else {
          EXPECT_GT(counts[RayStatus::kBoundary], 300u);
        }
      }
    }
  for (const int lanes : {kMaxOpenClRaysInFlight + 1, -1})
    EXPECT_THROW(
        device_walker(mesh, Precision::kFloat, GeodesicModel::kFlat, WalkLayout::kBases, lanes),
        Error)
        << lanes << " rays in flight";
}

// The compact layout refuses on the device what it refuses on the CPU, naming the layout: a
// smooth model and objects. Rays in flight do not apply to it (one ray per work-item), and the
// hits stay those of one ray per work-item.
TEST_F(OpenCl, CompactLayoutRefusesWhatItCannotWalk) {
  const PackedMesh& mesh = wormhole_mesh();
  for (const GeodesicModel model : {GeodesicModel::kSmooth, GeodesicModel::kSmoothQuadratic,
                                    GeodesicModel::kSmoothUnlifted, GeodesicModel::kConnection}) {
    try {
      device_walker(mesh, Precision::kFloat, model, WalkLayout::kCompact);
      ADD_FAILURE() << "the OpenCL compact layout took " << geodesic_model_name(model);
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kUsage);
      EXPECT_NE(std::string(e.what()).find("layout compact walks flat geodesics only"),
                std::string::npos)
          << e.what();
    }
  }
  const auto compact =
      device_walker(mesh, Precision::kFloat, GeodesicModel::kFlat, WalkLayout::kCompact, 4);
  EXPECT_EQ(compact->description().find("rays in flight"), std::string::npos)
      << compact->description();
  const auto one =
      device_walker(mesh, Precision::kFloat, GeodesicModel::kFlat, WalkLayout::kCompact, 1);
  const std::vector<RayStart> rays = seeded_rays(mesh, 300, 0.3, 9.0, 31);
  EXPECT_EQ(differing_hits(one->walk(rays, kMaxSteps), compact->walk(rays, kMaxSteps)), 0u);
  SceneObject ball;
  ball.name = "ball";
  ball.center = {5, 0, 0};
  ball.radius = 0.5;
  try {
    compact->set_objects(std::make_shared<const ObjectIndex>(index_objects(mesh, {ball})));
    ADD_FAILURE() << "the OpenCL compact layout took objects";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("layout compact"), std::string::npos) << e.what();
  }
  compact->set_objects(nullptr);  // none is fine
}

TEST_F(OpenCl, BadDeviceIndicesAreUsageErrors) {
  const PackedMesh mesh = unit_cube_grid();
  try {
    make_walker(mesh, parse_device_spec("opencl:7:0"), std::nullopt, {});
    FAIL() << "opencl:7:0 was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
  }
  EXPECT_THROW(parse_device_spec("gpu"), Error);
  EXPECT_THROW(parse_device_spec("opencl:0"), Error);
}

// SPACEMESH_KERNEL_DIR loads the kernel from disk; a kernel that does not compile must report
// the OpenCL build log.
TEST_F(OpenCl, KernelDirOverrideLoadsFromDiskAndReportsTheBuildLog) {
  const PackedMesh mesh = unit_cube_grid();
  ASSERT_EQ(setenv("SPACEMESH_KERNEL_DIR", SPACEMESH_KERNEL_SOURCE_DIR, 1), 0);
  EXPECT_NO_THROW(make_opencl_walker(mesh, 0, 0, Precision::kFloat));
  const std::filesystem::path broken = std::filesystem::temp_directory_path() /
                                       ("spacemesh_broken_kernel_" + std::to_string(getpid()));
  std::filesystem::create_directories(broken);
  {
    std::ofstream cl(broken / "walk.cl");
    cl << "__kernel void sm_walk_rays(__global int* x) { this is not OpenCL C; }\n";
  }
  ASSERT_EQ(setenv("SPACEMESH_KERNEL_DIR", broken.c_str(), 1), 0);
  try {
    make_opencl_walker(mesh, 0, 0, Precision::kFloat);
    ADD_FAILURE() << "a broken kernel was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("Build log"), std::string::npos) << e.what();
  }
  unsetenv("SPACEMESH_KERNEL_DIR");
  std::filesystem::remove_all(broken);
}

}  // namespace
}  // namespace spacemesh::test
