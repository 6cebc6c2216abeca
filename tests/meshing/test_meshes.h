// Small hand-built meshes for the check tests.
#pragma once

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

}  // namespace spacemesh::testing
