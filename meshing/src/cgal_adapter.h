// Internal: the CGAL corner. Plain types in, plain types out.
#pragma once

#include <cstdint>
#include <vector>

#include "spacemesh/meshing/space_mesh.h"

namespace spacemesh::cgal {

// Exact orientation of each tet in the chart: +1 for the VTK convention (det[p1-p0,p2-p0,p3-p0]
// > 0), -1 for inverted, 0 for flat.
std::vector<int8_t> exact_tet_orientations(const std::vector<Vec3>& chart,
                                           const std::vector<Tet>& tets);
// The same for `count` tets from `tets`, written to `signs`: lets callers split the work.
void exact_tet_orientations(const std::vector<Vec3>& chart, const Tet* tets, size_t count,
                            int8_t* signs);

// Whether the triangles (indices into any vertex numbering) form a consistently oriented, vertex-
// and edge-manifold polygon mesh: PMP::is_polygon_soup_a_polygon_mesh, without building one.
bool is_polygon_mesh_soup(const std::vector<Tri>& faces);

}  // namespace spacemesh::cgal
