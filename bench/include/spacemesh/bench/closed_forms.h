// Fidelity against closed forms for the spaces meshed without an embedding or glued (issue 15):
// hyperbolic distances in the Poincare ball, great circles of the round S^3 (space `spherical`)
// and straight lines modulo the lattice in the flat 3-torus. These have no radial reference in
// the main fidelity study (fidelity.h); each has a formula instead. Geodesics of a Riemannian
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

// One mesh of one space. Errors are in the space's own length units (R = 1, the unit torus).
struct ClosedFormRow {
  std::string space;      // "hyperbolic" | "spherical" | "torus3"
  std::string setting;    // the space's parameters, e.g. "rho 1.5"
  std::string rays_kind;  // what the rays are and what they are compared with
  double max_edge = 0;    // Resolution::max_edge (metric length; torus: chart = metric)
  size_t tets = 0;
  size_t rays = 0;
  size_t failed = 0;      // did not start, or ended in another status than expected
  double end_worst = -1;  // worst distance from the walked end point to the closed form's (-1: n/a)
  double end_median = -1;
  double length_worst = -1;  // worst |L - d(start, end)| against the closed-form distance (-1: n/a)
  double length_median = -1;
  double order = 0;  // observed order of the worst error in max_edge against the previous row
};

struct ClosedFormTable {
  std::vector<ClosedFormRow> rows;
  std::string machine;
};

ClosedFormTable run_closed_form_study(const ClosedFormOptions& options);
std::string closed_form_markdown(const ClosedFormTable& table);
std::string closed_form_json(const ClosedFormTable& table);

}  // namespace spacemesh::bench
