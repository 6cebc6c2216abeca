// The tracer walks the cubic wormhole: rays down the tunnel come out of the far mouth, and rays
// that circle the tunnel end as max_steps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/meshing/recipes.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/walker.h"

namespace spacemesh {
namespace {

double max_norm(const Vec4& p) {
  return std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
}

SpaceMesh cubic_wormhole() {
  SpaceSpec spec;
  spec.space = "cubic-wormhole";
  spec.steps = 4;
  spec.subdivisions = 2;
  spec.parameters = {{"throat", 1}, {"mouth", 3}, {"length", 2}};
  return build_extrusion_recipe(spec, {});
}

TEST(CubicWormholeTrace, RaysDownTheTunnelLeaveThroughTheFarMouth) {
  const SpaceMesh mesh = cubic_wormhole();
  const PackedMesh packed = pack_bases(mesh);
  const PointLocator locator(packed);
  // Sheet A's chart radius is throat + (mouth - s), so chart (2, 0.13, 0.07) lies on the layer
  // of half size s = 2 at w = 0, and +x in the chart (growing radius) heads for the throat.
  const int32_t mouth_b = boundary_id_of(mesh, "mouth_b");
  for (const Vec3& direction : {Vec3{1, 0.2, 0.1}, Vec3{1, -0.15, 0.05}, Vec3{1, 0.02, -0.3}}) {
    const auto ray = chart_ray(packed, locator, {2, 0.13, 0.07}, direction);
    ASSERT_TRUE(ray.has_value());
    const TracedPath path = trace_path(packed, *ray, 10000);
    ASSERT_EQ(path.hit.status, RayStatus::kBoundary);
    EXPECT_EQ(path.hit.boundary_id, mouth_b);
    const Vec4 end = embedding_point(packed, path.hit.base, path.hit.position);
    EXPECT_NEAR(end[3], 2, 1e-9);         // on the far sheet, w = length
    EXPECT_NEAR(max_norm(end), 3, 1e-9);  // at its mouth
    // It went through the tunnel: some point of the path is inside it, at mid length.
    const bool crossed_tunnel =
        std::any_of(path.points.begin(), path.points.end(), [&](const PathPoint& p) {
          const Vec4 q = embedding_point(packed, p.base, p.position);
          return q[3] > 0.5 && q[3] < 1.5 && std::abs(max_norm(q) - 1) < 1e-9;
        });
    EXPECT_TRUE(crossed_tunnel);
    // Straight in the unfolded tunnel: at least the 1 + 2 + 2 of the axis, and not much more.
    EXPECT_GT(path.hit.length, 5 - 1e-9);
    EXPECT_LT(path.hit.length, 5.5);
  }
}

TEST(CubicWormholeTrace, RaysCirclingTheTunnelEndAsMaxSteps) {
  const SpaceMesh mesh = cubic_wormhole();
  const PackedMesh packed = pack_bases(mesh);
  const PointLocator locator(packed);
  // In the tunnel (chart radius mouth + w = 4, so w = 1), heading sideways round the throat cube.
  const auto ray = chart_ray(packed, locator, {4, 1.2, 0.4}, {0, 1, 0});
  ASSERT_TRUE(ray.has_value());
  const RayHit hit = make_cpu_walker(packed)->walk({*ray}, 400).front();
  EXPECT_EQ(hit.status, RayStatus::kMaxSteps) << ray_status_name(hit.status);
  EXPECT_EQ(hit.steps, 400);
  const Vec4 end = embedding_point(packed, hit.base, hit.position);
  EXPECT_NEAR(max_norm(end), 1, 1e-9);  // still in the tunnel,
  EXPECT_NEAR(end[3], 1, 1e-6);         // at the w it started from: a closed geodesic
  EXPECT_GT(hit.length, 10 * 8);        // after many laps round the throat (perimeter 8)
}

}  // namespace
}  // namespace spacemesh
