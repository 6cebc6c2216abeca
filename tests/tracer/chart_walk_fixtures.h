// Walking rays given by chart points and chart directions with the double CPU walker, and reading
// where they leave in the chart: what the metric-space tests (Ellis, Kerr) compare with their
// closed forms, and the glued boxes (periodic, twisted) compare with straight lines.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/walker.h"

namespace spacemesh::test {

struct ChartExit {
  RayHit hit;
  Vec3 chart{};
};

// One ray from each from[i] along dirs[i] (flat geodesics, the walker's defaults); a start that
// is not in the mesh fails the test and returns no exits.
inline std::vector<ChartExit> walk_chart_rays(const PackedMesh& mesh, const std::vector<Vec3>& from,
                                              const std::vector<Vec3>& dirs) {
  const PointLocator locator(mesh);
  auto walker = make_cpu_walker(mesh, Precision::kDouble);
  std::vector<RayStart> rays;
  for (size_t i = 0; i < from.size(); ++i) {
    auto ray = chart_ray(mesh, locator, from[i], dirs[i]);
    EXPECT_TRUE(ray.has_value()) << "ray " << i;
    if (!ray) return {};
    rays.push_back(*ray);
  }
  std::vector<ChartExit> exits;
  for (const RayHit& hit : walker->walk(rays, 1000000))
    exits.push_back({hit, chart_point(mesh, hit.base, hit.position)});
  return exits;
}

// One ray from `from` along `dir` that stops after `max_length` (or at a boundary).
inline RayHit walk_one(const PackedMesh& packed, const Vec3& from, const Vec3& dir,
                       double max_length, GeodesicModel model = GeodesicModel::kFlat) {
  const PointLocator locator(packed);
  auto ray = chart_ray(packed, locator, from, dir);
  EXPECT_TRUE(ray.has_value());
  ray->max_length = max_length;
  return make_cpu_walker(packed, Precision::kDouble, 1, model)->walk({*ray}, 100000)[0];
}

// The distance between two points of the unit box, modulo the unit lattice along the glued axes.
inline double distance_modulo(const Vec3& a, const Vec3& b, const std::array<bool, 3>& glued) {
  double sum = 0;
  for (int c = 0; c < 3; ++c) {
    double d = a[c] - b[c];
    if (glued[c]) d -= std::round(d);
    sum += d * d;
  }
  return std::sqrt(sum);
}

}  // namespace spacemesh::test
