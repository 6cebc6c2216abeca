// How a mesh's chart relates to the areal chart of the radial reference (radial_geodesic.h), so
// that a space meshed in another chart of the same spherically symmetric slice is measured
// against the same exact geodesics.
//
// The one such chart is the isotropic chart of Schwarzschild's slice outside the horizon
// (blackhole-isotropic): rho = |p| with r(rho) = rho (1 + q)^2, q = rs / (4 rho), rho >= rs/4,
// and the metric psi^4 (drho^2 + rho^2 dOmega^2), psi = 1 + q. Both charts put a point on the
// same ray from the centre (p / |p| is the same), so exit angles seen from the centre agree. A
// tangent vector's radial part scales by dr/drho = (1 + q)(1 - q) and its tangential part by
// r / rho = (1 + q)^2 (the angular rate |v_t| / radius is the same in both); with A = 1/(1 -
// rs/r) = psi^2 / (1 - q)^2 this keeps lengths, A (dr/drho)^2 = psi^4, and so metric angles.
//
// It is written here from its formulas, apart from the mesh generator's, so the reference stays
// independent of the code it measures.
#pragma once

#include "spacemesh/util/vec.h"

namespace spacemesh::reference {

class ChartMap {
 public:
  static ChartMap areal();  // the identity: the mesh chart is the reference's own
  // Sheet A of the isotropic chart (rho >= rs/4) of the Schwarzschild slice of radius rs.
  static ChartMap isotropic(double rs);

  bool is_identity() const { return rs_ == 0; }
  double rs() const { return rs_; }

  double areal_radius(double chart_radius) const;  // r(rho)
  // rho(r) for r >= rs, the root on sheet A; below rs (inside the horizon) there is none: NaN.
  double chart_radius(double areal_radius) const;
  // dr/drho at chart radius rho: 0 on the horizon, where a radial chart velocity has no areal one.
  double areal_radius_slope(double chart_radius) const;

  Vec3 areal_point(const Vec3& chart_point) const;
  Vec3 chart_point(const Vec3& areal_point) const;
  // A tangent vector given in one chart at a point given in that chart, as the other chart's
  // velocity of the same curve at the same point. The areal-to-chart map divides by dr/drho,
  // unbounded at the horizon.
  Vec3 areal_direction(const Vec3& chart_point, const Vec3& chart_vector) const;
  Vec3 chart_direction(const Vec3& areal_point, const Vec3& areal_vector) const;

 private:
  explicit ChartMap(double rs) : rs_(rs) {}
  double rs_;  // 0 for the identity
};

}  // namespace spacemesh::reference
