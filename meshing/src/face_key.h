// Internal: sorted vertex triples as hashable, sortable face keys.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "spacemesh/meshing/space_mesh.h"

namespace spacemesh {

struct FaceKey {
  int32_t a, b, c;  // ascending
  bool operator==(const FaceKey& o) const { return a == o.a && b == o.b && c == o.c; }
  bool operator<(const FaceKey& o) const {
    return a != o.a ? a < o.a : (b != o.b ? b < o.b : c < o.c);
  }
};

inline FaceKey make_face_key(int32_t x, int32_t y, int32_t z) {
  if (x > y) std::swap(x, y);
  if (y > z) std::swap(y, z);
  if (x > y) std::swap(x, y);
  return {x, y, z};
}

struct FaceKeyHash {
  size_t operator()(const FaceKey& k) const {
    uint64_t h = static_cast<uint64_t>(k.a) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<uint64_t>(k.b) + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
    h ^= static_cast<uint64_t>(k.c) + 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return static_cast<size_t>(h);
  }
};

struct FaceSlot {
  FaceKey key;
  int32_t tet;
  int32_t face;
  bool operator<(const FaceSlot& o) const { return key < o.key; }
};

// All 4n tet faces, sorted by key so that equal faces are adjacent.
inline std::vector<FaceSlot> sorted_face_slots(const std::vector<Tet>& tets) {
  std::vector<FaceSlot> slots;
  slots.reserve(tets.size() * 4);
  for (size_t t = 0; t < tets.size(); ++t)
    for (int f = 0; f < 4; ++f) {
      const Tet& v = tets[t];
      slots.push_back({make_face_key(v[kTetFaceVertices[f][0]], v[kTetFaceVertices[f][1]],
                                     v[kTetFaceVertices[f][2]]),
                       static_cast<int32_t>(t), f});
    }
  std::sort(slots.begin(), slots.end());
  return slots;
}

}  // namespace spacemesh
