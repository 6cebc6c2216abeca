// Internal to io: the checks a .vtu gets before VTK parses it, shared by the 3D reader
// (vtu_io.cpp, where they live) and the 2D one (vtu_2d_io.cpp).
#pragma once

#include <string>

namespace spacemesh::detail {

// Refuses, naming the file, what VTK would crash on or allocate without bound for: an element
// structure VTK does not expect, a DataArray of unknown type, counts larger than the file can
// hold, corrupt compressed-block counts (vtu_io.cpp, check_declared_sizes).
void check_vtu_before_parse(const std::string& path);

}  // namespace spacemesh::detail
