// Tet renumbering for memory locality (see reorder_tets_for_locality in space_mesh.h).
#include <algorithm>
#include <cmath>
#include <numeric>

#include "spacemesh/meshing/space_mesh.h"

namespace spacemesh {
namespace {

// Spreads the low 21 bits of x so that two zero bits follow each: the per-axis step of a 3-D
// Morton code in 63 bits.
uint64_t spread_bits(uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

}  // namespace

std::vector<int32_t> reorder_tets_for_locality(SpaceMesh& mesh) {
  const size_t n = mesh.tets.size();
  std::vector<int32_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  if (n < 2) return order;

  std::vector<Vec3> centroid(n);
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (size_t t = 0; t < n; ++t) {
    for (int c = 0; c < 3; ++c) {
      double sum = 0;
      for (int k = 0; k < 4; ++k) sum += mesh.chart[mesh.tets[t][k]][c];
      centroid[t][c] = sum / 4;
      lo[c] = std::min(lo[c], centroid[t][c]);
      hi[c] = std::max(hi[c], centroid[t][c]);
    }
  }
  // One scale for all three axes keeps the curve's cells cubes in the chart.
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-300});
  const double cells = static_cast<double>((1 << 21) - 1);
  std::vector<uint64_t> code(n);
  for (size_t t = 0; t < n; ++t) {
    uint64_t key = 0;
    for (int c = 0; c < 3; ++c) {
      const double s = std::clamp((centroid[t][c] - lo[c]) / extent, 0.0, 1.0) * cells;
      key |= spread_bits(static_cast<uint64_t>(s)) << c;
    }
    code[t] = key;
  }
  // Stable, so that equal codes (tets of one prism, say) keep their relative order.
  std::stable_sort(order.begin(), order.end(),
                   [&](int32_t a, int32_t b) { return code[a] < code[b]; });

  std::vector<int32_t> new_index(n);
  for (size_t t = 0; t < n; ++t) new_index[order[t]] = static_cast<int32_t>(t);
  auto permuted = [&](const auto& per_tet) {
    std::remove_cv_t<std::remove_reference_t<decltype(per_tet)>> out(n);
    for (size_t t = 0; t < n; ++t) out[t] = per_tet[order[t]];
    return out;
  };
  mesh.tets = permuted(mesh.tets);
  if (mesh.neighbors.size() == n) {
    mesh.neighbors = permuted(mesh.neighbors);
    for (Tet& nb : mesh.neighbors)
      for (int32_t& t : nb)
        if (t >= 0 && static_cast<size_t>(t) < n) t = new_index[t];
  }
  for (BoundaryFace& f : mesh.boundary_faces)
    if (f.tet >= 0 && static_cast<size_t>(f.tet) < n) f.tet = new_index[f.tet];
  // Boundary faces in tet order too, as rebuild_boundary_faces lists them.
  std::stable_sort(mesh.boundary_faces.begin(), mesh.boundary_faces.end(),
                   [](const BoundaryFace& a, const BoundaryFace& b) {
                     return a.tet != b.tet ? a.tet < b.tet : a.local_face < b.local_face;
                   });
  if (mesh.prisms.tet_prism.size() == n) mesh.prisms.tet_prism = permuted(mesh.prisms.tet_prism);
  if (mesh.edge_lengths.size() == n) mesh.edge_lengths = permuted(mesh.edge_lengths);
  return order;
}

}  // namespace spacemesh
