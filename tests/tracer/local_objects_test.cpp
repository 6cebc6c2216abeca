// Objects of frame = "local" (docs/scenes.md): sized in metric units in the orthonormal tangent
// frame of the tet that holds their centre. In a flat space whose chart is sheared and scaled
// (the embedding is a linear map A that is not a rotation, so the chart metric G = A^T A is not
// the identity) a local sphere of metric radius r is hit at R^4 distance r from its centre, while
// a chart sphere of chart radius r is not; a local box is a metric box; an object that leaves its
// tet is flagged; a centre outside the space is refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "spacemesh/meshing/surface.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/object_shading.h"
#include "spacemesh/tracer/scene.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/error.h"
#include "test_meshes.h"

namespace spacemesh::test {
namespace {

// A flat space seen through a chart that is neither orthogonal nor of unit scale: R^4 = A x + b.
Vec4 sheared(const Vec3& p) {
  return {2.0 * p[0] + 0.5 * p[1] + 0.1, 1.5 * p[1] - 0.2 * p[2], 0.3 * p[0] + 0.7 * p[2],
          0.4 * p[1] + 0.2 * p[2]};
}

const PackedMesh& sheared_box() {
  static const PackedMesh mesh = pack_bases(grid_mesh({-1, -1, -1}, {1, 1, 1}, {2, 2, 2}, sheared));
  return mesh;
}

double distance4(const Vec4& a, const Vec4& b) {
  double s = 0;
  for (int c = 0; c < 4; ++c) s += (a[c] - b[c]) * (a[c] - b[c]);
  return std::sqrt(s);
}

double dot4(const Vec4& a, const Vec4& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
}

Vec4 minus4(const Vec4& a, const Vec4& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3]};
}

// The tet that holds `p`, its chart centroid, and the R^4 distance from that centroid to the
// nearest face plane of the tet (3 V / (4 A_f) for the smallest-distance face, from Gram
// determinants of the embedded edges: the space's own metric, computed apart from the code).
struct HoldingTet {
  int32_t tet = -1;
  Vec3 centroid{};
  double inner = 0;
};
HoldingTet holding_tet(const PackedMesh& mesh, const Vec3& p) {
  const PointLocator locator(mesh);
  HoldingTet h;
  h.tet = locator.locate(p)->tet;
  std::array<Vec4, 4> y;
  for (int v = 0; v < 4; ++v) {
    const Vec3& x = mesh.chart[mesh.tets[h.tet][v]];
    h.centroid = add(h.centroid, scale(x, 0.25));
    y[v] = sheared(x);
  }
  auto gram3 = [](const Vec4& a, const Vec4& b, const Vec4& c) {
    const double aa = dot4(a, a), ab = dot4(a, b), ac = dot4(a, c), bb = dot4(b, b),
                 bc = dot4(b, c), cc = dot4(c, c);
    return aa * (bb * cc - bc * bc) - ab * (ab * cc - bc * ac) + ac * (ab * bc - bb * ac);
  };
  const double volume =
      std::sqrt(gram3(minus4(y[1], y[0]), minus4(y[2], y[0]), minus4(y[3], y[0]))) / 6;
  h.inner = INFINITY;
  for (int f = 0; f < 4; ++f) {
    const Vec4& a = y[(f + 1) % 4];
    const Vec4 e1 = minus4(y[(f + 2) % 4], a), e2 = minus4(y[(f + 3) % 4], a);
    const double area = 0.5 * std::sqrt(dot4(e1, e1) * dot4(e2, e2) - dot4(e1, e2) * dot4(e1, e2));
    h.inner = std::min(h.inner, 3 * volume / (4 * area));
  }
  return h;
}

SceneObject ball(const std::string& name, const Vec3& c, double r, ObjectFrame frame) {
  SceneObject o;
  o.name = name;
  o.shape = ObjectShape::kSphere;
  o.frame = frame;
  o.center = c;
  o.radius = r;
  return o;
}

// Rays from points around `c` aimed near it, walked among `objects`; returns the R^4 distances
// from sheared(c) of the object hits (and the count of rays).
std::vector<double> hit_distances(const PackedMesh& mesh, const ObjectIndex& index, const Vec3& c,
                                  double aim, std::vector<Vec4>* hit_points = nullptr,
                                  std::vector<ObjectHit>* object_hits = nullptr) {
  const PointLocator locator(mesh);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::vector<RayStart> rays;
  for (int n = 0; n < 400; ++n) {
    Vec3 from{unit(rng), unit(rng), unit(rng)};
    from = scale(from, 0.8);
    const Vec3 target = add(c, scale(Vec3{unit(rng), unit(rng), unit(rng)}, aim));
    if (norm(sub(target, from)) < 0.3) continue;
    rays.push_back(*chart_ray(mesh, locator, from, normalized(sub(target, from))));
  }
  auto walker = make_cpu_walker(mesh, Precision::kDouble, 0, GeodesicModel::kFlat);
  walker->set_objects(std::make_shared<const ObjectIndex>(index));
  const auto hits = walker->walk(rays, 100000);
  std::vector<double> out;
  for (const RayHit& hit : hits) {
    if (hit.status != RayStatus::kObject) continue;
    const ObjectHit h = object_hit(mesh, index, hit);
    out.push_back(distance4(h.embedding, sheared(c)));
    if (hit_points) hit_points->push_back(h.embedding);
    if (object_hits) object_hits->push_back(h);
  }
  return out;
}

TEST(LocalObjects, TheTangentFrameIsOrthonormalInTheMetricAndGramSchmidtOfTheChartAxes) {
  const PackedMesh& mesh = sheared_box();
  const HoldingTet h = holding_tet(mesh, {0.4, 0.3, -0.2});
  const std::array<Vec3, 3> e = tet_tangent_frame(mesh, h.tet);
  std::array<Vec4, 3> image;
  for (int a = 0; a < 3; ++a) image[a] = minus4(sheared(e[a]), sheared({0, 0, 0}));
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      EXPECT_NEAR(dot4(image[a], image[b]), a == b ? 1.0 : 0.0, 1e-12) << a << " " << b;
  // Gram-Schmidt of x, y, z: the first along chart x, the second in the chart xy plane.
  EXPECT_GT(e[0][0], 0);
  EXPECT_EQ(e[0][1], 0);
  EXPECT_EQ(e[0][2], 0);
  EXPECT_GT(e[1][1], 0);
  EXPECT_EQ(e[1][2], 0);
  EXPECT_GT(e[2][2], 0);
}

TEST(LocalObjects, ALocalSphereIsHitAtItsMetricRadiusAndAChartSphereIsNot) {
  const PackedMesh& mesh = sheared_box();
  const HoldingTet h = holding_tet(mesh, {0.4, 0.3, -0.2});
  const double r = 0.5 * h.inner;
  const ObjectIndex local =
      index_objects(mesh, {ball("local", h.centroid, r, ObjectFrame::kLocal)});
  ASSERT_EQ(local.placements.size(), 1u);
  EXPECT_EQ(local.placements[0].tet, h.tet);
  EXPECT_FALSE(local.placements[0].overflows);
  std::vector<ObjectHit> local_hits;
  const std::vector<double> d_local =
      hit_distances(mesh, local, h.centroid, 0.3 * r, nullptr, &local_hits);
  ASSERT_GT(d_local.size(), 100u);
  for (double d : d_local) EXPECT_NEAR(d, r, 1e-9);
  // The surface normal, as an R^4 tangent, is the metric sphere's: radial, towards the eye.
  for (const ObjectHit& hit : local_hits) {
    const Vec4 radial = minus4(hit.embedding, sheared(h.centroid));
    EXPECT_NEAR(dot4(radial, hit.normal_embedding), r, 1e-9);
  }
  // Exported (and bounded) where it is drawn: the placed icosphere's vertices at metric
  // distance r, inside the bounding sphere.
  const ObjectSurface surface = object_surface(local.objects[0]);
  const BoundingSphere bounds = object_bounds(local.objects[0]);
  for (const Vec3& v : surface.vertices) {
    EXPECT_NEAR(distance4(sheared(v), sheared(h.centroid)), r, 1e-12);
    EXPECT_LE(norm(sub(v, bounds.center)), bounds.radius * (1 + 1e-12));
  }

  // The same numbers as a chart sphere: a chart ball of radius r, which this chart stretches.
  const ObjectIndex chart =
      index_objects(mesh, {ball("chart", h.centroid, r, ObjectFrame::kChart)});
  const std::vector<double> d_chart = hit_distances(mesh, chart, h.centroid, 0.3 * r);
  ASSERT_GT(d_chart.size(), 100u);
  double worst = 0;
  for (double d : d_chart) worst = std::max(worst, std::abs(d - r));
  EXPECT_GT(worst, 0.2 * r);
}

TEST(LocalObjects, ALocalBoxIsAMetricBoxAlongTheRotatedTetFrame) {
  const PackedMesh& mesh = sheared_box();
  const HoldingTet h = holding_tet(mesh, {-0.6, 0.2, 0.5});
  SceneObject box;
  box.name = "crate";
  box.shape = ObjectShape::kBox;
  box.frame = ObjectFrame::kLocal;
  box.center = h.centroid;
  box.half_size = scale(Vec3{0.3, 0.2, 0.25}, h.inner);
  const double a = 0.4;  // a rotation about the frame's third axis
  box.axes = {Vec3{std::cos(a), std::sin(a), 0}, Vec3{-std::sin(a), std::cos(a), 0}, Vec3{0, 0, 1}};
  const ObjectIndex index = index_objects(mesh, {box});
  EXPECT_FALSE(index.placements[0].overflows);
  // The placed axes are orthonormal in R^4, and the rotation is applied in the tet's frame.
  const SceneObject& placed = index.objects[0];
  const std::array<Vec3, 3> e = tet_tangent_frame(mesh, h.tet);
  std::array<Vec4, 3> g;
  for (int k = 0; k < 3; ++k) g[k] = minus4(sheared(placed.axes[k]), sheared({0, 0, 0}));
  for (int k = 0; k < 3; ++k)
    for (int l = 0; l < 3; ++l) EXPECT_NEAR(dot4(g[k], g[l]), k == l ? 1.0 : 0.0, 1e-12);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(placed.axes[0][c], std::cos(a) * e[0][c] + std::sin(a) * e[1][c], 1e-12);
  std::vector<Vec4> points;
  const std::vector<double> d = hit_distances(mesh, index, h.centroid, 0.2 * h.inner, &points);
  ASSERT_GT(points.size(), 100u);
  for (const Vec4& p : points) {
    const Vec4 q = minus4(p, sheared(h.centroid));
    double outmost = 0;
    for (int k = 0; k < 3; ++k) {
      const double s = std::abs(dot4(q, g[k])) / box.half_size[k];
      EXPECT_LE(s, 1 + 1e-9);
      outmost = std::max(outmost, s);
    }
    EXPECT_NEAR(outmost, 1.0, 1e-9);  // on a face of the metric box
  }
}

// A local cylinder along `axis` (the tet frame's coordinates) through `c`, and a local disc.
SceneObject local_pole(const Vec3& c, const Vec3& axis, double length, double r) {
  SceneObject o;
  o.name = "pole";
  o.shape = ObjectShape::kCylinder;
  o.frame = ObjectFrame::kLocal;
  o.center = c;
  o.from = scale(normalized(axis), -0.5 * length);
  o.to = scale(normalized(axis), 0.5 * length);
  o.radius = r;
  return o;
}

SceneObject local_disc(const Vec3& c, const Vec3& normal, double r) {
  SceneObject o;
  o.name = "plate";
  o.shape = ObjectShape::kDisc;
  o.frame = ObjectFrame::kLocal;
  o.center = c;
  o.normal = normalized(normal);
  o.radius = r;
  return o;
}

// The R^4 image of the tet-frame direction u: sum u_a (E e_a), E from the tangent frame.
Vec4 frame_direction(const PackedMesh& mesh, int32_t tet, const Vec3& u) {
  const std::array<Vec3, 3> e = tet_tangent_frame(mesh, tet);
  Vec3 chart{0, 0, 0};
  for (int a = 0; a < 3; ++a) chart = add(chart, scale(e[a], u[a]));
  return minus4(sheared(chart), sheared({0, 0, 0}));
}

TEST(LocalObjects, ALocalCylinderIsHitAtItsMetricRadiusWithinItsLengthAndAChartOneIsNot) {
  const PackedMesh& mesh = sheared_box();
  const HoldingTet h = holding_tet(mesh, {-0.3, 0.4, 0.2});
  const double r = 0.3 * h.inner, length = 0.8 * h.inner;
  const Vec3 axis = normalized(Vec3{0.3, -0.5, 0.8});
  const ObjectIndex index = index_objects(mesh, {local_pole(h.centroid, axis, length, r)});
  EXPECT_EQ(index.placements[0].tet, h.tet);
  EXPECT_FALSE(index.placements[0].overflows);
  // The axis in R^4, computed from the frame apart from the placement; the first end's centre.
  const Vec4 a4 = frame_direction(mesh, h.tet, axis);
  ASSERT_NEAR(dot4(a4, a4), 1.0, 1e-12);
  Vec4 start = sheared(h.centroid);
  for (int c = 0; c < 4; ++c) start[c] -= 0.5 * length * a4[c];
  std::vector<ObjectHit> hits;
  hit_distances(mesh, index, h.centroid, 0.5 * h.inner, nullptr, &hits);
  ASSERT_GT(hits.size(), 100u);
  int side = 0, caps = 0;
  for (const ObjectHit& hit : hits) {
    const Vec4 q = minus4(hit.embedding, start);
    const double s = dot4(q, a4);
    Vec4 radial = q;
    for (int c = 0; c < 4; ++c) radial[c] -= s * a4[c];
    const double rho = std::sqrt(dot4(radial, radial));
    EXPECT_GE(s, -1e-9);
    EXPECT_LE(s, length + 1e-9);
    EXPECT_LE(rho, r + 1e-9);
    if (std::abs(rho - r) < 1e-9) {
      ++side;  // the outward R^4 normal is radial
      EXPECT_NEAR(dot4(radial, hit.normal_embedding), r, 1e-9);
    } else {
      ++caps;  // on an end, with the axis as its normal
      EXPECT_TRUE(std::abs(s) < 1e-9 || std::abs(s - length) < 1e-9) << s;
      EXPECT_NEAR(std::abs(dot4(a4, hit.normal_embedding)), 1.0, 1e-9);
    }
  }
  EXPECT_GT(side, 50);
  EXPECT_GT(caps, 10);
  // Drawn and bounded where it is hit: the exported rings are at metric radius r.
  const ObjectSurface surface = object_surface(index.objects[0]);
  const BoundingSphere bounds = object_bounds(index.objects[0]);
  for (const Vec3& v : surface.vertices) {
    const Vec4 q = minus4(sheared(v), start);
    const double s = dot4(q, a4);
    Vec4 radial = q;
    for (int c = 0; c < 4; ++c) radial[c] -= s * a4[c];
    const double rho = std::sqrt(dot4(radial, radial));
    EXPECT_TRUE(std::abs(rho - r) < 1e-9 || rho < 1e-9) << rho;  // a ring, or a cap's centre
    EXPECT_TRUE(std::abs(s) < 1e-9 || std::abs(s - length) < 1e-9) << s;
    EXPECT_LE(norm(sub(v, bounds.center)), bounds.radius * (1 + 1e-12));
  }

  // The same numbers as a chart cylinder: its hits are not at R^4 distance r from the axis.
  SceneObject chart = local_pole(h.centroid, axis, length, r);
  chart.frame = ObjectFrame::kChart;
  chart.from = add(h.centroid, chart.from);
  chart.to = add(h.centroid, chart.to);
  std::vector<ObjectHit> chart_hits;
  hit_distances(mesh, index_objects(mesh, {chart}), h.centroid, 0.5 * h.inner, nullptr,
                &chart_hits);
  ASSERT_GT(chart_hits.size(), 100u);
  double worst = 0;
  const Vec4 from4 = sheared(chart.from), along = minus4(sheared(chart.to), from4);
  for (const ObjectHit& hit : chart_hits) {
    const Vec4 q = minus4(hit.embedding, from4);
    const double s = dot4(q, along) / dot4(along, along);
    Vec4 radial = q;
    for (int c = 0; c < 4; ++c) radial[c] -= s * along[c];
    if (s > 0.05 && s < 0.95)
      worst = std::max(worst, std::abs(std::sqrt(dot4(radial, radial)) - r));
  }
  EXPECT_GT(worst, 0.2 * r);
  // Its checker frame starts at the first end and is the turned tet frame: R^4-orthonormal, the
  // third axis the cylinder's.
  const PatternFrame pattern = pattern_frame(index.objects[0]);
  EXPECT_NEAR(distance4(sheared(pattern.origin), start), 0.0, 1e-12);
  std::array<Vec4, 3> g;
  for (int k = 0; k < 3; ++k) g[k] = minus4(sheared(pattern.axes[k]), sheared({0, 0, 0}));
  for (int k = 0; k < 3; ++k)
    for (int l = 0; l < 3; ++l) EXPECT_NEAR(dot4(g[k], g[l]), k == l ? 1.0 : 0.0, 1e-12);
  EXPECT_NEAR(dot4(g[2], a4), 1.0, 1e-12);
  // A pole far longer than the tet leaves it.
  EXPECT_TRUE(
      index_objects(mesh, {local_pole(h.centroid, axis, 50 * h.inner, r)}).placements[0].overflows);
}

TEST(LocalObjects, ALocalDiscLiesInItsMetricPlaneWithinItsMetricRadius) {
  const PackedMesh& mesh = sheared_box();
  const HoldingTet h = holding_tet(mesh, {0.4, -0.3, -0.4});
  const double r = 0.6 * h.inner;
  const Vec3 normal = normalized(Vec3{-0.4, 0.7, 0.6});
  const ObjectIndex index = index_objects(mesh, {local_disc(h.centroid, normal, r)});
  EXPECT_FALSE(index.placements[0].overflows);
  // The plane's R^4 normal: orthogonal (in R^4) to the frame images of the in-plane directions.
  const Vec4 n4 = frame_direction(mesh, h.tet, normal);
  std::vector<ObjectHit> hits;
  hit_distances(mesh, index, h.centroid, 0.5 * h.inner, nullptr, &hits);
  ASSERT_GT(hits.size(), 100u);
  double widest = 0;
  for (const ObjectHit& hit : hits) {
    const Vec4 q = minus4(hit.embedding, sheared(h.centroid));
    EXPECT_NEAR(dot4(q, n4), 0.0, 1e-9);
    EXPECT_LE(std::sqrt(dot4(q, q)), r + 1e-9);
    EXPECT_NEAR(std::abs(dot4(n4, hit.normal_embedding)), 1.0, 1e-9);
    widest = std::max(widest, std::sqrt(dot4(q, q)));
  }
  EXPECT_GT(widest, 0.9 * r);
  // Its outline is the metric circle.
  const ObjectSurface surface = object_surface(index.objects[0]);
  for (size_t k = 0; k + 1 < surface.vertices.size(); ++k)
    EXPECT_NEAR(distance4(sheared(surface.vertices[k]), sheared(h.centroid)), r, 1e-12);
}

TEST(LocalObjects, AnObjectThatLeavesItsTetIsFlaggedAndOneThatFitsIsNot) {
  const PackedMesh& mesh = sheared_box();
  const HoldingTet h = holding_tet(mesh, {0.4, 0.3, -0.2});
  SceneObject cube;
  cube.name = "cube";
  cube.shape = ObjectShape::kBox;
  cube.frame = ObjectFrame::kLocal;
  cube.center = h.centroid;
  SceneObject shell;
  shell.name = "shell";
  shell.shape = ObjectShape::kMesh;
  shell.frame = ObjectFrame::kLocal;
  shell.center = h.centroid;
  for (double r : {0.9 * h.inner, 1.3 * h.inner}) {
    const bool fits = r < h.inner;
    // A cube of half size r / sqrt(3) fits in the ball of radius r (so inside the tet when that
    // ball is); one of half size r reaches past the nearest face.
    cube.half_size = scale(Vec3{r, r, r}, fits ? 1 / std::sqrt(3.0) : 1.0);
    const TriangleSurface ico = make_icosphere(r, 2);
    shell.mesh_vertices.clear();
    shell.mesh_faces.clear();
    for (const Vec3& v : ico.vertices) shell.mesh_vertices.push_back(add(h.centroid, v));
    for (const Tri& f : ico.faces) shell.mesh_faces.push_back(f);
    const ObjectIndex index =
        index_objects(mesh, {ball("ball", h.centroid, r, ObjectFrame::kLocal), cube, shell});
    for (size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(index.placements[k].tet, h.tet);
      // The icosphere's vertices lie on the ball, so it leaves the tet with the ball (its
      // vertices are at most 10 degrees apart, and 1.3 cos 10 > 1).
      EXPECT_EQ(index.placements[k].overflows, !fits) << k << " r " << r;
    }
    // Every placed mesh vertex is at R^4 distance r from the centre (a metric icosphere).
    for (const Vec3& v : index.objects[2].mesh_vertices)
      EXPECT_NEAR(distance4(sheared(v), sheared(h.centroid)), r, 1e-12);
  }
  // A chart object is never placed, nor flagged.
  const ObjectIndex chart = index_objects(mesh, {ball("big", h.centroid, 5, ObjectFrame::kChart)});
  EXPECT_EQ(chart.placements[0].tet, -1);
  EXPECT_FALSE(chart.placements[0].overflows);
}

// A local object that overflows is binned into every tet its chart region reaches (the flat
// space here makes that region the metric ball everywhere, so a vertex within metric distance r
// of the centre is inside it).
TEST(LocalObjects, AnOverflowingLocalObjectIsBinnedIntoEveryTetItReaches) {
  const PackedMesh mesh = pack_bases(grid_mesh({-1, -1, -1}, {1, 1, 1}, {6, 6, 6}, sheared));
  const HoldingTet h = holding_tet(mesh, {0.1, 0.05, -0.1});
  const double r = 0.6;
  const ObjectIndex index = index_objects(mesh, {ball("big", h.centroid, r, ObjectFrame::kLocal)});
  EXPECT_TRUE(index.placements[0].overflows);
  int reached = 0;
  for (size_t t = 0; t < mesh.tets.size(); ++t) {
    bool inside = false;
    for (int v = 0; v < 4; ++v)
      inside |= distance4(sheared(mesh.chart[mesh.tets[t][v]]), sheared(h.centroid)) < r;
    if (!inside) continue;
    ++reached;
    EXPECT_LT(index.tet_start[t], index.tet_start[t + 1]) << "tet " << t;
  }
  EXPECT_GT(reached, 50);
}

// The same for a long local pole: every tet with a vertex inside the metric cylinder holds it.
TEST(LocalObjects, AnOverflowingLocalPoleIsBinnedIntoEveryTetItReaches) {
  const PackedMesh mesh = pack_bases(grid_mesh({-1, -1, -1}, {1, 1, 1}, {6, 6, 6}, sheared));
  const HoldingTet h = holding_tet(mesh, {0.1, 0.05, -0.1});
  const double r = 0.25, length = 1.2;
  const Vec3 axis = normalized(Vec3{0.6, 0.2, -0.7});
  const ObjectIndex index = index_objects(mesh, {local_pole(h.centroid, axis, length, r)});
  EXPECT_TRUE(index.placements[0].overflows);
  const Vec4 a4 = frame_direction(mesh, h.tet, axis);
  const Vec4 centre = sheared(h.centroid);
  int reached = 0;
  for (size_t t = 0; t < mesh.tets.size(); ++t) {
    bool inside = false;
    for (int v = 0; v < 4; ++v) {
      const Vec4 q = minus4(sheared(mesh.chart[mesh.tets[t][v]]), centre);
      const double s = dot4(q, a4);
      inside |= std::abs(s) < 0.5 * length && dot4(q, q) - s * s < r * r;
    }
    if (!inside) continue;
    ++reached;
    EXPECT_LT(index.tet_start[t], index.tet_start[t + 1]) << "tet " << t;
  }
  EXPECT_GT(reached, 50);
}

TEST(LocalObjects, ACentreOutsideTheSpaceIsRefusedNamingTheObjectAndTheKey) {
  SceneObject o = ball("ball", {3, 0, 0}, 0.1, ObjectFrame::kLocal);
  o.origin = "scene.toml: objects[0] 'ball'";
  try {
    index_objects(sheared_box(), {o});
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scene.toml: objects[0] 'ball': key 'center': frame = \"local\""),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("(3, 0, 0) is in no tet"), std::string::npos) << what;
  }
}

#if SPACEMESH_TEST_OPENCL_BUILT
// The OpenCL kernel's ellipsoid and parallelepiped are the CPU reference's: the same status,
// object, base and hit position for every ray, in float (PoCL's float is the host's).
TEST(LocalObjects, OpenClAndCpuAgreeOnLocalObjectHits) {
  if (list_opencl_devices().empty()) GTEST_SKIP() << "no OpenCL platform on this machine";
  const PackedMesh& mesh = sheared_box();
  const HoldingTet a = holding_tet(mesh, {0.4, 0.3, -0.2});
  const HoldingTet b = holding_tet(mesh, {-0.6, 0.2, 0.5});
  SceneObject box;
  box.name = "crate";
  box.shape = ObjectShape::kBox;
  box.frame = ObjectFrame::kLocal;
  box.center = b.centroid;
  box.half_size = scale(Vec3{0.5, 0.4, 0.3}, b.inner);
  auto index = std::make_shared<const ObjectIndex>(
      index_objects(mesh, {ball("ball", a.centroid, 0.7 * a.inner, ObjectFrame::kLocal), box}));
  const PointLocator locator(mesh);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::vector<RayStart> rays;
  for (int n = 0; n < 2000; ++n) {
    const Vec3 from = scale(Vec3{unit(rng), unit(rng), unit(rng)}, 0.9);
    const Vec3& c = n % 2 ? a.centroid : b.centroid;
    const Vec3 target = add(c, scale(Vec3{unit(rng), unit(rng), unit(rng)}, 0.3 * a.inner));
    if (norm(sub(target, from)) < 0.3) continue;
    rays.push_back(*chart_ray(mesh, locator, from, normalized(sub(target, from))));
  }
  auto cpu = make_cpu_walker(mesh, Precision::kFloat, 0, GeodesicModel::kFlat);
  auto device =
      make_opencl_walker(mesh, 0, 0, Precision::kFloat, std::nullopt, GeodesicModel::kFlat);
  cpu->set_objects(index);
  device->set_objects(index);
  const auto x = cpu->walk(rays, 100000);
  const auto y = device->walk(rays, 100000);
  int hits[2] = {0, 0};
  for (size_t n = 0; n < rays.size(); ++n) {
    ASSERT_EQ(x[n].status, y[n].status) << n;
    EXPECT_EQ(x[n].object, y[n].object) << n;
    EXPECT_EQ(x[n].base, y[n].base) << n;
    EXPECT_EQ(x[n].position, y[n].position) << n;
    if (x[n].status == RayStatus::kObject) ++hits[x[n].object];
  }
  EXPECT_GT(hits[0], 100);
  EXPECT_GT(hits[1], 100);
}
// The same for the elliptic cylinder and disc: the kernel maps the segment into the turned tet
// frame and runs the circular tests there, on the device as on the CPU.
TEST(LocalObjects, OpenClAndCpuAgreeOnLocalCylinderAndDiscHits) {
  if (list_opencl_devices().empty()) GTEST_SKIP() << "no OpenCL platform on this machine";
  const PackedMesh& mesh = sheared_box();
  const HoldingTet a = holding_tet(mesh, {0.4, 0.3, -0.2});
  const HoldingTet b = holding_tet(mesh, {-0.6, 0.2, 0.5});
  auto index = std::make_shared<const ObjectIndex>(
      index_objects(mesh, {local_pole(a.centroid, {0.2, 0.9, -0.3}, 1.2 * a.inner, 0.4 * a.inner),
                           local_disc(b.centroid, {0.5, -0.2, 0.8}, 0.8 * b.inner)}));
  const PointLocator locator(mesh);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::vector<RayStart> rays;
  for (int n = 0; n < 2000; ++n) {
    const Vec3 from = scale(Vec3{unit(rng), unit(rng), unit(rng)}, 0.9);
    const HoldingTet& h = n % 2 ? a : b;
    const Vec3 target =
        add(h.centroid, scale(Vec3{unit(rng), unit(rng), unit(rng)}, 0.4 * h.inner));
    if (norm(sub(target, from)) < 0.3) continue;
    rays.push_back(*chart_ray(mesh, locator, from, normalized(sub(target, from))));
  }
  auto cpu = make_cpu_walker(mesh, Precision::kFloat, 0, GeodesicModel::kFlat);
  auto device =
      make_opencl_walker(mesh, 0, 0, Precision::kFloat, std::nullopt, GeodesicModel::kFlat);
  cpu->set_objects(index);
  device->set_objects(index);
  const auto x = cpu->walk(rays, 100000);
  const auto y = device->walk(rays, 100000);
  int hits[2] = {0, 0};
  for (size_t n = 0; n < rays.size(); ++n) {
    ASSERT_EQ(x[n].status, y[n].status) << n;
    EXPECT_EQ(x[n].object, y[n].object) << n;
    EXPECT_EQ(x[n].base, y[n].base) << n;
    EXPECT_EQ(x[n].position, y[n].position) << n;
    if (x[n].status == RayStatus::kObject) ++hits[x[n].object];
  }
  EXPECT_GT(hits[0], 100);
  EXPECT_GT(hits[1], 100);
}
#endif

}  // namespace
}  // namespace spacemesh::test
