// The .bases file (docs/bases_format.md): a space-mesh's packed bases with the tets, boundary
// ids, chart and R^4 positions they came from, so the tracer can start without repacking.
#pragma once

#include <functional>
#include <string>

#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/util/error.h"

namespace spacemesh {

// Written atomically (io/atomic_file.h).
void write_bases_file(const PackedMesh& packed, const std::string& path);
void write_bases_file(const SpaceMesh& mesh, const std::string& path);

// Reads and fully validates a .bases file; corrupt or truncated files throw Error naming the file.
PackedMesh read_bases_file(const std::string& path);

// Whether the file starts with the (3D) .bases magic number (false for a missing file): how the
// 2D commands tell a 3D .bases file apart and say so by name.
bool is_bases_3d(const std::string& path);

// How far a load has got: its stage ("reading", "validating", "packing", "checking") and the
// fraction of that stage done (0..1), or -1 where the stage cannot tell. Called on the loading
// thread, often: the caller decides what to print and when.
using LoadProgress = std::function<void(const std::string& stage, double fraction)>;

// As read_bases_file(path), telling `progress` how far it is.
PackedMesh read_bases_file(const std::string& path, const LoadProgress& progress);
// As write_bases_file(packed, path), telling `progress` each stage (validating, encoding,
// assembling, checksumming, writing) with the fraction done where the stage can tell.
void write_bases_file(const PackedMesh& packed, const std::string& path,
                      const LoadProgress& progress);

struct TracerMeshOptions {
  // Run spacemesh's checks (meshing/checks.h, as `spacemesh check` does) on the loaded mesh: a
  // mesh they reject (tets negatively oriented, an open or untagged boundary, a vertex link that
  // is not a ball...) would be traced without a word, into a wrong picture.
  bool check = false;
  LoadProgress progress;  // optional
};

// Thrown by load_tracer_mesh when the mesh was read but fails its checks; the message names the
// file and every failed check with its first offenders.
class MeshCheckFailed : public Error {
 public:
  using Error::Error;
};

// What spacetrace can trace: a .bases file, or a .vtu space-mesh (bases packed on load), chosen
// by the file's extension; checked first with options.check.
PackedMesh load_tracer_mesh(const std::string& path, const TracerMeshOptions& options = {});

// The space-mesh that a packed mesh was made from, as far as the checks need it: vertices, tets,
// their neighbours (from the cpair links) and the tagged boundary faces. No prism records.
SpaceMesh unpack_space_mesh(const PackedMesh& packed);

}  // namespace spacemesh
