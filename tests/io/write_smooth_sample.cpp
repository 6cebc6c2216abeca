// Writes a small curved mesh with exact vertex normals and Jacobians (and one vertex without a
// smooth normal) to the .vtu named on the command line, for the independent meshio reader.
#include <cmath>
#include <exception>
#include <iostream>

#include "../meshing/test_meshes.h"
#include "spacemesh/io/vtu_io.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: write_smooth_sample OUT.vtu\n";
    return 2;
  }
  try {
    spacemesh::SpaceMesh mesh = spacemesh::testing::curved_graph_grid(4);
    mesh.vertex_normals[10].fill(NAN);
    for (spacemesh::Vec4& column : mesh.vertex_jacobians[10]) column.fill(NAN);
    spacemesh::write_vtu(mesh, argv[1]);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "write_smooth_sample: " << e.what() << "\n";
    return 1;
  }
}
