// The radial reference on its own. Every expected value here is independent of the code under
// test: line-sphere intersections, closed forms, or the other reference.
#include "spacemesh/reference/radial_geodesic.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace ref = spacemesh::reference;
using ref::Vec3;
using ref::Vec4;

namespace {

double dot(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
double norm(const Vec3& a) {
  return std::sqrt(dot(a, a));
}
Vec3 scale(const Vec3& a, double s) {
  return {a[0] * s, a[1] * s, a[2] * s};
}
Vec3 add(const Vec3& a, const Vec3& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
double dist(const Vec3& a, const Vec3& b) {
  return norm(add(a, scale(b, -1)));
}
Vec3 chart_of(const Vec4& t) {
  return {t[0], t[1], t[2]};
}

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  for (;;) {
    const Vec3 v{n(rng), n(rng), n(rng)};
    if (norm(v) > 1e-3) return scale(v, 1.0 / norm(v));
  }
}

struct Ray {
  Vec3 start, direction;
};

// A start at radius r0 whose metric angle to the outward radial direction is alpha.
Ray ray_with_angle(const ref::RadialProfile& profile, std::mt19937_64& rng, double r0,
                   double alpha) {
  const Vec3 e1 = random_unit(rng);
  Vec3 t = random_unit(rng);
  t = add(t, scale(e1, -dot(t, e1)));
  const Vec3 e2 = scale(t, 1.0 / norm(t));
  // A unit metric vector: A v_r^2 = cos^2(alpha) and |v_t| = sin(alpha).
  const double vr = std::cos(alpha) * std::sqrt(profile.inverse_metric_a(r0));
  return {scale(e1, r0), add(scale(e1, vr), scale(e2, std::sin(alpha)))};
}

// Seeded rays through a shell: uniform radii and directions, plus rays that start on each
// boundary, and (for the black hole) rays that graze the horizon from either side.
std::vector<Ray> seeded_rays(const ref::RadialSpace& s, unsigned count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Ray> rays;
  for (unsigned i = 0; i < count; ++i) {
    const double r0 = s.r_in + (s.r_out - s.r_in) * u(rng);
    rays.push_back({scale(random_unit(rng), r0), random_unit(rng)});
  }
  std::mt19937_64 rng2(seed + 1);
  // On the outer sphere only clearly outward (leaves at once) or clearly inward starts: a start
  // tangent to the sphere within rounding of it has an ill-conditioned exit (length ~ sqrt(ulp)).
  for (double alpha : {0.0, 0.3, 2.0, 2.9, M_PI})
    rays.push_back(ray_with_angle(s.profile, rng2, s.r_out, alpha));
  for (double alpha : {0.0, 0.3, 1.2, M_PI / 2, 2.0, 2.9, M_PI})
    rays.push_back(ray_with_angle(s.profile, rng2, 0.5 * (s.r_in + s.r_out), alpha));
  if (s.profile.kind() == ref::ProfileKind::kBlackhole) {
    const double rs = s.profile.parameter();
    for (double eps : {1e-2, 1e-3, 1e-4}) {
      for (double r0 : {std::max(1.5 * rs, 1.2 * s.r_in), 0.4 * s.r_out, s.r_out}) {
        // L = rs (1 + eps): turns just above the horizon. L = r_in (1 - eps): hits it grazing.
        rays.push_back(ray_with_angle(s.profile, rng2, r0, M_PI - std::asin(rs * (1 + eps) / r0)));
        rays.push_back(
            ray_with_angle(s.profile, rng2, r0, M_PI - std::asin(s.r_in * (1 - eps) / r0)));
      }
    }
    // Starts just off the inner sphere (the horizon itself when r_in = rs).
    rays.push_back(ray_with_angle(s.profile, rng2, s.r_in * (1 + 1e-6), 0.7));
  }
  return rays;
}

// Flat space: the exit of the line p + s d from the shell, by solving |p + s d|^2 = R^2.
struct LineExit {
  ref::ExitBoundary boundary;
  double length;
};
LineExit line_exit(const Vec3& p, const Vec3& d_in, double r_in, double r_out) {
  const Vec3 d = scale(d_in, 1.0 / norm(d_in));
  const double b = dot(p, d), c0 = dot(p, p);
  if (r_in > 0 && b < 0) {
    const double disc = b * b - (c0 - r_in * r_in);
    if (disc > 0) {
      const double s = -b - std::sqrt(disc);
      if (s >= 0) return {ref::ExitBoundary::kInner, s};
    }
  }
  return {ref::ExitBoundary::kOuter, -b + std::sqrt(b * b - (c0 - r_out * r_out))};
}

}  // namespace

TEST(RadialReference, FlatSpaceIsExactlyStraight) {
  for (double r_in : {0.0, 0.3}) {
    const ref::RadialSpace s = ref::radial_space("flat", {{"r_in", r_in}, {"r_out", 1.0}});
    int inner = 0, turned = 0;
    for (const Ray& ray : seeded_rays(s, 400, 11)) {
      const LineExit line = line_exit(ray.start, ray.direction, s.r_in, s.r_out);
      const Vec3 d = scale(ray.direction, 1.0 / norm(ray.direction));
      const Vec3 expected = add(ray.start, scale(d, line.length));
      const ref::ExitResult q = ref::exact_exit(s, ray.start, ray.direction);
      ASSERT_EQ(q.boundary, line.boundary);
      EXPECT_NEAR(q.length, line.length, 1e-12);
      EXPECT_LT(dist(q.point, expected), 1e-12);
      EXPECT_LT(ref::angle_between(q.chart_direction, d), 1e-12);
      EXPECT_LT(ref::angle_between(q.tangent, Vec4{d[0], d[1], d[2], 0}), 1e-12);
      EXPECT_EQ(q.tangent[3], 0.0);
      inner += q.boundary == ref::ExitBoundary::kInner;
      turned += q.turned;
      // The ODE is not straight by construction (polar coordinates): it must agree anyway.
      const ref::ExitResult o = ref::odeint_exit(s, ray.start, ray.direction);
      ASSERT_EQ(o.boundary, line.boundary);
      EXPECT_NEAR(o.length, line.length, 1e-9);
      EXPECT_LT(dist(o.point, expected), 1e-9);
    }
    if (r_in > 0) {
      EXPECT_GT(inner, 20);
    }
    EXPECT_GT(turned, 20);
  }
}

TEST(RadialReference, RadialRayThroughTheCentreOfAFlatBall) {
  const ref::RadialSpace s = ref::radial_space("flat", {{"r_out", 2.0}});
  for (const auto& ex : {ref::exact_exit(s, {0.5, 0, 0}, {-3, 0, 0}),
                         ref::odeint_exit(s, {0.5, 0, 0}, {-3, 0, 0})}) {
    EXPECT_EQ(ex.boundary, ref::ExitBoundary::kOuter);
    EXPECT_NEAR(ex.length, 2.5, 1e-10);
    EXPECT_NEAR(ex.point[0], -2.0, 1e-10);
    EXPECT_NEAR(std::abs(ex.point[1]) + std::abs(ex.point[2]), 0.0, 1e-10);
    EXPECT_NEAR(ex.tangent[0], -1.0, 1e-10);
  }
}

TEST(RadialReference, HyperconeMatchesItsClosedForm) {
  // A = 1 + k^2 is constant: phi(r) = sqrt(A) arccos(L/r) and s(r) = sqrt(A) sqrt(r^2 - L^2)
  // along a leg moving away from the turning radius L.
  for (double k : {0.5, 1.0, 2.5}) {
    const ref::RadialSpace s = ref::radial_space("hypercone", {{"k", k}});
    const double sa = std::sqrt(1 + k * k);
    auto phi = [&](double L, double r) { return sa * std::acos(std::min(1.0, L / r)); };
    auto len = [&](double L, double r) { return sa * std::sqrt(std::max(0.0, r * r - L * L)); };
    for (const Ray& ray : seeded_rays(s, 300, 23)) {
      const ref::ExitResult q = ref::exact_exit(s, ray.start, ray.direction);
      const double r0 = norm(ray.start), L = q.angular_momentum;
      const bool out = dot(ray.start, ray.direction) >= 0;
      double ephi, elen;
      if (out) {
        ephi = phi(L, s.r_out) - phi(L, r0), elen = len(L, s.r_out) - len(L, r0);
      } else if (L < s.r_in) {
        ephi = phi(L, r0) - phi(L, s.r_in), elen = len(L, r0) - len(L, s.r_in);
      } else {
        ephi = phi(L, r0) + phi(L, s.r_out), elen = len(L, r0) + len(L, s.r_out);
      }
      EXPECT_NEAR(q.swept_angle, ephi, 1e-12 * (1 + ephi));
      EXPECT_NEAR(q.length, elen, 1e-12 * (1 + elen));
      EXPECT_NEAR(norm(q.point), q.boundary == ref::ExitBoundary::kInner ? s.r_in : s.r_out, 1e-14);
    }
  }
}

TEST(RadialReference, BlackHoleRadialLengthMatchesClosedForm) {
  // L = 0: s = integral of sqrt(r / (r - rs)) dr = [sqrt(r (r - rs)) + rs ln(sqrt r + sqrt(r -
  // rs))].
  const double rs = 1.3;
  const ref::RadialSpace s = ref::radial_space("blackhole", {{"rs", rs}, {"r_out", 9.0}});
  auto F = [&](double r) {
    return std::sqrt(r * (r - rs)) + rs * std::log(std::sqrt(r) + std::sqrt(r - rs));
  };
  for (double r0 : {rs, 1.01 * rs, 2.0, 5.0, 8.9}) {
    const ref::ExitResult in = ref::exact_exit(s, {0, r0, 0}, {0, -1, 0});
    if (r0 > rs) {
      EXPECT_EQ(in.boundary, ref::ExitBoundary::kInner);
      EXPECT_NEAR(in.length, F(r0) - F(rs), 1e-12 * F(9.0));
      // At the horizon the chart speed is zero: the geodesic moves only in w, downwards.
      EXPECT_NEAR(in.tangent[3], -1.0, 1e-12);
    }
    const ref::ExitResult out = ref::exact_exit(s, {0, 0, r0}, {0, 0, 2});
    EXPECT_EQ(out.boundary, ref::ExitBoundary::kOuter);
    EXPECT_NEAR(out.length, F(9.0) - F(r0), 1e-12 * F(9.0));
    EXPECT_NEAR(out.point[2], 9.0, 1e-13);
  }
}

// The core agreement: two independent methods, 1e-9 on exit points, directions and lengths.
void expect_references_agree(const ref::RadialSpace& s, const std::vector<Ray>& rays, int& turned,
                             int& inner) {
  // 1e-14: rays that wind near the throat amplify the ODE's local error by d(phi)/dL ~ 1/(L - rs);
  // at 1e-13 the L = rs (1 + 1e-4) rays drift 5e-8, at 1e-14 5e-10 (the quadrature is stable to
  // 1e-15 under its own tolerance changes).
  ref::OdeOptions ode;
  ode.abs_tolerance = ode.rel_tolerance = 1e-14;
  ode.track_drift = true;
  for (size_t i = 0; i < rays.size(); ++i) {
    const Ray& ray = rays[i];
    const ref::ExitResult q = ref::exact_exit(s, ray.start, ray.direction);
    const ref::ExitResult o = ref::odeint_exit(s, ray.start, ray.direction, ode);
    SCOPED_TRACE("ray " + std::to_string(i) + " L=" + std::to_string(q.angular_momentum));
    ASSERT_EQ(q.boundary, o.boundary);
    EXPECT_LT(dist(q.point, o.point), 1e-9 * s.r_out);
    EXPECT_LT(ref::angle_between(q.tangent, o.tangent), 1e-9);
    EXPECT_NEAR(q.length, o.length, 1e-9 * std::max(1.0, q.length));
    EXPECT_NEAR(q.position[3], o.position[3], 1e-9 * s.r_out);
    // Both tangents are unit in R^4: the metric is the induced one.
    double n = 0;
    for (double c : q.tangent) n += c * c;
    EXPECT_NEAR(n, 1.0, 1e-12);
    // L = r^2 dphi/ds is a constant of the motion; the integrator must keep it.
    EXPECT_LT(o.max_angular_momentum_drift, 1e-10 * s.r_out);
    if (q.length > 0) {
      EXPECT_GT(o.steps, 0);
    }
    turned += q.turned;
    inner += q.boundary == ref::ExitBoundary::kInner;
  }
}

TEST(RadialReference, QuadratureAndOdeintAgreeOnTheBlackHole) {
  const ref::RadialSpace s = ref::radial_space("blackhole", {});
  int turned = 0, inner = 0;
  expect_references_agree(s, seeded_rays(s, 300, 5), turned, inner);
  EXPECT_GT(turned, 40);
  EXPECT_GT(inner, 25);
  // And with the inner boundary off the horizon.
  const ref::RadialSpace s2 =
      ref::radial_space("blackhole", {{"rs", 0.5}, {"r_in", 0.8}, {"r_out", 4}});
  expect_references_agree(s2, seeded_rays(s2, 150, 6), turned, inner);
}

TEST(RadialReference, QuadratureAndOdeintAgreeOnTheHypercone) {
  for (double k : {1.0, 3.0}) {
    const ref::RadialSpace s = ref::radial_space("hypercone", {{"k", k}});
    int turned = 0, inner = 0;
    expect_references_agree(s, seeded_rays(s, 300, 7), turned, inner);
    EXPECT_GT(turned, 40);
    EXPECT_GT(inner, 20);
  }
}

TEST(RadialReference, NearHorizonRaysWindAndStillAgree) {
  // As L -> rs from above the ray winds around the throat, with phi growing like -log(L - rs).
  const ref::RadialSpace s = ref::radial_space("blackhole", {});
  double previous = 0;
  for (double eps : {1e-1, 1e-2, 1e-3, 1e-4, 1e-5}) {
    std::mt19937_64 rng(3);
    const Ray ray = ray_with_angle(s.profile, rng, 5.0, M_PI - std::asin((1 + eps) / 5.0));
    ref::OdeOptions tight;
    tight.abs_tolerance = tight.rel_tolerance = 1e-14;
    const ref::ExitResult q = ref::exact_exit(s, ray.start, ray.direction);
    const ref::ExitResult o = ref::odeint_exit(s, ray.start, ray.direction, tight);
    EXPECT_TRUE(q.turned);
    EXPECT_EQ(q.boundary, ref::ExitBoundary::kOuter);
    EXPECT_GT(q.swept_angle, previous + 0.5);
    previous = q.swept_angle;
    // Past eps = 1e-4 the ODE's local error, amplified by d(phi)/dL ~ 1/(L - rs), exceeds 1e-9
    // even at tolerance 1e-14; the quadrature's winding is still checked above.
    if (eps >= 1e-4) {
      EXPECT_NEAR(q.swept_angle, o.swept_angle, 1e-9 * q.swept_angle);
      EXPECT_LT(dist(q.point, o.point), 1e-9 * s.r_out);
    }
  }
  // The degenerate orbit L = rs = r_in spirals onto the throat circle forever: no exit.
  std::mt19937_64 rng(4);
  const Ray critical = ray_with_angle(s.profile, rng, 5.0, M_PI - std::asin(1.0 / 5.0));
  const ref::ExitResult stuck = ref::exact_exit(s, critical.start, critical.direction);
  EXPECT_EQ(stuck.boundary, ref::ExitBoundary::kNoExit);
}

TEST(RadialReference, RotationsCommuteWithTheGeodesic) {
  const ref::RadialSpace s = ref::radial_space("blackhole", {});
  std::mt19937_64 rng(99);
  // A rotation from two random unit vectors (Rodrigues about their cross product).
  const Vec3 a = random_unit(rng), b = random_unit(rng);
  const Vec3 axis0{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  const Vec3 axis = scale(axis0, 1.0 / norm(axis0));
  const double th = 1.1;
  auto rot = [&](const Vec3& v) {
    const Vec3 kxv{axis[1] * v[2] - axis[2] * v[1], axis[2] * v[0] - axis[0] * v[2],
                   axis[0] * v[1] - axis[1] * v[0]};
    return add(add(scale(v, std::cos(th)), scale(kxv, std::sin(th))),
               scale(axis, dot(axis, v) * (1 - std::cos(th))));
  };
  for (const Ray& ray : seeded_rays(s, 100, 17)) {
    const ref::ExitResult e = ref::exact_exit(s, ray.start, ray.direction);
    const ref::ExitResult r = ref::exact_exit(s, rot(ray.start), rot(ray.direction));
    EXPECT_EQ(e.boundary, r.boundary);
    EXPECT_LT(dist(rot(e.point), r.point), 1e-11 * s.r_out);
    EXPECT_NEAR(e.length, r.length, 1e-11 * e.length);
    EXPECT_NEAR(e.tangent[3], r.tangent[3], 1e-11);
    if (norm(chart_of(e.tangent)) > 1e-6) {  // radial rays reach the horizon with no chart speed
      EXPECT_LT(ref::angle_between(rot(chart_of(e.tangent)), chart_of(r.tangent)), 1e-9);
    }
  }
}

TEST(RadialReference, GeodesicsAreReversible) {
  // From the outer sphere inwards, then back from the exit along the reversed tangent: the
  // reversed geodesic must end where the first began, after the same length.
  for (const char* name : {"blackhole", "hypercone"}) {
    const ref::RadialSpace s = ref::radial_space(name, {});
    std::mt19937_64 rng(41);
    std::uniform_real_distribution<double> u(0, 1);
    for (int i = 0; i < 200; ++i) {
      const Ray ray = ray_with_angle(s.profile, rng, s.r_out, M_PI / 2 + 0.999 * u(rng) * M_PI / 2);
      const ref::ExitResult e = ref::exact_exit(s, ray.start, ray.direction);
      if (e.boundary == ref::ExitBoundary::kInner &&
          s.profile.kind() == ref::ProfileKind::kBlackhole)
        continue;  // at the horizon the chart direction is degenerate (purely tangential)
      const Vec3 back = scale(chart_of(e.tangent), -1);
      const ref::ExitResult r = ref::exact_exit(s, e.point, back);
      EXPECT_EQ(r.boundary, ref::ExitBoundary::kOuter);
      EXPECT_LT(dist(r.point, ray.start), 1e-10 * s.r_out) << name << " ray " << i;
      EXPECT_NEAR(r.length, e.length, 1e-10 * e.length);
    }
  }
}

TEST(RadialReference, OdeToleranceTradesStepsForAccuracy) {
  const ref::RadialSpace s = ref::radial_space("blackhole", {});
  // The uniform rays only: the near-horizon ones amplify any tolerance by 1e4 and more.
  std::vector<Ray> rays = seeded_rays(s, 60, 8);
  rays.resize(60);
  double previous_error = -1;
  int64_t previous_steps = 0;
  for (double tol : {1e-5, 1e-8, 1e-11}) {
    ref::OdeOptions o;
    o.abs_tolerance = o.rel_tolerance = tol;
    double worst = 0;
    int64_t steps = 0;
    for (const Ray& ray : rays) {
      const ref::ExitResult q = ref::exact_exit(s, ray.start, ray.direction);
      const ref::ExitResult e = ref::odeint_exit(s, ray.start, ray.direction, o);
      if (e.boundary != q.boundary) {
        worst = 1e9;
        continue;
      }
      worst = std::max(worst, dist(q.point, e.point));
      steps += e.steps;
    }
    if (previous_error >= 0) {
      EXPECT_LT(worst, previous_error);
      EXPECT_GT(steps, previous_steps);
    }
    previous_error = worst, previous_steps = steps;
  }
  EXPECT_LT(previous_error, 1e-7);
}

TEST(RadialReference, RejectsBadStarts) {
  const ref::RadialSpace s = ref::radial_space("blackhole", {});
  EXPECT_THROW(ref::exact_exit(s, {0.5, 0, 0}, {1, 0, 0}), std::invalid_argument);  // inside r_in
  EXPECT_THROW(ref::exact_exit(s, {11, 0, 0}, {1, 0, 0}), std::invalid_argument);   // past r_out
  EXPECT_THROW(ref::exact_exit(s, {2, 0, 0}, {0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(ref::odeint_exit(s, {2, 0, NAN}, {1, 0, 0}), std::invalid_argument);
  EXPECT_THROW(ref::radial_space("wormhole", {}), std::invalid_argument);
  EXPECT_THROW(ref::radial_space("blackhole", {{"rs", 1}, {"r_in", 0.5}}), std::invalid_argument);
  EXPECT_THROW(ref::radial_space("hypercone", {{"q", 1}}), std::invalid_argument);
  // Already on a boundary and heading out: zero length, that boundary.
  EXPECT_EQ(ref::exact_exit(s, {10, 0, 0}, {1, 1, 0}).length, 0.0);
  EXPECT_EQ(ref::odeint_exit(s, {0, 1, 0}, {0, -1, 1}).boundary, ref::ExitBoundary::kInner);
}
