// 2D space-meshes as VTK XML unstructured grids (.vtu), and geodesic fans on them (.vtp).
// Layout of a 2D .vtu:
//   points       the R^3 embedding (so ParaView shows the surface itself)
//   cells        VTK_TRIANGLE, counter-clockwise in the chart
//   point data   "chart" (2 components)
//   cell data    "edge_boundary_id" (3 components: boundary id of edge e, from vertex e to
//                vertex e + 1, or -1)
//   field data   "dim" (Int32, the value 2: what tells a 2D file from a 3D one), "space",
//                "parameters" (JSON), "boundary_names" (JSON), "max_edge"
#pragma once

#include <string>
#include <vector>

#include "spacemesh/meshing/space_mesh_2d.h"

namespace spacemesh {

void write_vtu_2d(const SpaceMesh2D& mesh, const std::string& path);

// Reads and validates a 2D .vtu (as written by write_vtu_2d). Throws Error naming the file and
// what is wrong; a 3D space-mesh is refused with a message that says so.
SpaceMesh2D read_vtu_2d(const std::string& path);

// Whether `path` looks like a 2D space-mesh: a VTK XML file whose header declares the field data
// array "dim" (read_vtu_2d then checks its value). Reads only the XML header; false for a file
// that is missing or is not VTK XML (the 3D reader then reports what is wrong with it).
bool is_vtu_2d(const std::string& path);

// Geodesics on a 2D space as polylines at their R^3 positions, with point data "chart"
// (2 components), "length" (from the start) and "ray_id".
struct SurfacePolyline {
  std::vector<Vec3> embedding;
  std::vector<Vec2> chart;
  std::vector<double> length;
};
void write_polylines_2d(const std::vector<SurfacePolyline>& lines, const std::string& path);

}  // namespace spacemesh
