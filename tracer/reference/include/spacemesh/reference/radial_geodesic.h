// Exact geodesics of spherically symmetric spatial slices w = f(r) over a chart p in R^3,
// r = |p|, with the induced metric dl^2 = A(r) dr^2 + r^2 dOmega^2, A = 1 + f'(r)^2.
//
// These are geodesics of a Riemannian 3-space (a spatial slice), not light rays in spacetime.
//
// Two independent references for the same geodesic, used to measure the mesh tracer:
//  * exact_exit: the conserved angular momentum L = r0 sin(alpha) reduces the path to two
//    one-dimensional integrals (dphi/dr and ds/dr), evaluated by adaptive Gauss-Kronrod after a
//    change of variables r = a + t^2 that removes the inverse square roots at turning points and
//    at the black-hole horizon;
//  * odeint_exit: the second-order geodesic ODE in the orbital plane, integrated with adaptive
//    Dormand-Prince (boost::odeint) with the boundary crossing located on the dense output.
// Both return where and how the geodesic leaves the shell r_in <= r <= r_out.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>

#include "spacemesh/util/vec.h"

namespace spacemesh::reference {

using spacemesh::Vec3;
using spacemesh::Vec4;

enum class ProfileKind { kFlat, kBlackhole, kHypercone };

// The radial profile w = f(r) of a spherically symmetric space, with the pieces both references
// need in a form that stays finite at the black-hole horizon (where f' and A are infinite).
class RadialProfile {
 public:
  static RadialProfile flat();
  static RadialProfile blackhole(double rs);  // Flamm: f = 2 sqrt(rs (r - rs)), r >= rs
  static RadialProfile hypercone(double k);   // f = k r

  ProfileKind kind() const { return kind_; }
  std::string name() const;
  double parameter() const { return p_; }  // rs or k (0 for flat)

  double f(double r) const;                 // embedding height
  double df(double r) const;                // f'(r); +inf at the horizon
  double d2f(double r) const;               // f''(r)
  double metric_a(double r) const;          // A = 1 + f'^2 (+inf at the horizon)
  double inverse_metric_a(double r) const;  // 1/A, exactly 0 at the horizon
  double slope_sign() const;                // sign of f' (0 for flat): fixes the sign of dw/ds

  // A(r) = sqrt_a_regular(r)^2 / (r - singular_radius()) for the black hole (sqrt_a_regular =
  // sqrt(r), singular_radius = rs); for the others singular_radius() = -inf and
  // sqrt_a_regular = sqrt(A). The quadrature cancels the 1/sqrt(r - rs) against its Jacobian.
  bool has_singular_radius() const { return kind_ == ProfileKind::kBlackhole; }
  double singular_radius() const;
  double sqrt_a_regular(double r) const;

  // A radial coordinate q in which the orbital-plane metric B(q) dq^2 + R(q)^2 dphi^2 is smooth
  // everywhere, the horizon included: q = w for the black hole (R = rs + q^2/(4 rs), B = R/rs),
  // q = r otherwise (B = A). The ODE reference integrates in (q, phi).
  double q_of_r(double r) const;
  double r_of_q(double q) const;
  double dr_dq(double q) const;
  double b_of_q(double q) const;
  double db_dq(double q) const;
  double w_of_q(double q) const;
  double dw_dq(double q) const;

 private:
  RadialProfile(ProfileKind kind, double p) : kind_(kind), p_(p) {}
  ProfileKind kind_;
  double p_;
};

// A spherically symmetric space restricted to the chart shell r_in <= |p| <= r_out.
struct RadialSpace {
  RadialProfile profile = RadialProfile::flat();
  double r_in = 0;  // 0: a ball (no inner boundary)
  double r_out = 1;
};

// The built-in spaces of that form, with the generator's defaults (meshing/builtin_spaces.cpp):
// "blackhole" (rs = 1, r_in = rs, r_out = 10 rs), "hypercone" (k = 1, shell 0.2..1), "flat"
// (shell given by r_in/r_out parameters, default ball of radius 1). Throws std::invalid_argument
// for other names or bad parameters.
RadialSpace radial_space(const std::string& space, const std::map<std::string, double>& parameters);

enum class ExitBoundary : int32_t {
  kOuter = 0,  // same ids as the generator: outer = 0, inner = 1
  kInner = 1,
  kNoExit = -1,  // did not leave within max_length (only the degenerate L = r_in = rs orbit)
};

struct ExitResult {
  ExitBoundary boundary = ExitBoundary::kNoExit;
  Vec3 point{};                 // exit point in the chart, on the sphere |p| = r_in or r_out
  Vec4 position{};              // the same point in R^4: (point, f(|point|))
  Vec4 tangent{};               // unit R^4 tangent of the geodesic at the exit (unit in the metric)
  Vec3 chart_direction{};       // the same tangent's chart part, normalised in the Euclidean chart
  double length = 0;            // geodesic length from start to exit
  double angular_momentum = 0;  // L = r0 sin(alpha)
  double swept_angle = 0;       // phi at the exit, in the orbital plane, from the start radius
  bool turned = false;          // passed a radial turning point r = L
  // ODE only: steps taken (accepted) and the worst drift of r^2 dphi/ds from L along the way.
  int64_t steps = 0;
  double max_angular_momentum_drift = 0;
};

struct QuadratureOptions {
  double tolerance = 1e-14;       // relative, per integral (estimated error / |integral|)
  unsigned max_intervals = 4000;  // cap on the global-adaptive Gauss-Kronrod subdivision
};

struct OdeOptions {
  double abs_tolerance = 1e-13;
  double rel_tolerance = 1e-13;
  double max_length = 0;     // 0: 1000 r_out
  bool polish_event = true;  // re-integrate to the located crossing and Newton-correct it
  bool track_drift = false;  // record max_angular_momentum_drift (costs a little per step)
};

// The geodesic from chart point `start` (r_in <= |start| <= r_out) along chart vector
// `direction` (any length, not zero), to where it leaves the shell. Throws std::invalid_argument
// for a start outside the shell, a start at the origin, or a zero / non-finite direction.
ExitResult exact_exit(const RadialSpace& space, const Vec3& start, const Vec3& direction,
                      const QuadratureOptions& options = {});
ExitResult odeint_exit(const RadialSpace& space, const Vec3& start, const Vec3& direction,
                       const OdeOptions& options = {});

// The angular momentum L = r0 sin(alpha) of a start, alpha measured in the metric.
double angular_momentum(const RadialProfile& profile, const Vec3& start, const Vec3& direction);

// Angle in radians between two vectors of R^4 (or R^3), robust near 0 and pi.
double angle_between(const Vec4& a, const Vec4& b);
double angle_between(const Vec3& a, const Vec3& b);

}  // namespace spacemesh::reference
