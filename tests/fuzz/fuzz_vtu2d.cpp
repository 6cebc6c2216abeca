// Fuzzes the 2D .vtu (issue 16): read_vtu_2d's validation after VTK's parse (the "dim" marker,
// points, triangles, "chart", "edge_boundary_id", the JSON metadata, the periods), then what
// spacemesh check and spacetrace do with an accepted file: every 2D check, and, for a mesh that
// passes them, the walker's set-up (frames, adjacency, the chart grid, the seams of a periodic
// chart), a located start and a short walk from the first triangle's centroid.
#include "fuzz_input_file.h"
#include "spacemesh/io/vtu_2d_io.h"
#include "spacemesh/meshing/space_mesh_2d.h"
#include "spacemesh/tracer/walker2d.h"
#include "spacemesh/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = spacemesh::fuzz::write_input("input.vtu", data, size);
  if (!spacemesh::is_vtu_2d(path)) return 0;
  spacemesh::SpaceMesh2D mesh;
  try {
    mesh = spacemesh::read_vtu_2d(path);
  } catch (const spacemesh::Error&) {
    return 0;
  }
  const spacemesh::Check2DReport report = spacemesh::check_space_mesh_2d(mesh);
  (void)report.summary();
  if (!report.passed()) return 0;
  try {
    const spacemesh::SurfaceWalker walker(mesh);
    const auto& t = mesh.triangles[0];
    spacemesh::Vec2 centroid{0, 0};
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 2; ++d)
        centroid[d] += spacemesh::unwrap_chart_2d(mesh, mesh.chart[t[k]], mesh.chart[t[0]])[d] / 3;
    walker.locate(centroid);
    walker.trace(centroid, {1, 0.3}, 2000);
  } catch (const spacemesh::Error&) {
  }
  return 0;
}
