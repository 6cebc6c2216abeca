// The CPU host of the 2D walk: frames and adjacency from the mesh, point location in the chart,
// and the kernel's loop (walk2d.h) compiled in double.
#include "spacemesh/tracer/walker2d.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "spacemesh/util/error.h"
#include "walker2d_impl.h"

namespace spacemesh {

const char* ray_2d_status_name(Ray2DStatus status) {
  switch (status) {
    case Ray2DStatus::kBoundary:
      return "boundary";
    case Ray2DStatus::kMaxSteps:
      return "max_steps";
    case Ray2DStatus::kDegenerate:
      return "degenerate";
    case Ray2DStatus::kOutside:
      return "outside";
    case Ray2DStatus::kLength:
      return "length";
  }
  return "unknown";
}

const char* geodesics_2d_name(Geodesics2D model) {
  return model == Geodesics2D::kSmooth ? "smooth" : "flat";
}

using kernel2d_double::sm2_barycentric_rates;
using kernel2d_double::sm2_step_model;
using kernel2d_double::sm2_vertex;
using kernel2d_double::sm2_walk_model;
using kernel2d_double::Sm2Ray;
using kernel2d_double::Sm2Smooth;
using kernel2d_double::Sm2Triangle;

namespace {

double chart_weight(const Vec2& a, const Vec2& b, const Vec2& p) {
  return (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
}

// Barycentric weights of the point of triangle abc nearest to p: the projection onto the plane
// when it falls inside, else the nearest point of the nearest edge.
std::array<double, 3> closest_weights(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p) {
  const Vec3 ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const double d00 = dot(ab, ab), d01 = dot(ab, ac), d11 = dot(ac, ac);
  const double d20 = dot(ap, ab), d21 = dot(ap, ac);
  const double det = d00 * d11 - d01 * d01;
  if (det > 0) {
    const double v = (d11 * d20 - d01 * d21) / det, w = (d00 * d21 - d01 * d20) / det;
    if (v >= 0 && w >= 0 && v + w <= 1) return {1 - v - w, v, w};
  }
  // On an edge: the segment's nearest point, for each of the three, and the nearest of those.
  const Vec3* corner[3] = {&a, &b, &c};
  std::array<double, 3> best{1, 0, 0};
  double best_distance = std::numeric_limits<double>::infinity();
  for (int e = 0; e < 3; ++e) {
    const Vec3 &s = *corner[e], &t = *corner[(e + 1) % 3];
    const Vec3 st = sub(t, s);
    const double len2 = dot(st, st);
    const double f = len2 > 0 ? std::clamp(dot(sub(p, s), st) / len2, 0.0, 1.0) : 0.0;
    const double d = norm(sub(add(s, scale(st, f)), p));
    if (d < best_distance) {
      best_distance = d;
      best = {0, 0, 0};
      best[e] = 1 - f;
      best[(e + 1) % 3] = f;
    }
  }
  return best;
}

// A vertex whose incident triangle normals spread more than this from their mean is a crease (or
// an apex): it gets no estimated normal and its triangles walk flat, as in 3D
// (kNormalCreaseDegrees, docs/tracer.md).
constexpr double kCreaseDegrees2D = 60;

// A vertex normal closer than this (the cosine) to its triangle's plane walks that triangle flat:
// the lift divides by n.N (acos(0.1), about 84 degrees, as walk_smooth.h's tets).
constexpr double kMinNormalCosine2D = 0.1;

// The unit vertex normals the smooth model walks with: the mesh's own (exact), oriented as the
// triangles' winding, or the area-weighted mean of the incident triangles' normals. NaN where
// there is none.
std::vector<Vec3> walk_normals(const SpaceMesh2D& mesh) {
  std::vector<Vec3> area_sum(mesh.chart.size(), Vec3{0, 0, 0});
  for (const auto& tri : mesh.triangles) {
    const Vec3 twice_area_normal = cross(sub(mesh.embedding[tri[1]], mesh.embedding[tri[0]]),
                                         sub(mesh.embedding[tri[2]], mesh.embedding[tri[0]]));
    for (int32_t v : tri) area_sum[v] = add(area_sum[v], twice_area_normal);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Vec3> normals(mesh.chart.size(), Vec3{nan, nan, nan});
  const bool exact = mesh.normals.size() == mesh.chart.size();
  for (size_t v = 0; v < normals.size(); ++v) {
    const double length = norm(area_sum[v]);
    if (!(length > 0)) continue;
    const Vec3 mean = scale(area_sum[v], 1 / length);
    if (exact) {
      const Vec3& n = mesh.normals[v];
      // A normal given the other way round (a surface wound the other way) is turned over.
      normals[v] = dot(n, mean) < 0 ? scale(n, -1) : n;
    } else {
      normals[v] = mean;
    }
  }
  if (!exact) {
    const double crease = std::cos(kCreaseDegrees2D * M_PI / 180);
    for (const auto& tri : mesh.triangles) {
      const Vec3 facet = cross(sub(mesh.embedding[tri[1]], mesh.embedding[tri[0]]),
                               sub(mesh.embedding[tri[2]], mesh.embedding[tri[0]]));
      const Vec3 unit = scale(facet, 1 / norm(facet));
      for (int32_t v : tri)
        if (dot(unit, normals[v]) < crease) normals[v] = {nan, nan, nan};
    }
  }
  return normals;
}

}  // namespace

size_t SurfaceWalker::smooth_triangle_count() const {
  return static_cast<size_t>(std::count_if(impl_->smooth.begin(), impl_->smooth.end(),
                                           [](const Sm2Smooth& s) { return s.smooth != 0; }));
}

SurfaceWalker::SurfaceWalker(const SpaceMesh2D& mesh)
    : mesh_(mesh), impl_(std::make_unique<Impl>()) {
  const auto neighbours = triangle_neighbours_2d(mesh_);
  const size_t n = mesh_.triangles.size();
  impl_->triangles.resize(n);
  for (size_t t = 0; t < n; ++t) {
    const auto& tri = mesh_.triangles[t];
    const Vec3 &e0 = mesh_.embedding[tri[0]], &e1 = mesh_.embedding[tri[1]],
               &e2 = mesh_.embedding[tri[2]];
    const double l01 = norm(sub(e1, e0)), l02 = norm(sub(e2, e0)), l12 = norm(sub(e2, e1));
    Sm2Triangle& k = impl_->triangles[t];
    const Vec2& c0 = mesh_.chart[tri[0]];
    impl_->corners.push_back({c0, unwrap_chart_2d(mesh_, mesh_.chart[tri[1]], c0),
                              unwrap_chart_2d(mesh_, mesh_.chart[tri[2]], c0)});
    k.x1 = l01;
    k.x2 = (l01 * l01 + l02 * l02 - l12 * l12) / (2 * l01);
    k.y2 = std::sqrt(std::max(0.0, l02 * l02 - k.x2 * k.x2));
    if (!(l01 > 0) || !(k.y2 > 0))
      throw Error("triangle " + std::to_string(t) + " is degenerate in R^3 (run spacemesh check)");
    for (int e = 0; e < 3; ++e) {
      k.neighbour[e] = neighbours[t][e];
      k.boundary[e] = mesh_.edge_boundary[t][e];
      k.neighbour_edge[e] = -1;
      if (neighbours[t][e] >= 0) {
        const auto& other = mesh_.triangles[neighbours[t][e]];
        for (int f = 0; f < 3; ++f)
          if (other[f] == tri[(e + 1) % 3] && other[(f + 1) % 3] == tri[e]) k.neighbour_edge[e] = f;
      }
    }
  }
  // The smooth model's records: the frames' axes in R^3, the vertex normals in them, the hinges.
  impl_->axes.resize(n);
  for (size_t t = 0; t < n; ++t) {
    const auto& tri = mesh_.triangles[t];
    const Vec3& e0 = mesh_.embedding[tri[0]];
    const Vec3 u = sub(mesh_.embedding[tri[1]], e0), w = sub(mesh_.embedding[tri[2]], e0);
    const Vec3 ex = scale(u, 1 / norm(u));
    const Vec3 across = sub(w, scale(ex, dot(w, ex)));
    const Vec3 ey = scale(across, 1 / norm(across));
    impl_->axes[t] = {ex, ey, cross(ex, ey)};
  }
  const std::vector<Vec3> normals = walk_normals(mesh_);
  impl_->smooth.resize(n);
  for (size_t t = 0; t < n; ++t) {
    const auto& tri = mesh_.triangles[t];
    const auto& [ex, ey, nz] = impl_->axes[t];
    Sm2Smooth& s = impl_->smooth[t];
    s.smooth = 1;
    for (int k = 0; k < 3; ++k) {
      const Vec3& v = normals[tri[k]];
      s.normal[3 * k + 0] = dot(v, ex);
      s.normal[3 * k + 1] = dot(v, ey);
      s.normal[3 * k + 2] = dot(v, nz);
      if (!(s.normal[3 * k + 2] >= kMinNormalCosine2D)) s.smooth = 0;  // NaN too
    }
    for (int e = 0; e < 3; ++e) {
      s.hinge_cos[e] = 1;
      s.hinge_sin[e] = 0;
      const int32_t next = impl_->triangles[t].neighbour[e];
      if (next < 0) continue;
      const Vec3 edge = sub(mesh_.embedding[tri[(e + 1) % 3]], mesh_.embedding[tri[e]]);
      const Vec3 u = scale(edge, 1 / norm(edge));
      const Vec3 m = cross(u, nz), m_next = cross(u, impl_->axes[next][2]);
      s.hinge_cos[e] = dot(m, m_next);
      s.hinge_sin[e] = dot(nz, m_next);
    }
    if (!s.smooth)
      for (double& c : s.normal) c = 0;  // no NaN in a record, even one that is never read
  }
  double x1 = -1e300, y1 = -1e300;
  impl_->x0 = impl_->y0 = 1e300;
  for (const auto& corners : impl_->corners)
    for (const Vec2& p : corners) {
      impl_->x0 = std::min(impl_->x0, p[0]);
      impl_->y0 = std::min(impl_->y0, p[1]);
      x1 = std::max(x1, p[0]);
      y1 = std::max(y1, p[1]);
    }
  const double area = std::max((x1 - impl_->x0) * (y1 - impl_->y0), 1e-300);
  impl_->cell = std::max(std::sqrt(area / static_cast<double>(n)), 1e-300);
  impl_->nx = std::clamp(static_cast<int32_t>((x1 - impl_->x0) / impl_->cell) + 1, 1, 4096);
  impl_->ny = std::clamp(static_cast<int32_t>((y1 - impl_->y0) / impl_->cell) + 1, 1, 4096);
  impl_->cell = std::max((x1 - impl_->x0) / impl_->nx, (y1 - impl_->y0) / impl_->ny) * (1 + 1e-12);
  if (!(impl_->cell > 0)) impl_->cell = 1;
  impl_->cells.resize(static_cast<size_t>(impl_->nx) * impl_->ny);
  for (size_t t = 0; t < n; ++t) {
    double lx = 1e300, ly = 1e300, hx = -1e300, hy = -1e300;
    for (const Vec2& p : impl_->corners[t]) {
      lx = std::min(lx, p[0]);
      ly = std::min(ly, p[1]);
      hx = std::max(hx, p[0]);
      hy = std::max(hy, p[1]);
    }
    const auto cx = [&](double x) {
      return std::clamp(static_cast<int32_t>((x - impl_->x0) / impl_->cell), 0, impl_->nx - 1);
    };
    const auto cy = [&](double y) {
      return std::clamp(static_cast<int32_t>((y - impl_->y0) / impl_->cell), 0, impl_->ny - 1);
    };
    for (int32_t j = cy(ly); j <= cy(hy); ++j)
      for (int32_t i = cx(lx); i <= cx(hx); ++i)
        impl_->cells[static_cast<size_t>(j) * impl_->nx + i].push_back(static_cast<int32_t>(t));
  }
}

SurfaceWalker::~SurfaceWalker() = default;

void SurfaceWalker::set_max_length(double max_length) {
  if (!(max_length >= 0) || !std::isfinite(max_length))
    throw Error("the 2D walk's max length must be a finite number >= 0 (0: no bound), got " +
                std::to_string(max_length));
  max_length_ = max_length;
}

std::optional<SurfacePoint> SurfaceWalker::locate(const Vec2& point) const {
  if (!std::isfinite(point[0]) || !std::isfinite(point[1]) || !has_chart_2d(mesh_))
    return std::nullopt;
  std::optional<SurfacePoint> best;
  double best_min = -1e-12;  // a point on an edge (to rounding) is on the surface
  // On a periodic chart the point is taken into the fundamental domain; the unwrapped triangles
  // reach up to a period's fraction beyond it on either side, so its copies one period away are
  // looked up too.
  const Vec2 base = wrap_chart_2d(mesh_, point);
  for (int sx = -1; sx <= 1; ++sx)
    for (int sy = -1; sy <= 1; ++sy) {
      if ((sx != 0 && !(mesh_.period[0] > 0)) || (sy != 0 && !(mesh_.period[1] > 0))) continue;
      const Vec2 p{base[0] + sx * mesh_.period[0], base[1] + sy * mesh_.period[1]};
      const double fx = (p[0] - impl_->x0) / impl_->cell, fy = (p[1] - impl_->y0) / impl_->cell;
      if (fx < 0 || fy < 0 || fx > impl_->nx || fy > impl_->ny) continue;
      const int32_t i = std::min(static_cast<int32_t>(fx), impl_->nx - 1);
      const int32_t j = std::min(static_cast<int32_t>(fy), impl_->ny - 1);
      for (int32_t t : impl_->cells[static_cast<size_t>(j) * impl_->nx + i]) {
        const auto& [a, b, c] = impl_->corners[t];
        const double twice = chart_weight(a, b, c);
        const std::array<double, 3> w{chart_weight(b, c, p) / twice, chart_weight(c, a, p) / twice,
                                      chart_weight(a, b, p) / twice};
        const double lowest = std::min({w[0], w[1], w[2]});
        if (lowest >= best_min) {
          best_min = lowest;
          best = SurfacePoint{t, w};
        }
      }
    }
  if (best)
    for (double& w : best->weights) w = std::max(w, 0.0);
  if (best) {
    const double sum = best->weights[0] + best->weights[1] + best->weights[2];
    for (double& w : best->weights) w /= sum;
  }
  return best;
}

Vec2 SurfaceWalker::chart_point(const SurfacePoint& p) const {
  Vec2 c{0, 0};
  for (int k = 0; k < 3; ++k)
    for (int d = 0; d < 2; ++d) c[d] += p.weights[k] * impl_->corners[p.triangle][k][d];
  return wrap_chart_2d(mesh_, c);
}

Vec3 SurfaceWalker::embedding_point(const SurfacePoint& p) const {
  Vec3 e{0, 0, 0};
  for (int k = 0; k < 3; ++k)
    e = add(e, scale(mesh_.embedding[mesh_.triangles[p.triangle][k]], p.weights[k]));
  return e;
}

Ray2DHit SurfaceWalker::trace_turned(
    const Vec2& from, const Vec2& direction, double turn, int max_steps,
    const std::function<void(const SurfacePoint&, double)>& visit) const {
  const std::optional<SurfaceRay> ray = launch(from, direction, turn);
  if (!ray) return Ray2DHit{};  // kOutside
  return walk(*ray, max_steps, visit);
}

std::optional<SurfaceRay> SurfaceWalker::launch(const Vec2& from, const Vec2& direction,
                                                double turn) const {
  const std::optional<SurfacePoint> start = locate(from);
  if (!start) return std::nullopt;
  const Sm2Triangle& t0 = impl_->triangles[start->triangle];
  if (geodesics_ == Geodesics2D::kSmooth && has_jacobians()) {
    // The smooth launch: the exact tangent J(p) v (J interpolated from the vertex Jacobians),
    // projected onto the start triangle's plane. Affine where a vertex has none (the horizon).
    const auto& tri = mesh_.triangles[start->triangle];
    Vec3 tangent{0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      const auto& j = mesh_.jacobians[tri[k]];
      tangent = add(tangent, scale(add(scale(j[0], direction[0]), scale(j[1], direction[1])),
                                   start->weights[k]));
    }
    if (std::isfinite(tangent[0]) && std::isfinite(tangent[1]) && std::isfinite(tangent[2])) {
      const auto& axes = impl_->axes[start->triangle];
      return frame_ray(*start, dot(tangent, axes[0]), dot(tangent, axes[1]), turn);
    }
  }
  // The chart vector pushed forward by the start triangle's affine map: the rates of its chart
  // barycentric weights, applied to the frame's vertices.
  const auto& [a, b, c] = impl_->corners[start->triangle];
  const double twice = chart_weight(a, b, c);
  const Vec2 corners[3] = {a, b, c};
  double dx = 0, dy = 0;
  for (int k = 0; k < 3; ++k) {
    const Vec2& p = corners[(k + 1) % 3];
    const Vec2& q = corners[(k + 2) % 3];
    const double rate = (-(q[1] - p[1]) * direction[0] + (q[0] - p[0]) * direction[1]) / twice;
    double vx = 0, vy = 0;
    sm2_vertex(&t0, k, &vx, &vy);
    dx += rate * vx;
    dy += rate * vy;
  }
  return frame_ray(*start, dx, dy, turn);
}

std::optional<SurfacePoint> SurfaceWalker::locate_embedding(const Vec3& p) const {
  if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) return std::nullopt;
  std::optional<SurfacePoint> best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (size_t t = 0; t < mesh_.triangles.size(); ++t) {
    const auto& tri = mesh_.triangles[t];
    const Vec3 &a = mesh_.embedding[tri[0]], &b = mesh_.embedding[tri[1]],
               &c = mesh_.embedding[tri[2]];
    const std::array<double, 3> w = closest_weights(a, b, c, p);
    const Vec3 q = add(add(scale(a, w[0]), scale(b, w[1])), scale(c, w[2]));
    const double d = norm(sub(q, p));
    if (d < best_distance) {
      best_distance = d;
      best = SurfacePoint{static_cast<int32_t>(t), w};
    }
  }
  return best;
}

Ray2DHit SurfaceWalker::trace_embedded(
    const SurfacePoint& start, const Vec3& direction, double turn, int max_steps,
    const std::function<void(const SurfacePoint&, double)>& visit) const {
  const std::optional<SurfaceRay> ray = launch_embedded(start, direction, turn);
  if (!ray) return Ray2DHit{};  // kOutside
  return walk(*ray, max_steps, visit);
}

std::optional<SurfaceRay> SurfaceWalker::launch_embedded(const SurfacePoint& start,
                                                         const Vec3& direction, double turn) const {
  if (start.triangle < 0 || static_cast<size_t>(start.triangle) >= mesh_.triangles.size())
    return std::nullopt;
  // The frame's axes in R^3: x along the edge from vertex 0 to vertex 1, y towards vertex 2.
  const auto& tri = mesh_.triangles[start.triangle];
  const Vec3& e0 = mesh_.embedding[tri[0]];
  const Vec3 u = sub(mesh_.embedding[tri[1]], e0), w = sub(mesh_.embedding[tri[2]], e0);
  const Vec3 ex = scale(u, 1 / norm(u));
  const Vec3 across = sub(w, scale(ex, dot(w, ex)));
  const Vec3 ey = scale(across, 1 / norm(across));
  return frame_ray(start, dot(direction, ex), dot(direction, ey), turn);
}

SurfaceRay SurfaceWalker::frame_ray(const SurfacePoint& start, double dx, double dy,
                                    double turn) const {
  SurfaceRay ray;
  ray.at = start;
  const double length = std::hypot(dx, dy);
  if (!(length > 0) || !std::isfinite(length)) return ray;  // a zero direction: degenerate
  // The frame is an isometric picture of the triangle, so a rotation there is one on the surface.
  ray.dx = (dx * std::cos(turn) - dy * std::sin(turn)) / length;
  ray.dy = (dx * std::sin(turn) + dy * std::cos(turn)) / length;
  return ray;
}

Sm2Ray surface_kernel_ray(const SurfaceRay& start, double max_length) {
  Sm2Ray ray{};
  ray.triangle = start.at.triangle;
  for (int k = 0; k < 3; ++k) ray.b[k] = start.at.weights[k];
  ray.dx = start.dx;
  ray.dy = start.dy;
  ray.boundary = -1;
  ray.status = SM_STATUS_RUNNING;
  ray.max_length = max_length;
  return ray;
}

Ray2DHit SurfaceWalker::walk(const SurfaceRay& start, int max_steps,
                             const std::function<void(const SurfacePoint&, double)>& visit) const {
  if (!(start.dx != 0 || start.dy != 0)) {
    Ray2DHit hit;
    hit.status = Ray2DStatus::kDegenerate;
    hit.at = start.at;
    hit.chart = chart_point(start.at);
    hit.embedding = embedding_point(start.at);
    return hit;
  }
  Sm2Ray ray = surface_kernel_ray(start, max_length_);
  const auto point = [&ray] { return SurfacePoint{ray.triangle, {ray.b[0], ray.b[1], ray.b[2]}}; };
  if (visit) visit(point(), 0);
  const int32_t count = static_cast<int32_t>(impl_->triangles.size());
  const int32_t model = kernel_geodesics_2d(geodesics_);
  if (visit) {
    // The kernel's loop, one step at a time so that each crossing can be recorded.
    int step = 0;
    for (; step < max_steps; ++step) {
      const SM_INT status =
          sm2_step_model(impl_->triangles.data(), impl_->smooth.data(), count, &ray, model);
      visit(point(), ray.length);
      if (status != SM_STATUS_RUNNING) break;
    }
    if (step == max_steps) ray.status = SM_STATUS_MAX_STEPS;
  } else {
    sm2_walk_model(impl_->triangles.data(), impl_->smooth.data(), count, &ray, max_steps, model);
  }
  return surface_hit(*this, ray);
}

Ray2DHit surface_hit(const SurfaceWalker& walker, const Sm2Ray& ray) {
  const SpaceMesh2D& mesh = walker.mesh();
  const SurfaceWalker::Impl& impl = walker.impl();
  Ray2DHit hit;
  hit.status = ray.status == SM_STATUS_BOUNDARY    ? Ray2DStatus::kBoundary
               : ray.status == SM_STATUS_MAX_STEPS ? Ray2DStatus::kMaxSteps
               : ray.status == SM_STATUS_LENGTH    ? Ray2DStatus::kLength
                                                   : Ray2DStatus::kDegenerate;
  hit.at = SurfacePoint{ray.triangle, {ray.b[0], ray.b[1], ray.b[2]}};
  hit.chart = walker.chart_point(hit.at);
  hit.embedding = walker.embedding_point(hit.at);
  hit.boundary = ray.boundary;
  hit.length = ray.length;
  hit.crossings = ray.crossings;
  double rate[3];
  const Sm2Triangle& tk = impl.triangles[ray.triangle];
  sm2_barycentric_rates(&tk, ray.dx, ray.dy, rate);
  const auto& end = mesh.triangles[ray.triangle];
  Vec2 cd{0, 0};
  Vec3 ed{0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    cd[0] += rate[k] * impl.corners[ray.triangle][k][0];
    cd[1] += rate[k] * impl.corners[ray.triangle][k][1];
    ed = add(ed, scale(mesh.embedding[end[k]], rate[k]));
  }
  const double cn = std::hypot(cd[0], cd[1]), en = norm(ed);
  if (cn > 0) hit.chart_direction = {cd[0] / cn, cd[1] / cn};
  if (en > 0) hit.embedding_direction = scale(ed, 1 / en);
  return hit;
}

namespace {

class CpuSurfaceRayWalker : public SurfaceRayWalker {
 public:
  explicit CpuSurfaceRayWalker(const SurfaceWalker& walker) : walker_(walker) {}
  std::vector<Ray2DHit> walk(const std::vector<SurfaceRay>& rays, int max_steps) override {
    std::vector<Ray2DHit> hits;
    hits.reserve(rays.size());
    for (const SurfaceRay& ray : rays) hits.push_back(walker_.walk(ray, max_steps));
    return hits;
  }
  std::vector<SurfacePath> trace(const std::vector<SurfaceRay>& rays, int max_steps) override {
    std::vector<SurfacePath> paths(rays.size());
    for (size_t n = 0; n < rays.size(); ++n) {
      SurfacePath& path = paths[n];
      path.hit = walker_.walk(rays[n], max_steps, [&path](const SurfacePoint& p, double length) {
        path.points.push_back(p);
        path.lengths.push_back(length);
      });
    }
    return paths;
  }
  std::string description() const override { return "CPU (double)"; }

 private:
  const SurfaceWalker& walker_;
};

}  // namespace

std::unique_ptr<SurfaceRayWalker> make_cpu_surface_ray_walker(const SurfaceWalker& walker) {
  return std::make_unique<CpuSurfaceRayWalker>(walker);
}

}  // namespace spacemesh
