// The .bases file (docs/bases_format.md): a space-mesh's packed bases with the tets, boundary
// ids, chart and R^4 positions they came from, so the tracer can start without repacking.
#pragma once

#include <string>

#include "spacemesh/meshing/packed_bases.h"

namespace spacemesh {

// Written atomically (io/atomic_file.h).
void write_bases_file(const PackedMesh& packed, const std::string& path);
void write_bases_file(const SpaceMesh& mesh, const std::string& path);

// Reads and fully validates a .bases file; corrupt or truncated files throw Error naming the file.
PackedMesh read_bases_file(const std::string& path);

// What spacetrace can trace: a .bases file, or a .vtu space-mesh (bases packed on load), chosen
// by the file's extension.
PackedMesh load_tracer_mesh(const std::string& path);

}  // namespace spacemesh
