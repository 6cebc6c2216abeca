// The isotropic chart of the Schwarzschild slice against the reference's areal chart
// (chart_map.h has the formulas).
#include "spacemesh/reference/chart_map.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace spacemesh::reference {

namespace {

double length(const Vec3& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

// v split at point p into its part along p / |p| (scaled by `radial`) and the rest (scaled by
// `tangential`).
Vec3 rescale(const Vec3& p, const Vec3& v, double radial, double tangential) {
  const double n = length(p);
  if (!(n > 0)) throw std::invalid_argument("chart map: a direction at the centre");
  const Vec3 e{p[0] / n, p[1] / n, p[2] / n};
  const double along = v[0] * e[0] + v[1] * e[1] + v[2] * e[2];
  Vec3 out{};
  for (int i = 0; i < 3; ++i) out[i] = radial * along * e[i] + tangential * (v[i] - along * e[i]);
  return out;
}

}  // namespace

ChartMap ChartMap::areal() {
  return ChartMap(0);
}

ChartMap ChartMap::isotropic(double rs) {
  if (!(rs > 0) || !std::isfinite(rs))
    throw std::invalid_argument("isotropic chart: rs must be finite and > 0");
  return ChartMap(rs);
}

double ChartMap::areal_radius(double rho) const {
  if (is_identity()) return rho;
  const double psi = 1 + rs_ / (4 * rho);
  return rho * psi * psi;
}

double ChartMap::chart_radius(double r) const {
  if (is_identity()) return r;
  if (r < rs_) return std::numeric_limits<double>::quiet_NaN();
  // rho^2 - (r - rs/2) rho + rs^2/16 = 0; its discriminant (r - rs/2)^2 - rs^2/4 = r (r - rs).
  return 0.5 * ((r - rs_ / 2) + std::sqrt(r * (r - rs_)));
}

double ChartMap::areal_radius_slope(double rho) const {
  if (is_identity()) return 1;
  const double q = rs_ / (4 * rho);
  return (1 + q) * (1 - q);
}

Vec3 ChartMap::areal_point(const Vec3& p) const {
  if (is_identity()) return p;
  const double rho = length(p), s = areal_radius(rho) / rho;
  return {p[0] * s, p[1] * s, p[2] * s};
}

Vec3 ChartMap::chart_point(const Vec3& x) const {
  if (is_identity()) return x;
  const double r = length(x), s = chart_radius(r) / r;
  return {x[0] * s, x[1] * s, x[2] * s};
}

Vec3 ChartMap::areal_direction(const Vec3& p, const Vec3& v) const {
  if (is_identity()) return v;
  const double rho = length(p);
  return rescale(p, v, areal_radius_slope(rho), areal_radius(rho) / rho);
}

Vec3 ChartMap::chart_direction(const Vec3& x, const Vec3& v) const {
  if (is_identity()) return v;
  const double rho = chart_radius(length(x));
  return rescale(x, v, 1 / areal_radius_slope(rho), rho / areal_radius(rho));
}

}  // namespace spacemesh::reference
