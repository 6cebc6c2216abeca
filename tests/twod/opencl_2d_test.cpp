// The OpenCL 2D walk (walk2d.cl, float) against the CPU walk (walk2d.h in double) on the same
// launched rays: on Flamm's paraboloid and on the torus the two agree in status and boundary, and
// their end points and lengths to 1e-4, except on rays that the double walk itself shows to turn
// on a change of their direction far below float rounding's reach (a ray through a vertex, a
// near-critical orbit); on a flat disc the float rays are straight lines to float precision. The
// same for paths (sm2_trace_rays, every crossing recorded), and a path that overflows its buffer
// is walked again with the room it needs.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "spacemesh/meshing/space_mesh_2d.h"
#include "spacemesh/tracer/backends.h"
#include "spacemesh/tracer/walker2d.h"
#include "spacemesh/util/error.h"

namespace spacemesh {
// In the sanitizer build, LeakSanitizer's end-of-process scan crashes ("Tracer caught signal
// 11") when this binary runs PathsThatOverflowTheirBufferAreWalkedAgainWithRoomForTheLongest on
// its own, as ctest runs it: the scan stops PoCL's worker threads, and its tracer faults on one of
// them after the test has passed. It does not happen with leak detection off or with the other
// tests in the same process. AddressSanitizer and UBSan stay on for every test here; only the
// leak scan, whose PoCL reports tests/fuzz/lsan.supp suppresses anyway, is turned off in this
// binary. LeakSanitizer calls this hook, where it exists, before its scan.
extern "C" int __lsan_is_turned_off() {
  return 1;
}

namespace {

SpaceMesh2D space_2d(const std::string& space, double h,
                     const std::map<std::string, double>& parameters = {}) {
  Space2DOptions o;
  o.space = space;
  o.max_edge = h;
  o.parameters = parameters;
  return generate_space_2d(o);
}

bool have_device() {
  return !list_opencl_devices().empty();
}

SurfaceRay turned(SurfaceRay ray, double turn) {
  const double dx = ray.dx, dy = ray.dy;
  ray.dx = dx * std::cos(turn) - dy * std::sin(turn);
  ray.dy = dx * std::sin(turn) + dy * std::cos(turn);
  return ray;
}

bool same_end(const Ray2DHit& a, const Ray2DHit& b, double tolerance) {
  return a.status == b.status && a.boundary == b.boundary &&
         norm(sub(a.embedding, b.embedding)) <= tolerance &&
         std::abs(a.length - b.length) <= tolerance * std::max(1.0, a.length);
}

struct Agreement {
  int rays = 0;
  int sensitive = 0;  // the double walk's end moves by more than the tolerance under a 1e-6 turn
  int disagree = 0;   // not sensitive, and float and double still differ
  double worst_point = 0, worst_length = 0;
};

// Walks `rays` on both backends and compares them ray by ray.
Agreement compare(const SurfaceWalker& walker, const std::vector<SurfaceRay>& rays, int max_steps) {
  constexpr double kTolerance = 1e-4;
  // Far more than float rounding of a unit direction (6e-8), so a ray that the double walk sends
  // elsewhere at this turn is one whose end float rounding can move.
  constexpr double kNudge = 1e-6;
  const auto cpu = make_cpu_surface_ray_walker(walker);
  const auto opencl = make_opencl_surface_ray_walker(walker, 0, 0);
  const std::vector<Ray2DHit> reference = cpu->walk(rays, max_steps);
  const std::vector<Ray2DHit> device = opencl->walk(rays, max_steps);
  Agreement a;
  a.rays = static_cast<int>(rays.size());
  for (size_t n = 0; n < rays.size(); ++n) {
    const Ray2DHit &r = reference[n], &d = device[n];
    const bool sensitive =
        !same_end(r, walker.walk(turned(rays[n], kNudge), max_steps), kTolerance) ||
        !same_end(r, walker.walk(turned(rays[n], -kNudge), max_steps), kTolerance);
    if (sensitive) {
      ++a.sensitive;
      continue;
    }
    if (!same_end(r, d, kTolerance)) {
      ++a.disagree;
      std::printf("ray %zu: cpu %s %d length %.9g, opencl %s %d length %.9g, %.3g apart\n", n,
                  ray_2d_status_name(r.status), r.boundary, r.length, ray_2d_status_name(d.status),
                  d.boundary, d.length, norm(sub(r.embedding, d.embedding)));
      continue;
    }
    a.worst_point = std::max(a.worst_point, norm(sub(r.embedding, d.embedding)));
    a.worst_length = std::max(a.worst_length, std::abs(r.length - d.length) / r.length);
  }
  std::printf(
      "%d rays: %d sensitive at a 1e-6 turn, %d disagree; worst end point %.3g, length "
      "%.3g relative\n",
      a.rays, a.sensitive, a.disagree, a.worst_point, a.worst_length);
  return a;
}

std::vector<SurfaceRay> random_rays(const SurfaceWalker& walker, int count, double r_min,
                                    double r_max, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<SurfaceRay> rays;
  while (static_cast<int>(rays.size()) < count) {
    const double r = r_min + (r_max - r_min) * u(rng), phi = 2 * M_PI * u(rng);
    const double a = 2 * M_PI * u(rng);
    const auto ray =
        walker.launch({r * std::cos(phi), r * std::sin(phi)}, {std::cos(a), std::sin(a)}, 0);
    if (ray) rays.push_back(*ray);
  }
  return rays;
}

TEST(OpenCl2D, FlammRaysAgreeWithTheCpuDoubleWalk) {
  if (!have_device()) GTEST_SKIP() << "no OpenCL platform on this machine";
  const SpaceMesh2D m = space_2d("blackhole", 0.3, {{"rs", 1}, {"r_in", 1}, {"r_out", 10}});
  const SurfaceWalker walker(m);
  const std::vector<SurfaceRay> rays = random_rays(walker, 2000, 1.2, 9.5, 11);
  const Agreement a = compare(walker, rays, 100000);
  EXPECT_EQ(a.disagree, 0);
  EXPECT_LE(a.sensitive, a.rays / 50);  // few rays are that close to a vertex or to capture
  EXPECT_LT(a.worst_point, 1e-4);
  EXPECT_LT(a.worst_length, 1e-4);
}

// The smooth model (sm2_step_smooth) in float against double, launched smooth, with the same
// tolerances as the flat walk. More rays are sensitive than in the flat walk (72 and 136 of 1500
// here, against 2 and 2 flat): all have angular momentum L in (1, 1.6) rs, and swing round the
// throat, an unstable closed geodesic of the smooth surface, where the exit moves by about a
// hundred times a change of the start direction; the flat walk bends them far less.
TEST(OpenCl2D, SmoothFlammAndWormholeRaysAgreeWithTheCpuDoubleWalk) {
  if (!have_device()) GTEST_SKIP() << "no OpenCL platform on this machine";
  const SpaceMesh2D flamm = space_2d("blackhole", 0.3, {{"rs", 1}, {"r_in", 1}, {"r_out", 10}});
  const SpaceMesh2D wormhole = space_2d("wormhole", 0.4);
  for (const SpaceMesh2D* m : {&flamm, &wormhole}) {
    SurfaceWalker walker(*m);
    walker.set_geodesics(Geodesics2D::kSmooth);
    ASSERT_GT(walker.smooth_triangle_count(), m->triangles.size() * 9 / 10);
    const std::vector<SurfaceRay> rays = random_rays(walker, 1500, 1.2, 9.5, 13);
    const Agreement a = compare(walker, rays, 100000);
    EXPECT_EQ(a.disagree, 0);
    EXPECT_LE(a.sensitive, a.rays / 8);
    EXPECT_LT(a.worst_point, 1e-4);
    EXPECT_LT(a.worst_length, 1e-4);
  }
}

TEST(OpenCl2D, TorusRaysAgreeWithTheCpuDoubleWalkToALengthBound) {
  if (!have_device()) GTEST_SKIP() << "no OpenCL platform on this machine";
  const SpaceMesh2D m = space_2d("torus", 0.3, {{"R", 2}, {"a", 1}});
  SurfaceWalker walker(m);
  // Closed: every ray ends at the length bound (status length), about 25 crossings in.
  walker.set_max_length(6);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 2 * M_PI);
  std::vector<SurfaceRay> rays;
  for (int n = 0; n < 1000; ++n) {
    const double a = u(rng);
    rays.push_back(*walker.launch({u(rng), u(rng)}, {std::cos(a), std::sin(a)}, 0));
  }
  const Agreement a = compare(walker, rays, 100000);
  EXPECT_EQ(a.disagree, 0);
  EXPECT_LE(a.sensitive, a.rays / 50);
  EXPECT_LT(a.worst_point, 1e-4);
  EXPECT_LT(a.worst_length, 1e-4);
  for (const Ray2DHit& hit : make_opencl_surface_ray_walker(walker, 0, 0)->walk(rays, 100000)) {
    ASSERT_EQ(hit.status, Ray2DStatus::kLength);
    EXPECT_NEAR(hit.length, 6, 1e-5);
  }
}

TEST(OpenCl2D, FlatDiscRaysAreStraightToFloatPrecision) {
  if (!have_device()) GTEST_SKIP() << "no OpenCL platform on this machine";
  const SpaceMesh2D m = space_2d("flat", 0.1);
  const SurfaceWalker walker(m);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec2> from, dir;
  std::vector<SurfaceRay> rays;
  while (rays.size() < 500) {
    const Vec2 p{0.6 * u(rng), 0.6 * u(rng)};
    const double a = M_PI * u(rng);
    from.push_back(p);
    dir.push_back({std::cos(a), std::sin(a)});
    rays.push_back(*walker.launch(p, dir.back(), 0));
  }
  // A zero direction is degenerate at its start, as on the CPU.
  rays.push_back(*walker.launch({0.1, 0}, {0, 0}, 0));
  const auto opencl = make_opencl_surface_ray_walker(walker, 0, 0);
  EXPECT_NE(opencl->description().find("(float)"), std::string::npos);
  const std::vector<Ray2DHit> hits = opencl->walk(rays, 100000);
  double worst_line = 0, worst_dir = 0, worst_length = 0;
  int crossings = 0;
  for (size_t n = 0; n < from.size(); ++n) {
    const Ray2DHit& hit = hits[n];
    ASSERT_EQ(hit.status, Ray2DStatus::kBoundary) << "ray " << n;
    EXPECT_EQ(hit.boundary, 0);
    const Vec2 d{hit.chart[0] - from[n][0], hit.chart[1] - from[n][1]};
    worst_line = std::max(worst_line, std::abs(d[0] * dir[n][1] - d[1] * dir[n][0]));
    worst_dir = std::max(worst_dir, std::hypot(hit.chart_direction[0] - dir[n][0],
                                               hit.chart_direction[1] - dir[n][1]));
    worst_length = std::max(worst_length, std::abs(hit.length - std::hypot(d[0], d[1])));
    // On the unit circle (to the polygon's sagitta, h^2/8).
    EXPECT_NEAR(std::hypot(hit.chart[0], hit.chart[1]), 1, 0.1 * 0.1 / 8 + 1e-6);
    crossings = std::max(crossings, hit.crossings);
  }
  std::printf(
      "flat disc, float: off the line by %.3g, direction %.3g, length %.3g (up to %d "
      "crossings)\n",
      worst_line, worst_dir, worst_length, crossings);
  // Float rounding of unit-scale numbers (6e-8), over a few dozen crossings.
  EXPECT_LT(worst_line, 2e-6);
  EXPECT_LT(worst_dir, 2e-6);
  EXPECT_LT(worst_length, 2e-6);
  // And not double: the float walk is not exact to 1e-12 as the CPU's is.
  EXPECT_GT(worst_line + worst_dir + worst_length, 1e-10);
  EXPECT_EQ(hits.back().status, Ray2DStatus::kDegenerate);
}

TEST(OpenCl2D, AutoPicksOpenClAndAMissingDeviceIsAUsageError) {
  if (!have_device()) GTEST_SKIP() << "no OpenCL platform on this machine";
  const SpaceMesh2D m = space_2d("flat", 0.3);
  const SurfaceWalker walker(m);
  EXPECT_NE(make_surface_ray_walker(walker, DeviceSpec{}, {})->description().find("OpenCL"),
            std::string::npos);
  DeviceSpec cpu;
  cpu.kind = DeviceSpec::Kind::kCpu;
  EXPECT_EQ(make_surface_ray_walker(walker, cpu, {})->description(), "CPU (double)");
  try {
    make_opencl_surface_ray_walker(walker, 0, 99);
    FAIL() << "device 99 accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
    EXPECT_NE(std::string(e.what()).find("has no device 99"), std::string::npos) << e.what();
  }
}

// Paths (sm2_trace_rays, float) against the CPU's (SurfaceWalker::walk's visit, double), ray by
// ray. A well-conditioned ray is one whose double path a 1e-6 turn either way leaves with the same
// number of points, each within 1e-4 in R^3: a crossing where the ray grazes an edge moves along
// that edge by the ray's own error over the sine of the angle, so a path has more ill-conditioned
// points than its end has. Such a ray must record the same number of points in float, each within
// 1e-4 in R^3, with its length so far within 1e-4 relative (as the rays' ends, above).
struct PathAgreement {
  int rays = 0;
  int sensitive = 0;
  int disagree = 0;
  long points = 0;
  double worst_point = 0, worst_length = 0;
};

// The largest distance in R^3 between two paths' points, point for point; infinite when they
// have different numbers of points. `length` gets the largest relative difference of lengths.
double path_distance(const SurfaceWalker& walker, const SurfacePath& a, const SurfacePath& b,
                     double* length = nullptr) {
  if (a.points.size() != b.points.size()) return std::numeric_limits<double>::infinity();
  double worst = 0, worst_length = 0;
  for (size_t k = 0; k < a.points.size(); ++k) {
    worst = std::max(
        worst, norm(sub(walker.embedding_point(a.points[k]), walker.embedding_point(b.points[k]))));
    worst_length =
        std::max(worst_length, std::abs(a.lengths[k] - b.lengths[k]) / std::max(1.0, a.lengths[k]));
  }
  if (length) *length = worst_length;
  return worst;
}

PathAgreement compare_paths(const SurfaceWalker& walker, const std::vector<SurfaceRay>& rays,
                            int max_steps) {
  constexpr double kTolerance = 1e-4;
  constexpr double kNudge = 1e-6;
  const auto cpu = make_cpu_surface_ray_walker(walker);
  const auto opencl = make_opencl_surface_ray_walker(walker, 0, 0);
  const std::vector<SurfacePath> reference = cpu->trace(rays, max_steps);
  const std::vector<SurfacePath> device = opencl->trace(rays, max_steps);
  PathAgreement a;
  a.rays = static_cast<int>(rays.size());
  for (size_t n = 0; n < rays.size(); ++n) {
    const SurfacePath &r = reference[n], &d = device[n];
    bool sensitive = false;
    for (double nudge : {kNudge, -kNudge}) {
      const SurfacePath moved = cpu->trace({turned(rays[n], nudge)}, max_steps)[0];
      sensitive = sensitive || !(path_distance(walker, r, moved) <= kTolerance);
    }
    if (sensitive) {
      ++a.sensitive;
      continue;
    }
    double worst_length = 0;
    const double worst_point = path_distance(walker, r, d, &worst_length);
    if (!same_end(r.hit, d.hit, kTolerance) || !(worst_point <= kTolerance) ||
        !(worst_length <= kTolerance)) {
      ++a.disagree;
      std::printf("path %zu: cpu %zu points, opencl %zu; worst point %.3g, length %.3g\n", n,
                  r.points.size(), d.points.size(), worst_point, worst_length);
      continue;
    }
    a.points += static_cast<long>(r.points.size());
    a.worst_point = std::max(a.worst_point, worst_point);
    a.worst_length = std::max(a.worst_length, worst_length);
  }
  std::printf(
      "%d paths: %d sensitive at a 1e-6 turn, %d disagree; %ld points compared, worst "
      "point %.3g, length %.3g relative\n",
      a.rays, a.sensitive, a.disagree, a.points, a.worst_point, a.worst_length);
  return a;
}

TEST(OpenCl2D, FlammPathsAgreeWithTheCpuDoubleWalkInBothModels) {
  if (!have_device()) GTEST_SKIP() << "no OpenCL platform on this machine";
  const SpaceMesh2D m = space_2d("blackhole", 0.3, {{"rs", 1}, {"r_in", 1}, {"r_out", 10}});
  for (Geodesics2D model : {Geodesics2D::kFlat, Geodesics2D::kSmooth}) {
    SurfaceWalker walker(m);
    walker.set_geodesics(model);
    const std::vector<SurfaceRay> rays = random_rays(walker, 400, 1.2, 9.5, 17);
    const PathAgreement a = compare_paths(walker, rays, 100000);
    EXPECT_EQ(a.disagree, 0) << geodesics_2d_name(model);
    // 85 (flat) and 105 (smooth) of these 400: rays that swing round the throat, where a crossing
    // moves by a hundred times a change of the start direction or more.
    EXPECT_LE(a.sensitive, a.rays * 3 / 10) << geodesics_2d_name(model);
    EXPECT_GT(a.points, 10L * a.rays);  // the paths cross many edges: the points are compared
    EXPECT_LT(a.worst_point, 1e-4);
    EXPECT_LT(a.worst_length, 1e-4);
  }
}

TEST(OpenCl2D, TorusPathsAgreeWithTheCpuDoubleWalkInBothModels) {
  if (!have_device()) GTEST_SKIP() << "no OpenCL platform on this machine";
  const SpaceMesh2D m = space_2d("torus", 0.3, {{"R", 2}, {"a", 1}});
  for (Geodesics2D model : {Geodesics2D::kFlat, Geodesics2D::kSmooth}) {
    SurfaceWalker walker(m);
    walker.set_geodesics(model);
    walker.set_max_length(6);
    std::mt19937 rng(19);
    std::uniform_real_distribution<double> u(0, 2 * M_PI);
    std::vector<SurfaceRay> rays;
    for (int n = 0; n < 300; ++n) {
      const double a = u(rng);
      rays.push_back(*walker.launch({u(rng), u(rng)}, {std::cos(a), std::sin(a)}, 0));
    }
    const PathAgreement a = compare_paths(walker, rays, 100000);
    EXPECT_EQ(a.disagree, 0) << geodesics_2d_name(model);
    EXPECT_LE(a.sensitive, a.rays / 10) << geodesics_2d_name(model);  // 13 and 23 of 300
    EXPECT_GT(a.points, 10L * a.rays);
    EXPECT_LT(a.worst_point, 1e-4);
    EXPECT_LT(a.worst_length, 1e-4);
  }
}

// A first buffer too small for most paths: those rays are walked again with room for exactly the
// longest path (the first pass counted it), and the result is the one a large buffer gives.
TEST(OpenCl2D, PathsThatOverflowTheirBufferAreWalkedAgainWithRoomForTheLongest) {
  if (!have_device()) GTEST_SKIP() << "no OpenCL platform on this machine";
  const SpaceMesh2D m = space_2d("blackhole", 0.3, {{"rs", 1}, {"r_in", 1}, {"r_out", 10}});
  SurfaceWalker walker(m);
  walker.set_geodesics(Geodesics2D::kSmooth);
  const std::vector<SurfaceRay> rays = random_rays(walker, 200, 1.2, 9.5, 23);
  const auto opencl = make_opencl_surface_ray_walker(walker, 0, 0);
  constexpr int kSteps = 20000;
  const std::vector<SurfacePath> roomy = opencl->trace(rays, kSteps);
  const SurfacePathBuffers first = opencl->last_path_buffers();
  EXPECT_EQ(first.capacity, 2048);  // the default room: more than these paths need
  EXPECT_EQ(first.overflowed, 0u);
  // A path has at most max_steps + 1 points, so no more room is given than that, and none
  // overflows it (a ray cut off by max_steps ends with status max_steps).
  const std::vector<SurfacePath> cut = opencl->trace(rays, 10);
  EXPECT_EQ(opencl->last_path_buffers().capacity, 11);
  EXPECT_EQ(opencl->last_path_buffers().overflowed, 0u);
  size_t cut_off = 0;
  for (const SurfacePath& p : cut) {
    ASSERT_LE(p.points.size(), 11u);
    if (p.hit.status == Ray2DStatus::kMaxSteps) {
      ++cut_off;
      EXPECT_EQ(p.points.size(), 11u);
    }
  }
  EXPECT_GT(cut_off, rays.size() / 2);
  // Room for the median path: about half overflow, and both kinds are exercised.
  std::vector<size_t> sizes;
  for (const SurfacePath& p : roomy) sizes.push_back(p.points.size());
  std::sort(sizes.begin(), sizes.end());
  const int kRoom = static_cast<int>(sizes[sizes.size() / 2]);
  size_t longer = 0;
  for (size_t size : sizes) longer += size > static_cast<size_t>(kRoom);
  const size_t longest = sizes.back();
  ASSERT_GT(longer, rays.size() / 4);
  ASSERT_LT(longer, rays.size());
  opencl->set_path_capacity(kRoom);
  const std::vector<SurfacePath> tight = opencl->trace(rays, kSteps);
  const SurfacePathBuffers buffers = opencl->last_path_buffers();
  EXPECT_EQ(buffers.capacity, kRoom);
  EXPECT_EQ(buffers.overflowed, longer);
  EXPECT_EQ(buffers.rerun_capacity, static_cast<int>(longest));
  ASSERT_EQ(tight.size(), roomy.size());
  for (size_t n = 0; n < rays.size(); ++n) {
    ASSERT_EQ(tight[n].points.size(), roomy[n].points.size()) << "ray " << n;
    for (size_t k = 0; k < roomy[n].points.size(); ++k) {
      EXPECT_EQ(tight[n].points[k].triangle, roomy[n].points[k].triangle);
      EXPECT_EQ(tight[n].points[k].weights, roomy[n].points[k].weights);
      EXPECT_EQ(tight[n].lengths[k], roomy[n].lengths[k]);
    }
    EXPECT_EQ(tight[n].hit.length, roomy[n].hit.length);
    EXPECT_EQ(tight[n].hit.crossings, roomy[n].hit.crossings);
  }
  // A path's points are the start, one per step, and the end: crossings + 2 on a boundary exit,
  // and more where a smooth step grazed an edge without crossing it.
  for (const SurfacePath& p : tight) {
    if (p.hit.status == Ray2DStatus::kBoundary) {
      EXPECT_GE(p.points.size(), static_cast<size_t>(p.hit.crossings) + 2);
    }
  }
}

TEST(OpenCl2D, FlatDiscPathsAreStraightLines) {
  if (!have_device()) GTEST_SKIP() << "no OpenCL platform on this machine";
  const SpaceMesh2D m = space_2d("flat", 0.1);
  const SurfaceWalker walker(m);
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec2> from, dir;
  std::vector<SurfaceRay> rays;
  while (rays.size() < 200) {
    const Vec2 p{0.6 * u(rng), 0.6 * u(rng)};
    const double a = M_PI * u(rng);
    from.push_back(p);
    dir.push_back({std::cos(a), std::sin(a)});
    rays.push_back(*walker.launch(p, dir.back(), 0));
  }
  const std::vector<SurfacePath> paths =
      make_opencl_surface_ray_walker(walker, 0, 0)->trace(rays, 100000);
  double worst_line = 0, worst_length = 0, worst_back = 0;
  size_t points = 0;
  for (size_t n = 0; n < rays.size(); ++n) {
    const SurfacePath& path = paths[n];
    ASSERT_EQ(path.hit.status, Ray2DStatus::kBoundary);
    ASSERT_EQ(path.points.size(), static_cast<size_t>(path.hit.crossings) + 2);
    points += path.points.size();
    double along_before = -1;
    for (size_t k = 0; k < path.points.size(); ++k) {
      const Vec2 c = walker.chart_point(path.points[k]);
      const Vec2 d{c[0] - from[n][0], c[1] - from[n][1]};
      const double along = d[0] * dir[n][0] + d[1] * dir[n][1];
      worst_line = std::max(worst_line, std::abs(d[0] * dir[n][1] - d[1] * dir[n][0]));
      worst_length = std::max(worst_length, std::abs(path.lengths[k] - along));
      worst_back = std::max(worst_back, along_before - along);  // the points run forwards
      along_before = along;
    }
  }
  std::printf("flat disc paths, float: %zu points off the line by %.3g, length %.3g\n", points,
              worst_line, worst_length);
  EXPECT_GT(points, 20 * rays.size());
  EXPECT_LT(worst_line, 2e-6);
  EXPECT_LT(worst_length, 2e-6);
  EXPECT_LE(worst_back, 2e-6);
}

// The fan measurement in docs/spaces_2d.md (run by hand: --gtest_also_run_disabled_tests
// --gtest_filter=*FanPathsPerSecond): 2000 rays of a 360-degree fan from r = 5 on Flamm's
// paraboloid (max edge 0.2), smooth geodesics, recorded on each backend three times in one process.
TEST(OpenCl2D, DISABLED_FanPathsPerSecond) {
  if (!have_device()) GTEST_SKIP() << "no OpenCL platform on this machine";
  const SpaceMesh2D m = space_2d("blackhole", 0.2, {{"rs", 1}, {"r_in", 1}, {"r_out", 10}});
  SurfaceWalker walker(m);
  walker.set_geodesics(Geodesics2D::kSmooth);
  constexpr int kRays = 2000;
  std::vector<SurfaceRay> rays;
  for (int c = 0; c < kRays; ++c)
    rays.push_back(*walker.launch({5, 0}, {0, 1}, M_PI - (c + 0.5) * 2 * M_PI / kRays));
  const auto cpu = make_cpu_surface_ray_walker(walker);
  const auto built = std::chrono::steady_clock::now();
  const auto opencl = make_opencl_surface_ray_walker(walker, 0, 0);
  std::printf("%zu triangles; OpenCL walker set up in %.3f s\n", m.triangles.size(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - built).count());
  for (int round = 0; round < 3; ++round)
    for (SurfaceRayWalker* backend : {cpu.get(), opencl.get()}) {
      const auto start = std::chrono::steady_clock::now();
      const std::vector<SurfacePath> paths = backend->trace(rays, 100000);
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      long points = 0;
      for (const SurfacePath& p : paths) points += static_cast<long>(p.points.size());
      std::printf("round %d, %s: %.4f s, %.0f paths/s (%ld points; first buffer %d points)\n",
                  round, backend->description().c_str(), s, kRays / s, points,
                  backend->last_path_buffers().capacity);
    }
}

// The measurement in docs/spaces_2d.md (run by hand: --gtest_also_run_disabled_tests
// --gtest_filter=*RaysPerSecond): a 16384-column panorama from r = 5 on Flamm's paraboloid
// (max edge 0.2, r_out 10), walked three times on each backend in one process, so that the
// first OpenCL launch (where PoCL compiles the kernel for its work-group size) is seen apart
// from the later ones.
TEST(OpenCl2D, DISABLED_RaysPerSecond) {
  if (!have_device()) GTEST_SKIP() << "no OpenCL platform on this machine";
  const SpaceMesh2D m = space_2d("blackhole", 0.2, {{"rs", 1}, {"r_in", 1}, {"r_out", 10}});
  const SurfaceWalker walker(m);
  constexpr int kColumns = 16384;
  std::vector<SurfaceRay> rays;
  for (int c = 0; c < kColumns; ++c)
    rays.push_back(*walker.launch({5, 0}, {0, 1}, M_PI - (c + 0.5) * 2 * M_PI / kColumns));
  const auto cpu = make_cpu_surface_ray_walker(walker);
  const auto built = std::chrono::steady_clock::now();
  const auto opencl = make_opencl_surface_ray_walker(walker, 0, 0);
  std::printf("%zu triangles; OpenCL walker set up in %.3f s\n", m.triangles.size(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - built).count());
  for (int round = 0; round < 3; ++round)
    for (SurfaceRayWalker* backend : {cpu.get(), opencl.get()}) {
      const auto start = std::chrono::steady_clock::now();
      const std::vector<Ray2DHit> hits = backend->walk(rays, 100000);
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      long crossings = 0;
      for (const Ray2DHit& h : hits) crossings += h.crossings;
      std::printf("round %d, %s: %.4f s, %.0f rays/s (%ld crossings)\n", round,
                  backend->description().c_str(), s, kColumns / s, crossings);
    }
}

}  // namespace
}  // namespace spacemesh
