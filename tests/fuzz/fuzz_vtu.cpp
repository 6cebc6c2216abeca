// Fuzzes the .vtu validation that follows VTK's parse: read_vtu (points, the "embedding" array,
// cell types, connectivity, boundary tags, metadata JSON, prism records), then what spacemesh
// check and spacetrace do with an accepted mesh: every check, the summary and the packed bases.
#include "fuzz_input_file.h"
#include "spacemesh/io/vtu_io.h"
#include "spacemesh/meshing/checks.h"
#include "spacemesh/meshing/mesh_info.h"
#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = spacemesh::fuzz::write_input("input.vtu", data, size);
  spacemesh::SpaceMesh mesh;
  try {
    mesh = spacemesh::read_vtu(path);
  } catch (const spacemesh::Error&) {
    return 0;
  }
  spacemesh::check_mesh(mesh);
  spacemesh::mesh_info(mesh);
  try {
    spacemesh::pack_bases(mesh);
  } catch (const spacemesh::Error&) {
  }
  return 0;
}
