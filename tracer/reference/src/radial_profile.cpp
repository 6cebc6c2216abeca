// The radial profiles of the built-in spherically symmetric spaces, and the vector helpers the
// two references share.
#include <cmath>
#include <limits>
#include <stdexcept>

#include "reference_internal.h"
#include "spacemesh/reference/radial_geodesic.h"

namespace spacemesh::reference {

RadialProfile RadialProfile::flat() {
  return RadialProfile(ProfileKind::kFlat, 0.0);
}

RadialProfile RadialProfile::blackhole(double rs) {
  if (!(rs > 0) || !std::isfinite(rs))
    throw std::invalid_argument("blackhole profile: rs must be finite and > 0");
  return RadialProfile(ProfileKind::kBlackhole, rs);
}

RadialProfile RadialProfile::hypercone(double k) {
  if (!std::isfinite(k)) throw std::invalid_argument("hypercone profile: k must be finite");
  return RadialProfile(ProfileKind::kHypercone, k);
}

std::string RadialProfile::name() const {
  switch (kind_) {
    case ProfileKind::kFlat:
      return "flat";
    case ProfileKind::kBlackhole:
      return "blackhole";
    case ProfileKind::kHypercone:
      return "hypercone";
  }
  return "?";
}

double RadialProfile::f(double r) const {
  switch (kind_) {
    case ProfileKind::kFlat:
      return 0.0;
    // max(): the horizon sphere itself is stored with rounding that may put r a hair below rs.
    case ProfileKind::kBlackhole:
      return 2.0 * std::sqrt(p_ * std::max(0.0, r - p_));
    case ProfileKind::kHypercone:
      return p_ * r;
  }
  return 0.0;
}

double RadialProfile::df(double r) const {
  switch (kind_) {
    case ProfileKind::kFlat:
      return 0.0;
    case ProfileKind::kBlackhole:
      return r > p_ ? std::sqrt(p_ / (r - p_)) : std::numeric_limits<double>::infinity();
    case ProfileKind::kHypercone:
      return p_;
  }
  return 0.0;
}

double RadialProfile::d2f(double r) const {
  switch (kind_) {
    case ProfileKind::kFlat:
      return 0.0;
    case ProfileKind::kBlackhole:
      return r > p_ ? -0.5 * std::sqrt(p_) * std::pow(r - p_, -1.5)
                    : -std::numeric_limits<double>::infinity();
    case ProfileKind::kHypercone:
      return 0.0;
  }
  return 0.0;
}

double RadialProfile::metric_a(double r) const {
  switch (kind_) {
    case ProfileKind::kFlat:
      return 1.0;
    case ProfileKind::kBlackhole:
      return r > p_ ? r / (r - p_) : std::numeric_limits<double>::infinity();
    case ProfileKind::kHypercone:
      return 1.0 + p_ * p_;
  }
  return 1.0;
}

double RadialProfile::inverse_metric_a(double r) const {
  switch (kind_) {
    case ProfileKind::kFlat:
      return 1.0;
    case ProfileKind::kBlackhole:
      return std::max(0.0, 1.0 - p_ / r);
    case ProfileKind::kHypercone:
      return 1.0 / (1.0 + p_ * p_);
  }
  return 1.0;
}

double RadialProfile::slope_sign() const {
  if (kind_ == ProfileKind::kFlat) return 0.0;
  return p_ > 0 ? 1.0 : (p_ < 0 ? -1.0 : 0.0);
}

double RadialProfile::singular_radius() const {
  return kind_ == ProfileKind::kBlackhole ? p_ : -std::numeric_limits<double>::infinity();
}

double RadialProfile::sqrt_a_regular(double r) const {
  switch (kind_) {
    case ProfileKind::kFlat:
      return 1.0;
    case ProfileKind::kBlackhole:
      return std::sqrt(r);
    case ProfileKind::kHypercone:
      return std::sqrt(1.0 + p_ * p_);
  }
  return 1.0;
}

double RadialProfile::q_of_r(double r) const {
  return kind_ == ProfileKind::kBlackhole ? f(r) : r;
}

double RadialProfile::r_of_q(double q) const {
  return kind_ == ProfileKind::kBlackhole ? p_ + q * q / (4.0 * p_) : q;
}

double RadialProfile::dr_dq(double q) const {
  return kind_ == ProfileKind::kBlackhole ? q / (2.0 * p_) : 1.0;
}

double RadialProfile::b_of_q(double q) const {
  // Black hole: B = A (dr/dq)^2 = (r / (r - rs)) (q / 2 rs)^2 = r / rs, since q^2 = 4 rs (r - rs).
  return kind_ == ProfileKind::kBlackhole ? r_of_q(q) / p_ : metric_a(q);
}

double RadialProfile::db_dq(double q) const {
  return kind_ == ProfileKind::kBlackhole ? q / (2.0 * p_ * p_) : 0.0;
}

double RadialProfile::w_of_q(double q) const {
  switch (kind_) {
    case ProfileKind::kFlat:
      return 0.0;
    case ProfileKind::kBlackhole:
      return q;
    case ProfileKind::kHypercone:
      return p_ * q;
  }
  return 0.0;
}

double RadialProfile::dw_dq(double /*q*/) const {
  switch (kind_) {
    case ProfileKind::kFlat:
      return 0.0;
    case ProfileKind::kBlackhole:
      return 1.0;
    case ProfileKind::kHypercone:
      return p_;
  }
  return 0.0;
}

namespace {
double parameter_or(const std::map<std::string, double>& p, const std::string& name, double v) {
  auto it = p.find(name);
  return it == p.end() ? v : it->second;
}
void reject_unknown(const std::map<std::string, double>& p, std::initializer_list<const char*> ok,
                    const std::string& space) {
  for (const auto& kv : p) {
    bool known = false;
    for (const char* name : ok) known = known || kv.first == name;
    if (!known) throw std::invalid_argument(space + ": unknown parameter '" + kv.first + "'");
  }
}
}  // namespace

RadialSpace radial_space(const std::string& space, const std::map<std::string, double>& params) {
  RadialSpace s;
  if (space == "blackhole") {
    reject_unknown(params, {"rs", "r_in", "r_out"}, space);
    const double rs = parameter_or(params, "rs", 1.0);
    s.profile = RadialProfile::blackhole(rs);
    s.r_in = parameter_or(params, "r_in", rs);
    s.r_out = parameter_or(params, "r_out", 10.0 * rs);
    if (s.r_in < rs) throw std::invalid_argument("blackhole: r_in must be >= rs");
  } else if (space == "hypercone") {
    reject_unknown(params, {"k", "r_in", "r_out"}, space);
    s.profile = RadialProfile::hypercone(parameter_or(params, "k", 1.0));
    s.r_in = parameter_or(params, "r_in", 0.2);
    s.r_out = parameter_or(params, "r_out", 1.0);
  } else if (space == "flat") {
    reject_unknown(params, {"r_in", "r_out"}, space);
    s.profile = RadialProfile::flat();
    s.r_in = parameter_or(params, "r_in", 0.0);
    s.r_out = parameter_or(params, "r_out", 1.0);
  } else {
    throw std::invalid_argument("no radial reference for space '" + space +
                                "' (known: blackhole, hypercone, flat)");
  }
  if (!(s.r_in >= 0) || !(s.r_out > s.r_in))
    throw std::invalid_argument(space + ": need 0 <= r_in < r_out");
  return s;
}

double angle_between(const Vec4& a, const Vec4& b) {
  // atan2(|a x b|, a.b) via the Lagrange identity |a|^2|b|^2 - (a.b)^2 loses accuracy near 0;
  // the half-angle form 2 atan(|a/|a| - b/|b|| / |a/|a| + b/|b||) stays exact there.
  double na = 0, nb = 0;
  for (int i = 0; i < 4; ++i) na += a[i] * a[i], nb += b[i] * b[i];
  na = std::sqrt(na), nb = std::sqrt(nb);
  double dm = 0, dp = 0;
  for (int i = 0; i < 4; ++i) {
    const double u = a[i] / na, v = b[i] / nb;
    dm += (u - v) * (u - v);
    dp += (u + v) * (u + v);
  }
  return 2.0 * std::atan2(std::sqrt(dm), std::sqrt(dp));
}

double angle_between(const Vec3& a, const Vec3& b) {
  return angle_between(Vec4{a[0], a[1], a[2], 0.0}, Vec4{b[0], b[1], b[2], 0.0});
}

namespace detail {

StartFrame start_frame(const RadialSpace& space, const Vec3& start, const Vec3& direction) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(start[i]) || !std::isfinite(direction[i]))
      throw std::invalid_argument("radial reference: non-finite start or direction");
  StartFrame s;
  s.r0 = norm(start);
  if (!(s.r0 > 0)) throw std::invalid_argument("radial reference: start at the origin");
  // A relative slack: a start produced on a boundary sphere by rounding counts as on it.
  const double slack = 1e-12 * space.r_out;
  if (s.r0 < space.r_in - slack || s.r0 > space.r_out + slack)
    throw std::invalid_argument("radial reference: start outside the shell r_in <= r <= r_out");
  if (space.profile.has_singular_radius() && s.r0 <= space.profile.singular_radius())
    s.r0 = space.profile.singular_radius();
  s.e1 = scale(start, 1.0 / s.r0);
  s.v_r = dot(direction, s.e1);
  const Vec3 vt = sub(direction, scale(s.e1, s.v_r));
  const double vt_norm = norm(vt);
  if (!(norm(direction) > 0)) throw std::invalid_argument("radial reference: zero direction");
  if (vt_norm > 1e-300) {
    s.e2 = scale(vt, 1.0 / vt_norm);
  } else {
    // Radial ray: the plane is any plane through the start radius; phi stays 0 in it.
    const Vec3 axis = std::abs(s.e1[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    const Vec3 t = sub(axis, scale(s.e1, dot(axis, s.e1)));
    s.e2 = scale(t, 1.0 / norm(t));
  }
  // cos(alpha) = sqrt(A) v_r / |v|_g with |v|_g^2 = A v_r^2 + |v_t|^2; divided through by sqrt(A)
  // so it stays finite at the horizon where A = inf.
  const double inv_a = space.profile.inverse_metric_a(s.r0);
  const double denom = std::sqrt(s.v_r * s.v_r + inv_a * vt_norm * vt_norm);
  s.cos_alpha = s.v_r / denom;
  s.sin_alpha = std::sqrt(inv_a) * vt_norm / denom;
  s.angular_momentum = s.r0 * s.sin_alpha;
  return s;
}

void fill_exit(const RadialProfile& profile, const StartFrame& frame, double r, double phi,
               double sigma, ExitResult& out) {
  const double c = std::cos(phi), s = std::sin(phi);
  const Vec3 rhat = add(scale(frame.e1, c), scale(frame.e2, s));
  const Vec3 phat = add(scale(frame.e1, -s), scale(frame.e2, c));
  const double L = frame.angular_momentum;
  // From A rdot^2 + L^2/r^2 = 1: rdot^2 = (1 - L^2/r^2)/A and wdot^2 = f'^2 rdot^2
  // = (1 - 1/A)(1 - L^2/r^2), both finite at the horizon.
  const double radial = std::max(0.0, 1.0 - (L / r) * (L / r));
  const double inv_a = profile.inverse_metric_a(r);
  const double rdot = sigma * std::sqrt(inv_a * radial);
  const double wdot = sigma * profile.slope_sign() * std::sqrt((1.0 - inv_a) * radial);
  const double tang = L / r;  // r dphi/ds
  out.point = scale(rhat, r);
  out.position = {out.point[0], out.point[1], out.point[2], profile.f(r)};
  const Vec3 v = add(scale(rhat, rdot), scale(phat, tang));
  out.tangent = {v[0], v[1], v[2], wdot};
  const double n = norm(v);
  out.chart_direction = n > 0 ? scale(v, 1.0 / n) : scale(rhat, sigma);
  out.swept_angle = phi;
  out.angular_momentum = L;
}

}  // namespace detail

double angular_momentum(const RadialProfile& profile, const Vec3& start, const Vec3& direction) {
  RadialSpace whole{profile, 0.0, std::numeric_limits<double>::max()};
  return detail::start_frame(whole, start, direction).angular_momentum;
}

}  // namespace spacemesh::reference
