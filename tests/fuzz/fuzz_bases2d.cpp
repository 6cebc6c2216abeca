// Fuzzes the 2D .bases file (issue 16): parse_bases_2d's validation (magic, version, checksum,
// counts against the size, strings, the 2D checks, the stored neighbours and edge lengths, the
// version-2 smooth surface's normals and Jacobians), then, for an accepted file, the walker's
// set-up and a short walk from the first triangle's centroid with each geodesic model: along an
// R^3 tangent (every 2D mesh, with or without a chart, takes one) and, on a mesh with a chart,
// along a chart direction (the smooth launch reads the vertex Jacobians).
#include <string>

#include "spacemesh/io/bases_2d_file.h"
#include "spacemesh/meshing/space_mesh_2d.h"
#include "spacemesh/tracer/walker2d.h"
#include "spacemesh/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  spacemesh::SpaceMesh2D mesh;
  try {
    mesh = spacemesh::parse_bases_2d(bytes, "input.bases2d");
  } catch (const spacemesh::Error&) {
    return 0;
  }
  try {
    spacemesh::SurfaceWalker walker(mesh);
    walker.set_max_length(10);
    const spacemesh::SurfacePoint start{0, {1.0 / 3, 1.0 / 3, 1.0 / 3}};
    const auto& t = mesh.triangles[0];
    const spacemesh::Vec3 along = spacemesh::sub(mesh.embedding[t[1]], mesh.embedding[t[0]]);
    spacemesh::Vec2 centroid{0, 0};
    for (const int32_t v : t)
      for (int d = 0; d < 2; ++d) centroid[d] += mesh.chart[v][d] / 3;
    for (const auto model : {spacemesh::Geodesics2D::kFlat, spacemesh::Geodesics2D::kSmooth}) {
      walker.set_geodesics(model);
      walker.trace_embedded(start, along, 0.3, 2000);
      if (spacemesh::has_chart_2d(mesh)) walker.trace(centroid, {0.6, -0.8}, 2000);
    }
  } catch (const spacemesh::Error&) {
  }
  return 0;
}
