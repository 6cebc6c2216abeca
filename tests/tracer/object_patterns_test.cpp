// Checker and texture colours on objects (docs/scenes.md): in flat space, rays meet a checkered or
// textured sphere where the analytic ray-sphere intersection says, and the colour object_colour
// gives each hit is the one the analytic hit point predicts (its checker cube in the sphere's
// frame, or its longitude and latitude about the centre); the other shapes' frames and
// parametrisations at known surface points; and a render's pixel through the render path.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/object_shading.h"
#include "spacemesh/tracer/render.h"
#include "spacemesh/tracer/scene.h"
#include "spacemesh/tracer/walker.h"
#include "test_meshes.h"

namespace spacemesh::test {
namespace {

const PackedMesh& flat_box() {
  static const PackedMesh mesh = pack_bases(grid_mesh({-2, -2, -2}, {2, 2, 2}, {7, 7, 7}));
  return mesh;
}

SceneObject sphere(const Vec3& c, double r) {
  SceneObject o;
  o.name = "ball";
  o.shape = ObjectShape::kSphere;
  o.center = c;
  o.radius = r;
  return o;
}

// The nearer crossing t >= 0 of p + t d (|d| = 1) with the sphere, or infinity.
double ray_sphere(const Vec3& p, const Vec3& d, const Vec3& c, double r) {
  const Vec3 oc = sub(p, c);
  const double b = dot(oc, d), disc = b * b - (dot(oc, oc) - r * r);
  if (disc < 0) return INFINITY;
  const double t = -b - std::sqrt(disc);
  return t >= 0 ? t : INFINITY;
}

// What object_colour gives a surface colour under the headlight of the given cosine.
std::array<int, 3> headlit(const Vec3& colour, double cosine) {
  const double light = kObjectAmbient + (1 - kObjectAmbient) * cosine;
  std::array<int, 3> rgb{};
  for (int c = 0; c < 3; ++c)
    rgb[c] = static_cast<int>(std::lround(255 * std::clamp(colour[c] * light, 0.0, 1.0)));
  return rgb;
}

// A 64 x 32 equirectangular texture of four flat quadrants: north (top rows, theta < 90 degrees)
// and south, west (left columns, phi < 0) and east.
const Vec3 kNorthWest{200 / 255.0, 40 / 255.0, 10 / 255.0}, kNorthEast{20 / 255.0, 220 / 255.0, 0},
    kSouthWest{0, 30 / 255.0, 230 / 255.0}, kSouthEast{250 / 255.0, 250 / 255.0, 60 / 255.0};
std::shared_ptr<const RgbImage> quadrant_texture() {
  auto image = std::make_shared<RgbImage>();
  image->width = 64;
  image->height = 32;
  image->pixels.resize(3 * 64 * 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) {
      const Vec3& c =
          y < 16 ? (x < 32 ? kNorthWest : kNorthEast) : (x < 32 ? kSouthWest : kSouthEast);
      for (int k = 0; k < 3; ++k)
        image->at(x, y)[k] = static_cast<uint8_t>(std::lround(255 * c[k]));
    }
  return image;
}

// The quadrant colour of a direction's polar angle and azimuth, or nullptr within `margin`
// (radians) of a quadrant edge, where the bilinear sampler blends (half a texel is 0.05 rad).
const Vec3* quadrant_of(double theta, double phi, double margin) {
  if (std::abs(theta - M_PI / 2) < margin || std::abs(phi) < margin ||
      M_PI - std::abs(phi) < margin || theta < margin || theta > M_PI - margin)
    return nullptr;
  const bool north = theta<M_PI / 2, east = phi> 0;
  return north ? (east ? &kNorthEast : &kNorthWest) : (east ? &kSouthEast : &kSouthWest);
}

void expect_colour_near(const Vec3& got, const Vec3& want, const std::string& what) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 1e-9) << what << " channel " << c;
}

struct Shot {
  std::vector<Vec3> from, dir;
  std::vector<RayHit> hits;
};

// 400 rays from the -x side at random points of the sphere's front half, walked among `objects`.
Shot shoot(const std::shared_ptr<const ObjectIndex>& objects, const Vec3& centre, double radius) {
  const PackedMesh& mesh = flat_box();
  const PointLocator locator(mesh);
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> spread(-1, 1);
  Shot shot;
  std::vector<RayStart> rays;
  for (int n = 0; n < 400; ++n) {
    const Vec3 p{-1.8, 0.5 * spread(rng), 0.5 * spread(rng)};
    const Vec3 target = add(centre, scale(Vec3{spread(rng), spread(rng), spread(rng)}, radius));
    const Vec3 d = normalized(sub(target, p));
    rays.push_back(*chart_ray(mesh, locator, p, d));
    shot.from.push_back(p);
    shot.dir.push_back(d);
  }
  auto walker = make_cpu_walker(mesh);
  walker->set_objects(objects);
  shot.hits = walker->walk(rays, 100000);
  return shot;
}

// Every hit on a checkered sphere has the colour of the checker cube that its analytic hit point
// lies in, in cubes of edge 0.3 with cube 0 centred on the sphere's centre (not the chart's
// origin): colour where the sum of the cube indices is even, color2 where it is odd.
TEST(ObjectPatterns, ACheckeredSphereIsColouredByTheCubeOfItsAnalyticHitPoint) {
  const PackedMesh& mesh = flat_box();
  const Vec3 centre{0.3, -0.2, 0.1};
  const double radius = 0.7, size = 0.3;
  SceneObject ball = sphere(centre, radius);
  ball.color = {1, 0.25, 0};
  ball.checker_color2 = {0, 0.5, 1};
  ball.checker_size = size;
  ball.pattern = SceneObject::Pattern::kChecker;
  auto objects = std::make_shared<const ObjectIndex>(index_objects(mesh, {ball}));
  const Shot shot = shoot(objects, centre, radius);
  int counted[2] = {0, 0};
  for (size_t n = 0; n < shot.hits.size(); ++n) {
    const double t = ray_sphere(shot.from[n], shot.dir[n], centre, radius);
    if (!std::isfinite(t)) continue;
    ASSERT_EQ(shot.hits[n].status, RayStatus::kObject) << n;
    const Vec3 q = sub(add(shot.from[n], scale(shot.dir[n], t)), centre);
    long sum = 0;
    bool near_edge = false;
    for (int c = 0; c < 3; ++c) {
      const double u = q[c] / size + 0.5;
      near_edge = near_edge || std::abs(u - std::round(u)) < 1e-3;
      sum += static_cast<long>(std::floor(u));
    }
    if (near_edge) continue;
    const int parity = static_cast<int>((sum % 2 + 2) % 2);
    ++counted[parity];
    const double cosine = -dot(shot.dir[n], scale(q, 1 / radius));
    const auto want = headlit(parity == 0 ? ball.color : ball.checker_color2, cosine);
    const auto got = object_colour(mesh, *objects, shot.hits[n]);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 1) << n << " channel " << c;
  }
  // Both colours are seen, many times each.
  EXPECT_GT(counted[0], 60);
  EXPECT_GT(counted[1], 60);
}

// Every hit on a textured sphere has the colour of the texture's quadrant at the analytic hit
// point's latitude (north = +z) and longitude (atan2(y, x) about the centre; west = negative).
TEST(ObjectPatterns, ATexturedSphereShowsItsLongitudeAndLatitude) {
  const PackedMesh& mesh = flat_box();
  const Vec3 centre{0.3, -0.2, 0.1};
  const double radius = 0.7;
  SceneObject ball = sphere(centre, radius);
  ball.texture = quadrant_texture();
  ball.texture_file = "quadrants.png";
  ball.pattern = SceneObject::Pattern::kTexture;
  auto objects = std::make_shared<const ObjectIndex>(index_objects(mesh, {ball}));
  const Shot shot = shoot(objects, centre, radius);
  int seen_west = 0, seen_east = 0, seen_north = 0, seen_south = 0;
  for (size_t n = 0; n < shot.hits.size(); ++n) {
    const double t = ray_sphere(shot.from[n], shot.dir[n], centre, radius);
    if (!std::isfinite(t)) continue;
    ASSERT_EQ(shot.hits[n].status, RayStatus::kObject) << n;
    const Vec3 q = sub(add(shot.from[n], scale(shot.dir[n], t)), centre);
    const double theta = std::acos(q[2] / radius), phi = std::atan2(q[1], q[0]);
    const Vec3* quadrant = quadrant_of(theta, phi, 0.12);
    if (!quadrant) continue;
    (phi > 0 ? seen_east : seen_west) += 1;
    (theta < M_PI / 2 ? seen_north : seen_south) += 1;
    const auto want = headlit(*quadrant, -dot(shot.dir[n], scale(q, 1 / radius)));
    const auto got = object_colour(mesh, *objects, shot.hits[n]);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 1) << n << " channel " << c;
  }
  // The rays come from -x, so they see longitudes around 180 degrees on both sides of it.
  EXPECT_GT(seen_west, 40);
  EXPECT_GT(seen_east, 40);
  EXPECT_GT(seen_north, 40);
  EXPECT_GT(seen_south, 40);
}

// A rotated box's checker is laid out along its own axes, from its centre: random points on its
// faces get the cube of their coordinates in the box's frame, a face that lies exactly on a cube
// boundary taking the cubes just inside it.
TEST(ObjectPatterns, ABoxCheckerFollowsTheBoxsAxes) {
  SceneObject box;
  box.name = "crate";
  box.shape = ObjectShape::kBox;
  box.center = {0.4, -0.3, 0.2};
  box.half_size = {1.0, 0.55, 0.75};  // 0.75 / 0.5 + 0.5 = 2: the z faces lie on boundaries
  const double a = 0.6;               // about z by a, then the box's x axis tilted by 90 degrees
  box.axes = {Vec3{std::cos(a), std::sin(a), 0}, Vec3{0, 0, 1}, Vec3{std::sin(a), -std::cos(a), 0}};
  box.checker_size = 0.5;
  box.color = {1, 0, 0};
  box.checker_color2 = {0, 0, 1};
  box.pattern = SceneObject::Pattern::kChecker;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> face(0, 5);
  int counted[2] = {0, 0};
  for (int n = 0; n < 600; ++n) {
    const int f = face(rng), axis = f / 2;
    const double side = f % 2 ? 1.0 : -1.0;
    Vec3 local{unit(rng) * box.half_size[0], unit(rng) * box.half_size[1],
               unit(rng) * box.half_size[2]};
    local[axis] = side * box.half_size[axis];
    long sum = 0;
    bool near_edge = false;
    for (int c = 0; c < 3; ++c) {
      // Just inside the face the point is on.
      const double x = c == axis ? side * (box.half_size[c] - 1e-6) : local[c];
      const double u = x / box.checker_size + 0.5;
      if (c != axis) near_edge = near_edge || std::abs(u - std::round(u)) < 1e-3;
      sum += static_cast<long>(std::floor(u));
    }
    if (near_edge) continue;
    const int parity = static_cast<int>((sum % 2 + 2) % 2);
    ++counted[parity];
    Vec3 p = box.center;
    for (int c = 0; c < 3; ++c) p = add(p, scale(box.axes[c], local[c]));
    const Vec3 outward = scale(box.axes[axis], side);
    expect_colour_near(object_surface_colour(box, p, outward),
                       parity == 0 ? box.color : box.checker_color2, "point " + std::to_string(n));
  }
  EXPECT_GT(counted[0], 150);
  EXPECT_GT(counted[1], 150);
}

// Cylinder: angle around its axis and height along it (top row at `to`); disc: angle around its
// normal and distance from its centre (top row at the centre), in the frames object_frame names.
TEST(ObjectPatterns, CylinderAndDiscTexturesUseAngleAndHeightOrRadius) {
  SceneObject pole;
  pole.name = "pole";
  pole.shape = ObjectShape::kCylinder;
  pole.from = {0, 0, 0};
  pole.to = {0, 0, 2};
  pole.radius = 0.5;
  pole.texture = quadrant_texture();
  pole.pattern = SceneObject::Pattern::kTexture;
  // phi = 90 degrees (east), three quarters up (north); then phi = -90, a quarter up.
  expect_colour_near(object_surface_colour(pole, {0, 0.5, 1.5}, {0, 1, 0}), kNorthEast, "pole NE");
  expect_colour_near(object_surface_colour(pole, {0, -0.5, 0.5}, {0, -1, 0}), kSouthWest,
                     "pole SW");
  // Along x the frame's axis 0 is the chart's y (x is too close to the axis) and axis 1 = x * y =
  // z, so the point at chart +z is at phi = 90 degrees.
  SceneObject lying = pole;
  lying.to = {2, 0, 0};
  expect_colour_near(object_surface_colour(lying, {1.5, 0, 0.5}, {0, 0, 1}), kNorthEast,
                     "lying NE");
  expect_colour_near(object_surface_colour(lying, {0.5, 0, -0.5}, {0, 0, -1}), kSouthWest,
                     "lying SW");
  // Turned end for end, axis 2 points the other way and the frame stays right-handed.
  SceneObject flipped = pole;
  std::swap(flipped.from, flipped.to);
  const PatternFrame f = pattern_frame(flipped);
  EXPECT_NEAR(f.axes[2][2], -1, 1e-12);
  EXPECT_NEAR(dot(cross(f.axes[0], f.axes[1]), f.axes[2]), 1, 1e-12);  // right-handed

  SceneObject disc;
  disc.name = "disc";
  disc.shape = ObjectShape::kDisc;
  disc.center = {0.2, 0.1, 0};
  disc.normal = {0, 0, 1};
  disc.radius = 1;
  disc.texture = quadrant_texture();
  disc.pattern = SceneObject::Pattern::kTexture;
  // Near the centre (north rows), east; near the rim (south rows), west.
  expect_colour_near(object_surface_colour(disc, {0.2, 0.4, 0}, {0, 0, 1}), kNorthEast, "disc NE");
  expect_colour_near(object_surface_colour(disc, {0.2, -0.7, 0}, {0, 0, -1}), kSouthWest,
                     "disc SW");
}

// Through the render path (shade_hits with the objects): the centre pixel of a frame looking
// along +x at a checkered ball centred at x = 0.5 (radius 0.5) meets it at the chart origin,
// which is -1.25 cubes of 0.4 from its centre along x: cube -1, so color2.
TEST(ObjectPatterns, TheRenderPathDrawsTheChecker) {
  const PackedMesh& mesh = flat_box();
  const PointLocator locator(mesh);
  SceneObject ball = sphere({0.5, 0, 0}, 0.5);
  ball.color = {1, 1, 1};
  ball.checker_color2 = {0, 0.6, 0};
  ball.checker_size = 0.4;
  ball.pattern = SceneObject::Pattern::kChecker;
  auto objects = std::make_shared<const ObjectIndex>(index_objects(mesh, {ball}));
  CameraSpec spec;
  spec.eye = {-1.5, 0, 0};
  spec.look = {1, 0, 0};
  spec.width = 33;
  spec.height = 25;
  const Camera camera(mesh, locator, spec);
  auto walker = make_cpu_walker(mesh);
  walker->set_objects(objects);
  const auto hits = trace_frame(camera, *walker, {});
  ShadeSpec shade;
  shade.kind = ShadeKind::kBoundary;
  shade.objects = objects.get();
  const RgbImage image = shade_hits(mesh, hits, 33, 25, shade);
  const uint8_t* centre = image.at(16, 12);
  EXPECT_EQ(centre[0], 0);
  EXPECT_NEAR(centre[1], 153, 2);
  EXPECT_EQ(centre[2], 0);
}

}  // namespace
}  // namespace spacemesh::test
