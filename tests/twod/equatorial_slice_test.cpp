// The equatorial slice (issue 16): the 2D black hole (Flamm's paraboloid) is the plane z = 0 of
// the 3D black hole's chart, so a ray launched in that plane on the 3D mesh and the same ray on
// the 2D mesh are the same geodesic of the same surface, each within its own discretisation
// error of the exact one (the radial quadrature reference).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "spacemesh/meshing/space_mesh_2d.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/reference/radial_geodesic.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/tracer/walker2d.h"

namespace spacemesh {
namespace {

TEST(EquatorialSlice, BlackHole2DAnd3DExitAnglesAgree) {
  // rs = 1, r from 1 to 10 in both. The 3D mesh is the tracer tests' black hole (max edge 1.3
  // in R^4); the 2D mesh is finer (max edge 0.25 in R^3), since it is cheap.
  SpaceSpec spec;
  spec.space = "blackhole";
  spec.resolution.max_edge = 1.3;
  GenerateOptions generate;
  generate.quiet = true;
  generate.run_checks = false;
  const PackedMesh mesh3 = pack_bases(generate_space(spec, generate).mesh);
  const PointLocator locator(mesh3);
  const auto walker3 = make_cpu_walker(mesh3);
  Space2DOptions options;
  options.space = "blackhole";
  options.max_edge = 0.25;
  const SurfaceWalker walker2(generate_space_2d(options));
  const reference::RadialSpace exact{reference::RadialProfile::blackhole(1), 1, 10};

  double worst = 0;
  for (double b : {2.5, 3.5, 5.0, 6.5}) {
    // From (-7, b) along +x: impact parameter b, bent toward the hole.
    const RayHit hit3 =
        walker3->walk({chart_ray(mesh3, locator, {-7, b, 0}, {1, 0, 0}).value()}, 20000)[0];
    ASSERT_EQ(hit3.status, RayStatus::kBoundary) << "b = " << b;
    ASSERT_EQ(mesh3.boundary_names.at(hit3.boundary_id), "outer");
    const Vec3 end3 = chart_point(mesh3, hit3.base, hit3.position);
    const Ray2DHit hit2 = walker2.trace({-7, b}, {1, 0}, 100000);
    ASSERT_EQ(hit2.status, Ray2DStatus::kBoundary) << "b = " << b;
    ASSERT_EQ(walker2.mesh().boundary_names.at(hit2.boundary), "outer");
    const reference::ExitResult ref = reference::exact_exit(exact, {-7, b, 0}, {1, 0, 0});
    const double angle3 = std::atan2(end3[1], end3[0]),
                 angle2 = std::atan2(hit2.chart[1], hit2.chart[0]);
    const double angle_exact = std::atan2(ref.point[1], ref.point[0]);
    const double straight = std::atan2(b, std::sqrt(100 - b * b));
    std::printf("b = %.1f: exit angle 3D %.4f, 2D %.4f, exact %.4f (straight %.4f), 3D z %.4f\n", b,
                angle3, angle2, angle_exact, straight, end3[2]);
    // Measured (the printed lines): the two agree within 0.0055 rad; the 3D ray is within
    // 0.0056 rad of the exact angle and the 2D ray within 0.0031, while the bending
    // (straight - exact) is 0.19 to 0.60 rad. Asserted with some margin over those.
    EXPECT_NEAR(angle3, angle2, 0.015) << "b = " << b;
    EXPECT_NEAR(angle2, angle_exact, 0.01) << "b = " << b;
    EXPECT_NEAR(angle3, angle_exact, 0.015) << "b = " << b;
    EXPECT_LT(angle2, straight - 0.1) << "the 2D ray must bend toward the hole";
    EXPECT_LT(std::abs(end3[2]), 0.3) << "the 3D ray must stay in the equatorial plane";
    worst = std::max(worst, std::abs(angle3 - angle2));
  }
  std::printf("largest 3D - 2D exit angle difference: %.4f rad\n", worst);
}

}  // namespace
}  // namespace spacemesh
