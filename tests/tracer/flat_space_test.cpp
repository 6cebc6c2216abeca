// Flat space: geodesics are straight lines, so every endpoint and length has an exact answer.
// Double must match it to 1e-9 and float to 1e-4, on paths of 1000+ face crossings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>

#include "spacemesh/meshing/spaces.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/error.h"
#include "test_meshes.h"
#include "tracer_test_util.h"

namespace spacemesh::test {
namespace {

struct StraightAnswer {
  Vec3 end;
  double length;
};

// Where the line from `from` along `dir` leaves the box [lower, upper].
StraightAnswer straight_exit(const Vec3& lower, const Vec3& upper, const Vec3& from,
                             const Vec3& dir) {
  double t = INFINITY;
  for (int c = 0; c < 3; ++c) {
    if (dir[c] > 0) t = std::min(t, (upper[c] - from[c]) / dir[c]);
    if (dir[c] < 0) t = std::min(t, (lower[c] - from[c]) / dir[c]);
  }
  StraightAnswer a{};
  for (int c = 0; c < 3; ++c) a.end[c] = from[c] + t * dir[c];
  a.length = t * std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
  return a;
}

// A long slab of 400 x 3 x 3 cells (21600 tets), rotated into a generic 3-plane of R^4: rays
// along it cross more than 1000 faces. They leave through the far end, never grazing a side, so
// the endpoint error is the accumulated lateral error rather than that error magnified by a
// grazing exit.
class LongFlatSlab : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    mesh_ =
        new PackedMesh(pack_bases(grid_mesh(kLower, kUpper, {400, 3, 3}, rotated_flat_embedding)));
  }
  static void TearDownTestSuite() { delete mesh_; }

  void check(Precision precision, double tolerance) {
    const PointLocator locator(*mesh_);
    auto walker = make_cpu_walker(*mesh_, precision);
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> across(0.01, 0.02), slope(-0.002, 0.002);
    std::vector<RayStart> rays;
    std::vector<StraightAnswer> answers;
    for (int n = 0; n < 64; ++n) {
      const Vec3 from{0.004 + 0.001 * (n % 5), across(rng), across(rng)};
      const Vec3 dir{1.0, slope(rng), slope(rng)};
      const auto ray = chart_ray(*mesh_, locator, from, dir);
      ASSERT_TRUE(ray.has_value());
      rays.push_back(*ray);
      answers.push_back(straight_exit(kLower, kUpper, from, dir));
    }
    const auto hits = walker->walk(rays, 100000);
    int long_paths = 0, min_crossings = INT32_MAX;
    double worst = 0;
    for (size_t n = 0; n < hits.size(); ++n) {
      ASSERT_EQ(hits[n].status, RayStatus::kBoundary) << "ray " << n;
      const Vec3 end = chart_point(*mesh_, hits[n].base, hits[n].position);
      worst = std::max(
          {worst, distance(end, answers[n].end), std::abs(hits[n].length - answers[n].length)});
      min_crossings = std::min(min_crossings, hits[n].crossings);
      EXPECT_LT(distance(end, answers[n].end), tolerance) << "ray " << n;
      EXPECT_NEAR(hits[n].length, answers[n].length, tolerance) << "ray " << n;
      EXPECT_NEAR(end[0], kUpper[0], tolerance) << "ray " << n << " must leave through the far end";
      if (hits[n].crossings >= 1000) ++long_paths;
    }
    std::printf("slab: worst endpoint/length error %.3g over >= %d crossings\n", worst,
                min_crossings);
    EXPECT_EQ(long_paths, 64) << "every ray must cross at least 1000 faces";
  }

  static inline const Vec3 kLower{0, 0, 0};
  static inline const Vec3 kUpper{4, 0.03, 0.03};
  static inline PackedMesh* mesh_ = nullptr;
};

TEST_F(LongFlatSlab, DoubleMatchesStraightLinesTo1e9) {
  check(Precision::kDouble, 1e-9);
}
TEST_F(LongFlatSlab, FloatMatchesStraightLinesTo1e4) {
  check(Precision::kFloat, 1e-4);
}

// Random rays in every direction through a cube grid, start points anywhere (faces included).
TEST(FlatSpace, RandomRaysInAGridCubeAreStraight) {
  const Vec3 lower{-1, -1, -1}, upper{1, 1, 1};
  const PackedMesh mesh = pack_bases(grid_mesh(lower, upper, {10, 10, 10}, rotated_flat_embedding));
  const PointLocator locator(mesh);
  auto walker = make_cpu_walker(mesh);
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> inside(-0.99, 0.99), any(-1, 1);
  std::vector<RayStart> rays;
  std::vector<StraightAnswer> answers;
  for (int n = 0; n < 2000; ++n) {
    Vec3 from{inside(rng), inside(rng), inside(rng)};
    if (n % 10 == 0) from[n % 3] = 0.2 * std::round(from[n % 3] * 5);  // on a grid plane
    Vec3 dir{any(rng), any(rng), any(rng)};
    const auto ray = chart_ray(mesh, locator, from, dir);
    ASSERT_TRUE(ray.has_value());
    rays.push_back(*ray);
    answers.push_back(straight_exit(lower, upper, from, dir));
  }
  const auto hits = walker->walk(rays, 100000);
  for (size_t n = 0; n < hits.size(); ++n) {
    ASSERT_EQ(hits[n].status, RayStatus::kBoundary) << "ray " << n;
    EXPECT_LT(distance(chart_point(mesh, hits[n].base, hits[n].position), answers[n].end), 1e-9);
    EXPECT_NEAR(hits[n].length, answers[n].length, 1e-9);
  }
}

// An exception thrown while the CPU walker's threads run (here by the progress callback, which
// the calling thread runs between its chunks) reaches the caller after every thread has joined,
// instead of ending the process; the walker stays usable.
TEST(FlatSpace, AnExceptionDuringAThreadedWalkReachesTheCaller) {
  const Vec3 lower{-1, -1, -1}, upper{1, 1, 1};
  const PackedMesh mesh = pack_bases(grid_mesh(lower, upper, {6, 6, 6}, rotated_flat_embedding));
  const PointLocator locator(mesh);
  auto walker = make_cpu_walker(mesh, Precision::kDouble, 2);
  const RayStart ray = chart_ray(mesh, locator, {0.1, 0.2, 0.3}, {1, 0.3, 0.2}).value();
  const std::vector<RayStart> rays(200000, ray);
  // Only a call between chunks (done < total) throws: that one runs while the other thread walks.
  int calls_between_chunks = 0;
  bool thrown = false;
  try {
    walker->walk(rays, 100000, [&](size_t done, size_t total) {
      if (done < total && ++calls_between_chunks == 1) throw Error("stop: progress refused");
    });
  } catch (const Error& e) {
    thrown = true;
    EXPECT_STREQ(e.what(), "stop: progress refused");
  }
  // The calling thread walks its share of the chunks unless the other thread took them all first
  // (a machine under load can deschedule it that long); then there was nothing to test.
  if (calls_between_chunks == 0) GTEST_SKIP() << "the calling thread walked no chunk";
  EXPECT_TRUE(thrown);
  const auto hits = walker->walk(rays, 100000);
  EXPECT_EQ(hits.back().status, RayStatus::kBoundary);
}

// In flat space a geodesic keeps its direction: the exit direction RayHit carries is the launch
// direction, as a unit chart vector and as its unit image in the rotated 3-plane of R^4.
TEST(FlatSpace, ExitDirectionIsTheLaunchDirection) {
  const Vec3 lower{-1, -1, -1}, upper{1, 1, 1};
  const PackedMesh mesh = pack_bases(grid_mesh(lower, upper, {6, 6, 6}, rotated_flat_embedding));
  const PointLocator locator(mesh);
  auto walker = make_cpu_walker(mesh);
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> inside(-0.9, 0.9), any(-1, 1);
  std::vector<RayStart> rays;
  std::vector<Vec3> launch;
  for (int n = 0; n < 300; ++n) {
    const Vec3 from{inside(rng), inside(rng), inside(rng)};
    const Vec3 dir{any(rng), any(rng), any(rng)};
    rays.push_back(chart_ray(mesh, locator, from, dir).value());
    launch.push_back(normalized(dir));
  }
  const auto hits = walker->walk(rays, 100000);
  for (size_t n = 0; n < hits.size(); ++n) {
    ASSERT_EQ(hits[n].status, RayStatus::kBoundary) << "ray " << n;
    const Vec4 image =
        normalized(sub(rotated_flat_embedding(launch[n]), rotated_flat_embedding({0, 0, 0})));
    const TangentDirection exit = exit_direction(mesh, hits[n]);
    EXPECT_LT(distance(exit.chart, launch[n]), 1e-12) << "ray " << n;
    EXPECT_LT(distance(exit.embedding, image), 1e-12) << "ray " << n;
    // At a boundary the direction leaves through the exit base's face (w = 0): dw < 0.
    EXPECT_LT(hits[n].direction[2], 0) << "ray " << n;
  }
}

// The same in a TetGen mesh of a long box from generate_space("flat").
TEST(FlatSpace, TetGenBoxRaysAreStraight) {
  SpaceSpec spec;
  spec.space = "flat";
  spec.domain = "box:-5,-0.04,-0.04,5,0.04,0.04";
  spec.resolution.max_volume = 2e-6;
  GenerateOptions options;
  options.quiet = true;
  options.run_checks = false;
  const GenerateResult generated = generate_space(spec, options);
  const PackedMesh mesh = pack_bases(generated.mesh);
  const PointLocator locator(mesh);
  const Vec3 lower{-5, -0.04, -0.04}, upper{5, 0.04, 0.04};
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> across(-0.015, 0.015), slope(-0.002, 0.002);
  std::vector<RayStart> rays;
  std::vector<StraightAnswer> answers;
  for (int n = 0; n < 200; ++n) {
    const Vec3 from{-4.98, across(rng), across(rng)};
    const Vec3 dir{1, slope(rng), slope(rng)};
    rays.push_back(chart_ray(mesh, locator, from, dir).value());
    answers.push_back(straight_exit(lower, upper, from, dir));
  }
  for (Precision precision : {Precision::kDouble, Precision::kFloat}) {
    const double tolerance = precision == Precision::kDouble ? 1e-9 : 1e-4;
    const auto hits = make_cpu_walker(mesh, precision)->walk(rays, 100000);
    int long_paths = 0;
    double worst = 0;
    for (size_t n = 0; n < hits.size(); ++n) {
      ASSERT_EQ(hits[n].status, RayStatus::kBoundary) << "ray " << n;
      const Vec3 end = chart_point(mesh, hits[n].base, hits[n].position);
      worst = std::max(
          {worst, distance(end, answers[n].end), std::abs(hits[n].length - answers[n].length)});
      EXPECT_LT(distance(end, answers[n].end), tolerance);
      EXPECT_NEAR(end[0], 5.0, tolerance) << "ray " << n << " must leave through the far end";
      EXPECT_NEAR(hits[n].length, answers[n].length, tolerance);
      if (hits[n].crossings >= 1000) ++long_paths;
    }
    std::printf(
        "TetGen box (%zu tets), %s: worst error %.3g, %d of 200 rays with >= 1000 crossings\n",
        mesh.tet_count(), precision == Precision::kDouble ? "double" : "float", worst, long_paths);
    EXPECT_GE(long_paths, 190) << "nearly every ray must cross at least 1000 faces";
  }
}

}  // namespace
}  // namespace spacemesh::test
