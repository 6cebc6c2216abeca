// Shared helpers for tracer tests: R^4 vectors of barycentric directions, conversions between
// base slots, and distances.
#pragma once

#include <array>
#include <cmath>
#include <cstring>
#include <vector>

#include "spacemesh/meshing/packed_bases.h"
#include "walk_host.h"

namespace spacemesh::test {

using Bary = std::array<double, 3>;

inline std::vector<kernel_double::sm_base> double_bases(const PackedMesh& mesh) {
  return make_kernel_bases<kernel_double::sm_base>(mesh.bases);
}

inline kernel_double::sm_vec3 to_vec(const Bary& b) {
  return {b[0], b[1], b[2]};
}
inline Bary to_bary(const kernel_double::sm_vec3& v) {
  return {v.u, v.v, v.w};
}

// The R^4 vector of a barycentric direction: du (b-a) + dv (c-a) + dw (e-a).
inline Vec4 r4_direction(const PackedMesh& mesh, int32_t base, const Bary& d) {
  const Vec4 origin = embedding_point(mesh, base, {0, 0, 0});
  const Vec4 moved = embedding_point(mesh, base, d);
  return {moved[0] - origin[0], moved[1] - origin[1], moved[2] - origin[2], moved[3] - origin[3]};
}

// Per-local-vertex weights (sum 1 for points, 0 for directions) -> (u, v, w) of a base slot.
inline Bary weights_to_slot(const std::array<double, 4>& weights, int slot) {
  const BaseVertices v = base_vertices(slot);
  return {weights[v.b], weights[v.c], weights[v.e]};
}

inline double distance(const Vec4& a, const Vec4& b) {
  double s = 0;
  for (int c = 0; c < 4; ++c) s += (a[c] - b[c]) * (a[c] - b[c]);
  return std::sqrt(s);
}
inline double distance(const Vec3& a, const Vec3& b) {
  double s = 0;
  for (int c = 0; c < 3; ++c) s += (a[c] - b[c]) * (a[c] - b[c]);
  return std::sqrt(s);
}
inline double norm(const Vec4& a) {
  return distance(a, Vec4{0, 0, 0, 0});
}
inline double dot(const Vec4& a, const Vec4& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
}

}  // namespace spacemesh::test
