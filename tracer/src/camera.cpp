#include "spacemesh/tracer/camera.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "spacemesh/tracer/connection.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/parallel.h"

namespace spacemesh {
namespace {

Eigen::Vector3d to_eigen(const Vec3& p) {
  return {p[0], p[1], p[2]};
}
Eigen::Vector4d to_eigen(const Vec4& p) {
  return {p[0], p[1], p[2], p[3]};
}

std::string format(const Vec3& p) {
  std::ostringstream s;
  s.precision(10);
  s << p[0] << "," << p[1] << "," << p[2];
  return s.str();
}

// The affine chart map of a tet in the frame of base slot `slot`: chart point = a + M (u,v,w).
struct ChartFrame {
  Eigen::Vector3d origin;
  Eigen::Matrix3d edges;           // columns b-a, c-a, e-a in the chart
  Eigen::Matrix3d metric;          // Gram matrix of the same edges in R^4
  Eigen::Matrix<double, 4, 3> r4;  // the same edges in R^4
};

ChartFrame chart_frame(const PackedMesh& mesh, int32_t tet, int slot) {
  const BaseVertices v = base_vertices(slot);
  const Tet& t = mesh.tets[tet];
  ChartFrame f;
  f.origin = to_eigen(mesh.chart[t[v.a]]);
  Eigen::Matrix<double, 4, 3> r4;
  const int others[3] = {v.b, v.c, v.e};
  // The R^4 corners, or for an edge-length mesh an isometric placement of the tet: either way
  // r4^T r4 is the Gram matrix of the edges, the tet's metric, which orthonormalises the frame.
  const std::array<Vec4, 4> corners = tet_corner_positions(mesh, tet);
  for (int n = 0; n < 3; ++n) {
    f.edges.col(n) = to_eigen(mesh.chart[t[others[n]]]) - f.origin;
    r4.col(n) = to_eigen(corners[others[n]]) - to_eigen(corners[v.a]);
  }
  f.metric = r4.transpose() * r4;
  f.r4 = r4;
  return f;
}

// The smooth launch at a point of a tet: J (4x3) interpolated from the vertex Jacobians, and the
// map from chart vectors to barycentric directions of the start slot that takes J v and projects
// it orthogonally onto the tet's 3-plane, (E^T E)^-1 E^T J v with E the slot's R^4 edges.
struct SmoothLaunch {
  Eigen::Matrix<double, 4, 3> jacobian;
  Eigen::Matrix3d chart_to_barycentric;
};

std::optional<SmoothLaunch> smooth_launch(const PackedMesh& mesh, const PointLocation& where,
                                          const ChartFrame& frame) {
  if (!smooth_launch_available(mesh, where.tet)) return std::nullopt;
  SmoothLaunch s;
  s.jacobian.setZero();
  const Tet& tet = mesh.tets[where.tet];
  for (int k = 0; k < 4; ++k)
    for (int axis = 0; axis < 3; ++axis)
      for (int c = 0; c < 4; ++c)
        s.jacobian(c, axis) += where.weights[k] * mesh.vertex_jacobians[tet[k]][axis][c];
  s.chart_to_barycentric = frame.metric.ldlt().solve(frame.r4.transpose() * s.jacobian);
  if (!s.chart_to_barycentric.allFinite()) return std::nullopt;
  return s;
}

void require_usable_vector(const Vec3& vector, const char* what) {
  const Eigen::Vector3d v = to_eigen(vector);
  if (!v.allFinite())
    throw Error(std::string(what) + " " + format(vector) + " is not finite", ErrorKind::kUsage);
  if (v.norm() == 0)
    throw Error(std::string(what) + " must not be the zero vector", ErrorKind::kUsage);
}

double metric_dot(const Eigen::Matrix3d& g, const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
  return x.dot(g * y);
}

Eigen::Vector3d chart_to_barycentric(const ChartFrame& f, const Vec3& vector, const char* what) {
  const Eigen::Vector3d v = to_eigen(vector);
  if (!v.allFinite())
    throw Error(std::string(what) + " " + format(vector) + " is not finite", ErrorKind::kUsage);
  if (v.norm() == 0)
    throw Error(std::string(what) + " must not be the zero vector", ErrorKind::kUsage);
  return f.edges.partialPivLu().solve(v);
}

}  // namespace

PointLocator::PointLocator(const PackedMesh& mesh) : mesh_(mesh) {
  Vec3 upper{};
  for (int c = 0; c < 3; ++c) {
    lower_[c] = INFINITY;
    upper[c] = -INFINITY;
  }
  for (const Vec3& p : mesh.chart)
    for (int c = 0; c < 3; ++c) {
      lower_[c] = std::min(lower_[c], p[c]);
      upper[c] = std::max(upper[c], p[c]);
    }
  const int per_axis = std::clamp(
      static_cast<int>(std::ceil(std::cbrt(static_cast<double>(mesh.tet_count()) / 2.0))), 1, 200);
  for (int c = 0; c < 3; ++c) {
    cells_[c] = per_axis;
    const double extent = std::max(upper[c] - lower_[c], 1e-300);
    cell_size_[c] = extent / per_axis;
  }
  const size_t cell_count = static_cast<size_t>(cells_[0]) * cells_[1] * cells_[2];
  // Two passes (count, then fill) build a compact cell -> tets table.
  std::vector<std::array<int, 6>> ranges(mesh.tet_count());
  std::vector<int32_t> counts(cell_count + 1, 0);
  for (size_t t = 0; t < mesh.tet_count(); ++t) {
    Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
    for (int32_t v : mesh.tets[t])
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], mesh.chart[v][c]);
        hi[c] = std::max(hi[c], mesh.chart[v][c]);
      }
    for (int c = 0; c < 3; ++c) {
      ranges[t][c] = cell_index(lo, c);
      ranges[t][c + 3] = cell_index(hi, c);
    }
    for (int x = ranges[t][0]; x <= ranges[t][3]; ++x)
      for (int y = ranges[t][1]; y <= ranges[t][4]; ++y)
        for (int z = ranges[t][2]; z <= ranges[t][5]; ++z)
          ++counts[(static_cast<size_t>(z) * cells_[1] + y) * cells_[0] + x + 1];
  }
  for (size_t c = 0; c < cell_count; ++c) counts[c + 1] += counts[c];
  cell_start_ = counts;
  cell_tets_.resize(counts[cell_count]);
  std::vector<int32_t> fill(counts.begin(), counts.end() - 1);
  for (size_t t = 0; t < mesh.tet_count(); ++t)
    for (int x = ranges[t][0]; x <= ranges[t][3]; ++x)
      for (int y = ranges[t][1]; y <= ranges[t][4]; ++y)
        for (int z = ranges[t][2]; z <= ranges[t][5]; ++z)
          cell_tets_[fill[(static_cast<size_t>(z) * cells_[1] + y) * cells_[0] + x]++] =
              static_cast<int32_t>(t);
}

int PointLocator::cell_index(const Vec3& p, int axis) const {
  const int i = static_cast<int>(std::floor((p[axis] - lower_[axis]) / cell_size_[axis]));
  return std::clamp(i, 0, cells_[axis] - 1);
}

std::optional<PointLocation> PointLocator::locate(const Vec3& point) const {
  for (double x : point)
    if (!std::isfinite(x)) return std::nullopt;
  // Slack for points on the bounding box itself (rounding in the cell index).
  constexpr double kSlack = 1e-9;
  for (int c = 0; c < 3; ++c) {
    const double extent = cell_size_[c] * cells_[c];
    if (point[c] < lower_[c] - kSlack * extent || point[c] > lower_[c] + extent * (1 + kSlack))
      return std::nullopt;
  }
  const size_t cell =
      (static_cast<size_t>(cell_index(point, 2)) * cells_[1] + cell_index(point, 1)) * cells_[0] +
      cell_index(point, 0);
  std::optional<PointLocation> best;
  double best_min_weight = -INFINITY;
  const Eigen::Vector3d p = to_eigen(point);
  for (int32_t n = cell_start_[cell]; n < cell_start_[cell + 1]; ++n) {
    const int32_t t = cell_tets_[n];
    const Tet& tet = mesh_.tets[t];
    Eigen::Matrix3d m;
    const Eigen::Vector3d origin = to_eigen(mesh_.chart[tet[0]]);
    for (int k = 0; k < 3; ++k) m.col(k) = to_eigen(mesh_.chart[tet[k + 1]]) - origin;
    const Eigen::Vector3d w = m.partialPivLu().solve(p - origin);
    if (!w.allFinite()) continue;
    const std::array<double, 4> weights{1.0 - w.sum(), w[0], w[1], w[2]};
    const double min_weight = *std::min_element(weights.begin(), weights.end());
    if (min_weight > best_min_weight) {
      best_min_weight = min_weight;
      best = PointLocation{t, weights};
    }
  }
  if (!best || best_min_weight < -1e-9) return std::nullopt;
  // Snap rounding noise so the walk starts exactly inside the tet.
  double sum = 0;
  for (double& w : best->weights) sum += (w = std::max(w, 0.0));
  for (double& w : best->weights) w /= sum;
  return best;
}

namespace {

RayStart start_at(const PointLocation& where) {
  const BaseVertices v = base_vertices(kStartSlot);
  RayStart start;
  start.base = where.tet * kBasesPerTet + kStartSlot;
  start.position = {where.weights[v.b], where.weights[v.c], where.weights[v.e]};
  return start;
}

}  // namespace

bool smooth_launch_available(const PackedMesh& mesh, int32_t tet) {
  if (!has_vertex_jacobians(mesh)) return false;
  for (int32_t v : mesh.tets[tet])
    for (const Vec4& column : mesh.vertex_jacobians[v])
      for (double x : column)
        if (!std::isfinite(x)) return false;
  return true;
}

std::optional<RayStart> chart_ray(const PackedMesh& mesh, const PointLocator& locator,
                                  const Vec3& from, const Vec3& direction, const char* what) {
  return chart_ray(mesh, locator, from, direction, what, LaunchModel::kAffine,
                   GeodesicModel::kFlat);
}

std::optional<RayStart> chart_ray(const PackedMesh& mesh, const PointLocator& locator,
                                  const Vec3& from, const Vec3& direction, const char* what,
                                  LaunchModel launch, GeodesicModel geodesics) {
  require_launch_fits(launch, geodesics);
  const auto where = locator.locate(from);
  if (!where) return std::nullopt;
  const ChartFrame frame = chart_frame(mesh, where->tet, kStartSlot);
  std::optional<SmoothLaunch> smooth;
  if (launch == LaunchModel::kSmooth) smooth = smooth_launch(mesh, *where, frame);
  Eigen::Vector3d d;
  if (smooth) {
    require_usable_vector(direction, what);
    d = smooth->chart_to_barycentric * to_eigen(direction);
  } else {
    d = chart_to_barycentric(frame, direction, what);
  }
  d /= std::sqrt(metric_dot(frame.metric, d, d));
  RayStart start = start_at(*where);
  start.direction = {d[0], d[1], d[2]};
  return start;
}

Projection parse_projection(const std::string& text, const std::string& parameter) {
  for (Projection p : {Projection::kPinhole, Projection::kPanorama, Projection::kFisheye})
    if (text == projection_name(p)) return p;
  throw Error(parameter + " must be pinhole, panorama or fisheye, not '" + text + "'",
              ErrorKind::kUsage);
}

const char* projection_name(Projection projection) {
  switch (projection) {
    case Projection::kPinhole:
      return "pinhole";
    case Projection::kPanorama:
      return "panorama";
    case Projection::kFisheye:
      return "fisheye";
  }
  return "pinhole";
}

Camera::Camera(const PackedMesh& mesh, const PointLocator& locator, const CameraSpec& spec)
    : spec_(spec) {
  require_launch_fits(spec.launch, spec.geodesics);
  if (spec.projection == Projection::kPinhole && !(spec.fov_degrees > 0 && spec.fov_degrees < 180))
    throw Error("fov must be between 0 and 180 degrees (exclusive), got " +
                    std::to_string(spec.fov_degrees) +
                    " (the pinhole's image plane cannot reach 180; the fisheye and panorama "
                    "cameras see wider)",
                ErrorKind::kUsage);
  if (spec.projection == Projection::kFisheye && !(spec.fov_degrees > 0 && spec.fov_degrees <= 360))
    throw Error("fov must be over 0 and at most 360 degrees for the fisheye camera, got " +
                    std::to_string(spec.fov_degrees),
                ErrorKind::kUsage);
  if (spec.width < 1 || spec.height < 1 || spec.width > 16384 || spec.height > 16384)
    throw Error("width and height must be 1..16384 pixels each, got " + std::to_string(spec.width) +
                    "x" + std::to_string(spec.height),
                ErrorKind::kUsage);
  const auto where = locator.locate(spec.eye);
  if (!where)
    throw Error("camera eye " + format(spec.eye) + " is outside the mesh (chart coordinates)");
  const ChartFrame frame = chart_frame(mesh, where->tet, kStartSlot);
  // Where the mesh carries its chart metric, or the connection model will walk the rays (in the
  // metric connection_metric gives, the induced one on an embedded mesh), the frame is
  // orthonormal in that metric at the eye, E^T G(eye) E in the slot's barycentric terms, rather
  // than in the eye tet's constant metric, which is O(h) off it.
  Eigen::Matrix3d eye_metric = frame.metric;
  const Metric chart_metric = mesh.metric || spec.geodesics != GeodesicModel::kConnection
                                  ? mesh.metric
                                  : connection_metric(mesh);
  if (chart_metric) {
    const MetricComponents c = chart_metric.tensor(spec.eye);
    Eigen::Matrix3d G;
    G << c[0], c[1], c[2], c[1], c[3], c[4], c[2], c[4], c[5];
    eye_metric = frame.edges.transpose() * G * frame.edges;
    if (!eye_metric.allFinite())
      throw Error("camera eye " + format(spec.eye) + ": the mesh's metric is not finite there");
  }
  const Eigen::Matrix3d& g = eye_metric;
  const Eigen::Vector3d look = chart_to_barycentric(frame, spec.look, "look");
  const Eigen::Vector3d up = chart_to_barycentric(frame, spec.up, "up");
  const Eigen::Vector3d side =
      frame.edges.partialPivLu().solve(to_eigen(spec.look).cross(to_eigen(spec.up)));
  // Gram-Schmidt in the R^4 metric of the eye's tet.
  const Eigen::Vector3d f = look / std::sqrt(metric_dot(g, look, look));
  Eigen::Vector3d u = up - metric_dot(g, up, f) * f;
  const double up_norm = std::sqrt(metric_dot(g, up, up));
  const Eigen::Vector3d chart_cross = to_eigen(spec.look).cross(to_eigen(spec.up));
  if (!(std::sqrt(metric_dot(g, u, u)) > 1e-9 * up_norm) ||
      !(chart_cross.norm() > 1e-9 * to_eigen(spec.look).norm() * to_eigen(spec.up).norm()))
    throw Error("look " + format(spec.look) + " and up " + format(spec.up) +
                    " are parallel; the camera has no up direction",
                ErrorKind::kUsage);
  u /= std::sqrt(metric_dot(g, u, u));
  Eigen::Vector3d r = side - metric_dot(g, side, f) * f - metric_dot(g, side, u) * u;
  r /= std::sqrt(metric_dot(g, r, r));
  forward_ = {f[0], f[1], f[2]};
  up_ = {u[0], u[1], u[2]};
  right_ = {r[0], r[1], r[2]};
  if (spec.launch == LaunchModel::kSmooth) {
    if (const auto smooth = smooth_launch(mesh, *where, frame)) {
      // Gram-Schmidt of the chart vectors in the smooth metric J^T J, then each mapped to the
      // barycentric direction of its projected exact tangent (linear, so per pixel the same
      // combination of the three as in the affine camera).
      const Eigen::Matrix3d gs = smooth->jacobian.transpose() * smooth->jacobian;
      const Eigen::Vector3d look_chart = to_eigen(spec.look);
      const Eigen::Vector3d up_chart = to_eigen(spec.up);
      const Eigen::Vector3d fc = look_chart / std::sqrt(metric_dot(gs, look_chart, look_chart));
      Eigen::Vector3d uc = up_chart - metric_dot(gs, up_chart, fc) * fc;
      const double uc_norm = std::sqrt(metric_dot(gs, uc, uc));
      if (!(uc_norm > 1e-9 * std::sqrt(metric_dot(gs, up_chart, up_chart))))
        throw Error("look " + format(spec.look) + " and up " + format(spec.up) +
                        " are parallel in the space's metric; the camera has no up direction",
                    ErrorKind::kUsage);
      uc /= uc_norm;
      Eigen::Vector3d rc =
          chart_cross - metric_dot(gs, chart_cross, fc) * fc - metric_dot(gs, chart_cross, uc) * uc;
      rc /= std::sqrt(metric_dot(gs, rc, rc));
      const Eigen::Vector3d fb = smooth->chart_to_barycentric * fc;
      const Eigen::Vector3d ub = smooth->chart_to_barycentric * uc;
      const Eigen::Vector3d rb = smooth->chart_to_barycentric * rc;
      forward_ = {fb[0], fb[1], fb[2]};
      up_ = {ub[0], ub[1], ub[2]};
      right_ = {rb[0], rb[1], rb[2]};
      launch_ = LaunchModel::kSmooth;
    }
  }
  if (spec.projection == Projection::kPinhole)
    tan_half_fov_ = std::tan(spec.fov_degrees * M_PI / 360.0);
  half_fov_radians_ = spec.fov_degrees * M_PI / 360.0;
  start_ = start_at(*where);
  // Normalising each pixel's direction needs the metric; keep it with the start.
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) metric_[3 * row + col] = g(row, col);
}

RayStart Camera::pixel_ray(int x, int y) const {
  return image_ray(x + 0.5, y + 0.5);
}

bool Camera::sees(double px, double py) const {
  if (spec_.projection != Projection::kFisheye) return true;
  const double half = 0.5 * std::min(spec_.width, spec_.height);
  const double dx = px - 0.5 * spec_.width, dy = py - 0.5 * spec_.height;
  return dx * dx + dy * dy <= half * half;
}

RayStart Camera::image_ray(double px, double py) const {
  // The direction as f F + r R + u U (F, R, U orthonormal in the metric the walk measures in).
  double f = 1, r = 0, u = 0;
  switch (spec_.projection) {
    case Projection::kPinhole:
      r = (2.0 * px / spec_.width - 1.0) * tan_half_fov_;
      u = (1.0 - 2.0 * py / spec_.height) * tan_half_fov_ * spec_.height / spec_.width;
      break;
    case Projection::kPanorama: {
      const double longitude = 2 * M_PI * (px / spec_.width - 0.5);
      const double latitude = M_PI * (0.5 - py / spec_.height);
      f = std::cos(latitude) * std::cos(longitude);
      r = std::cos(latitude) * std::sin(longitude);
      u = std::sin(latitude);
      break;
    }
    case Projection::kFisheye: {
      const double half = 0.5 * std::min(spec_.width, spec_.height);
      const double dx = (px - 0.5 * spec_.width) / half, dy = (0.5 * spec_.height - py) / half;
      const double rho = std::sqrt(dx * dx + dy * dy);
      // Outside the circle the rim's ray (sees() tells the frame not to walk it).
      const double angle = std::min(rho, 1.0) * half_fov_radians_;
      f = std::cos(angle);
      if (rho > 0) {
        r = std::sin(angle) * dx / rho;
        u = std::sin(angle) * dy / rho;
      }
      break;
    }
  }
  std::array<double, 3> d{};
  for (int c = 0; c < 3; ++c) d[c] = f * forward_[c] + r * right_[c] + u * up_[c];
  double norm2 = 0;
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) norm2 += d[row] * metric_[3 * row + col] * d[col];
  const double scale = 1.0 / std::sqrt(norm2);
  RayStart ray = start_;
  for (int c = 0; c < 3; ++c) ray.direction[c] = d[c] * scale;
  return ray;
}

std::vector<RayStart> Camera::all_rays() const {
  std::vector<RayStart> rays;
  rays.reserve(static_cast<size_t>(spec_.width) * spec_.height);
  for (int y = 0; y < spec_.height; ++y)
    for (int x = 0; x < spec_.width; ++x) rays.push_back(pixel_ray(x, y));
  return rays;
}

std::vector<uint32_t> frame_walk_order(int width, int height) {
  std::vector<uint32_t> order;
  order.reserve(static_cast<size_t>(width) * static_cast<size_t>(height));
  for (int ty = 0; ty < height; ty += kFrameTile)
    for (int tx = 0; tx < width; tx += kFrameTile)
      for (int y = ty; y < std::min(height, ty + kFrameTile); ++y)
        for (int x = tx; x < std::min(width, tx + kFrameTile); ++x)
          order.push_back(static_cast<uint32_t>(y) * static_cast<uint32_t>(width) +
                          static_cast<uint32_t>(x));
  return order;
}

int checked_samples(int samples, const std::string& name) {
  if (samples < 1 || samples > kMaxSamples)
    throw Error(name + " must be 1.." + std::to_string(kMaxSamples) + " rays per pixel, got " +
                    std::to_string(samples),
                ErrorKind::kUsage);
  return samples;
}

std::array<double, 2> sample_offset(int samples, int s) {
  int rows = static_cast<int>(std::sqrt(static_cast<double>(samples)));
  while (rows > 1 && samples % rows != 0) --rows;
  const int columns = samples / rows;
  return {(s % columns + 0.5) / columns, (s / columns + 0.5) / rows};
}

std::vector<RayHit> trace_frame(const Camera& camera, Walker& walker, const FrameOptions& options) {
  const int samples = options.samples;
  if (samples < 1 || samples > kMaxSamples)
    throw Error(
        "samples must be 1.." + std::to_string(kMaxSamples) + ", got " + std::to_string(samples),
        ErrorKind::kUsage);
  const size_t width = static_cast<size_t>(camera.width());
  const size_t pixels = width * static_cast<size_t>(camera.height());
  const size_t per_pixel = static_cast<size_t>(samples);
  const size_t total = pixels * per_pixel;
  const std::vector<uint32_t> order = frame_walk_order(camera.width(), camera.height());
  // Chunks of whole tiles, each pixel with all of its samples.
  const size_t tile = static_cast<size_t>(kFrameTile) * kFrameTile * per_pixel;
  const size_t chunk = std::max(tile, options.chunk_rays / tile * tile);
  std::vector<std::array<double, 2>> offsets(per_pixel);
  for (int s = 0; s < samples; ++s) offsets[s] = sample_offset(samples, s);
  // Only a fisheye has image points without a ray; the others walk every sample.
  const bool may_skip = camera.projection() == Projection::kFisheye;
  std::vector<RayHit> hits(total);
  // One chunk of rays and its hits, reused: the hits are walked in tile order and scattered to
  // their pixels.
  std::vector<RayStart> rays(std::min(chunk, total));
  std::vector<RayHit> part(rays.size());
  std::vector<uint8_t> seen(may_skip ? rays.size() : 0);
  std::vector<uint32_t> walked(may_skip ? rays.size() : 0);  // chunk index of each walked ray
  auto slot = [&](size_t sample) {
    return order[sample / per_pixel] * per_pixel + sample % per_pixel;
  };
  for (size_t first = 0; first < total; first += chunk) {
    const size_t count = std::min(chunk, total - first);
    // Ray generation and the scatter run on all cores too: serial, they cost a tenth of a
    // flat frame's time on 2 cores.
    parallel_for(count, [&](size_t n) {
      const size_t sample = first + n;
      const uint32_t pixel = order[sample / per_pixel];
      const std::array<double, 2>& o = offsets[sample % per_pixel];
      const double px = static_cast<double>(pixel % width) + o[0];
      const double py = static_cast<double>(pixel / width) + o[1];
      rays[n] = camera.image_ray(px, py);
      rays[n].max_length = options.max_length;
      if (may_skip) seen[n] = camera.sees(px, py);
    });
    if (!may_skip) {
      walker.walk_into(rays.data(), count, options.max_steps, part.data());
      parallel_for(count, [&](size_t n) { hits[slot(first + n)] = part[n]; });
    } else {
      // Compacted, so that the pixels outside the circle cost no walk.
      size_t kept = 0;
      for (size_t n = 0; n < count; ++n)
        if (seen[n]) {
          rays[kept] = rays[n];
          walked[kept++] = static_cast<uint32_t>(n);
        }
      // A chunk wholly outside the circle has nothing to walk.
      if (kept > 0) walker.walk_into(rays.data(), kept, options.max_steps, part.data());
      RayHit background;
      background.status = RayStatus::kOutside;
      parallel_for(count, [&](size_t n) { hits[slot(first + n)] = background; });
      parallel_for(kept, [&](size_t k) { hits[slot(first + walked[k])] = part[k]; });
    }
    if (options.progress) options.progress(first + count, total);
  }
  return hits;
}

double frame_memory_bytes(int width, int height, double bytes_per_pixel_extra, int samples) {
  const double pixels = static_cast<double>(width) * static_cast<double>(height);
  // The hits, the walk order, the RGB image; one chunk of rays and its hits besides. With more
  // than one sample, every sample's hit, and the shading's linear sum (three floats a pixel).
  const double per_pixel = static_cast<double>(samples) * sizeof(RayHit) + sizeof(uint32_t) + 3 +
                           (samples > 1 ? 3 * sizeof(float) : 0) + bytes_per_pixel_extra;
  const double chunk =
      static_cast<double>(size_t{1} << 16) * (sizeof(RayStart) + 2 * sizeof(RayHit));
  return pixels * per_pixel + chunk;
}

}  // namespace spacemesh
