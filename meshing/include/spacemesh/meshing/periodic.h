// Periodic boxes (docs/gluing.md): a box whose opposite faces are glued along some axes, meshed
// so that the two sides of every glued face carry the same triangulation.
#pragma once

#include <array>
#include <string>

#include "spacemesh/meshing/domain.h"
#include "spacemesh/meshing/space_mesh.h"

namespace spacemesh {

// Which axes are periodic, from "x", "y", "z", "xy", "xz", "yz" or "xyz" (in that order). Throws
// Error naming `field` for any other text.
std::array<bool, 3> parse_periodic_axes(const std::string& text,
                                        const std::string& field = "periodic");

// Cells per axis of the periodic grid for a tet volume bound and an edge bound (0 = none): cubic
// cells of side at most cbrt(6 max_volume) and max_edge / sqrt(3) (the cell diagonal is the
// longest edge). Throws Error when a periodic axis would get fewer than 3 cells: with fewer, a
// tet or face would touch its own glued copy and the quotient would not be a simplicial mesh.
std::array<int, 3> periodic_grid_cells(const Domain& box, const std::array<bool, 3>& periodic,
                                       double max_volume, double max_edge);

// The box split into cells x 6 tets (the Kuhn/Freudenthal triangulation, positively oriented):
// every cell is cut the same way, so the triangulation is invariant under the lattice
// translations and opposite faces match vertex for vertex. Vertices on a glued face keep their
// own chart positions; glued_vertex maps each to the copy with the lowest grid index on every
// periodic axis. Neighbours (across glued faces too) and the boundary of the non-periodic
// faces are filled in; the embedding is left to the caller.
SpaceMesh periodic_box_mesh(const Domain& box, const std::array<bool, 3>& periodic,
                            const std::array<int, 3>& cells);

}  // namespace spacemesh
