// The second reference: the geodesic ODE of the same smooth metric, in the orbital plane, with
// boost::odeint's adaptive Dormand-Prince and event location on its dense output.
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "reference_internal.h"
#include "spacemesh/reference/radial_geodesic.h"

namespace spacemesh::reference {

namespace {

namespace odeint = boost::numeric::odeint;

// (q, phi, dq/ds, dphi/ds). In q (see RadialProfile) the plane metric B(q) dq^2 + R(q)^2 dphi^2
// is smooth through the horizon, so rays that reach r_in = rs need no special treatment here.
using State = std::array<double, 4>;

struct PlaneGeodesic {
  const RadialProfile& profile;
  void operator()(const State& x, State& dxds, double /*s*/) const {
    const double q = x[0], qd = x[2], pd = x[3];
    const double R = profile.r_of_q(q), Rp = profile.dr_dq(q);
    const double B = profile.b_of_q(q), Bp = profile.db_dq(q);
    // Euler-Lagrange of (B qd^2 + R^2 pd^2)/2.
    dxds[0] = qd;
    dxds[1] = pd;
    dxds[2] = (-0.5 * Bp * qd * qd + R * Rp * pd * pd) / B;
    dxds[3] = -2.0 * Rp * qd * pd / R;
  }
};

using Dopri = odeint::runge_kutta_dopri5<State>;

// Which boundary the state is past, if any; ball = no inner sphere (a flat ball, where q = r may
// go negative through the centre and |q| is the distance from it).
struct Bounds {
  double q_in, q_out;
  bool ball;
  double outer_gap(const State& x) const { return (ball ? std::abs(x[0]) : x[0]) - q_out; }
  double inner_gap(const State& x) const { return ball ? 1.0 : x[0] - q_in; }
};

}  // namespace

ExitResult odeint_exit(const RadialSpace& space, const Vec3& start, const Vec3& direction,
                       const OdeOptions& options) {
  const detail::StartFrame frame = detail::start_frame(space, start, direction);
  const RadialProfile& profile = space.profile;
  const bool ball = space.r_in <= 0;
  if (ball && profile.kind() != ProfileKind::kFlat)
    throw std::invalid_argument("odeint_exit: a ball (r_in = 0) is supported in flat space only");
  const double r0 = std::min(std::max(frame.r0, space.r_in), space.r_out);
  const Bounds bounds{ball ? 0.0 : profile.q_of_r(space.r_in), profile.q_of_r(space.r_out), ball};
  const double L0 = frame.angular_momentum;

  State x0{profile.q_of_r(r0), 0.0, 0.0, frame.sin_alpha / r0};
  // Unit speed in the metric: B qd^2 = cos^2(alpha), R^2 pd^2 = sin^2(alpha).
  x0[2] = frame.cos_alpha / std::sqrt(profile.b_of_q(x0[0]));

  ExitResult out;
  out.angular_momentum = L0;
  auto finish = [&](const State& x, double s, ExitBoundary b) {
    const double q = x[0];
    const double R = profile.r_of_q(q);
    const double c = std::cos(x[1]), sn = std::sin(x[1]);
    const Vec3 rhat = detail::add(detail::scale(frame.e1, c), detail::scale(frame.e2, sn));
    const Vec3 phat = detail::add(detail::scale(frame.e1, -sn), detail::scale(frame.e2, c));
    out.boundary = b;
    out.point = detail::scale(rhat, R);
    out.position = {out.point[0], out.point[1], out.point[2], profile.w_of_q(q)};
    const Vec3 v =
        detail::add(detail::scale(rhat, profile.dr_dq(q) * x[2]), detail::scale(phat, R * x[3]));
    out.tangent = {v[0], v[1], v[2], profile.dw_dq(q) * x[2]};
    const double n = detail::norm(v);
    out.chart_direction =
        n > 0 ? detail::scale(v, 1.0 / n) : detail::scale(rhat, x[2] < 0 ? -1 : 1);
    out.length = s;
    out.swept_angle = x[1];
    return out;
  };

  // Already on a boundary and heading out through it.
  if (!ball && bounds.inner_gap(x0) <= 0 && x0[2] < 0) return finish(x0, 0.0, ExitBoundary::kInner);
  if (bounds.outer_gap(x0) >= 0 && x0[2] >= 0) return finish(x0, 0.0, ExitBoundary::kOuter);

  const PlaneGeodesic system{profile};
  auto dense = odeint::make_dense_output(options.abs_tolerance, options.rel_tolerance, Dopri());
  const double max_length = options.max_length > 0 ? options.max_length : 1000.0 * space.r_out;
  dense.initialize(x0, 0.0, 1e-3 * space.r_out);

  // Sign convention for both events: the gap is > 0 inside, <= 0 once through the boundary.
  auto gap = [&](const State& x, ExitBoundary b) {
    return b == ExitBoundary::kInner ? bounds.inner_gap(x) : -bounds.outer_gap(x);
  };
  State xt;
  auto state_at = [&](double s) {
    dense.calc_state(s, xt);
    return xt;
  };

  while (dense.current_time() < max_length) {
    dense.do_step(system);
    ++out.steps;
    const double s0 = dense.previous_time(), s1 = dense.current_time();
    const State& x1 = dense.current_state();
    if (options.track_drift) {
      const double R = profile.r_of_q(x1[0]);
      out.max_angular_momentum_drift =
          std::max(out.max_angular_momentum_drift, std::abs(R * R * x1[3] - L0));
    }
    for (ExitBoundary b : {ExitBoundary::kInner, ExitBoundary::kOuter}) {
      if (b == ExitBoundary::kInner && ball) continue;
      // A crossing either shows at the step's end, or hides between two sign changes of q' (the
      // ray dips through the sphere and back within one step): then test the extremum of q.
      double s_hit = s1;
      bool crossed = gap(x1, b) <= 0;
      if (!crossed) {
        const double qd0 = dense.previous_state()[2], qd1 = x1[2];
        const bool dips = b == ExitBoundary::kInner ? (qd0 < 0 && qd1 >= 0) : (qd0 > 0 && qd1 <= 0);
        if (dips) {
          double lo = s0, hi = s1;
          for (int i = 0; i < 100 && hi - lo > 1e-16 * hi; ++i) {
            const double mid = 0.5 * (lo + hi);
            ((state_at(mid)[2] < 0) == (qd0 < 0) ? lo : hi) = mid;
          }
          if (gap(state_at(hi), b) <= 0) crossed = true, s_hit = hi;
        }
      }
      if (!crossed) continue;
      // Bisection on the dense output between the step start (inside) and s_hit (through).
      double lo = s0, hi = s_hit;
      for (int i = 0; i < 200 && hi - lo > 2 * std::numeric_limits<double>::epsilon() * hi; ++i) {
        const double mid = 0.5 * (lo + hi);
        (gap(state_at(mid), b) > 0 ? lo : hi) = mid;
      }
      double s_event = 0.5 * (lo + hi);
      State x = state_at(s_event);
      if (options.polish_event) {
        // The dense output interpolates at 4th order; integrating from the accepted step start
        // to the event, then Newton-correcting the arc length with q' = dq/ds, gives the event
        // to the stepper's own (5th order, tolerance-controlled) accuracy.
        const State x_prev = dense.previous_state();
        for (int it = 0; it < 4; ++it) {
          State y = x_prev;
          if (s_event > s0)
            odeint::integrate_adaptive(
                odeint::make_controlled(options.abs_tolerance, options.rel_tolerance, Dopri()),
                system, y, s0, s_event, 1e-3 * (s_event - s0));
          x = y;
          if (it == 3) break;  // x must stay the state at s_event
          const double g = gap(x, b);
          const double dg = b == ExitBoundary::kInner ? x[2] : (ball && x[0] < 0 ? x[2] : -x[2]);
          if (!(std::abs(dg) > 1e-8)) break;  // grazing: the crossing time is ill-conditioned
          const double ds = -g / dg;
          if (!(std::abs(ds) < 0.5 * (s1 - s0)) || std::abs(ds) <= 1e-16 * s_event) break;
          s_event = std::max(s0, s_event + ds);
        }
      }
      // Snap q onto the sphere: the residual is below the tolerance and the exit point is
      // defined on the boundary.
      if (b == ExitBoundary::kInner)
        x[0] = bounds.q_in;
      else
        x[0] = (ball && x[0] < 0) ? -bounds.q_out : bounds.q_out;
      return finish(x, s_event, b);
    }
  }
  out.boundary = ExitBoundary::kNoExit;
  out.length = dense.current_time();
  return out;
}

}  // namespace spacemesh::reference
