// A camera exactly on a vertex, an edge or a face, inside the mesh or on its boundary: the eye
// tet is ambiguous there, and a locator or walk that mishandles the tie would crash, return NaN or
// lose rays. In the flat box every ray is a straight line, so each one must leave through the box
// surface (|coordinate| = 1) at exactly the straight-line distance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/error.h"

namespace spacemesh {
namespace {

class CameraOnFeatures : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    SpaceSpec spec;
    spec.space = "flat";
    spec.resolution.max_volume = 0.02;
    GenerateOptions options;
    options.quiet = true;
    mesh_ = new PackedMesh(pack_bases(generate_space(spec, options).mesh));
  }
  static void TearDownTestSuite() { delete mesh_; }

  static bool on_box(const Vec3& p) {
    return std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])}) > 1 - 1e-12;
  }

  // Renders a small image from `eye` toward `target` and checks every ray against the straight
  // line through the box.
  static void expect_straight_rays(const Vec3& eye, const Vec3& target, const char* what) {
    SCOPED_TRACE(what);
    const PointLocator locator(*mesh_);
    CameraSpec spec;
    spec.eye = eye;
    for (int c = 0; c < 3; ++c) spec.look[c] = target[c] - eye[c];
    spec.up = std::abs(spec.look[2]) >
                      0.9 * std::sqrt(spec.look[0] * spec.look[0] + spec.look[1] * spec.look[1] +
                                      spec.look[2] * spec.look[2])
                  ? Vec3{1, 0, 0}
                  : Vec3{0, 0, 1};
    spec.fov_degrees = 70;
    spec.width = 12;
    spec.height = 9;
    const Camera camera(*mesh_, locator, spec);
    const std::vector<RayStart> rays = camera.all_rays();
    const std::vector<RayHit> hits =
        make_cpu_walker(*mesh_, Precision::kDouble, 1)->walk(rays, 100000);
    ASSERT_EQ(hits.size(), rays.size());
    int boundary = 0;
    for (size_t n = 0; n < hits.size(); ++n) {
      const RayHit& hit = hits[n];
      ASSERT_TRUE(std::isfinite(hit.length)) << "pixel " << n;
      if (hit.status != RayStatus::kBoundary) continue;
      ++boundary;
      const Vec3 end = chart_point(*mesh_, hit.base, hit.position);
      EXPECT_TRUE(on_box(end)) << "pixel " << n << " ended inside the box";
      const double straight =
          std::sqrt((end[0] - eye[0]) * (end[0] - eye[0]) + (end[1] - eye[1]) * (end[1] - eye[1]) +
                    (end[2] - eye[2]) * (end[2] - eye[2]));
      EXPECT_NEAR(hit.length, straight, 1e-9) << "pixel " << n;
    }
    // Every ray of a flat box reaches its boundary; a tie broken badly shows up as degenerate.
    EXPECT_EQ(boundary, static_cast<int>(hits.size()));
  }

  static inline PackedMesh* mesh_ = nullptr;
};

TEST_F(CameraOnFeatures, InteriorVertexEdgeAndFace) {
  // The interior vertex nearest the centre, one of its edges and one of its faces.
  int32_t best_tet = -1, best_local = -1;
  double best = INFINITY;
  for (size_t t = 0; t < mesh_->tets.size(); ++t)
    for (int k = 0; k < 4; ++k) {
      const Vec3& p = mesh_->chart[mesh_->tets[t][k]];
      const double r = std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
      if (r < best) {
        best = r;
        best_tet = static_cast<int32_t>(t);
        best_local = k;
      }
    }
  ASSERT_LT(best, 0.9) << "the box mesh has no interior vertex";
  const Tet& tet = mesh_->tets[best_tet];
  const Vec3 a = mesh_->chart[tet[best_local]];
  const Vec3 b = mesh_->chart[tet[(best_local + 1) % 4]];
  const Vec3 c = mesh_->chart[tet[(best_local + 2) % 4]];
  Vec3 edge{}, face{};
  for (int i = 0; i < 3; ++i) {
    edge[i] = 0.5 * (a[i] + b[i]);
    face[i] = (a[i] + b[i] + c[i]) / 3.0;
  }
  for (const Vec3& target : {Vec3{1, 0.3, 0.1}, Vec3{-0.2, -1, 0.4}, Vec3{0.1, 0.2, 1}}) {
    expect_straight_rays(a, target, "eye on an interior vertex");
    expect_straight_rays(edge, target, "eye on an interior edge");
    expect_straight_rays(face, target, "eye on an interior face");
  }
}

TEST_F(CameraOnFeatures, BoundaryCornerEdgeAndFaceLookingIn) {
  expect_straight_rays({1, 1, 1}, {0, 0, 0}, "eye on a corner of the box");
  expect_straight_rays({1, 1, 0.25}, {0, 0, 0.1}, "eye on an edge of the box");
  expect_straight_rays({1, 0.3, -0.2}, {-1, 0.1, 0}, "eye on a face of the box");
}

TEST_F(CameraOnFeatures, JustOutsideTheBoundaryIsOutside) {
  const PointLocator locator(*mesh_);
  CameraSpec spec;
  spec.eye = {1 + 1e-6, 0.3, -0.2};
  spec.look = {-1, 0, 0};
  try {
    const Camera camera(*mesh_, locator, spec);
    FAIL() << "an eye 1e-6 outside the box was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 1);
    EXPECT_NE(std::string(e.what()).find("outside the mesh"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace spacemesh
