#include "spacemesh/tracer/navigation.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <utility>

#include "kernel_buffers.h"
#include "spacemesh/util/error.h"

namespace spacemesh {

struct NavigationMesh::Data {
  KernelMesh<KernelDouble> kernel;
};

// The flights step the flat or normal-turning walk; the connection model has no flight yet.
static GeodesicModel navigable(GeodesicModel geodesics) {
  if (geodesics == GeodesicModel::kConnection)
    throw Error("geodesics: navigation does not fly the connection model yet", ErrorKind::kUsage);
  return geodesics;
}

NavigationMesh::NavigationMesh(const PackedMesh& mesh, GeodesicModel geodesics)
    : mesh_(mesh),
      geodesics_(navigable(geodesics)),
      data_(std::make_unique<Data>(Data{KernelMesh<KernelDouble>(mesh, geodesics)})) {}
NavigationMesh::~NavigationMesh() = default;
NavigationMesh::NavigationMesh(NavigationMesh&&) noexcept = default;

namespace {

namespace kd = kernel_double;
using kd::sm_vec3;
using Bary = std::array<double, 3>;

sm_vec3 to_sm(const Bary& v) {
  return kd::sm_vec(v[0], v[1], v[2]);
}
Bary to_bary(const sm_vec3& v) {
  return {v.u, v.v, v.w};
}

std::string format(const Vec3& p) {
  std::ostringstream s;
  s.precision(10);
  s << p[0] << "," << p[1] << "," << p[2];
  return s.str();
}

// Barycentric -> the base's Cartesian frame, which is an isometric copy of the tet's 3-plane in
// R^4, so Cartesian dot products are the metric's.
Eigen::Vector3d cartesian(const PackedBase& b, const Bary& x) {
  return {b.d * x[0] + b.g * x[1] + b.i * x[2], b.h * x[1] + b.j * x[2], b.k * x[2]};
}
Bary barycentric(const PackedBase& b, const Eigen::Vector3d& c) {
  const double w = c[2] / b.k;
  const double v = (c[1] - b.j * w) / b.h;
  const double u = (c[0] - b.g * v - b.i * w) / b.d;
  return {u, v, w};
}

// The chart and R^4 edges of a base (a->b, a->c, a->e) and their Gram matrix.
struct BaseEdges {
  Eigen::Matrix3d chart;
  Eigen::Matrix<double, 4, 3> r4;
  Eigen::Matrix3d metric;
};
BaseEdges base_edges(const PackedMesh& mesh, int32_t base) {
  const BaseVertices v = base_vertices(base % kBasesPerTet);
  const Tet& tet = mesh.tets[static_cast<size_t>(base / kBasesPerTet)];
  const int others[3] = {v.b, v.c, v.e};
  BaseEdges e;
  // Isometric corners (the embedding, or a placement from the edge lengths; packed_bases.h).
  const std::array<Vec4, 4> corners = tet_corner_positions(mesh, base / kBasesPerTet);
  for (int n = 0; n < 3; ++n) {
    for (int c = 0; c < 3; ++c)
      e.chart(c, n) = mesh.chart[tet[others[n]]][c] - mesh.chart[tet[v.a]][c];
    for (int c = 0; c < 4; ++c) e.r4(c, n) = corners[others[n]][c] - corners[v.a][c];
  }
  e.metric = e.r4.transpose() * e.r4;
  return e;
}

// The smooth launch's map at a point of a base (camera.cpp's, for the same conversion): chart
// vector v -> barycentric (E^T E)^-1 E^T J v, and the smooth metric J^T J of chart vectors; none
// where the tet has no finite Jacobians.
struct SmoothMap {
  Eigen::Matrix3d chart_to_barycentric;
  Eigen::Matrix3d chart_metric;
};
std::optional<SmoothMap> smooth_map(const PackedMesh& mesh, int32_t base, const Bary& position,
                                    const BaseEdges& edges) {
  const int32_t tet_index = base / kBasesPerTet;
  if (!smooth_launch_available(mesh, tet_index)) return std::nullopt;
  const BaseVertices v = base_vertices(base % kBasesPerTet);
  const Tet& tet = mesh.tets[static_cast<size_t>(tet_index)];
  const int locals[4] = {v.a, v.b, v.c, v.e};
  const double weights[4] = {1.0 - position[0] - position[1] - position[2], position[0],
                             position[1], position[2]};
  Eigen::Matrix<double, 4, 3> jacobian = Eigen::Matrix<double, 4, 3>::Zero();
  for (int n = 0; n < 4; ++n)
    for (int axis = 0; axis < 3; ++axis)
      for (int c = 0; c < 4; ++c)
        jacobian(c, axis) += weights[n] * mesh.vertex_jacobians[tet[locals[n]]][axis][c];
  SmoothMap s;
  s.chart_to_barycentric = edges.metric.ldlt().solve(edges.r4.transpose() * jacobian);
  s.chart_metric = jacobian.transpose() * jacobian;
  if (!s.chart_to_barycentric.allFinite() || !s.chart_metric.allFinite()) return std::nullopt;
  return s;
}

Eigen::Vector3d to_eigen(const Vec3& v) {
  return {v[0], v[1], v[2]};
}
Vec3 to_vec3(const Eigen::Vector3d& v) {
  return {v[0], v[1], v[2]};
}

void require_usable(const Vec3& v, const char* what) {
  if (!to_eigen(v).allFinite())
    throw Error(std::string(what) + " " + format(v) + " is not finite", ErrorKind::kUsage);
  if (to_eigen(v).norm() == 0)
    throw Error(std::string(what) + " must not be the zero vector", ErrorKind::kUsage);
}

double gram_dot(const Eigen::Matrix3d& g, const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
  return x.dot(g * y);
}

// Gram-Schmidt of (look, up) in the metric g, look first; false where up is (nearly) parallel
// to look or either has no length.
bool orthonormalise(const Eigen::Matrix3d& g, Eigen::Vector3d& look, Eigen::Vector3d& up) {
  const double look_norm = std::sqrt(gram_dot(g, look, look));
  const double up_norm = std::sqrt(gram_dot(g, up, up));
  if (!(look_norm > 0) || !(up_norm > 0) || !std::isfinite(look_norm) || !std::isfinite(up_norm))
    return false;
  look /= look_norm;
  up -= gram_dot(g, up, look) * look;
  const double rest = std::sqrt(gram_dot(g, up, up));
  if (!(rest > 1e-9 * up_norm)) return false;
  up /= rest;
  return true;
}

// The same in a kernel base's Cartesian frame (the walk's own numbers), for the carried frame.
bool orthonormalise(const kd::sm_base* b, sm_vec3& look, sm_vec3& up) {
  const sm_vec3 cl = kd::sm_to_cartesian(b, look);
  const sm_vec3 cu = kd::sm_to_cartesian(b, up);
  Eigen::Vector3d l(cl.u, cl.v, cl.w), u(cu.u, cu.v, cu.w);
  if (!orthonormalise(Eigen::Matrix3d::Identity(), l, u)) return false;
  look = kd::sm_to_barycentric(b, kd::sm_vec(l[0], l[1], l[2]));
  up = kd::sm_to_barycentric(b, kd::sm_vec(u[0], u[1], u[2]));
  return true;
}

sm_vec3 rotate_to_exit(int exit_face, sm_vec3 d) {
  if (exit_face == SM_EXIT_PREV_PAIR) d = kd::sm_direction_to_prev(d);
  if (exit_face == SM_EXIT_NEXT_PAIR) d = kd::sm_direction_to_next(d);
  if (exit_face != SM_EXIT_BASE) d = kd::sm_direction_to_pair(d);
  return d;
}

// The tet's smooth record where this step walks smooth, else null (walk_smooth.h's rule).
const kd::sm_tet_smooth* smooth_record(const KernelMesh<KernelDouble>& km, bool smooth_model,
                                       int32_t base) {
  if (!smooth_model) return nullptr;
  const kd::sm_tet_smooth* s = &km.smooth[static_cast<size_t>(base / kBasesPerTet)];
  return s->normal[0] > 0 ? s : nullptr;
}

// The tet's smooth record where this step crosses it unturned in the smooth model, else null
// (walk_smooth.h's rule).
const kd::sm_tet_smooth* unturned_smooth_record(const KernelMesh<KernelDouble>& km,
                                                bool smooth_model, int32_t base) {
  if (!smooth_model) return nullptr;
  const kd::sm_tet_smooth* s = &km.smooth[static_cast<size_t>(base / kBasesPerTet)];
  return s->normal[0] < 0 ? s : nullptr;
}

// The direction a step of any smooth model moves the position along: in an unturned tet (of the
// quadratic records q or the linear ones u) the chart direction of the ray's R^4 tangent.
sm_vec3 step_motion(const kd::sm_tet_smooth_quadratic* q, const kd::sm_tet_smooth* u,
                    const kd::sm_ray& ray) {
  if (q) return kd::sm_quadratic_motion(q, &ray);
  return u ? kd::sm_smooth_motion(u, &ray) : ray.dir;
}

// The tet's quadratic record where this step walks smooth-quadratic, turned or unturned, else
// null (walk_smooth_quadratic.h's rule).
const kd::sm_tet_smooth_quadratic* quadratic_record(const KernelMesh<KernelDouble>& km,
                                                    bool quadratic, int32_t base) {
  if (!quadratic) return nullptr;
  const kd::sm_tet_smooth_quadratic* q =
      &km.smooth_quadratic[static_cast<size_t>(base / kBasesPerTet)];
  return q->normal[0] > 0 || q->normal[0] < 0 ? q : nullptr;
}

bool turns(const kd::sm_tet_smooth_quadratic* q) {
  return q && q->normal[0] > 0;
}

// What one full kernel step from `before` does to directions: v[0] is the walked direction,
// whose outcome decides the branches (grazing, boundary, which passage), the rest go through the
// same linear maps. Mirrors sm_walk_step / sm_walk_step_smooth / sm_walk_step_smooth_quadratic
// operation for operation (the quadratic turn is linear in the direction too), so that
// v[0] comes out bit for bit as the kernel's own direction (move() checks it, so a kernel change
// that this stops mirroring fails loudly instead of skewing the frame).
void carry_step(const KernelMesh<KernelDouble>& km, bool smooth_model, bool quadratic,
                int32_t model, const kd::sm_ray& before, sm_vec3* v, int count) {
  const int32_t slot = before.base % kBasesPerTet;
  const kd::sm_base* b = &km.bases[static_cast<size_t>(before.base)];
  const kd::sm_tet_smooth* s = smooth_record(km, smooth_model, before.base);
  const kd::sm_tet_smooth_quadratic* q = quadratic_record(km, quadratic, before.base);
  const kd::sm_tet_smooth* u = unturned_smooth_record(km, smooth_model, before.base);
  double t = 0;
  // An unturned tet moves the position along its own motion (the kernel's rule).
  const sm_vec3 motion = step_motion(q, u, before);
  const int exit_face = kd::sm_select_exit(before.pos, motion, &t);
  const sm_vec3 exit = kd::sm_vec(before.pos.u + t * motion.u, before.pos.v + t * motion.v,
                                  before.pos.w + t * motion.w);
  // An unturned tet passes the walked direction on with the out-of-plane part it came in with;
  // the frame's other vectors, orthonormalised to it after the step, with none.
  double normal_part[4] = {q || u ? before.out_of_plane : 0, 0, 0, 0};
  // The kernel's normals: the entry normal the ray carries (or interpolates), the exit's.
  kd::sm_normal na{}, nb{};
  if (s) {
    na = kd::sm_entry_normal(b, s, slot, &before);
    nb = kd::sm_normal_at(b, s, slot, exit);
  }
  if (turns(q)) {  // an unturned tet has no field (and ignores a carried normal)
    na = kd::sm_entry_normal_quadratic(b, q, slot, &before);
    nb = kd::sm_exit_normal_quadratic(b, q, slot, exit_face, exit);
  }
  // The quadratic step turns as the lifted linear one does, between its own two normals; an
  // unturned tet does not turn.
  const int32_t turn_model = q ? SM_GEODESIC_SMOOTH : model;
  for (int n = 0; n < count; ++n) {
    if (s || turns(q)) v[n] = kd::sm_smooth_turn(b, &na, &nb, v[n], turn_model, &normal_part[n]);
    v[n] = rotate_to_exit(exit_face, v[n]);
  }
  const int32_t h = before.base - slot + kd::sm_exit_slot[4 * slot + exit_face];
  if ((s || turns(q)) && !(v[0].w < 0)) return;  // grazing: the walk goes on in this tet, base h
  const int32_t next = km.bases[static_cast<size_t>(h)].cpair;
  if (next < 0) return;  // boundary: the frame stays in base h, on the exit face
  const kd::sm_base* crossed = &km.bases[static_cast<size_t>(h)];
  const kd::sm_base* cpair = &km.bases[static_cast<size_t>(next)];
  if (!s && !q && !u) {
    for (int n = 0; n < count; ++n) v[n] = kd::sm_direction_passage(crossed, cpair, v[n]);
    return;
  }
  const int face = (h % kBasesPerTet) / 3;
  const double* hinge_cos_of = s ? s->hinge_cos : q ? q->hinge_cos : u->hinge_cos;
  const double* hinge_sin_of = s ? s->hinge_sin : q ? q->hinge_sin : u->hinge_sin;
  const double hinge_cos = hinge_cos_of[face];
  const double hinge_sin = hinge_sin_of[face];
  auto through_hinge = [&](sm_vec3 d, double nu) {
    const sm_vec3 c = kd::sm_to_cartesian(crossed, d);
    const double w = -crossed->k_ratio * hinge_cos * d.w + nu * hinge_sin;
    const double dv = (c.v - cpair->j * w) * cpair->inv_h;
    const double du = (-c.u - cpair->g * dv - cpair->i * w) * cpair->inv_d;
    return kd::sm_vec(du, dv, w);
  };
  // The walked direction falls back to the flat unfolding where the hinge would turn it back
  // across the face; the frame takes the same map as it.
  const bool hinge = through_hinge(v[0], normal_part[0]).w > 0;
  const bool unturned = u || (q && !turns(q));
  for (int n = 0; n < count; ++n)
    v[n] = hinge ? through_hinge(v[n], normal_part[n])
                 : kd::sm_direction_passage(crossed, cpair, v[n]);
  // An unturned tet's walked direction that, unfolded, points back out of the next tet goes on
  // along the motion unfolded (walk_smooth.h's sm_smooth_step_exit); the frame's other vectors
  // keep the unfolding, and are orthonormalised to it after the step.
  if (unturned && !(v[0].w > 0))
    v[0] = kd::sm_direction_passage(crossed, cpair, rotate_to_exit(exit_face, motion));
}

bool same_bits(const sm_vec3& a, const sm_vec3& b) {
  return a.u == b.u && a.v == b.v && a.w == b.w;
}

void require_base(const PackedMesh& mesh, const NavigationState& state) {
  if (state.base < 0 || static_cast<size_t>(state.base) >= mesh.bases.size())
    throw Error("navigation state base " + std::to_string(state.base) + " is outside the mesh (" +
                std::to_string(mesh.bases.size()) + " bases)");
}

// +1 where the base's chart map keeps the orientation of its Cartesian frame, -1 where it
// reverses it, so that right = look x up in the chart as the Camera takes it.
double chart_orientation(const PackedMesh& mesh, int32_t base) {
  return base_edges(mesh, base).chart.determinant() < 0 ? -1.0 : 1.0;
}

// The state's frame in its base's Cartesian frame, orthonormal: look, up, right.
struct CartesianFrame {
  Eigen::Vector3d look, up, right;
};
CartesianFrame cartesian_frame(const PackedMesh& mesh, const NavigationState& state) {
  require_base(mesh, state);
  const PackedBase& b = mesh.bases[static_cast<size_t>(state.base)];
  CartesianFrame f{cartesian(b, state.look), cartesian(b, state.up), {}};
  if (!orthonormalise(Eigen::Matrix3d::Identity(), f.look, f.up))
    throw Error("the navigation frame's look and up are zero, non-finite or parallel");
  f.right = chart_orientation(mesh, state.base) * f.look.cross(f.up);
  return f;
}

}  // namespace

const char* move_status_name(MoveStatus status) {
  switch (status) {
    case MoveStatus::kOk:
      return "ok";
    case MoveStatus::kBoundary:
      return "boundary";
    case MoveStatus::kMaxSteps:
      return "max_steps";
    case MoveStatus::kDegenerate:
      return "degenerate";
  }
  return "unknown";
}

double metric_dot(const PackedMesh& mesh, int32_t base, const std::array<double, 3>& x,
                  const std::array<double, 3>& y) {
  const PackedBase& b = mesh.bases[static_cast<size_t>(base)];
  return cartesian(b, x).dot(cartesian(b, y));
}

double frame_orthonormality_error(const PackedMesh& mesh, const NavigationState& state) {
  const double ll = metric_dot(mesh, state.base, state.look, state.look);
  const double uu = metric_dot(mesh, state.base, state.up, state.up);
  const double lu = metric_dot(mesh, state.base, state.look, state.up);
  return std::max({std::abs(ll - 1), std::abs(uu - 1), std::abs(lu)});
}

std::array<double, 3> navigation_right(const PackedMesh& mesh, const NavigationState& state) {
  return barycentric(mesh.bases[static_cast<size_t>(state.base)],
                     cartesian_frame(mesh, state).right);
}

NavigationState navigation_state(const PackedMesh& mesh, const PointLocator& locator,
                                 const ChartView& view, LaunchModel launch) {
  const auto where = locator.locate(view.eye);
  if (!where) throw Error("eye " + format(view.eye) + " is outside the mesh (chart coordinates)");
  require_usable(view.look, "look");
  require_usable(view.up, "up");
  NavigationState state;
  state.base = where->tet * kBasesPerTet + kStartSlot;
  const BaseVertices v = base_vertices(kStartSlot);
  state.position = {where->weights[v.b], where->weights[v.c], where->weights[v.e]};
  const BaseEdges edges = base_edges(mesh, state.base);
  const std::optional<SmoothMap> smooth = launch == LaunchModel::kSmooth
                                              ? smooth_map(mesh, state.base, state.position, edges)
                                              : std::nullopt;
  Eigen::Vector3d look = to_eigen(view.look), up = to_eigen(view.up);
  const std::string parallel = "look " + format(view.look) + " and up " + format(view.up) +
                               " are parallel; the camera has no up direction";
  if (smooth) {
    // As the Camera's smooth launch: orthonormal in J^T J first, then along the projected
    // exact tangents.
    if (!orthonormalise(smooth->chart_metric, look, up)) throw Error(parallel, ErrorKind::kUsage);
    look = smooth->chart_to_barycentric * look;
    up = smooth->chart_to_barycentric * up;
  } else {
    const auto lu = edges.chart.partialPivLu();
    look = lu.solve(look);
    up = lu.solve(up);
  }
  if (!orthonormalise(edges.metric, look, up)) throw Error(parallel, ErrorKind::kUsage);
  state.look = {look[0], look[1], look[2]};
  state.up = {up[0], up[1], up[2]};
  return state;
}

ChartView chart_view(const PackedMesh& mesh, const NavigationState& state, LaunchModel launch) {
  const CartesianFrame frame = cartesian_frame(mesh, state);
  const PackedBase& b = mesh.bases[static_cast<size_t>(state.base)];
  const Bary look = barycentric(b, frame.look), up = barycentric(b, frame.up);
  const Eigen::Vector3d l(look[0], look[1], look[2]), u(up[0], up[1], up[2]);
  const BaseEdges edges = base_edges(mesh, state.base);
  const std::optional<SmoothMap> smooth = launch == LaunchModel::kSmooth
                                              ? smooth_map(mesh, state.base, state.position, edges)
                                              : std::nullopt;
  ChartView view;
  view.eye = chart_point(mesh, state.base, state.position);
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> smooth_vectors;
  if (smooth) {
    // The chart vectors whose projected exact tangents are look and up, of unit length in J^T J.
    const auto lu = smooth->chart_to_barycentric.partialPivLu();
    Eigen::Vector3d lc = lu.solve(l), uc = lu.solve(u);
    lc /= std::sqrt(gram_dot(smooth->chart_metric, lc, lc));
    uc /= std::sqrt(gram_dot(smooth->chart_metric, uc, uc));
    if (lc.allFinite() && uc.allFinite()) smooth_vectors = {lc, uc};
  }
  if (smooth_vectors) {
    view.look = to_vec3(smooth_vectors->first);
    view.up = to_vec3(smooth_vectors->second);
  } else {
    // look and up have unit R^4 length, so their chart images have unit metric length.
    view.look = to_vec3(edges.chart * l);
    view.up = to_vec3(edges.chart * u);
  }
  return view;
}

CameraSpec camera_spec(const ChartView& view, LaunchModel launch, CameraSpec base) {
  base.eye = view.eye;
  base.look = view.look;
  base.up = view.up;
  base.launch = launch;
  return base;
}

NavigationState turn(const PackedMesh& mesh, const NavigationState& state,
                     const TurnOptions& options) {
  for (double angle : {options.yaw_degrees, options.pitch_degrees, options.roll_degrees})
    if (!std::isfinite(angle))
      throw Error("turn angles must be finite, got " + std::to_string(angle), ErrorKind::kUsage);
  CartesianFrame f = cartesian_frame(mesh, state);
  auto rotate = [](Eigen::Vector3d& from, Eigen::Vector3d& towards, double degrees) {
    const double a = degrees * M_PI / 180.0;
    const Eigen::Vector3d x = std::cos(a) * from + std::sin(a) * towards;
    towards = -std::sin(a) * from + std::cos(a) * towards;
    from = x;
  };
  rotate(f.look, f.right, options.yaw_degrees);
  rotate(f.look, f.up, options.pitch_degrees);
  rotate(f.up, f.right, options.roll_degrees);
  orthonormalise(Eigen::Matrix3d::Identity(), f.look, f.up);
  const PackedBase& b = mesh.bases[static_cast<size_t>(state.base)];
  NavigationState out = state;
  out.look = barycentric(b, f.look);
  out.up = barycentric(b, f.up);
  return out;
}

MoveResult move(const NavigationMesh& nav, const NavigationState& state,
                const MoveOptions& options) {
  const PackedMesh& mesh = nav.mesh();
  const KernelMesh<KernelDouble>& km = nav.data().kernel;
  require_base(mesh, state);
  if (!std::isfinite(options.distance))
    throw Error("distance must be finite, got " + std::to_string(options.distance),
                ErrorKind::kUsage);
  if (options.max_steps < 1)
    throw Error("max_steps must be at least 1, got " + std::to_string(options.max_steps),
                ErrorKind::kUsage);
  const CartesianFrame frame = cartesian_frame(mesh, state);
  const PackedBase& b0 = mesh.bases[static_cast<size_t>(state.base)];
  // The walked direction is the state's own look or up (bit for bit, so that a forward flight is
  // exactly the ray that the Camera's centre pixel would launch along look), or right.
  Bary walked = options.direction == MoveDirection::kForward    ? state.look
                : options.direction == MoveDirection::kVertical ? state.up
                                                                : barycentric(b0, frame.right);
  if (options.distance < 0)
    for (double& x : walked) x = -x;
  sm_vec3 look = to_sm(barycentric(b0, frame.look)), up = to_sm(barycentric(b0, frame.up));

  // Value-initialised, so fields this move does not use (max_length: no bound) are zero.
  kd::sm_ray_start start{};
  start.u = state.position[0];
  start.v = state.position[1];
  start.w = state.position[2];
  start.du = walked[0];
  start.dv = walked[1];
  start.dw = walked[2];
  start.base = state.base;
  start.padding = 0;
  kd::sm_ray ray;
  kd::sm_ray_init(&ray, start, static_cast<int32_t>(km.bases.size()));

  const bool quadratic = nav.geodesics() == GeodesicModel::kSmoothQuadratic;
  const bool smooth_model = nav.geodesics() != GeodesicModel::kFlat && !quadratic;
  const int32_t model = kernel_model(nav.geodesics());
  MoveResult result;
  double remaining = std::abs(options.distance);
  while (remaining > 0) {
    if (ray.steps >= options.max_steps) {
      result.status = MoveStatus::kMaxSteps;
      break;
    }
    const int32_t slot = ray.base % kBasesPerTet;
    const kd::sm_base* b = &km.bases[static_cast<size_t>(ray.base)];
    const kd::sm_tet_smooth* s = smooth_record(km, smooth_model, ray.base);
    const kd::sm_tet_smooth_quadratic* q = quadratic_record(km, quadratic, ray.base);
    const kd::sm_tet_smooth* u = unturned_smooth_record(km, smooth_model, ray.base);
    double t = 0;
    const sm_vec3 motion = step_motion(q, u, ray);
    const int exit_face = kd::sm_select_exit(ray.pos, motion, &t);
    double speed = kd::sm_cartesian_norm(b, ray.dir);
    if ((q && !turns(q)) || u)
      speed = std::sqrt(speed * speed + ray.out_of_plane * ray.out_of_plane);
    if (exit_face < 0 || !std::isfinite(t) || !(speed > 0)) {
      result.status = MoveStatus::kDegenerate;
      break;
    }
    if (remaining < t * speed) {
      // The flight ends inside this tet: along the same segment as the step, and in the smooth
      // model with the step's turn taken only as far as the end point (the normals interpolate
      // along one line, so the partial turns compose to the whole).
      const double part = remaining / speed;
      const sm_vec3 end = kd::sm_vec(ray.pos.u + part * motion.u, ray.pos.v + part * motion.v,
                                     ray.pos.w + part * motion.w);
      if (s) {
        double unused = 0;
        const kd::sm_normal na = kd::sm_entry_normal(b, s, slot, &ray);
        const kd::sm_normal nb = kd::sm_normal_at(b, s, slot, end);
        ray.dir = kd::sm_smooth_turn(b, &na, &nb, ray.dir, model, &unused);
        look = kd::sm_smooth_turn(b, &na, &nb, look, model, &unused);
        up = kd::sm_smooth_turn(b, &na, &nb, up, model, &unused);
      }
      if (turns(q)) {
        // The quadratic field bends along the segment, so a flight split inside a tet turns
        // slightly differently from one that is not (the walk itself turns once per tet).
        double unused = 0;
        const kd::sm_normal na = kd::sm_entry_normal_quadratic(b, q, slot, &ray);
        const kd::sm_normal nb = kd::sm_normal_at_quadratic(b, q, slot, end);
        look = kd::sm_smooth_turn(b, &na, &nb, look, SM_GEODESIC_SMOOTH, &unused);
        up = kd::sm_smooth_turn(b, &na, &nb, up, SM_GEODESIC_SMOOTH, &unused);
        ray.dir = kd::sm_smooth_turn(b, &na, &nb, ray.dir, SM_GEODESIC_SMOOTH, &unused);
      }
      ray.pos = end;
      ray.length += remaining;
      remaining = 0;
      if (!orthonormalise(b, look, up)) result.status = MoveStatus::kDegenerate;
      break;
    }
    const kd::sm_ray before = ray;
    sm_vec3 carried[3] = {ray.dir, look, up};
    carry_step(km, smooth_model, quadratic, model, before, carried, 3);
    if (quadratic)
      kd::sm_walk_step_smooth_quadratic(km.bases.data(), km.smooth_quadratic.data(),
                                        km.face_boundary.data(), &ray);
    else if (smooth_model)
      kd::sm_walk_step_smooth(km.bases.data(), km.smooth.data(), km.face_boundary.data(), &ray,
                              model);
    else
      kd::sm_walk_step(km.bases.data(), km.face_boundary.data(), &ray);
    remaining -= ray.length - before.length;
    if (ray.status == SM_STATUS_DEGENERATE) {
      result.status = MoveStatus::kDegenerate;
      break;
    }
    if (!same_bits(carried[0], ray.dir))
      throw Error("navigation: the frame carried across base " + std::to_string(before.base) +
                  " left the walk kernel's direction (navigation.cpp no longer mirrors the "
                  "kernel's step)");
    look = carried[1];
    up = carried[2];
    if (!orthonormalise(&km.bases[static_cast<size_t>(ray.base)], look, up)) {
      result.status = MoveStatus::kDegenerate;
      break;
    }
    if (ray.status == SM_STATUS_BOUNDARY) {
      result.status = MoveStatus::kBoundary;
      result.boundary_id = ray.boundary;
      break;
    }
  }
  result.state.base = ray.base;
  result.state.position = to_bary(ray.pos);
  result.state.look = to_bary(look);
  result.state.up = to_bary(up);
  result.distance = ray.length;
  result.crossings = ray.crossings;
  return result;
}

}  // namespace spacemesh
