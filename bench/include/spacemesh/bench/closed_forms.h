// Fidelity against closed forms for the spaces meshed without an embedding or glued (issue 15):
// hyperbolic distances in the Poincare ball, great circles of the round S^3 (space `spherical`),
// straight lines modulo the lattice in the flat 3-torus and the Ellis drainhole's geodesics (their
// swept angle in closed form, elliptic integrals of the first kind). These have no radial reference
// in the main fidelity study (fidelity.h); each has a formula instead. Geodesics of a Riemannian
// 3-space, not light in spacetime.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace spacemesh::bench {

struct ClosedFormOptions {
  bool quick = false;                                // two resolutions per space, fewer rays
  std::function<void(const std::string&)> progress;  // one line per mesh
};

// One mesh of one space. Errors are in the space's own length units (R = 1, the unit torus,
// b = 1).
struct ClosedFormRow {
  std::string space;      // "hyperbolic" | "spherical" | "torus3" | "ellis"
  std::string setting;    // the space's parameters, e.g. "rho 1.5"
  std::string rays_kind;  // what the rays are and what they are compared with
  std::string geodesics;  // the walk's geodesic model: "flat" | "connection"
  double max_edge = 0;    // Resolution::max_edge (metric length; torus: chart = metric)
  size_t tets = 0;
  size_t rays = 0;
  size_t failed = 0;      // did not start, or ended in another status than expected
  double end_worst = -1;  // worst distance from the walked end point to the closed form's (-1: n/a)
  double end_median = -1;
  double length_worst = -1;  // worst |L - d(start, end)| against the closed-form distance (-1: n/a)
  double length_median = -1;
  double order = 0;  // observed order of the worst error in max_edge against the previous row of
                     // the same space, rays and geodesics
};

struct ClosedFormTable {
  std::vector<ClosedFormRow> rows;
  std::string machine;
};

ClosedFormTable run_closed_form_study(const ClosedFormOptions& options);

// The Ellis drainhole ds^2 = dl^2 + (l^2 + b^2) dOmega^2 (space `ellis`): a geodesic of angular
// momentum L = (l^2 + b^2) dphi/ds >= 0 that starts at l0 moving toward smaller l, followed to
// the mouth |l| = l_max it leaves by. With r = sqrt(l^2 + b^2) the areal radius,
// dphi/dl = L / (r sqrt(r^2 - L^2)) and ds/dl = r / sqrt(r^2 - L^2).
struct EllisGeodesic {
  double phi = 0;       // the angle it sweeps in its plane
  double length = 0;    // its length
  bool through = true;  // whether it passes the throat (and leaves by the mouth l = -l_max)
};
// The swept angle in closed form (F, K: incomplete and complete elliptic integrals of the first
// kind): for L < b, with k = L/b and G(l) = k (K(k) - F(asin(b/r(l)), k)) the sweep from the
// throat to l, phi = G(l0) + G(l_max); for L > b, with q = b/L and H(r) = K(q) - F(asin(L/r), q)
// the sweep from the turning point r = L out to r, phi = H(r(l0)) + H(r(l_max)) if l0 > 0 (it
// turns back and leaves by l = +l_max) and H(r(l_max)) - H(r(l0)) if l0 <= 0. The length by
// adaptive Gauss-Kronrod quadrature (in u = sqrt(r^2 - L^2) where the ray turns, where the
// integrand is smooth). Throws Error for L = b (the throat's circular orbit: no exit), for a
// start with r(l0) < L (no such geodesic) or |l0| >= l_max.
EllisGeodesic ellis_geodesic(double b, double l_max, double L, double l0);
std::string closed_form_markdown(const ClosedFormTable& table);
std::string closed_form_json(const ClosedFormTable& table);

}  // namespace spacemesh::bench
