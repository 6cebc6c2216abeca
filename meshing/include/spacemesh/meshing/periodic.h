// Periodic boxes (docs/gluing.md): a box whose opposite faces are glued along some axes, meshed
// so that the two sides of every glued face carry the same triangulation.
#pragma once

#include <array>
#include <string>

#include "spacemesh/meshing/domain.h"
#include "spacemesh/meshing/space_mesh.h"
#include "spacemesh/util/vec.h"

namespace spacemesh {

// Which axes are periodic, from "x", "y", "z", "xy", "xz", "yz" or "xyz" (in that order). Throws
// Error naming `field` for any other text.
std::array<bool, 3> parse_periodic_axes(const std::string& text,
                                        const std::string& field = "periodic");

// A twist of the z gluing (the `twist` key, docs/gluing.md): "z:90", "z:180" or "z:270" (also
// "z:-90"), the face z = z1 glued to z = z0 turned by that angle about the box's vertical centre
// line, counterclockwise seen from +z. Returns the number of quarter turns (1, 2, 3); 0 for empty
// text. Throws Error naming `field` for any other text.
int parse_twist(const std::string& text, const std::string& field = "twist");

// Throws Error unless a twist of `quarter_turns` fits the box and its glued axes: z must be
// glued; a quarter turn (1 or 3) needs a box square in x and y, and x and y both glued or both
// not (the turn carries the x faces onto the y faces).
void require_twist_fits(const Domain& box, const std::array<bool, 3>& periodic, int quarter_turns);

// Cells per axis of the periodic grid for a tet volume bound and an edge bound (0 = none): cubic
// cells of side at most cbrt(6 max_volume) and max_edge / sqrt(3) (the cell diagonal is the
// longest edge). Throws Error when a periodic axis would get fewer than 3 cells: with fewer, a
// tet or face would touch its own glued copy and the quotient would not be a simplicial mesh.
// With a twist the x and y counts are rounded up to even numbers (see periodic_box_mesh).
std::array<int, 3> periodic_grid_cells(const Domain& box, const std::array<bool, 3>& periodic,
                                       double max_volume, double max_edge, int quarter_turns = 0);

// Where the gluing sends the chart point p of a glued face: the z = z1 face to z = z0 turned by
// `quarter_turns`, then the x = x1 and y = y1 faces to x = x0 and y = y0 (each where that axis is
// glued and p lies on the face within 1e-9 of the box's size). Unchanged elsewhere. This is the
// rule by which periodic_box_mesh picks representatives, so a representative's chart position is
// the image of each of its copies'.
Vec3 glued_chart_image(const Domain& box, const std::array<bool, 3>& periodic, int quarter_turns,
                       const Vec3& p);

// The box split into cells x 6 tets (the Kuhn/Freudenthal triangulation, positively oriented):
// every cell is cut the same way, so the triangulation is invariant under the lattice
// translations and opposite faces match vertex for vertex. Vertices on a glued face keep their
// own chart positions; glued_vertex maps each to the copy with the lowest grid index on every
// periodic axis. Neighbours (across glued faces too) and the boundary of the non-periodic
// faces are filled in; the embedding is left to the caller.
//
// With a twist (quarter_turns 1..3) the cells are cut as mirror images of their neighbours (the
// Kuhn cut reflected along each axis where the cell's index is odd), so every z = const face
// carries the "Union Jack" pattern, whose diagonals alternate from square to square. That pattern
// is invariant under the half turn and, on an even square grid, under the quarter turn, which is
// why twisted grids have even x and y counts: the face z = z1 turned onto z = z0 lands triangle on
// triangle. Representatives follow glued_chart_image.
SpaceMesh periodic_box_mesh(const Domain& box, const std::array<bool, 3>& periodic,
                            const std::array<int, 3>& cells, int quarter_turns = 0);

}  // namespace spacemesh
