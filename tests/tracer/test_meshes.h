// Hand-built space-meshes for tracer tests: structured grids of boxes split into six tets per
// cell (Kuhn triangulation, conforming across cells), with any embedding into R^4.
#pragma once

#include <array>
#include <functional>
#include <random>

#include "spacemesh/meshing/space_mesh.h"

namespace spacemesh::test {

using EmbeddingFn = std::function<Vec4(const Vec3&)>;

inline Vec4 flat_embedding(const Vec3& p) {
  return {p[0], p[1], p[2], 0.0};
}

// A box [lower, upper] cut into cells[0] x cells[1] x cells[2] cells, every cell into 6 tets
// around its main diagonal; boundary faces get boundary 0, named "outer".
inline SpaceMesh grid_mesh(const Vec3& lower, const Vec3& upper, const std::array<int, 3>& cells,
                           const EmbeddingFn& embed = flat_embedding) {
  SpaceMesh mesh;
  auto index = [&](int x, int y, int z) {
    return static_cast<int32_t>((z * (cells[1] + 1) + y) * (cells[0] + 1) + x);
  };
  for (int z = 0; z <= cells[2]; ++z)
    for (int y = 0; y <= cells[1]; ++y)
      for (int x = 0; x <= cells[0]; ++x) {
        const int at[3] = {x, y, z};
        Vec3 p{};
        for (int c = 0; c < 3; ++c) p[c] = lower[c] + (upper[c] - lower[c]) * at[c] / cells[c];
        mesh.chart.push_back(p);
        mesh.embedding.push_back(embed(p));
      }
  const int permutations[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int z = 0; z < cells[2]; ++z)
    for (int y = 0; y < cells[1]; ++y)
      for (int x = 0; x < cells[0]; ++x)
        for (const auto& perm : permutations) {
          int at[3] = {x, y, z};
          Tet tet{};
          tet[0] = index(at[0], at[1], at[2]);
          for (int step = 0; step < 3; ++step) {
            ++at[perm[step]];
            tet[step + 1] = index(at[0], at[1], at[2]);
          }
          mesh.tets.push_back(tet);
        }
  orient_tets_positively(mesh);
  compute_neighbors(mesh);
  rebuild_boundary_faces(mesh, 0);
  mesh.boundary_names = {"outer"};
  return mesh;
}

// A gently curved graph embedding w = f(x, y, z), for tests that need real curvature.
inline Vec4 bumpy_embedding(const Vec3& p) {
  return {p[0], p[1], p[2],
          0.3 * std::sin(1.3 * p[0] + 0.4) * std::cos(0.9 * p[1]) + 0.2 * p[2] * p[2]};
}

// The flat box moved into a generic 3-plane of R^4 by a rotation: still flat, but w != 0.
inline Vec4 rotated_flat_embedding(const Vec3& p) {
  const double c1 = std::cos(0.7), s1 = std::sin(0.7), c2 = std::cos(-0.4), s2 = std::sin(-0.4);
  // rotate in the (x, w) plane, then in the (y, w) plane
  const double x = c1 * p[0], w1 = s1 * p[0];
  const double y = c2 * p[1] - s2 * w1, w = s2 * p[1] + c2 * w1;
  return {x + 0.25, y - 0.5, p[2], w + 1.0};
}

}  // namespace spacemesh::test
