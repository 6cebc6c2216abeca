// Objects in the chart: their normals and bounds, binning them per tet for the walk kernel, and
// what a ray that met one hit.
#include "spacemesh/tracer/scene.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

#include "spacemesh/meshing/surface.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/parallel.h"

namespace spacemesh {

namespace {

Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

Vec3 triangle_normal(const SceneObject& o, int32_t f) {
  const auto& t = o.mesh_faces[static_cast<size_t>(f)];
  return normalized(cross(sub(o.mesh_vertices[t[1]], o.mesh_vertices[t[0]]),
                          sub(o.mesh_vertices[t[2]], o.mesh_vertices[t[0]])));
}

double triangle_distance(const SceneObject& o, int32_t f, const Vec3& p) {
  const auto& t = o.mesh_faces[static_cast<size_t>(f)];
  return norm(sub(p, closest_on_triangle(p, o.mesh_vertices[t[0]], o.mesh_vertices[t[1]],
                                         o.mesh_vertices[t[2]])));
}

// The chart distance from p to the box [lo, hi] (0 inside).
double box_distance(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  double s = 0;
  for (int c = 0; c < 3; ++c) {
    const double d = std::max({lo[c] - p[c], 0.0, p[c] - hi[c]});
    s += d * d;
  }
  return std::sqrt(s);
}

// The normal of the mesh triangle nearest p, through the hierarchy (nearest first, pruned by
// the nodes' box distances).
Vec3 mesh_normal(const SceneObject& o, const MeshBvh& bvh, const Vec3& p) {
  if (bvh.nodes.empty()) return object_normal(o, p);
  double best = INFINITY;
  int32_t best_face = -1;
  std::vector<int32_t> stack{0};
  while (!stack.empty()) {
    const MeshBvhNode& node = bvh.nodes[static_cast<size_t>(stack.back())];
    const int32_t k = stack.back();
    stack.pop_back();
    if (box_distance(p, node.lo, node.hi) >= best) continue;
    if (node.count > 0) {
      for (int32_t i = node.first; i < node.first + node.count; ++i) {
        const int32_t f = bvh.faces[static_cast<size_t>(i)];
        const double d = triangle_distance(o, f, p);
        if (d < best) {
          best = d;
          best_face = f;
        }
      }
    } else {
      stack.push_back(node.first);
      stack.push_back(k + 1);
    }
  }
  return best_face >= 0 ? triangle_normal(o, best_face) : Vec3{0, 0, 0};
}

}  // namespace

std::array<Vec3, 3> object_inverse_axes(const SceneObject& o) {
  if (o.shape == ObjectShape::kBox && o.frame == ObjectFrame::kChart) return o.axes;
  Eigen::Matrix3d m;
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < 3; ++c) m(c, a) = o.axes[a][c];
  const Eigen::Matrix3d w = m.inverse();
  std::array<Vec3, 3> rows{};
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < 3; ++c) rows[a][c] = w(a, c);
  return rows;
}

Vec3 object_normal(const SceneObject& o, const Vec3& p) {
  switch (o.shape) {
    case ObjectShape::kSphere:
      return normalized(sub(p, o.center));
    case ObjectShape::kBox: {
      // The face the point is on: the slab where it is furthest out relative to the half size.
      // A slab normal is the gradient of that slab's coordinate n_a . (p - c).
      const std::array<Vec3, 3> slabs = object_inverse_axes(o);
      const Vec3 q = sub(p, o.center);
      int best = 0;
      double best_ratio = -1;
      for (int a = 0; a < 3; ++a) {
        const double ratio = std::abs(dot(slabs[a], q)) / o.half_size[a];
        if (ratio > best_ratio) {
          best_ratio = ratio;
          best = a;
        }
      }
      return scale(normalized(slabs[best]), dot(slabs[best], q) >= 0 ? 1.0 : -1.0);
    }
    case ObjectShape::kEllipsoid: {
      // The gradient of |W (p - c)|^2 is 2 W^T W (p - c).
      const std::array<Vec3, 3> w = object_inverse_axes(o);
      const Vec3 q = sub(p, o.center);
      Vec3 g{0, 0, 0};
      for (int a = 0; a < 3; ++a) g = add(g, scale(w[a], dot(w[a], q)));
      return normalized(g);
    }
    case ObjectShape::kCylinder: {
      if (o.frame == ObjectFrame::kLocal) {
        // In u = W (p - from) it is the circular cylinder along the third axis; the chart
        // normal of a surface whose u-space normal is n is W^T n (the gradient).
        const std::array<Vec3, 3> w = object_inverse_axes(o);
        const Vec3 q = sub(p, o.from);
        const Vec3 u{dot(w[0], q), dot(w[1], q), dot(w[2], q)};
        const double length = dot(w[2], sub(o.to, o.from));
        const double rho = std::hypot(u[0], u[1]);
        const double to_side = std::abs(rho - o.radius);
        const double to_start = std::abs(u[2]), to_end = std::abs(length - u[2]);
        if (to_side <= to_start && to_side <= to_end && rho > 0)
          return normalized(add(scale(w[0], u[0] / rho), scale(w[1], u[1] / rho)));
        return normalized(scale(w[2], to_start < to_end ? -1.0 : 1.0));
      }
      const Vec3 axis_full = sub(o.to, o.from);
      const double length = norm(axis_full);
      const Vec3 axis = scale(axis_full, 1.0 / length);
      const Vec3 q = sub(p, o.from);
      const double s = dot(q, axis);
      const Vec3 radial = sub(q, scale(axis, s));
      const double rho = norm(radial);
      // The nearest of the three surfaces: the side, or either flat end.
      const double to_side = std::abs(rho - o.radius);
      const double to_start = std::abs(s), to_end = std::abs(length - s);
      if (to_side <= to_start && to_side <= to_end && rho > 0) return scale(radial, 1.0 / rho);
      return to_start < to_end ? scale(axis, -1.0) : axis;
    }
    case ObjectShape::kDisc:
      if (o.frame == ObjectFrame::kLocal) return normalized(object_inverse_axes(o)[2]);
      return normalized(o.normal);
    case ObjectShape::kMesh: {
      // The normal of the triangle nearest p (a hit lies on one), by brute force: callers with
      // an ObjectIndex (object_hit) use its hierarchy instead.
      double best = INFINITY;
      Vec3 n{0, 0, 0};
      for (size_t f = 0; f < o.mesh_faces.size(); ++f) {
        const double d = triangle_distance(o, static_cast<int32_t>(f), p);
        if (d < best) {
          best = d;
          n = triangle_normal(o, static_cast<int32_t>(f));
        }
      }
      return n;
    }
  }
  return {0, 0, 0};
}

namespace {

struct Box3 {
  Vec3 lo{}, hi{};
  bool overlaps(const Box3& b) const {
    for (int c = 0; c < 3; ++c)
      if (lo[c] > b.hi[c] || b.lo[c] > hi[c]) return false;
    return true;
  }
};

// The chart box of an object, tight for each shape (a pole's box is thin, not its sphere's).
Box3 object_box(const SceneObject& o) {
  Box3 b;
  auto disc_extent = [](const Vec3& n, double r, int c) {
    return r * std::sqrt(std::max(0.0, 1.0 - n[c] * n[c]));
  };
  switch (o.shape) {
    case ObjectShape::kSphere:
      for (int c = 0; c < 3; ++c) {
        b.lo[c] = o.center[c] - o.radius;
        b.hi[c] = o.center[c] + o.radius;
      }
      break;
    case ObjectShape::kBox:
      for (int c = 0; c < 3; ++c) {
        double e = 0;
        for (int a = 0; a < 3; ++a) e += std::abs(o.axes[a][c]) * o.half_size[a];
        b.lo[c] = o.center[c] - e;
        b.hi[c] = o.center[c] + e;
      }
      break;
    case ObjectShape::kEllipsoid:
      // The support of {c + M u : |u| <= 1} along chart axis c is the norm of row c of M.
      for (int c = 0; c < 3; ++c) {
        double e = 0;
        for (int a = 0; a < 3; ++a) e += o.axes[a][c] * o.axes[a][c];
        b.lo[c] = o.center[c] - std::sqrt(e);
        b.hi[c] = o.center[c] + std::sqrt(e);
      }
      break;
    case ObjectShape::kCylinder: {
      const Vec3 axis = normalized(sub(o.to, o.from));
      for (int c = 0; c < 3; ++c) {
        // A local one's end ellipses are {end + r (cos a axes[0] + sin a axes[1])}.
        const double e = o.frame == ObjectFrame::kLocal
                             ? o.radius * std::hypot(o.axes[0][c], o.axes[1][c])
                             : disc_extent(axis, o.radius, c);
        b.lo[c] = std::min(o.from[c], o.to[c]) - e;
        b.hi[c] = std::max(o.from[c], o.to[c]) + e;
      }
      break;
    }
    case ObjectShape::kDisc: {
      const Vec3 n = normalized(o.normal);
      for (int c = 0; c < 3; ++c) {
        const double e = o.frame == ObjectFrame::kLocal
                             ? o.radius * std::hypot(o.axes[0][c], o.axes[1][c])
                             : disc_extent(n, o.radius, c);
        b.lo[c] = o.center[c] - e;
        b.hi[c] = o.center[c] + e;
      }
      break;
    }
    case ObjectShape::kMesh:
      b.lo = {INFINITY, INFINITY, INFINITY};
      b.hi = {-INFINITY, -INFINITY, -INFINITY};
      for (const auto& f : o.mesh_faces)
        for (int32_t v : f)
          for (int c = 0; c < 3; ++c) {
            b.lo[c] = std::min(b.lo[c], o.mesh_vertices[v][c]);
            b.hi[c] = std::max(b.hi[c], o.mesh_vertices[v][c]);
          }
      break;
  }
  return b;
}

// The point of triangle (a, b, c) closest to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return add(a, scale(ab, d1 / (d1 - d3)));
  const Vec3 cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return add(a, scale(ac, d2 / (d2 - d6)));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return add(b, scale(sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6))));
  const double denom = 1.0 / (va + vb + vc);
  return add(a, add(scale(ab, vb * denom), scale(ac, vc * denom)));
}

// The chart distance from p to the solid tet with vertices x[0..3] (0 inside).
double distance_to_tet(const Vec3& p, const std::array<Vec3, 4>& x) {
  Eigen::Matrix3d m;
  for (int k = 0; k < 3; ++k)
    for (int c = 0; c < 3; ++c) m(c, k) = x[k + 1][c] - x[0][c];
  const Eigen::Vector3d l =
      m.fullPivLu().solve(Eigen::Vector3d(p[0] - x[0][0], p[1] - x[0][1], p[2] - x[0][2]));
  if (l.minCoeff() >= 0 && l.sum() <= 1) return 0;
  double best = std::numeric_limits<double>::infinity();
  for (int f = 0; f < 4; ++f) {
    const Vec3& a = x[(f + 1) % 4];
    const Vec3& b = x[(f + 2) % 4];
    const Vec3& c = x[(f + 3) % 4];
    best = std::min(best, norm(sub(p, closest_on_triangle(p, a, b, c))));
  }
  return best;
}

}  // namespace

std::array<Vec3, 3> tet_tangent_frame(const PackedMesh& mesh, int32_t tet) {
  // The tet's affine maps: chart = x0 + C l and R^4 = X0 + Y l, so J = Y C^-1 and G = J^T J.
  // An edge-length mesh has no R^4 positions; its tet's isometric placement gives the same G.
  const Tet& t = mesh.tets[static_cast<size_t>(tet)];
  const std::array<Vec4, 4> corners = tet_corner_positions(mesh, tet);
  Eigen::Matrix3d chart_edges;
  Eigen::Matrix<double, 4, 3> embedding_edges;
  for (int k = 0; k < 3; ++k) {
    for (int c = 0; c < 3; ++c) chart_edges(c, k) = mesh.chart[t[k + 1]][c] - mesh.chart[t[0]][c];
    for (int c = 0; c < 4; ++c) embedding_edges(c, k) = corners[k + 1][c] - corners[0][c];
  }
  const Eigen::Matrix<double, 4, 3> j = embedding_edges * chart_edges.inverse();
  const Eigen::Matrix3d g = j.transpose() * j;
  // G = L L^T with L lower triangular; E = L^-T is upper triangular with E^T G E = I, so its
  // columns are the Gram-Schmidt of the chart axes in G, in the order x, y, z.
  const Eigen::Matrix3d l = Eigen::LLT<Eigen::Matrix3d>(g).matrixL();
  const Eigen::Matrix3d e = l.transpose().inverse();
  std::array<Vec3, 3> frame{};
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < 3; ++c) frame[a][c] = e(c, a);
  return frame;
}

namespace {

std::array<Vec3, 2> frame_around(const Vec3& n);  // below, with the surfaces

std::string object_where(const SceneObject& o) {
  return o.origin.empty() ? "object '" + o.name + "'" : o.origin;
}

// The smallest barycentric weight, over the placed object, of the tet with chart vertices x:
// negative when the object leaves the tet. Each weight is affine in the chart point, l_i(p) =
// a_i . (p - x0) + b_i, so its minimum over an ellipsoid or a parallelepiped is exact.
double smallest_weight(const SceneObject& o, const std::array<Vec3, 4>& x) {
  Eigen::Matrix3d c;
  for (int k = 0; k < 3; ++k)
    for (int r = 0; r < 3; ++r) c(r, k) = x[k + 1][r] - x[0][r];
  const Eigen::Matrix3d inv = c.inverse();
  std::array<Vec3, 4> a{};
  std::array<double, 4> b{1, 0, 0, 0};
  for (int i = 1; i < 4; ++i)
    for (int r = 0; r < 3; ++r) {
      a[i][r] = inv(i - 1, r);
      a[0][r] -= inv(i - 1, r);
    }
  auto weight = [&](int i, const Vec3& p) { return dot(a[i], sub(p, x[0])) + b[i]; };
  double least = INFINITY;
  for (int i = 0; i < 4; ++i) {
    double w = weight(i, o.center);
    if (o.shape == ObjectShape::kEllipsoid) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += dot(a[i], o.axes[k]) * dot(a[i], o.axes[k]);
      w -= std::sqrt(s);
    } else if (o.shape == ObjectShape::kBox) {
      for (int k = 0; k < 3; ++k) w -= o.half_size[k] * std::abs(dot(a[i], o.axes[k]));
    } else if (o.shape == ObjectShape::kCylinder || o.shape == ObjectShape::kDisc) {
      // The centre (midway along a cylinder) less the reach of the cross-section ellipse and,
      // for a cylinder, of the half axis.
      w -= o.radius * std::hypot(dot(a[i], o.axes[0]), dot(a[i], o.axes[1]));
      if (o.shape == ObjectShape::kCylinder) w -= 0.5 * std::abs(dot(a[i], sub(o.to, o.from)));
    } else {
      for (const Vec3& v : o.mesh_vertices) w = std::min(w, weight(i, v));
    }
    least = std::min(least, w);
  }
  return least;
}

}  // namespace

SceneObject place_local_object(const PackedMesh& mesh, const SceneObject& object,
                               LocalPlacement* placement) {
  if (object.frame != ObjectFrame::kLocal) {
    if (placement) *placement = LocalPlacement{};
    return object;
  }
  return place_local_object(mesh, PointLocator(mesh), object, placement);
}

SceneObject place_local_object(const PackedMesh& mesh, const PointLocator& locator,
                               const SceneObject& object, LocalPlacement* placement) {
  LocalPlacement where;
  if (object.frame != ObjectFrame::kLocal) {
    if (placement) *placement = where;
    return object;
  }
  const std::optional<PointLocation> at = locator.locate(object.center);
  if (!at) {
    std::ostringstream c;
    c << "(" << object.center[0] << ", " << object.center[1] << ", " << object.center[2] << ")";
    throw Error(object_where(object) +
                ": key 'center': frame = \"local\" needs the centre inside "
                "the space (it is placed in the tet that holds it), but " +
                c.str() + " is in no tet");
  }
  where.tet = at->tet;
  const std::array<Vec3, 3> e = tet_tangent_frame(mesh, at->tet);
  // A chart vector from metric frame coordinates u: E u.
  auto to_chart = [&e](const Vec3& u) {
    return add(add(scale(e[0], u[0]), scale(e[1], u[1])), scale(e[2], u[2]));
  };
  SceneObject placed = object;
  switch (object.shape) {
    case ObjectShape::kSphere:
      placed.shape = ObjectShape::kEllipsoid;
      for (int a = 0; a < 3; ++a) placed.axes[a] = scale(e[a], object.radius);
      break;
    case ObjectShape::kBox:
      for (int a = 0; a < 3; ++a) placed.axes[a] = to_chart(object.axes[a]);
      break;
    case ObjectShape::kMesh:
      for (Vec3& v : placed.mesh_vertices) v = add(object.center, to_chart(sub(v, object.center)));
      break;
    case ObjectShape::kCylinder:
    case ObjectShape::kDisc: {
      // The metric frame turned so its third axis is the cylinder's axis or the disc's normal;
      // `axes` are its chart images (of unit metric length).
      const Vec3 along = object.shape == ObjectShape::kCylinder
                             ? normalized(sub(object.to, object.from))
                             : normalized(object.normal);
      const auto [u, w] = frame_around(along);
      placed.axes = {to_chart(u), to_chart(w), to_chart(along)};
      if (object.shape == ObjectShape::kCylinder) {
        placed.from = add(object.center, to_chart(object.from));
        placed.to = add(object.center, to_chart(object.to));
      } else {
        placed.normal = normalized(object_inverse_axes(placed)[2]);
      }
      break;
    }
    default:
      throw Error(object_where(object) +
                  ": key 'frame': frame = \"local\" is for a sphere, a box, a "
                  "cylinder, a disc or a mesh, not a " +
                  std::string(object_shape_name(object.shape)));
  }
  std::array<Vec3, 4> x;
  for (int v = 0; v < 4; ++v) x[v] = mesh.chart[mesh.tets[static_cast<size_t>(at->tet)][v]];
  where.overflows = smallest_weight(placed, x) < -1e-12;
  if (placement) *placement = where;
  return placed;
}

BoundingSphere object_bounds(const SceneObject& o) {
  switch (o.shape) {
    case ObjectShape::kSphere:
      return {o.center, o.radius};
    case ObjectShape::kBox: {
      if (o.frame == ObjectFrame::kChart) return {o.center, norm(o.half_size)};
      // A parallelepiped: its farthest corner from the centre.
      double r = 0;
      for (int corner = 0; corner < 8; ++corner) {
        Vec3 q{0, 0, 0};
        for (int a = 0; a < 3; ++a)
          q = add(q, scale(o.axes[a], (corner >> a & 1 ? 1.0 : -1.0) * o.half_size[a]));
        r = std::max(r, norm(q));
      }
      return {o.center, r};
    }
    case ObjectShape::kEllipsoid: {
      // The longest semi-axis: the largest singular value of M.
      Eigen::Matrix3d m;
      for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 3; ++c) m(c, a) = o.axes[a][c];
      return {o.center, Eigen::JacobiSVD<Eigen::Matrix3d>(m).singularValues()[0]};
    }
    case ObjectShape::kCylinder: {
      const double half = 0.5 * norm(sub(o.to, o.from));
      // A local one's cross-section: r |cos a axes[0] + sin a axes[1]| <= r (|axes[0]|^2 +
      // |axes[1]|^2)^(1/2), so the sphere holds it (not tightly).
      const double across = o.frame == ObjectFrame::kLocal
                                ? o.radius * std::hypot(norm(o.axes[0]), norm(o.axes[1]))
                                : o.radius;
      return {scale(add(o.from, o.to), 0.5), half + across};
    }
    case ObjectShape::kDisc:
      if (o.frame == ObjectFrame::kLocal)
        return {o.center, o.radius * std::hypot(norm(o.axes[0]), norm(o.axes[1]))};
      return {o.center, o.radius};
    case ObjectShape::kMesh: {
      const Box3 b = object_box(o);
      const Vec3 c = scale(add(b.lo, b.hi), 0.5);
      double r = 0;
      for (const auto& f : o.mesh_faces)
        for (int32_t v : f) r = std::max(r, norm(sub(o.mesh_vertices[v], c)));
      return {c, r};
    }
  }
  return {};
}

namespace {

// Splits faces[begin, end) at the median centroid along the widest axis of their centroids,
// until at most 4 are left; each node's box holds its triangles exactly.
void build_bvh_node(const SceneObject& o, const std::vector<Vec3>& centroids, int32_t begin,
                    int32_t end, MeshBvh& bvh) {
  const size_t k = bvh.nodes.size();
  bvh.nodes.emplace_back();
  MeshBvhNode node;
  node.lo = {INFINITY, INFINITY, INFINITY};
  node.hi = {-INFINITY, -INFINITY, -INFINITY};
  Vec3 clo = node.lo, chi = node.hi;
  for (int32_t i = begin; i < end; ++i) {
    const int32_t f = bvh.faces[static_cast<size_t>(i)];
    for (int32_t v : o.mesh_faces[static_cast<size_t>(f)])
      for (int c = 0; c < 3; ++c) {
        node.lo[c] = std::min(node.lo[c], o.mesh_vertices[v][c]);
        node.hi[c] = std::max(node.hi[c], o.mesh_vertices[v][c]);
      }
    for (int c = 0; c < 3; ++c) {
      clo[c] = std::min(clo[c], centroids[f][c]);
      chi[c] = std::max(chi[c], centroids[f][c]);
    }
  }
  if (end - begin <= 4) {
    node.first = begin;
    node.count = end - begin;
    bvh.nodes[k] = node;
    return;
  }
  int axis = 0;
  for (int c = 1; c < 3; ++c)
    if (chi[c] - clo[c] > chi[axis] - clo[axis]) axis = c;
  const int32_t middle = begin + (end - begin) / 2;
  std::nth_element(bvh.faces.begin() + begin, bvh.faces.begin() + middle, bvh.faces.begin() + end,
                   [&](int32_t a, int32_t b) { return centroids[a][axis] < centroids[b][axis]; });
  build_bvh_node(o, centroids, begin, middle, bvh);  // the left child is node k + 1
  node.first = static_cast<int32_t>(bvh.nodes.size());
  node.count = 0;
  build_bvh_node(o, centroids, middle, end, bvh);
  bvh.nodes[k] = node;
}

}  // namespace

MeshBvh build_mesh_bvh(const SceneObject& o) {
  MeshBvh bvh;
  if (o.shape != ObjectShape::kMesh || o.mesh_faces.empty()) return bvh;
  std::vector<Vec3> centroids(o.mesh_faces.size());
  for (size_t f = 0; f < o.mesh_faces.size(); ++f) {
    Vec3 c{0, 0, 0};
    for (int32_t v : o.mesh_faces[f]) c = add(c, o.mesh_vertices[v]);
    centroids[f] = scale(c, 1.0 / 3);
  }
  bvh.faces.resize(o.mesh_faces.size());
  for (size_t f = 0; f < bvh.faces.size(); ++f) bvh.faces[f] = static_cast<int32_t>(f);
  build_bvh_node(o, centroids, 0, static_cast<int32_t>(bvh.faces.size()), bvh);
  return bvh;
}

ObjectIndex index_objects(const PackedMesh& mesh, std::vector<SceneObject> objects) {
  ObjectIndex index;
  const size_t tet_count = mesh.tets.size();
  index.objects = std::move(objects);
  index.tet_start.assign(tet_count + 1, 0);
  if (index.objects.empty()) return index;
  index.placements.resize(index.objects.size());
  std::unique_ptr<PointLocator> locator;  // built once, only for a scene with local objects
  for (size_t k = 0; k < index.objects.size(); ++k)
    if (index.objects[k].frame == ObjectFrame::kLocal) {
      if (!locator) locator = std::make_unique<PointLocator>(mesh);
      index.objects[k] = place_local_object(mesh, *locator, index.objects[k], &index.placements[k]);
    }
  index.meshes.resize(index.objects.size());
  for (size_t k = 0; k < index.objects.size(); ++k)
    index.meshes[k] = build_mesh_bvh(index.objects[k]);
  index.tet_chart.resize(tet_count);
  parallel_for(tet_count, [&](size_t t) {
    for (int v = 0; v < 4; ++v)
      for (int c = 0; c < 3; ++c) index.tet_chart[t][3 * v + c] = mesh.chart[mesh.tets[t][v]][c];
  });

  // A uniform grid over the objects' boxes, so each tet looks only at the objects near it.
  const size_t n = index.objects.size();
  std::vector<Box3> boxes(n);
  std::vector<BoundingSphere> spheres(n);
  Box3 all{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
  for (size_t k = 0; k < n; ++k) {
    boxes[k] = object_box(index.objects[k]);
    spheres[k] = object_bounds(index.objects[k]);
    for (int c = 0; c < 3; ++c) {
      all.lo[c] = std::min(all.lo[c], boxes[k].lo[c]);
      all.hi[c] = std::max(all.hi[c], boxes[k].hi[c]);
    }
  }
  const int cells = std::clamp(static_cast<int>(std::ceil(2 * std::cbrt(double(n)))), 1, 64);
  Vec3 cell_size{};
  for (int c = 0; c < 3; ++c) cell_size[c] = std::max(all.hi[c] - all.lo[c], 1e-300) / cells;
  auto cell_of = [&](double x, int c) {
    return std::clamp(static_cast<int>(std::floor((x - all.lo[c]) / cell_size[c])), 0, cells - 1);
  };
  std::vector<std::vector<int32_t>> grid(static_cast<size_t>(cells) * cells * cells);
  auto cell_index = [cells](int i, int j, int k) {
    return (static_cast<size_t>(k) * cells + j) * cells + i;
  };
  for (size_t k = 0; k < n; ++k) {
    int lo[3], hi[3];
    for (int c = 0; c < 3; ++c) {
      lo[c] = cell_of(boxes[k].lo[c], c);
      hi[c] = cell_of(boxes[k].hi[c], c);
    }
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int x = lo[0]; x <= hi[0]; ++x)
          grid[cell_index(x, y, z)].push_back(static_cast<int32_t>(k));
  }

  // Per tet: the grid's candidates whose box overlaps the tet's, then those whose bounding
  // sphere reaches the tet itself (exact for a sphere).
  std::vector<std::vector<int32_t>> per_tet(tet_count);
  parallel_for(tet_count, [&](size_t t) {
    std::array<Vec3, 4> x;
    Box3 box{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
    for (int v = 0; v < 4; ++v) {
      x[v] = mesh.chart[mesh.tets[t][v]];
      for (int c = 0; c < 3; ++c) {
        box.lo[c] = std::min(box.lo[c], x[v][c]);
        box.hi[c] = std::max(box.hi[c], x[v][c]);
      }
    }
    if (!box.overlaps(all)) return;
    int lo[3], hi[3];
    for (int c = 0; c < 3; ++c) {
      lo[c] = cell_of(box.lo[c], c);
      hi[c] = cell_of(box.hi[c], c);
    }
    std::vector<int32_t>& out = per_tet[t];
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int xx = lo[0]; xx <= hi[0]; ++xx)
          for (int32_t k : grid[cell_index(xx, y, z)])
            if (boxes[k].overlaps(box)) out.push_back(k);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    out.erase(std::remove_if(out.begin(), out.end(),
                             [&](int32_t k) {
                               return distance_to_tet(spheres[k].center, x) > spheres[k].radius;
                             }),
              out.end());
  });
  for (size_t t = 0; t < tet_count; ++t)
    index.tet_start[t + 1] = index.tet_start[t] + static_cast<int32_t>(per_tet[t].size());
  index.tet_objects.reserve(static_cast<size_t>(index.tet_start.back()));
  for (const auto& ids : per_tet)
    index.tet_objects.insert(index.tet_objects.end(), ids.begin(), ids.end());
  return index;
}

namespace {

// Two unit vectors that make a right-handed orthonormal frame with the unit vector n.
std::array<Vec3, 2> frame_around(const Vec3& n) {
  const Vec3 other = std::abs(n[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 a = normalized(cross(n, other));
  return {a, cross(n, a)};
}

}  // namespace

ObjectSurface object_surface(const SceneObject& o) {
  ObjectSurface s;
  constexpr int kAround = 64;
  auto from_surface = [&s](const TriangleSurface& t, auto place) {
    for (const Vec3& v : t.vertices) s.vertices.push_back(place(v));
    for (const Tri& f : t.faces) s.faces.push_back(f);
  };
  switch (o.shape) {
    case ObjectShape::kSphere:
      from_surface(make_icosphere(o.radius, 3), [&](const Vec3& v) { return add(o.center, v); });
      break;
    case ObjectShape::kEllipsoid:
      from_surface(make_icosphere(1.0, 3), [&](const Vec3& v) {
        Vec3 x = o.center;
        for (int a = 0; a < 3; ++a) x = add(x, scale(o.axes[a], v[a]));
        return x;
      });
      break;
    case ObjectShape::kBox:
      from_surface(make_box_surface(scale(o.half_size, -1.0), o.half_size, 1), [&](const Vec3& v) {
        Vec3 x = o.center;
        for (int a = 0; a < 3; ++a) x = add(x, scale(o.axes[a], v[a]));
        return x;
      });
      break;
    case ObjectShape::kCylinder: {
      const Vec3 axis = normalized(sub(o.to, o.from));
      const auto [u, w] = o.frame == ObjectFrame::kLocal ? std::array<Vec3, 2>{o.axes[0], o.axes[1]}
                                                         : frame_around(axis);
      // Rings at both ends, then the two cap centres.
      for (const Vec3& end : {o.from, o.to})
        for (int k = 0; k < kAround; ++k) {
          const double a = 2 * M_PI * k / kAround;
          s.vertices.push_back(
              add(end, add(scale(u, o.radius * std::cos(a)), scale(w, o.radius * std::sin(a)))));
        }
      const int32_t c0 = 2 * kAround, c1 = c0 + 1;
      s.vertices.push_back(o.from);
      s.vertices.push_back(o.to);
      for (int32_t k = 0; k < kAround; ++k) {
        const int32_t n = (k + 1) % kAround;
        s.faces.push_back({k, n, kAround + n});
        s.faces.push_back({k, kAround + n, kAround + k});
        s.faces.push_back({c0, n, k});
        s.faces.push_back({c1, kAround + k, kAround + n});
      }
      break;
    }
    case ObjectShape::kDisc: {
      const auto [u, w] = o.frame == ObjectFrame::kLocal ? std::array<Vec3, 2>{o.axes[0], o.axes[1]}
                                                         : frame_around(normalized(o.normal));
      for (int k = 0; k < kAround; ++k) {
        const double a = 2 * M_PI * k / kAround;
        s.vertices.push_back(
            add(o.center, add(scale(u, o.radius * std::cos(a)), scale(w, o.radius * std::sin(a)))));
      }
      s.vertices.push_back(o.center);
      for (int32_t k = 0; k < kAround; ++k) s.faces.push_back({kAround, k, (k + 1) % kAround});
      break;
    }
    case ObjectShape::kMesh:
      s.vertices = o.mesh_vertices;
      s.faces = o.mesh_faces;
      break;
  }
  return s;
}

namespace {

// Whether the triangle (a, b, c) meets the box [lo, hi]: no separating axis among the box's
// three, the triangle's normal and the nine edge-axis cross products (Akenine-Moller).
bool box_meets_triangle(const Box3& box, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 centre = scale(add(box.lo, box.hi), 0.5), half = scale(sub(box.hi, box.lo), 0.5);
  const Vec3 v[3] = {sub(a, centre), sub(b, centre), sub(c, centre)};
  const Vec3 e[3] = {sub(v[1], v[0]), sub(v[2], v[1]), sub(v[0], v[2])};
  auto separated = [&](const Vec3& axis) {
    if (axis[0] == 0 && axis[1] == 0 && axis[2] == 0) return false;
    const double p0 = dot(axis, v[0]), p1 = dot(axis, v[1]), p2 = dot(axis, v[2]);
    const double r =
        half[0] * std::abs(axis[0]) + half[1] * std::abs(axis[1]) + half[2] * std::abs(axis[2]);
    return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
  };
  const Vec3 unit[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const Vec3& u : unit)
    if (separated(u)) return false;
  if (separated(cross(e[0], e[1]))) return false;
  for (const Vec3& u : unit)
    for (const Vec3& edge : e)
      if (separated(cross(u, edge))) return false;
  return true;
}

}  // namespace

std::vector<int32_t> objects_on_boundaries(const PackedMesh& mesh, const ObjectIndex& index) {
  std::vector<int32_t> out(index.objects.size(), -1);
  if (index.objects.empty() || index.tet_start.size() != mesh.tets.size() + 1) return out;
  std::vector<Box3> boxes(index.objects.size());
  for (size_t k = 0; k < boxes.size(); ++k) boxes[k] = object_box(index.objects[k]);
  // Only the tets an object was binned into can hold a boundary face it reaches.
  for (size_t t = 0; t < mesh.tets.size(); ++t) {
    for (int f = 0; f < 4; ++f) {
      const int32_t boundary = mesh.face_boundary[4 * t + f];
      if (boundary < 0) continue;
      Vec3 x[3];
      for (int i = 0, n = 0; i < 4; ++i)
        if (i != f) x[n++] = mesh.chart[mesh.tets[t][i]];
      for (int32_t k = index.tet_start[t]; k < index.tet_start[t + 1]; ++k) {
        const size_t id = static_cast<size_t>(index.tet_objects[static_cast<size_t>(k)]);
        if (out[id] >= 0) continue;
        const SceneObject& o = index.objects[id];
        const bool meets =
            o.shape == ObjectShape::kSphere
                ? norm(sub(o.center, closest_on_triangle(o.center, x[0], x[1], x[2]))) < o.radius
                : box_meets_triangle(boxes[id], x[0], x[1], x[2]);
        if (meets) out[id] = boundary;
      }
    }
  }
  return out;
}

ObjectHit object_hit(const PackedMesh& mesh, const ObjectIndex& index, const RayHit& hit) {
  if (hit.status != RayStatus::kObject || hit.object < 0 ||
      static_cast<size_t>(hit.object) >= index.objects.size() || hit.base < 0 ||
      static_cast<size_t>(hit.base / kBasesPerTet) >= mesh.tets.size())
    throw Error("object_hit: the hit is not on an object of this scene");
  ObjectHit out;
  out.object = hit.object;
  out.chart = chart_point(mesh, hit.base, hit.position);
  out.embedding = embedding_point(mesh, hit.base, hit.position);
  const SceneObject& object = index.objects[static_cast<size_t>(hit.object)];
  Vec3 n = object.shape == ObjectShape::kMesh && index.meshes.size() == index.objects.size()
               ? mesh_normal(object, index.meshes[static_cast<size_t>(hit.object)], out.chart)
               : object_normal(object, out.chart);
  // The tet's affine maps: chart = x0 + C l and R^4 = X0 + E l, so R^4 vectors are M = E C^-1
  // times chart vectors, and the metric on chart vectors is G = M^T M.
  const Tet& tet = mesh.tets[static_cast<size_t>(hit.base / kBasesPerTet)];
  Eigen::Matrix3d chart_edges;
  Eigen::Matrix<double, 4, 3> embedding_edges;
  // An edge-length mesh has no R^4 positions; its tet's isometric placement gives the same G.
  const std::array<Vec4, 4> corners =
      tet_corner_positions(mesh, static_cast<int32_t>(hit.base / kBasesPerTet));
  for (int k = 0; k < 3; ++k) {
    for (int c = 0; c < 3; ++c)
      chart_edges(c, k) = mesh.chart[tet[k + 1]][c] - mesh.chart[tet[0]][c];
    for (int c = 0; c < 4; ++c) embedding_edges(c, k) = corners[k + 1][c] - corners[0][c];
  }
  const Eigen::Matrix<double, 4, 3> m = embedding_edges * chart_edges.inverse();
  const Eigen::Matrix3d g_inverse = (m.transpose() * m).inverse();
  const TangentDirection arrival = tangent_direction(mesh, hit.base, hit.direction);
  if (dot(n, arrival.chart) > 0) n = scale(n, -1.0);  // the side the ray came from
  out.normal = n;
  const Eigen::Vector3d gradient(n[0], n[1], n[2]);
  const double length = std::sqrt(gradient.dot(g_inverse * gradient));
  if (length > 0 && std::isfinite(length)) {
    // The metric normal: the chart vector G^-1 n of unit metric length, orthogonal in G to every
    // chart vector tangent to the surface (those with n . v = 0).
    const Eigen::Vector4d r4 = m * (g_inverse * gradient) / length;
    for (int c = 0; c < 4; ++c) out.normal_embedding[c] = mesh.has_embedding() ? r4[c] : NAN;
    // arrival.chart has unit metric length, so <v, N>_G = v . n / |n|_{G^-1}.
    const bool arrived = arrival.chart[0] != 0 || arrival.chart[1] != 0 || arrival.chart[2] != 0;
    out.cosine = arrived ? std::clamp(-dot(arrival.chart, n) / length, 0.0, 1.0) : 1.0;
  }
  return out;
}

}  // namespace spacemesh
