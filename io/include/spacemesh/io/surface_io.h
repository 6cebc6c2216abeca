// Surface import through OpenMesh (OFF, OBJ, STL, PLY).
#pragma once

#include <string>

#include "spacemesh/meshing/surface.h"

namespace spacemesh {

// Reads a triangle surface; polygons are fanned into triangles. Throws Error naming the file.
TriangleSurface read_surface(const std::string& path);

// Writes a surface (format from the extension), atomically.
void write_surface(const TriangleSurface& surface, const std::string& path);

}  // namespace spacemesh
