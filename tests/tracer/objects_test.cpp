// Objects inside the space: the walk stops at the first object surface, where analytic
// intersection says in flat space; objects hidden in flat space are seen around a black hole;
// the OpenCL kernel agrees with the CPU reference; the binning finds every tet an object reaches.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "space_fixtures.h"
#include "spacemesh/meshing/surface.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/object_shading.h"
#include "spacemesh/tracer/render.h"
#include "spacemesh/tracer/scene.h"
#include "spacemesh/tracer/smooth.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/error.h"
#include "test_meshes.h"
#include "walk_host.h"

namespace spacemesh::test {
namespace {

namespace K = kernel_double;

K::sm_ray_start to_kernel_start(const RayStart& r) {
  K::sm_ray_start start{};
  start.u = r.position[0];
  start.v = r.position[1];
  start.w = r.position[2];
  start.du = r.direction[0];
  start.dv = r.direction[1];
  start.dw = r.direction[2];
  start.max_length = r.max_length;
  start.base = r.base;
  return start;
}

const Vec3 kLower{-2, -2, -2}, kUpper{2, 2, 2};

const PackedMesh& flat_box() {
  static const PackedMesh mesh = pack_bases(grid_mesh(kLower, kUpper, {7, 7, 7}));
  return mesh;
}

SceneObject sphere(const std::string& name, const Vec3& c, double r) {
  SceneObject o;
  o.name = name;
  o.shape = ObjectShape::kSphere;
  o.center = c;
  o.radius = r;
  return o;
}

SceneObject mesh_object(const std::string& name, const TriangleSurface& surface, const Vec3& at) {
  SceneObject o;
  o.name = name;
  o.shape = ObjectShape::kMesh;
  o.file = surface.source;
  for (const Vec3& v : surface.vertices) o.mesh_vertices.push_back(add(v, at));
  for (const Tri& f : surface.faces) o.mesh_faces.push_back(f);
  return o;
}

std::shared_ptr<const ObjectIndex> indexed(const PackedMesh& mesh,
                                           std::vector<SceneObject> objects) {
  return std::make_shared<const ObjectIndex>(index_objects(mesh, std::move(objects)));
}

// The analytic first crossing t >= 0 of p + t d with the sphere, or infinity.
double ray_sphere(const Vec3& p, const Vec3& d, const Vec3& c, double r) {
  const Vec3 oc = sub(p, c);
  const double a = dot(d, d), b = dot(oc, d), cc = dot(oc, oc) - r * r;
  const double disc = b * b - a * cc;
  if (disc < 0) return INFINITY;
  const double t0 = (-b - std::sqrt(disc)) / a, t1 = (-b + std::sqrt(disc)) / a;
  return t0 >= 0 ? t0 : (t1 >= 0 ? t1 : INFINITY);
}

// The analytic entry of p + t d into an oriented box (slabs), with the entry face's normal.
double ray_box(const Vec3& p, const Vec3& d, const SceneObject& box, Vec3* normal) {
  double t_near = -INFINITY, t_far = INFINITY;
  for (int a = 0; a < 3; ++a) {
    const double q = dot(box.axes[a], sub(p, box.center)), r = dot(box.axes[a], d);
    const double h = box.half_size[a];
    if (r == 0) {
      if (std::abs(q) > h) return INFINITY;
      continue;
    }
    const double s0 = (-h - q) / r, s1 = (h - q) / r;
    if (std::min(s0, s1) > t_near) {
      t_near = std::min(s0, s1);
      *normal = scale(box.axes[a], r > 0 ? -1.0 : 1.0);  // entered against the axis when r > 0
    }
    t_far = std::min(t_far, std::max(s0, s1));
  }
  if (t_near > t_far || t_near < 0) return INFINITY;
  return t_near;
}

std::vector<RayHit> walk(const PackedMesh& mesh, const std::vector<RayStart>& rays,
                         std::shared_ptr<const ObjectIndex> objects,
                         GeodesicModel model = GeodesicModel::kFlat,
                         Precision precision = Precision::kDouble) {
  auto walker = make_cpu_walker(mesh, precision, 0, model);
  walker->set_objects(std::move(objects));
  return walker->walk(rays, 100000);
}

// The frames of the shading tests: 32 x 24 pixels from (-1.5, 0, 0) looking down +x in the flat
// box, so the centre pixel looks straight at an orange ball of radius 0.5 at (0.5, 0, 0), walked
// on the CPU among the objects.
struct BallFrame {
  std::shared_ptr<const ObjectIndex> objects;
  Camera camera;
  std::unique_ptr<Walker> walker;
};

BallFrame orange_ball_frame() {
  const PackedMesh& mesh = flat_box();
  SceneObject ball = sphere("ball", {0.5, 0, 0}, 0.5);
  ball.color = {1, 0.5, 0};
  auto objects = indexed(mesh, {ball});
  CameraSpec spec;
  spec.eye = {-1.5, 0, 0};
  spec.look = {1, 0, 0};
  spec.width = 32;
  spec.height = 24;
  auto walker = make_cpu_walker(mesh);
  walker->set_objects(objects);
  return {objects, Camera(mesh, PointLocator(mesh), spec), std::move(walker)};
}

// A 90-degree view of the black hole from (0, -7, 1), over the ring of radius 4 around it in the
// z = 0 plane (64 x 48 pixels).
Camera camera_over_the_ring(const PackedMesh& mesh) {
  CameraSpec spec;
  spec.eye = {0, -7, 1};
  spec.look = {0, 1, -0.1};
  spec.fov_degrees = 90;
  spec.width = 64;
  spec.height = 48;
  return Camera(mesh, PointLocator(mesh), spec);
}

// Place k of `count` evenly spaced on that ring.
Vec3 on_the_ring(int k, int count) {
  const double a = 2 * M_PI * k / count;
  return {4 * std::cos(a), 4 * std::sin(a), 0};
}

// Twelve balls of radius 0.7 on the ring.
std::vector<SceneObject> ring_of_balls() {
  std::vector<SceneObject> ring;
  for (int k = 0; k < 12; ++k)
    ring.push_back(sphere("ball" + std::to_string(k), on_the_ring(k, 12), 0.7));
  return ring;
}

TEST(Objects, FlatSphereIsHitWhereRaySphereIntersectionSays) {
  const PackedMesh& mesh = flat_box();
  const PointLocator locator(mesh);
  const Vec3 centre{0.3, -0.2, 0.1};
  const double radius = 0.7;
  auto objects = indexed(mesh, {sphere("ball", centre, radius)});
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> spread(-0.6, 0.6);
  std::vector<RayStart> rays;
  std::vector<Vec3> from, dir;
  for (int n = 0; n < 300; ++n) {
    const Vec3 p{-1.7, spread(rng), spread(rng)};
    const Vec3 target{centre[0] + spread(rng), centre[1] + spread(rng), centre[2] + spread(rng)};
    const Vec3 d = normalized(sub(target, p));
    rays.push_back(*chart_ray(mesh, locator, p, d));
    from.push_back(p);
    dir.push_back(d);
  }
  const auto hits = walk(mesh, rays, objects);
  int object_hits = 0;
  for (size_t n = 0; n < rays.size(); ++n) {
    const double t = ray_sphere(from[n], dir[n], centre, radius);
    if (!std::isfinite(t)) {
      EXPECT_EQ(hits[n].status, RayStatus::kBoundary) << n;
      continue;
    }
    ++object_hits;
    ASSERT_EQ(hits[n].status, RayStatus::kObject) << n;
    EXPECT_EQ(hits[n].object, 0);
    const ObjectHit h = object_hit(mesh, *objects, hits[n]);
    const Vec3 expected = add(from[n], scale(dir[n], t));
    EXPECT_LT(norm(sub(h.chart, expected)), 1e-9) << n;
    EXPECT_NEAR(hits[n].length, t, 1e-9) << n;  // unit chart direction, flat metric
    const Vec3 normal = scale(sub(expected, centre), 1 / radius);
    EXPECT_LT(norm(sub(h.normal, normal)), 1e-9) << n;
    EXPECT_NEAR(h.cosine, -dot(dir[n], normal), 1e-9) << n;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(h.normal_embedding[c], normal[c], 1e-9);
    EXPECT_NEAR(h.embedding[3], 0, 1e-12);
  }
  EXPECT_GT(object_hits, 150);
  EXPECT_LT(object_hits, 300);
}

TEST(Objects, FlatRotatedBoxIsHitWhereRayBoxIntersectionSays) {
  const PackedMesh& mesh = flat_box();
  const PointLocator locator(mesh);
  SceneObject box;
  box.name = "crate";
  box.shape = ObjectShape::kBox;
  box.center = {0.2, 0.1, -0.1};
  box.half_size = {0.5, 0.3, 0.4};
  const double a = 0.5, b = 0.3;  // a rotation about z by a, then about x by b
  const Vec3 ex{std::cos(a), std::sin(a), 0}, ey0{-std::sin(a), std::cos(a), 0}, ez0{0, 0, 1};
  box.axes = {ex, add(scale(ey0, std::cos(b)), scale(ez0, std::sin(b))),
              add(scale(ey0, -std::sin(b)), scale(ez0, std::cos(b)))};
  auto objects = indexed(mesh, {box});
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> spread(-0.8, 0.8);
  std::vector<RayStart> rays;
  std::vector<Vec3> from, dir;
  for (int n = 0; n < 300; ++n) {
    const Vec3 p{spread(rng), -1.8, spread(rng)};
    const Vec3 target{box.center[0] + spread(rng), box.center[1] + spread(rng),
                      box.center[2] + spread(rng)};
    const Vec3 d = normalized(sub(target, p));
    rays.push_back(*chart_ray(mesh, locator, p, d));
    from.push_back(p);
    dir.push_back(d);
  }
  const auto hits = walk(mesh, rays, objects);
  int object_hits = 0;
  for (size_t n = 0; n < rays.size(); ++n) {
    Vec3 normal{};
    const double t = ray_box(from[n], dir[n], box, &normal);
    if (!std::isfinite(t)) {
      EXPECT_EQ(hits[n].status, RayStatus::kBoundary) << n;
      continue;
    }
    ++object_hits;
    ASSERT_EQ(hits[n].status, RayStatus::kObject) << n;
    const ObjectHit h = object_hit(mesh, *objects, hits[n]);
    EXPECT_LT(norm(sub(h.chart, add(from[n], scale(dir[n], t)))), 1e-9) << n;
    EXPECT_LT(norm(sub(h.normal, normal)), 1e-9) << n;
  }
  EXPECT_GT(object_hits, 100);
}

// A cube given as 12 triangles is hit exactly where the box object with the same corners is, with
// the same normal.
TEST(Objects, ACubeMeshIsHitWhereTheBoxObjectIs) {
  const PackedMesh& mesh = flat_box();
  const PointLocator locator(mesh);
  const Vec3 lo{-0.4, -0.3, -0.5}, hi{0.6, 0.5, 0.3};
  SceneObject box;
  box.name = "crate";
  box.shape = ObjectShape::kBox;
  box.center = scale(add(lo, hi), 0.5);
  box.half_size = scale(sub(hi, lo), 0.5);
  auto as_box = indexed(mesh, {box});
  auto as_mesh = indexed(mesh, {mesh_object("cube", make_box_surface(lo, hi, 1), {0, 0, 0})});
  ASSERT_EQ(as_mesh->objects[0].mesh_faces.size(), 12u);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> spread(-0.9, 0.9);
  std::vector<RayStart> rays;
  for (int n = 0; n < 300; ++n) {
    const Vec3 p{spread(rng), -1.8, spread(rng)};
    const Vec3 target{spread(rng), spread(rng), spread(rng)};
    rays.push_back(*chart_ray(mesh, locator, p, normalized(sub(target, p))));
  }
  const auto a = walk(mesh, rays, as_box);
  const auto b = walk(mesh, rays, as_mesh);
  int object_hits = 0;
  for (size_t n = 0; n < rays.size(); ++n) {
    ASSERT_EQ(a[n].status, b[n].status) << n;
    if (a[n].status != RayStatus::kObject) continue;
    ++object_hits;
    const ObjectHit ha = object_hit(mesh, *as_box, a[n]);
    const ObjectHit hb = object_hit(mesh, *as_mesh, b[n]);
    EXPECT_LT(norm(sub(ha.chart, hb.chart)), 1e-9) << n;
    EXPECT_LT(norm(sub(ha.normal, hb.normal)), 1e-9) << n;
    EXPECT_NEAR(a[n].length, b[n].length, 1e-9) << n;
  }
  EXPECT_GT(object_hits, 100);
}

// An icosphere (1280 triangles, vertices on the sphere) is hit within its tessellation error of
// the analytic sphere on the same rays: the gap between sphere and facets, over the cosine of
// the ray's incidence. Its hierarchy finds the same nearest triangle as testing all of them.
TEST(Objects, ATessellatedSphereIsHitWithinItsTessellationErrorOfTheSphere) {
  const PackedMesh& mesh = flat_box();
  const PointLocator locator(mesh);
  const Vec3 centre{0.2, 0.1, -0.1};
  const double radius = 0.8;
  const TriangleSurface ico = make_icosphere(radius, 3);
  double gap = 0;  // the largest distance from the sphere in to a facet's plane
  for (const Tri& f : ico.faces) {
    const Vec3 n = normalized(cross(sub(ico.vertices[f[1]], ico.vertices[f[0]]),
                                    sub(ico.vertices[f[2]], ico.vertices[f[0]])));
    gap = std::max(gap, radius - std::abs(dot(n, ico.vertices[f[0]])));
  }
  auto as_sphere = indexed(mesh, {sphere("ball", centre, radius)});
  auto as_mesh = indexed(mesh, {mesh_object("ico", ico, centre)});
  ASSERT_FALSE(as_mesh->meshes[0].nodes.empty());
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> spread(-0.5, 0.5);
  std::vector<RayStart> rays;
  for (int n = 0; n < 300; ++n) {
    const Vec3 p{-1.8, spread(rng), spread(rng)};
    const Vec3 target{centre[0] + spread(rng), centre[1] + spread(rng), centre[2] + spread(rng)};
    rays.push_back(*chart_ray(mesh, locator, p, normalized(sub(target, p))));
  }
  const auto a = walk(mesh, rays, as_sphere);
  const auto b = walk(mesh, rays, as_mesh);
  int compared = 0;
  for (size_t n = 0; n < rays.size(); ++n) {
    if (a[n].status != RayStatus::kObject) continue;
    const ObjectHit ha = object_hit(mesh, *as_sphere, a[n]);
    if (ha.cosine < 0.5) continue;  // near the silhouette a facet may be missed altogether
    ASSERT_EQ(b[n].status, RayStatus::kObject) << n;
    ++compared;
    const ObjectHit hb = object_hit(mesh, *as_mesh, b[n]);
    EXPECT_LE(norm(sub(ha.chart, hb.chart)), gap / ha.cosine + 1e-12) << n;
    EXPECT_GE(b[n].length, a[n].length - 1e-12) << n;  // the facets lie inside the sphere
    // The facet's normal is within the facets' angular size of the sphere's.
    EXPECT_GT(dot(ha.normal, hb.normal), 0.99) << n;
    EXPECT_LT(std::abs(dot(hb.normal, object_normal(as_mesh->objects[0], hb.chart))), 1 + 1e-12);
    EXPECT_LT(
        norm(sub(hb.normal, scale(object_normal(as_mesh->objects[0], hb.chart),
                                  dot(hb.normal, object_normal(as_mesh->objects[0], hb.chart))))),
        1e-12)
        << n;
  }
  EXPECT_GT(compared, 100);
  EXPECT_GT(gap, 0);
  EXPECT_LT(gap, 0.01);
}

TEST(Objects, CylinderAndDiscAreHitWhereAnalyticIntersectionSays) {
  const PackedMesh& mesh = flat_box();
  const PointLocator locator(mesh);
  SceneObject pole;
  pole.name = "pole";
  pole.shape = ObjectShape::kCylinder;
  pole.from = {0.5, 0, -1};
  pole.to = {0.5, 0, 1};
  pole.radius = 0.2;
  SceneObject disc;
  disc.name = "disc";
  disc.shape = ObjectShape::kDisc;
  disc.center = {-0.5, 0, 0};
  disc.normal = {1, 0, 0};
  disc.radius = 0.5;
  auto objects = indexed(mesh, {pole, disc});
  // Along -x from x = 1.8 at height z: the pole's side at x = 0.5 + sqrt(r^2 - y^2), then the disc.
  const std::vector<std::array<double, 2>> yz = {{0.0, 0.3}, {0.1, -0.5}, {0.3, 0.2}, {0.1, 1.3}};
  std::vector<RayStart> rays;
  for (const auto& p : yz) rays.push_back(*chart_ray(mesh, locator, {1.8, p[0], p[1]}, {-1, 0, 0}));
  const auto hits = walk(mesh, rays, objects);
  ASSERT_EQ(hits[0].status, RayStatus::kObject);
  EXPECT_EQ(hits[0].object, 0);
  ObjectHit h = object_hit(mesh, *objects, hits[0]);
  EXPECT_NEAR(h.chart[0], 0.7, 1e-9);
  EXPECT_LT(norm(sub(h.normal, {1, 0, 0})), 1e-9);
  h = object_hit(mesh, *objects, hits[1]);
  EXPECT_NEAR(h.chart[0], 0.5 + std::sqrt(0.04 - 0.01), 1e-9);
  // y = 0.3 misses the pole (radius 0.2) and meets the disc (radius 0.5) from its +x side.
  ASSERT_EQ(hits[2].status, RayStatus::kObject);
  EXPECT_EQ(hits[2].object, 1);
  h = object_hit(mesh, *objects, hits[2]);
  EXPECT_NEAR(h.chart[0], -0.5, 1e-9);
  EXPECT_LT(norm(sub(h.normal, {1, 0, 0})), 1e-9);
  // z = 1.3 is above the pole's top and outside the disc.
  EXPECT_EQ(hits[3].status, RayStatus::kBoundary);
}

TEST(Objects, RaysThatMissEveryBoundingSphereWalkAsWithoutObjects) {
  const PackedMesh& mesh = flat_box();
  const auto rays = [&] {
    const PointLocator locator(mesh);
    std::vector<RayStart> out;
    for (int n = 0; n < 50; ++n)
      out.push_back(*chart_ray(mesh, locator, {-1.5, -1.5 + 0.01 * n, 1.2}, {1, 0.1, 0.05}));
    return out;
  }();
  const auto plain = walk(mesh, rays, nullptr);
  // The ball is far from every ray (they stay above z = 1.2, its top is at z = 0.5).
  const auto with_ball = walk(mesh, rays, indexed(mesh, {sphere("ball", {0, 0, 0}, 0.5)}));
  const auto with_empty = walk(mesh, rays, indexed(mesh, {}));
  for (size_t n = 0; n < rays.size(); ++n)
    for (const auto* hits : {&with_ball, &with_empty}) {
      EXPECT_EQ((*hits)[n].status, RayStatus::kBoundary);
      EXPECT_EQ((*hits)[n].base, plain[n].base);
      EXPECT_EQ((*hits)[n].position, plain[n].position);
      EXPECT_EQ((*hits)[n].length, plain[n].length);
      EXPECT_EQ((*hits)[n].object, -1);
    }
}

TEST(Objects, TheNearerOfTwoObjectsOccludesTheOtherInFlatSpace) {
  const PackedMesh& mesh = flat_box();
  const PointLocator locator(mesh);
  // The far ball is listed first, so the order of the list cannot be what picks the near one.
  auto objects =
      indexed(mesh, {sphere("far", {1.2, 0, 0}, 0.5), sphere("near", {-0.2, 0, 0}, 0.3)});
  std::vector<RayStart> rays;
  for (int n = 0; n < 20; ++n)
    rays.push_back(*chart_ray(mesh, locator, {-1.8, 0.01 * n, -0.01 * n}, {1, 0, 0}));
  const auto hits = walk(mesh, rays, objects);
  for (const RayHit& hit : hits) {
    ASSERT_EQ(hit.status, RayStatus::kObject);
    EXPECT_EQ(objects->objects[hit.object].name, "near");
  }
}

// A ball directly behind the black hole's horizon, as seen from the eye: every straight chart
// line from the eye to the ball passes through the horizon (in flat space it is hidden). The
// curved space bends rays that pass beside the horizon onto it.
TEST(Objects, ABallHiddenBehindTheHorizonIsSeenAroundTheBlackHole) {
  const PackedMesh mesh = generate_packed("blackhole", 2.5);
  const PointLocator locator(mesh);
  const Vec3 eye{0, -7, 0};
  const Vec3 ball_centre{0, 5, 0};
  const double ball_radius = 1.0;
  // The ball's angular radius from the eye (atan(1/12) = 4.8 deg) is under the horizon's
  // (asin(1/7) = 8.2 deg): the ball is hidden in flat space.
  ASSERT_LT(std::atan(ball_radius / 12), std::asin(1.0 / 7));
  auto objects = indexed(mesh, {sphere("hidden", ball_centre, ball_radius)});
  for (GeodesicModel model : {GeodesicModel::kFlat, GeodesicModel::kSmooth}) {
    std::vector<RayStart> rays;
    std::vector<Vec3> dirs;
    for (int n = 0; n < 200; ++n) {
      const double angle = (8.5 + 0.1 * n) * M_PI / 180;  // all pass beside the horizon
      const Vec3 d{std::sin(angle), std::cos(angle), 0};
      rays.push_back(*chart_ray(mesh, locator, eye, d));
      dirs.push_back(d);
    }
    const auto hits = walk(mesh, rays, objects, model);
    int seen = 0;
    for (size_t n = 0; n < rays.size(); ++n) {
      if (hits[n].status != RayStatus::kObject) continue;
      ++seen;
      // The straight chart line of this direction would leave through the horizon, or miss
      // the ball: it is hidden in flat space either way.
      const double horizon = ray_sphere(eye, dirs[n], {0, 0, 0}, 1.0);
      const double ball = ray_sphere(eye, dirs[n], ball_centre, ball_radius);
      EXPECT_TRUE(!std::isfinite(ball) || horizon < ball) << n;
      // The geodesic went beside the horizon: it ended on the ball, and every point of its path
      // stays outside the horizon sphere.
      const TracedPath path = trace_path(mesh, rays[n], 100000, model);
      ASSERT_EQ(path.hit.status, RayStatus::kBoundary) << "path walks without objects";
      double closest = INFINITY;
      const ObjectHit h = object_hit(mesh, *objects, hits[n]);
      for (const PathPoint& p : path.points) {
        if (p.length > hits[n].length) break;  // the path without objects goes on past the ball
        closest = std::min(closest, norm(chart_point(mesh, p.base, p.position)));
      }
      EXPECT_GT(closest, 1.0) << n;
      EXPECT_NEAR(norm(sub(h.chart, ball_centre)), ball_radius, 1e-9);
    }
    EXPECT_GT(seen, 3) << geodesic_model_name(model);
  }
}

TEST(Objects, BinningListsEveryTetTheBallReaches) {
  const PackedMesh& mesh = flat_box();
  std::vector<SceneObject> balls;
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> where(-1.8, 1.8), size(0.02, 0.2);
  for (int n = 0; n < 1000; ++n)
    balls.push_back(
        sphere("b" + std::to_string(n), {where(rng), where(rng), where(rng)}, size(rng)));
  const ObjectIndex index = index_objects(mesh, balls);
  ASSERT_EQ(index.tet_start.size(), mesh.tets.size() + 1);
  // Every tet with a vertex inside a ball lists it (the exact test may only keep more).
  size_t listed = 0;
  for (size_t t = 0; t < mesh.tets.size(); ++t) {
    const auto first = index.tet_objects.begin() + index.tet_start[t];
    const auto last = index.tet_objects.begin() + index.tet_start[t + 1];
    listed += static_cast<size_t>(last - first);
    for (int k = 0; k < 1000; k += 7)
      for (int v = 0; v < 4; ++v)
        if (norm(sub(mesh.chart[mesh.tets[t][v]], balls[k].center)) < balls[k].radius) {
          EXPECT_NE(std::find(first, last, k), last) << "tet " << t << " ball " << k;
        }
  }
  // Small balls reach few tets: far fewer entries than objects x tets.
  EXPECT_LT(listed, 40 * mesh.tets.size());
}

TEST(Objects, AnIndexForAnotherMeshIsRefused) {
  const PackedMesh small = pack_bases(grid_mesh(kLower, kUpper, {2, 2, 2}));
  auto walker = make_cpu_walker(flat_box());
  EXPECT_THROW(walker->set_objects(indexed(small, {sphere("ball", {0, 0, 0}, 0.5)})), Error);
}

TEST(Objects, ShadingLightsObjectPixelsByTheHeadlight) {
  const BallFrame frame = orange_ball_frame();
  const auto hits = trace_frame(frame.camera, *frame.walker, {});
  RgbImage image;
  image.width = 32;
  image.height = 24;
  image.pixels.assign(3 * hits.size(), 7);
  shade_objects(flat_box(), *frame.objects, hits, image);
  // The centre pixel looks straight at the ball: full light, the ball's colour.
  const uint8_t* centre = image.at(16, 12);
  EXPECT_GE(centre[0], 250);
  EXPECT_NEAR(centre[1], 127, 3);
  EXPECT_EQ(centre[2], 0);
  // A corner pixel misses it and keeps its shade.
  EXPECT_EQ(image.at(0, 0)[0], 7);
}

// Supersampled pixels average objects too: with the objects in the shade, a 4-sample frame's
// centre pixel (all four samples on the ball) has the ball's colour, and a pixel on the ball's
// rim lies strictly between the ball's and the background's colours; without them the ball's
// samples would shade as degenerate rays.
TEST(Objects, SupersampledShadingAveragesObjectColours) {
  const PackedMesh& mesh = flat_box();
  const BallFrame frame = orange_ball_frame();
  FrameOptions options;
  options.samples = 4;
  const auto hits = trace_frame(frame.camera, *frame.walker, options);
  ShadeSpec shade;
  shade.kind = ShadeKind::kBoundary;
  shade.objects = frame.objects.get();
  const RgbImage image = shade_samples(mesh, hits, 32, 24, 4, shade);
  const uint8_t* centre = image.at(16, 12);
  EXPECT_GE(centre[0], 250);
  EXPECT_NEAR(centre[1], 127, 3);
  EXPECT_EQ(centre[2], 0);
  // A pixel partly on the ball blends the ball's and the background's colours (the corner pixel
  // sees only the background).
  const uint8_t* background = image.at(0, 0);
  int mixed = 0;
  for (size_t p = 0; p < 32 * 24; ++p) {
    const int x = static_cast<int>(p % 32), y = static_cast<int>(p / 32);
    int on = 0;
    for (int k = 0; k < 4; ++k) on += hits[p * 4 + k].status == RayStatus::kObject;
    if (on == 0 || on == 4) continue;
    ++mixed;
    const uint8_t* px = image.at(x, y);
    EXPECT_FALSE(std::equal(px, px + 3, centre)) << x << "," << y;
    EXPECT_FALSE(std::equal(px, px + 3, background)) << x << "," << y;
  }
  EXPECT_GT(mixed, 0);
  // Without the objects in the shade the ball's samples are degenerate-coloured.
  shade.objects = nullptr;
  const RgbImage without = shade_samples(mesh, hits, 32, 24, 4, shade);
  EXPECT_EQ(without.at(16, 12)[0], kDegenerateColor[0]);
  EXPECT_EQ(without.at(16, 12)[1], kDegenerateColor[1]);
}

// The quadratic model among objects (walk_objects.h runs walk_smooth_quadratic.h's step): on a
// frame of the black hole with a ring of balls, every ray that meets no ball ends exactly where
// it ends without objects (the objects step runs the model's own step in every tet, candidate or
// not), those that meet one end on its surface, and the quadratic walk is not the linear one
// there (so the objects step cannot be walking the other model unnoticed).
TEST(Objects, SmoothQuadraticAmongObjectsWalksAsWithoutThemUntilAnObjectIsMet) {
  const PackedMesh& mesh = blackhole_mesh();
  const std::vector<SceneObject> ring = ring_of_balls();
  const auto objects = indexed(mesh, ring);
  const Camera camera = camera_over_the_ring(mesh);
  auto bare = make_cpu_walker(mesh, Precision::kDouble, 0, GeodesicModel::kSmoothQuadratic);
  auto among = make_cpu_walker(mesh, Precision::kDouble, 0, GeodesicModel::kSmoothQuadratic);
  among->set_objects(objects);
  auto linear = make_cpu_walker(mesh, Precision::kDouble, 0, GeodesicModel::kSmooth);
  linear->set_objects(objects);
  const std::vector<RayStart> rays = camera.all_rays();
  const auto bases = make_kernel_bases<K::sm_base>(mesh.bases);
  bool thread_safe = true;
  const auto records = make_kernel_smooth_quadratic<K::sm_tet_smooth_quadratic>(
      smooth_quadratic_tets(mesh, exact_chart_normal(mesh, &thread_safe)));
  const auto without = trace_frame(camera, *bare, {});
  const auto with = trace_frame(camera, *among, {});
  const auto with_linear = trace_frame(camera, *linear, {});
  // Misses that crossed tets holding candidate balls exercise the objects step's fall-through to
  // the quadratic step.
  int object_hits = 0, misses_through_candidates = 0, differ_from_linear = 0;
  for (size_t n = 0; n < with.size(); ++n) {
    if (with[n].status == RayStatus::kObject) {
      ++object_hits;
      const ObjectHit h = object_hit(mesh, *objects, with[n]);
      EXPECT_NEAR(norm(sub(h.chart, ring[static_cast<size_t>(with[n].object)].center)), 0.7, 1e-9)
          << n;
      // The walk without objects went on past the ball: it is at least as long.
      EXPECT_GE(without[n].length, with[n].length - 1e-12) << n;
    } else {
      ASSERT_EQ(with[n].status, without[n].status) << n;
      EXPECT_EQ(with[n].base, without[n].base) << n;
      EXPECT_EQ(with[n].crossings, without[n].crossings) << n;
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(with[n].position[c], without[n].position[c], 1e-12) << n;
        EXPECT_NEAR(with[n].direction[c], without[n].direction[c], 1e-12) << n;
      }
      EXPECT_NEAR(with[n].length, without[n].length, 1e-12) << n;
      EXPECT_EQ(with[n].object, -1) << n;
      // Its path without objects, stepped in the kernel: through a tet with candidates?
      K::sm_ray ray;
      K::sm_ray_init(&ray, to_kernel_start(rays[n]), static_cast<int32_t>(bases.size()));
      bool through = false;
      while (K::sm_walk_continues(&ray, 100000)) {
        const size_t tet = static_cast<size_t>(ray.base / kBasesPerTet);
        through = through || objects->tet_start[tet] < objects->tet_start[tet + 1];
        K::sm_walk_step_smooth_quadratic(bases.data(), records.data(), mesh.face_boundary.data(),
                                         &ray);
      }
      misses_through_candidates += through;
    }
  }
  for (size_t n = 0; n < with.size(); ++n) {
    if (with[n].status != with_linear[n].status ||
        (with[n].status == RayStatus::kBoundary &&
         norm(sub(chart_point(mesh, with[n].base, with[n].position),
                  chart_point(mesh, with_linear[n].base, with_linear[n].position))) > 1e-6))
      ++differ_from_linear;
  }
  std::printf("%zu rays: %d object hits, %d misses through candidate tets, %d differ from smooth\n",
              with.size(), object_hits, misses_through_candidates, differ_from_linear);
  EXPECT_GT(object_hits, 100);
  EXPECT_GT(misses_through_candidates, 100);
  EXPECT_GT(differ_from_linear, 100);
}

// In flat space (the built-in flat space, whose exact normal is the facet normal everywhere) the
// quadratic model among objects hits a ball where ray-sphere intersection says, as the flat walk
// does on the grid box.
TEST(Objects, SmoothQuadraticHitsAFlatSphereWhereRaySphereIntersectionSays) {
  const PackedMesh mesh = generate_packed("flat", 0.3);  // the box [-1, 1]^3
  const PointLocator locator(mesh);
  const Vec3 centre{0.2, -0.1, 0.05};
  const double radius = 0.4;
  const auto objects = indexed(mesh, {sphere("ball", centre, radius)});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> spread(-0.35, 0.35);
  std::vector<RayStart> rays;
  std::vector<Vec3> from, dir;
  for (int n = 0; n < 300; ++n) {
    const Vec3 p{-0.9, spread(rng), spread(rng)};
    const Vec3 target{centre[0] + spread(rng), centre[1] + spread(rng), centre[2] + spread(rng)};
    const Vec3 d = normalized(sub(target, p));
    rays.push_back(*chart_ray(mesh, locator, p, d));
    from.push_back(p);
    dir.push_back(d);
  }
  const auto hits = walk(mesh, rays, objects, GeodesicModel::kSmoothQuadratic);
  int object_hits = 0;
  for (size_t n = 0; n < rays.size(); ++n) {
    const double t = ray_sphere(from[n], dir[n], centre, radius);
    if (!std::isfinite(t)) {
      EXPECT_EQ(hits[n].status, RayStatus::kBoundary) << n;
      continue;
    }
    ++object_hits;
    ASSERT_EQ(hits[n].status, RayStatus::kObject) << n;
    const ObjectHit h = object_hit(mesh, *objects, hits[n]);
    EXPECT_LT(norm(sub(h.chart, add(from[n], scale(dir[n], t)))), 1e-9) << n;
    EXPECT_NEAR(hits[n].length, t, 1e-9) << n;
  }
  EXPECT_GT(object_hits, 100);
  EXPECT_LT(object_hits, 300);
}

#if SPACEMESH_TEST_OPENCL_BUILT
// The OpenCL kernel and the CPU reference on a frame with objects: same status, object and hit
// point (PoCL's float build is the host's float build bit for bit, so the float frames are equal).
TEST(Objects, OpenClAndCpuAgreeOnObjectHits) {
  if (list_opencl_devices().empty()) GTEST_SKIP() << "no OpenCL platform on this machine";
  const PackedMesh& mesh = blackhole_mesh();
  auto objects = indexed(mesh, ring_of_balls());
  const Camera camera = camera_over_the_ring(mesh);
  for (GeodesicModel model :
       {GeodesicModel::kFlat, GeodesicModel::kSmooth, GeodesicModel::kSmoothQuadratic}) {
    SCOPED_TRACE(geodesic_model_name(model));
    auto cpu = make_cpu_walker(mesh, Precision::kFloat, 0, model);
    auto device = make_opencl_walker(mesh, 0, 0, Precision::kFloat, std::nullopt, model);
    cpu->set_objects(objects);
    device->set_objects(objects);
    const auto a = trace_frame(camera, *cpu, {});
    const auto b = trace_frame(camera, *device, {});
    int object_hits = 0;
    for (size_t n = 0; n < a.size(); ++n) {
      ASSERT_EQ(a[n].status, b[n].status) << n;
      EXPECT_EQ(a[n].object, b[n].object) << n;
      EXPECT_EQ(a[n].base, b[n].base) << n;
      EXPECT_EQ(a[n].position, b[n].position) << n;
      object_hits += a[n].status == RayStatus::kObject;
    }
    EXPECT_GT(object_hits, 100) << geodesic_model_name(model);
    // The double reference agrees to float accuracy on the object pixels' hit points.
    auto reference = make_cpu_walker(mesh, Precision::kDouble, 0, model);
    reference->set_objects(objects);
    const auto c = trace_frame(camera, *reference, {});
    int agree = 0;
    for (size_t n = 0; n < a.size(); ++n)
      if (a[n].status == RayStatus::kObject && c[n].status == RayStatus::kObject &&
          a[n].object == c[n].object &&
          norm(sub(object_hit(mesh, *objects, a[n]).chart,
                   object_hit(mesh, *objects, c[n]).chart)) < 1e-3)
        ++agree;
    EXPECT_GT(agree, 0.98 * object_hits);
  }
}

// The same for mesh objects: a ring of icospheres, in float on the device and on the CPU.
TEST(Objects, OpenClAndCpuAgreeOnMeshObjectHits) {
  if (list_opencl_devices().empty()) GTEST_SKIP() << "no OpenCL platform on this machine";
  const PackedMesh& mesh = blackhole_mesh();
  std::vector<SceneObject> ring;
  for (int k = 0; k < 6; ++k)
    ring.push_back(
        mesh_object("ico" + std::to_string(k), make_icosphere(0.7, 2), on_the_ring(k, 6)));
  auto objects = indexed(mesh, ring);
  const Camera camera = camera_over_the_ring(mesh);
  for (GeodesicModel model : {GeodesicModel::kFlat, GeodesicModel::kSmooth}) {
    auto cpu = make_cpu_walker(mesh, Precision::kFloat, 0, model);
    auto device = make_opencl_walker(mesh, 0, 0, Precision::kFloat, std::nullopt, model);
    cpu->set_objects(objects);
    device->set_objects(objects);
    const auto a = trace_frame(camera, *cpu, {});
    const auto b = trace_frame(camera, *device, {});
    int object_hits = 0;
    for (size_t n = 0; n < a.size(); ++n) {
      ASSERT_EQ(a[n].status, b[n].status) << n;
      if (a[n].status != RayStatus::kObject) continue;
      ++object_hits;
      EXPECT_EQ(a[n].object, b[n].object) << n;
      EXPECT_LT(
          norm(sub(object_hit(mesh, *objects, a[n]).chart, object_hit(mesh, *objects, b[n]).chart)),
          1e-4)
          << n;
    }
    EXPECT_GT(object_hits, 50) << geodesic_model_name(model);
  }
}
#endif

}  // namespace
}  // namespace spacemesh::test
