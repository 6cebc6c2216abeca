// The 2D .bases file (docs/spaces_2d.md, "The 2D .bases file"): a 2D space-mesh with what the 2D
// walk needs precomputed, each triangle's neighbours and R^3 edge lengths (its metric), so that a
// reader has the walk's adjacency without rebuilding it, and (version 2) the smooth surface's
// vertex normals and Jacobians that the smooth geodesics and launch use, as the 2D .vtu has them.
// Its own magic number ("SMBAS2D"), so the 3D reader refuses it by name and the reverse.
#pragma once

#include <string>

#include "spacemesh/meshing/space_mesh_2d.h"

namespace spacemesh {

// Written atomically (io/atomic_file.h), as version 2, with the smooth-surface records where the
// mesh has normals and Jacobians. Throws Error for a mesh that is not a manifold, consistently
// oriented triangulation (its neighbours are undefined), or that has normals or Jacobians for
// only some vertices.
void write_bases_2d(const SpaceMesh2D& mesh, const std::string& path);

// Reads and fully validates a 2D .bases file: every count against the file's size before
// anything is allocated, a checksum over the whole file, indices in range, the neighbours and
// edge lengths against those recomputed from the triangles and the embedding, the normals unit and
// orthogonal to the Jacobians (or the NaN markers of "none"). A version-1 file has no normals: the
// mesh comes back without them, as from an older .vtu. A corrupt,
// truncated or foreign file throws Error naming the file and what is wrong.
SpaceMesh2D read_bases_2d(const std::string& path);

// The same from the file's bytes in memory (`name` names it in messages): what read_bases_2d does
// after reading the file, and what a fuzzer calls.
SpaceMesh2D parse_bases_2d(const std::string& bytes, const std::string& name);

// Whether the file starts with the 2D .bases magic number (false for a missing file).
bool is_bases_2d(const std::string& path);

// Whether `bytes` (a file's contents, or its first bytes) start with that magic number: how the
// 3D .bases reader tells a 2D file apart and says so by name.
bool starts_with_bases_2d_magic(const std::string& bytes);

}  // namespace spacemesh
