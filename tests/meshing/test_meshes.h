// Small hand-built meshes for the check tests.
#pragma once

#include <cmath>

#include "spacemesh/meshing/space_mesh.h"

namespace spacemesh::testing {

// A structured n^3 grid of the unit cube, 6 positive tets per cell, w = 0, boundary "outer".
inline SpaceMesh cube_grid(int n) {
  SpaceMesh m;
  auto id = [n](int i, int j, int k) {
    return static_cast<int32_t>((i * (n + 1) + j) * (n + 1) + k);
  };
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= n; ++k) {
        m.chart.push_back({double(i) / n, double(j) / n, double(k) / n});
        m.embedding.push_back({double(i) / n, double(j) / n, double(k) / n, 0.0});
      }
  // Kuhn subdivision: the six tets along the main diagonal of each cell.
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (const auto& p : perms) {
          int c[3] = {i, j, k};
          Tet t;
          t[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[p[s]];
            t[s + 1] = id(c[0], c[1], c[2]);
          }
          m.tets.push_back(t);
        }
  orient_tets_positively(m);
  compute_neighbors(m);
  m.boundary_names = {"outer"};
  rebuild_boundary_faces(m, 0);
  return m;
}

// cube_grid(n) lifted onto the graph w = f(x, y, z) = 0.3 sin(2x) cos(y) + 0.2 z^2, with the
// exact vertex normals n = (-grad f, 1) / sqrt(1 + |grad f|^2) and Jacobians
// (e_x + f_x e_w, e_y + f_y e_w, e_z + f_z e_w), written out from f's derivatives.
inline SpaceMesh curved_graph_grid(int n) {
  SpaceMesh m = cube_grid(n);
  m.vertex_normals.resize(m.chart.size());
  m.vertex_jacobians.resize(m.chart.size());
  for (size_t v = 0; v < m.chart.size(); ++v) {
    const double x = m.chart[v][0], y = m.chart[v][1], z = m.chart[v][2];
    m.embedding[v][3] = 0.3 * std::sin(2 * x) * std::cos(y) + 0.2 * z * z;
    const double grad[3] = {0.6 * std::cos(2 * x) * std::cos(y),
                            -0.3 * std::sin(2 * x) * std::sin(y), 0.4 * z};
    const double length = std::sqrt(1 + grad[0] * grad[0] + grad[1] * grad[1] + grad[2] * grad[2]);
    m.vertex_normals[v] = {-grad[0] / length, -grad[1] / length, -grad[2] / length, 1 / length};
    for (int axis = 0; axis < 3; ++axis) {
      Vec4 column{0, 0, 0, grad[axis]};
      column[axis] = 1;
      m.vertex_jacobians[v][axis] = column;
    }
  }
  return m;
}

}  // namespace spacemesh::testing
