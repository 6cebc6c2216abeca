// Space-meshes as VTK XML unstructured grids (.vtu) and their boundaries as poly data (.vtp).
// Layout (see README "File layout of the .vtu"):
//   points            chart coordinates
//   cells             VTK_TETRA, positively oriented
//   point data        "embedding" (4 comps), "w", and where the mesh has them "normal"
//                     (4 comps) and "jacobian" (12 comps: J_x, then J_y, then J_z), all-NaN
//                     for a vertex without a smooth normal
//   cell data         "radius_edge_ratio", "min_dihedral_deg" (in R^4),
//                     "face_boundary_id" (4 comps: boundary id of local face f, or -1),
//                     "prism_id" (only for meshes built from prisms),
//                     "glued_neighbor" (4 comps; glued meshes only, docs/gluing.md)
//   point data (glued meshes only) "glued_vertex": each point's gluing representative
//   field data        "space", "parameters" (JSON), "options" (JSON), "spec" (TOML),
//                     "boundary_names", "prism_vertices" (only for prism meshes)
#pragma once

#include <functional>
#include <string>

#include "spacemesh/meshing/space_mesh.h"

namespace spacemesh {

struct VtuWriteOptions {
  bool compress = false;      // zlib-compress the appended data
  bool write_quality = true;  // cell data quality arrays
  // Told the stage ("building arrays", then "writing" with the fraction VTK has written, 0..1)
  // as the write goes; optional.
  std::function<void(const std::string& stage, double fraction)> progress;
};

void write_vtu(const SpaceMesh& mesh, const std::string& path, const VtuWriteOptions& options = {});

// Reads and validates a .vtu written by write_vtu (or any tetrahedral .vtu with an "embedding"
// array). Throws Error naming the file and what is wrong. Recomputes neighbours.
SpaceMesh read_vtu(const std::string& path);
// As above, telling `progress` how much of the file VTK has parsed (0..1) as it goes.
SpaceMesh read_vtu(const std::string& path, const std::function<void(double)>& progress);

// Boundary triangles with cell data "boundary_id" and field data "boundary_names"; points are
// chart coordinates with point data "embedding".
void write_boundary_vtp(const SpaceMesh& mesh, const std::string& path);

}  // namespace spacemesh
