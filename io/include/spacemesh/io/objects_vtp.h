// A scene's objects as triangulated surfaces in a VTK XML PolyData file (.vtp) that ParaView
// shows beside the space-mesh's .vtu: points in chart coordinates with their R^4 embedding as
// point data, and per triangle the object's index and colour as cell data. No VTK type here.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "spacemesh/util/vec.h"

namespace spacemesh {

struct ObjectSurfaces {
  std::vector<Vec3> chart;                        // per point
  std::vector<Vec4> embedding;                    // per point; NaN where outside the space
  std::vector<std::array<int32_t, 3>> triangles;  // point indices
  std::vector<int32_t> object;                    // per triangle: the object's index in the scene
  std::vector<Vec3> color;                        // per object, linear RGB in [0, 1]
  std::vector<std::string> names;                 // per object
};

// Writes point data "embedding" (4 components), cell data "object" (int) and "color" (RGB bytes,
// shown as is with ParaView's Map Scalars off), and field data "object_names", atomically.
// Throws Error naming the file on failure or on arrays of mismatched sizes.
void write_objects_vtp(const ObjectSurfaces& surfaces, const std::string& file);

}  // namespace spacemesh
