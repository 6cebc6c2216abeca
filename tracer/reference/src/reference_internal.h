// Pieces shared by the quadrature and the ODE reference: the orbital-plane
// frame of a start, and the conversion of an exit (r, phi) back to chart and R^4 quantities.
#pragma once

#include <cmath>

#include "spacemesh/reference/radial_geodesic.h"

namespace spacemesh::reference::detail {

using spacemesh::add;
using spacemesh::dot;
using spacemesh::norm;
using spacemesh::scale;
using spacemesh::sub;

// The orbital plane of a start: position r0 e1, direction in span(e1, e2) with positive e2
// component, so phi grows along the geodesic. alpha is the metric angle to the radial direction.
struct StartFrame {
  double r0 = 0;
  Vec3 e1{}, e2{};
  double v_r = 0;  // chart radial component of the given direction (its sign says in or out)
  double cos_alpha = 1, sin_alpha = 0;
  double angular_momentum = 0;
};

// Validates and decomposes a start (see exact_exit for what throws).
StartFrame start_frame(const RadialSpace& space, const Vec3& start, const Vec3& direction);

// Fills point/position/tangent/chart_direction/swept_angle/angular_momentum of an exit at
// radius r and plane angle phi, moving outward (sigma = +1) or inward (sigma = -1).
void fill_exit(const RadialProfile& profile, const StartFrame& frame, double r, double phi,
               double sigma, ExitResult& out);

}  // namespace spacemesh::reference::detail
