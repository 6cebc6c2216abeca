// A geodesic as a VTK XML polyline (.vtp) that ParaView draws over the mesh: points in chart
// coordinates, point data "embedding" (4 components, R^4) and "length" (geodesic length from the
// start). No VTK type appears here.
#pragma once

#include <string>
#include <vector>

#include "spacemesh/meshing/space_mesh.h"

namespace spacemesh {

struct GeodesicPolyline {
  std::vector<Vec3> chart;
  std::vector<Vec4> embedding;
  std::vector<double> length;
};

// Writes the polyline atomically. Throws Error naming the file on failure or on arrays of
// different sizes.
void write_path_vtp(const GeodesicPolyline& path, const std::string& file);

}  // namespace spacemesh
