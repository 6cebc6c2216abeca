// Fuzzes surface import: OpenMesh's readers behind read_surface, then spacemesh's own checks of
// what they return (CGAL closedness, manifoldness, self-intersection) and, for a surface that
// passes, the interior point used as TetGen's hole marker. The first byte picks the format, since
// OpenMesh chooses its reader by the file extension.
#include "fuzz_input_file.h"
#include "spacemesh/io/surface_io.h"
#include "spacemesh/meshing/surface.h"
#include "spacemesh/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* const kExtensions[] = {"off", "obj", "stl", "ply"};
  const std::string name = std::string("input.") + kExtensions[data[0] % 4];
  const std::string path = spacemesh::fuzz::write_input(name, data + 1, size - 1);
  spacemesh::TriangleSurface surface;
  try {
    surface = spacemesh::read_surface(path);
  } catch (const spacemesh::Error&) {
    return 0;
  }
  // CGAL's self-intersection test is quadratic at worst; the fuzzer's inputs are small.
  const spacemesh::SurfaceReport report = spacemesh::check_surface(surface);
  report.describe();
  // A closed but degenerate surface (all of it flat, say) has no interior point: an Error that
  // generate reports, as it does every other rejection.
  try {
    if (report.ok()) spacemesh::interior_point(surface);
  } catch (const spacemesh::Error&) {
  }
  return 0;
}
