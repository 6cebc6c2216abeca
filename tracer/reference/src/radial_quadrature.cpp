// The exact reference: geodesics of w = f(r) by quadrature of the conserved-L first integrals
//   dphi/dr = L sqrt(A) / (r sqrt(r^2 - L^2)),   ds/dr = sqrt(A) r / sqrt(r^2 - L^2).
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>
#include <limits>
#include <queue>
#include <vector>

#include "reference_internal.h"
#include "spacemesh/reference/radial_geodesic.h"

namespace spacemesh::reference {

namespace {

// Global-adaptive Gauss-Kronrod (QUADPACK QAG style): keep splitting the piece with the largest
// error estimate until the summed estimate meets tolerance * |integral|. Boost's G15/K31 rule
// does the evaluation; its own recursive driver is not used because in Boost 1.74 it compares
// the unscaled [-1, 1] error with a tolerance scaled to the interval, so on short intervals it
// never accepts a piece and recurses to max_depth (an exponential hang).
template <class F>
double adaptive_gauss_kronrod(F f, double a, double b, const QuadratureOptions& options) {
  using GK = boost::math::quadrature::gauss_kronrod<double, 31>;
  struct Piece {
    double a, b, value, error;
    bool operator<(const Piece& o) const { return error < o.error; }
  };
  auto evaluate = [&](double lo, double hi) {
    double err = 0;
    const double v = GK::integrate(f, lo, hi, 0, 0.0, &err);
    // The rule reports the error of the [-1, 1] integral; scale it to [lo, hi].
    return Piece{lo, hi, v, err * 0.5 * (hi - lo)};
  };
  std::priority_queue<Piece> pieces;
  Piece first = evaluate(a, b);
  double value = first.value, error = first.error;
  pieces.push(first);
  const double eps = std::numeric_limits<double>::epsilon();
  while (error > options.tolerance * std::abs(value) && pieces.size() < options.max_intervals) {
    const Piece worst = pieces.top();
    // Rounding floor: a piece this small or this accurate cannot be improved by splitting.
    if (worst.error <= 4 * eps * std::abs(worst.value) ||
        worst.b - worst.a <= 8 * eps * std::abs(worst.a))
      break;
    pieces.pop();
    const double mid = 0.5 * (worst.a + worst.b);
    const Piece l = evaluate(worst.a, mid), r = evaluate(mid, worst.b);
    value += l.value + r.value - worst.value;
    error += l.error + r.error - worst.error;
    pieces.push(l);
    pieces.push(r);
  }
  // Re-sum: the running updates accumulate rounding over thousands of splits.
  double sum = 0;
  while (!pieces.empty()) sum += pieces.top().value, pieces.pop();
  return sum;
}

struct SegmentIntegrals {
  double phi = 0;
  double length = 0;
  bool finite = true;
};

// phi and s swept between radii r_lo <= r_hi on one monotone leg of the geodesic.
//
// Both integrands carry 1/sqrt(r - L) (zero at a turning point r = L) and, for the black hole,
// 1/sqrt(r - rs) (A = inf at the horizon). With r = a + t^2, dr = 2 t dt, where a is the larger
// of those roots lying at or below r_lo, the factor 2t cancels the root that vanishes at the
// lower limit and leaves a smooth integrand; the other root, (a - root) + t^2, is formed without
// cancellation. A root just outside the interval (a ray grazing the horizon, L -> r_in) only
// makes the integrand steep, which the adaptive Gauss-Kronrod resolves.
SegmentIntegrals leg(const RadialProfile& profile, double L, double r_lo, double r_hi,
                     const QuadratureOptions& options) {
  SegmentIntegrals out;
  if (!(r_hi > r_lo)) return out;
  const bool singular = profile.has_singular_radius();
  const double rs = profile.singular_radius();
  double a = L;
  if (singular && rs <= r_lo) a = std::max(a, rs);
  // L == rs with the leg reaching rs: both roots vanish together and phi diverges (the ray
  // approaches the throat circle forever). Reported as no exit.
  if (singular && std::abs(L - rs) <= 4 * std::numeric_limits<double>::epsilon() * rs &&
      r_lo <= rs * (1 + 4 * std::numeric_limits<double>::epsilon())) {
    out.finite = false;
    return out;
  }
  const double gap_l0 = a - L;
  const double gap_s0 = singular ? a - rs : 0.0;
  const double t_lo = std::sqrt(std::max(0.0, r_lo - a));
  const double t_hi = std::sqrt(r_hi - a);

  // Common factor of both integrands: 2t sqrt(A) / sqrt(r^2 - L^2), regularised.
  auto common = [&](double t, double& r) {
    const double tt = t * t;
    r = a + tt;
    double den = std::sqrt((gap_l0 + tt) * (r + L));
    if (singular) den *= std::sqrt(gap_s0 + tt);
    return 2.0 * t * profile.sqrt_a_regular(r) / den;
  };
  if (L > 0) {
    out.phi = adaptive_gauss_kronrod(
        [&](double t) {
          double r;
          const double c = common(t, r);
          return c * L / r;
        },
        t_lo, t_hi, options);
  }
  out.length = adaptive_gauss_kronrod(
      [&](double t) {
        double r;
        const double c = common(t, r);
        return c * r;
      },
      t_lo, t_hi, options);
  return out;
}

}  // namespace

ExitResult exact_exit(const RadialSpace& space, const Vec3& start, const Vec3& direction,
                      const QuadratureOptions& options) {
  const detail::StartFrame frame = detail::start_frame(space, start, direction);
  const RadialProfile& profile = space.profile;
  // Starts within rounding of a boundary sphere are taken as on it.
  const double r0 = std::min(std::max(frame.r0, space.r_in), space.r_out);
  const double L = std::min(frame.angular_momentum, r0);
  const bool inward = frame.cos_alpha < 0;
  ExitResult out;

  if (inward && r0 <= space.r_in) {  // on the inner sphere, heading in: leaves at once
    out.boundary = ExitBoundary::kInner;
    detail::fill_exit(profile, frame, r0, 0.0, -1.0, out);
    return out;
  }
  if (!inward && r0 >= space.r_out) {
    out.boundary = ExitBoundary::kOuter;
    detail::fill_exit(profile, frame, r0, 0.0, 1.0, out);
    return out;
  }

  double phi = 0, length = 0, r_exit = space.r_out, sigma = 1.0;
  bool finite = true;
  if (!inward) {
    const SegmentIntegrals s = leg(profile, L, r0, space.r_out, options);
    phi = s.phi, length = s.length, finite = s.finite;
    out.boundary = ExitBoundary::kOuter;
  } else if (L < space.r_in) {
    const SegmentIntegrals s = leg(profile, L, space.r_in, r0, options);
    phi = s.phi, length = s.length, finite = s.finite;
    out.boundary = ExitBoundary::kInner;
    r_exit = space.r_in;
    sigma = -1.0;
  } else {
    // Turns at r = L (>= r_in), then runs out to the outer sphere.
    const SegmentIntegrals in = leg(profile, L, L, r0, options);
    const SegmentIntegrals outl = leg(profile, L, L, space.r_out, options);
    phi = in.phi + outl.phi;
    length = in.length + outl.length;
    finite = in.finite && outl.finite;
    out.turned = true;
    out.boundary = ExitBoundary::kOuter;
    if (L == 0) {
      // A radial ray through the centre of a ball: phi jumps by the limit of the L -> 0 orbits,
      // pi sqrt(A(0)) (pi in flat space; the hypercone apex deflects by pi sqrt(1 + k^2)).
      phi = M_PI * profile.sqrt_a_regular(0.0);
    }
  }
  if (!finite) {
    out = ExitResult{};
    out.boundary = ExitBoundary::kNoExit;
    out.angular_momentum = L;
    out.length = std::numeric_limits<double>::infinity();
    return out;
  }
  detail::fill_exit(profile, frame, r_exit, phi, sigma, out);
  out.length = length;
  return out;
}

}  // namespace spacemesh::reference
