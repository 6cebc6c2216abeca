// The TetGen corner, behind a plain interface: no tetgen.h here.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "spacemesh/meshing/space_mesh.h"
#include "spacemesh/meshing/surface.h"

namespace spacemesh {

// A piecewise-linear complex: triangle facets with boundary ids, plus hole points.
struct Plc {
  std::vector<Vec3> points;
  std::vector<Tri> facets;
  std::vector<int32_t> facet_boundary;  // boundary id per facet
  std::vector<Vec3> holes;
};

// Decides, from a tet's four chart corners, whether TetGen must split it further (TetGen's
// tetunsuitable hook; it is consulted during quality refinement).
using TetUnsuitable =
    std::function<bool(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)>;

struct TetgenOptions {
  double quality = 1.5;      // radius-edge bound, 0 = none
  double min_dihedral = 10;  // degrees; TetGen's -q R/D second value, removes chart slivers
  double max_volume = 0;     // 0 = none
  bool quiet = true;
  TetUnsuitable unsuitable;  // optional user refinement criterion
  // At most this many points added by TetGen (its -S switch); 0 = no limit. TetGen stops
  // inserting points when the budget is spent and returns the mesh it has, so a run that would
  // not fit a memory bound ends promptly and with TetGen's memory freed (throwing through
  // TetGen would leak its refinement queues).
  long max_added_points = 0;
};

// What one TetGen call did, for timing and for the caller's memory bound.
struct TetgenStats {
  double seconds = 0;                 // accumulated over calls
  bool point_budget_reached = false;  // TetGen stopped at max_added_points
};

// Tetrahedralizes the PLC: fills chart, tets (positively oriented), neighbors and tagged
// boundary faces. Embedding is left empty. Throws Error with TetGen's reason on failure. `stats`
// (optional) gains the time spent and whether the point budget was reached.
SpaceMesh tetrahedralize_plc(const Plc& plc, const TetgenOptions& options, TetgenStats* stats);

// Refines an existing mesh (TetGen -r), keeping boundary tags, with per-tet volume bounds (-a;
// volume_bounds[t] <= 0 means none for tet t; an empty vector means no bounds at all) and the
// options' quality bound and unsuitable criterion.
SpaceMesh refine_mesh(const SpaceMesh& mesh, const std::vector<double>& volume_bounds,
                      const TetgenOptions& options, TetgenStats* stats);

}  // namespace spacemesh
