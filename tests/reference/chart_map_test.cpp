// The isotropic chart map of the Schwarzschild slice (reference/chart_map.h) against properties it
// must have whatever its formulas: it inverts itself, it is the derivative of its own point map,
// it is an isometry from psi^4 |dp|^2 to A dr^2 + r^2 dOmega^2 (so radial stays radial and metric
// angles are kept), and it puts the exact geodesics of both charts on the same exits.
#include "spacemesh/reference/chart_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "spacemesh/reference/radial_geodesic.h"
#include "spacemesh/util/vec.h"

namespace ref = spacemesh::reference;
using ref::Vec3;

namespace {

using spacemesh::add;
using spacemesh::dot;
using spacemesh::norm;
using spacemesh::scale;
double distance(const Vec3& a, const Vec3& b) {
  return norm(spacemesh::sub(a, b));
}

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  for (;;) {
    const Vec3 v{n(rng), n(rng), n(rng)};
    if (norm(v) > 1e-3) return scale(v, 1.0 / norm(v));
  }
}

constexpr double kRs = 1.5;

// The two metrics, written from their textbook forms: isotropic psi^4 |v|^2 with psi = 1 +
// rs/(4 rho); areal A (v.rhat)^2 + |v - (v.rhat) rhat|^2 with A = 1 / (1 - rs/r).
double isotropic_metric(const Vec3& p, const Vec3& a, const Vec3& b) {
  const double psi = 1 + kRs / (4 * norm(p));
  return std::pow(psi, 4) * dot(a, b);
}
double areal_metric(const Vec3& x, const Vec3& a, const Vec3& b) {
  const double r = norm(x);
  const Vec3 e = scale(x, 1 / r);
  const double ar = dot(a, e), br = dot(b, e);
  return ar * br / (1 - kRs / r) + (dot(a, b) - ar * br);
}

TEST(ChartMap, RadiiFollowTheIsotropicRelation) {
  const ref::ChartMap chart = ref::ChartMap::isotropic(kRs);
  // The horizon is rho = rs/4, and r = rho (1 + rs/(4 rho))^2 by definition.
  EXPECT_NEAR(chart.chart_radius(kRs), kRs / 4, 1e-15);
  EXPECT_NEAR(chart.areal_radius(kRs / 4), kRs, 1e-15);
  EXPECT_NEAR(chart.areal_radius_slope(kRs / 4), 0, 1e-15);
  for (double r : {kRs, 1.01 * kRs, 2 * kRs, 7.0, 10 * kRs, 1e4}) {
    const double rho = chart.chart_radius(r);
    EXPECT_GE(rho, kRs / 4);  // sheet A
    EXPECT_NEAR(rho * std::pow(1 + kRs / (4 * rho), 2), r, 1e-12 * r);
    // The slope against a central difference of r(rho).
    const double h = 1e-6 * rho;
    EXPECT_NEAR(chart.areal_radius_slope(rho),
                (chart.areal_radius(rho + h) - chart.areal_radius(rho - h)) / (2 * h), 1e-7);
  }
  EXPECT_TRUE(std::isnan(chart.chart_radius(0.5 * kRs)));  // inside the horizon: no sheet-A point
  const ref::ChartMap identity = ref::ChartMap::areal();
  EXPECT_TRUE(identity.is_identity());
  EXPECT_EQ(identity.chart_radius(3.25), 3.25);
  EXPECT_THROW(ref::ChartMap::isotropic(0), std::invalid_argument);
}

TEST(ChartMap, DirectionsAreTheDerivativeOfThePointMapAndItsInverse) {
  const ref::ChartMap chart = ref::ChartMap::isotropic(kRs);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int n = 0; n < 200; ++n) {
    const double rho = kRs / 4 * (1.05 + 30 * u(rng));
    const Vec3 p = scale(random_unit(rng), rho);
    const Vec3 v = scale(random_unit(rng), 0.5 + u(rng));
    // d/dt areal_point(p + t v) at t = 0, by central differences.
    const double h = 1e-6 * rho;
    const Vec3 moved = scale(add(chart.areal_point(add(p, scale(v, h))),
                                 scale(chart.areal_point(add(p, scale(v, -h))), -1)),
                             1 / (2 * h));
    const Vec3 mapped = chart.areal_direction(p, v);
    EXPECT_LT(distance(mapped, moved), 1e-6 * norm(mapped)) << "rho " << rho;
    // Both maps invert each other.
    const Vec3 x = chart.areal_point(p);
    EXPECT_LT(distance(chart.chart_point(x), p), 1e-12 * rho);
    EXPECT_LT(distance(chart.chart_direction(x, mapped), v), 1e-12 * norm(v));
  }
}

TEST(ChartMap, IsAnIsometrySoRadialStaysRadialAndMetricAnglesAreKept) {
  const ref::ChartMap chart = ref::ChartMap::isotropic(kRs);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (int n = 0; n < 200; ++n) {
    const double rho = kRs / 4 * (1.02 + 30 * u(rng));
    const Vec3 e = random_unit(rng);
    const Vec3 p = scale(e, rho);
    const Vec3 a = random_unit(rng), b = scale(random_unit(rng), 2.0);
    const Vec3 x = chart.areal_point(p);
    const Vec3 ma = chart.areal_direction(p, a), mb = chart.areal_direction(p, b);
    // Same point on the same ray from the centre.
    EXPECT_LT(distance(scale(x, 1 / norm(x)), e), 1e-14);
    // g_iso(a, b) = g_areal(map a, map b): lengths and every metric angle are kept.
    const double g = isotropic_metric(p, a, b);
    EXPECT_NEAR(areal_metric(x, ma, mb), g, 1e-11 * std::abs(isotropic_metric(p, a, a) * 2));
    EXPECT_NEAR(areal_metric(x, ma, ma), isotropic_metric(p, a, a),
                1e-12 * isotropic_metric(p, a, a));
    // The metric angle to the outward radial direction (the one L = r sin(alpha) is made of).
    const double cos_iso = dot(a, e) / norm(a);
    const Vec3 radial = chart.areal_direction(p, e);
    EXPECT_LT(norm(add(radial, scale(e, -dot(radial, e)))), 1e-14 * norm(radial))
        << "a radial vector maps to a radial vector";
    EXPECT_GT(dot(radial, e), 0) << "outward stays outward";
    const double cos_areal = areal_metric(x, ma, radial) /
                             std::sqrt(areal_metric(x, ma, ma) * areal_metric(x, radial, radial));
    EXPECT_NEAR(cos_areal, cos_iso, 1e-12);
    // Tangential vectors stay tangential.
    const Vec3 t = add(a, scale(e, -dot(a, e)));
    const Vec3 mt = chart.areal_direction(p, t);
    EXPECT_LT(std::abs(dot(mt, e)), 1e-13 * norm(mt));
  }
}

// A ray started in the isotropic chart and mapped to the areal one has the angular momentum of
// its isotropic form, L = r sin(alpha): the chart map keeps the geodesic's constant of motion.
TEST(ChartMap, KeepsTheAngularMomentumOfAGeodesic) {
  const ref::ChartMap chart = ref::ChartMap::isotropic(kRs);
  const ref::RadialProfile profile = ref::RadialProfile::blackhole(kRs);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int n = 0; n < 50; ++n) {
    const double rho = kRs / 4 * (1.5 + 20 * u(rng));
    const Vec3 e = random_unit(rng);
    const Vec3 p = scale(e, rho);
    const Vec3 v = random_unit(rng);
    const double sin_alpha = norm(add(v, scale(e, -dot(v, e))));
    const double expected = chart.areal_radius(rho) * sin_alpha;
    EXPECT_NEAR(ref::angular_momentum(profile, chart.areal_point(p), chart.areal_direction(p, v)),
                expected, 1e-12 * expected + 1e-15);
  }
}

}  // namespace
