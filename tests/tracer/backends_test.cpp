// The tracer's seams: the walker backend table and device specs, status counting, and the one
// walk loop (trace_path and the walkers agree hit for hit, max_steps included).
#include "spacemesh/tracer/backends.h"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "spacemesh/tracer/camera.h"
#include "spacemesh/util/error.h"
#include "test_meshes.h"

namespace spacemesh::test {
namespace {

std::string error_of(const std::function<void()>& call) {
  try {
    call();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Backends, DeviceSpecsParse) {
  EXPECT_EQ(parse_device_spec("auto").kind, DeviceSpec::Kind::kAuto);
  EXPECT_EQ(parse_device_spec("cpu").kind, DeviceSpec::Kind::kCpu);
  const DeviceSpec first = parse_device_spec("opencl");
  EXPECT_EQ(first.kind, DeviceSpec::Kind::kOpenCl);
  EXPECT_EQ(first.platform, 0);
  EXPECT_EQ(first.device, 0);
  const DeviceSpec chosen = parse_device_spec("opencl:2:5");
  EXPECT_EQ(chosen.kind, DeviceSpec::Kind::kOpenCl);
  EXPECT_EQ(chosen.platform, 2);
  EXPECT_EQ(chosen.device, 5);
}

TEST(Backends, BadSpecsNameTheParameterNotAFlag) {
  for (const char* bad : {"gpu", "opencl:0", "opencl:1:2:3", "opencl:a:b", "", "CPU"}) {
    const std::string message = error_of([&] { parse_device_spec(bad); });
    EXPECT_EQ(message.rfind("device must be", 0), 0u) << bad << ": " << message;
    EXPECT_NE(message.find(std::string("'") + bad + "'"), std::string::npos) << message;
  }
  try {
    parse_device_spec("gpu");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
  }
  EXPECT_EQ(parse_precision("float"), Precision::kFloat);
  EXPECT_EQ(parse_precision("double"), Precision::kDouble);
  const std::string message = error_of([] { parse_precision("half"); });
  EXPECT_EQ(message.rfind("precision must be", 0), 0u) << message;
}

TEST(Backends, TheTableListsCpuAndOpenClAsBuilt) {
  const std::vector<WalkerBackend>& backends = walker_backends();
  ASSERT_EQ(backends.size(), 2u);
  EXPECT_STREQ(backends[0].name, "cpu");
  EXPECT_TRUE(backends[0].built);
  EXPECT_EQ(backends[0].default_precision, Precision::kDouble);
  EXPECT_STREQ(backends[1].name, "opencl");
  EXPECT_EQ(backends[0].build_option, nullptr);
  EXPECT_EQ(backends[1].built, SPACEMESH_TEST_OPENCL_BUILT != 0);
  EXPECT_STREQ(backends[1].build_option, "SPACEMESH_OPENCL");
  EXPECT_EQ(backends[1].default_precision, Precision::kFloat);
  EXPECT_EQ(&walker_backend("opencl"), &backends[1]);
  EXPECT_THROW(walker_backend("cuda"), Error);
}

TEST(Backends, MakeWalkerRunsTheBackendAndPrecisionAskedFor) {
  const PackedMesh mesh = pack_bases(grid_mesh({0, 0, 0}, {1, 1, 1}, {2, 2, 2}));
  std::vector<std::string> notices;
  auto note = [&](const std::string& n) { notices.push_back(n); };
  const DeviceSpec cpu = parse_device_spec("cpu");
  EXPECT_EQ(
      make_walker(mesh, cpu, std::nullopt, note)->description().rfind("CPU reference (double", 0),
      0u);
  EXPECT_EQ(make_walker(mesh, cpu, Precision::kFloat, note)
                ->description()
                .rfind("CPU reference (float", 0),
            0u);
  EXPECT_TRUE(notices.empty());
  if (!walker_backend("opencl").built) {
    const std::string message =
        error_of([&] { make_walker(mesh, parse_device_spec("opencl"), std::nullopt, note); });
    EXPECT_EQ(message.rfind("opencl: not built", 0), 0u) << message;
    EXPECT_TRUE(list_opencl_devices().empty());
    const auto fallback = make_walker(mesh, parse_device_spec("auto"), std::nullopt, note);
    EXPECT_EQ(fallback->description().rfind("CPU reference (double", 0), 0u);
    ASSERT_EQ(notices.size(), 1u);
    EXPECT_EQ(notices[0].rfind("opencl: not built", 0), 0u) << notices[0];
  } else if (list_opencl_devices().empty()) {
    make_walker(mesh, parse_device_spec("auto"), std::nullopt, note);
    ASSERT_EQ(notices.size(), 1u);
    EXPECT_NE(notices[0].find("no OpenCL device"), std::string::npos) << notices[0];
  }
}

TEST(RayStatuses, CountsAreByStatus) {
  std::vector<RayHit> hits(7);
  const RayStatus statuses[7] = {
      RayStatus::kBoundary,   RayStatus::kBoundary,   RayStatus::kBoundary, RayStatus::kMaxSteps,
      RayStatus::kDegenerate, RayStatus::kDegenerate, RayStatus::kOutside};
  for (size_t n = 0; n < hits.size(); ++n) hits[n].status = statuses[n];
  const RayStatusCounts counts(hits);
  EXPECT_EQ(counts[RayStatus::kBoundary], 3u);
  EXPECT_EQ(counts[RayStatus::kMaxSteps], 1u);
  EXPECT_EQ(counts[RayStatus::kDegenerate], 2u);
  EXPECT_EQ(counts[RayStatus::kOutside], 1u);
  size_t total = 0;
  for (RayStatus s : kRayStatuses) total += counts[s];
  EXPECT_EQ(total, hits.size());
  EXPECT_STREQ(ray_status_name(RayStatus::kMaxSteps), "max_steps");
}

// trace_path and the CPU walker run the same loop: the same hit, bit for bit, for rays that
// reach a boundary and for rays cut off at max_steps, on a curved (bumpy) embedding.
TEST(WalkLoop, TracePathAndTheWalkerAgreeHitForHit) {
  const PackedMesh mesh =
      pack_bases(grid_mesh({-1, -1, -1}, {1, 1, 1}, {5, 5, 5}, bumpy_embedding));
  const PointLocator locator(mesh);
  auto walker = make_cpu_walker(mesh, Precision::kDouble, 1);
  std::mt19937 rng(37);
  std::uniform_real_distribution<double> inside(-0.9, 0.9), any(-1, 1);
  for (int32_t max_steps : {100000, 7}) {
    std::vector<RayStart> rays;
    for (int n = 0; n < 50; ++n)
      rays.push_back(chart_ray(mesh, locator, {inside(rng), inside(rng), inside(rng)},
                               {any(rng), any(rng), any(rng)})
                         .value());
    const std::vector<RayHit> hits = walker->walk(rays, max_steps);
    int capped = 0, segments = 0;
    for (size_t n = 0; n < rays.size(); ++n) {
      const TracedPath path = trace_path(mesh, rays[n], max_steps);
      const RayHit& a = path.hit;
      const RayHit& b = hits[n];
      EXPECT_EQ(a.status, b.status);
      EXPECT_EQ(a.base, b.base);
      EXPECT_EQ(a.position, b.position);
      EXPECT_EQ(a.direction, b.direction);
      EXPECT_EQ(exit_direction(mesh, a).embedding, exit_direction(mesh, b).embedding);
      EXPECT_EQ(a.length, b.length);
      EXPECT_EQ(a.steps, b.steps);
      EXPECT_EQ(path.points.size(), static_cast<size_t>(a.steps) + 1) << "one point per step";
      // The walk is straight inside a tet, so the last segment, inside the exit tet, runs along the
      // exit direction (a capped ray has just passed into a new tet and turned there).
      const PathPoint& from = path.points[path.points.size() - 2];
      const PathPoint& to = path.points.back();
      const Vec4 segment = sub(embedding_point(mesh, to.base, to.position),
                               embedding_point(mesh, from.base, from.position));
      if (b.status == RayStatus::kBoundary && norm(segment) > 1e-3) {
        EXPECT_LT(norm(sub(normalized(segment), exit_direction(mesh, b).embedding)), 1e-9)
            << "ray " << n;
        ++segments;
      }
      if (b.status == RayStatus::kMaxSteps) {
        ++capped;
        EXPECT_EQ(b.steps, max_steps);
      } else {
        EXPECT_EQ(b.status, RayStatus::kBoundary);
      }
    }
    EXPECT_GT(segments, max_steps == 7 ? 5 : 25);
    if (max_steps == 7) {
      EXPECT_GT(capped, 0);
    }
  }
}

}  // namespace
}  // namespace spacemesh::test
