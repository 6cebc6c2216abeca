// Prism splits: the configuration table (our derivation of the dissertation's Table 3.2) and the
// global vertex-order rule that makes neighbouring prisms agree.
#include <algorithm>
#include <string>

#include "spacemesh/meshing/extrude.h"
#include "spacemesh/util/error.h"

namespace spacemesh {

std::array<int, 2> quad_diagonal(int quad, int bit) {
  const int a = quad, b = (quad + 1) % 3;  // bottom edge (a, b); a' = a + 3, b' = b + 3
  return bit == 0 ? std::array<int, 2>{a, b + 3} : std::array<int, 2>{b, a + 3};
}

int dompierre_configuration(const PrismVertices& prism) {
  int configuration = 0;
  for (int quad = 0; quad < 3; ++quad) {
    const int a = quad, b = (quad + 1) % 3;
    // The corners of the quad, opposite corners paired: (a, b') carry diagonal 0, (b, a') 1.
    const int32_t smallest_on_diagonal_0 = std::min(prism[a], prism[b + 3]);
    const int32_t smallest_on_diagonal_1 = std::min(prism[b], prism[a + 3]);
    if (smallest_on_diagonal_1 < smallest_on_diagonal_0) configuration |= 1 << quad;
  }
  return configuration;
}

std::array<std::array<int, 4>, 3> prism_split_local(int configuration) {
  // Derivation: in a valid configuration some vertex v carries two of the three diagonals. The
  // tet (v + the triangle not containing v) cuts off the opposite triangle; what is left is the
  // pyramid from v over the quad not containing v, which that quad's diagonal splits in two.
  // Each tet is listed so that it is positive when (v0 v1 v2 v3) is (the top lies on the side
  // the bottom triangle's right-hand normal points to). Rows are indexed by the configuration
  // q0 + 2 q1 + 4 q2; the comments write the bits q0 q1 q2 left to right, as Table 3.2 does.
  static constexpr int kTable[8][3][4] = {
      {{-1, -1, -1, -1}, {-1, -1, -1, -1}, {-1, -1, -1, -1}},  // 000: impossible
      {{1, 3, 4, 5}, {0, 1, 2, 3}, {1, 2, 3, 5}},  // 100 (q0 = 1): v1 carries 1-3 and 1-5
      {{0, 1, 2, 4}, {0, 2, 3, 4}, {2, 3, 4, 5}},  // 010: v4 carries 0-4 and 2-4
      {{2, 3, 4, 5}, {0, 1, 2, 3}, {1, 2, 3, 4}},  // 110: v2 carries 2-4 and 2-3
      {{0, 3, 4, 5}, {0, 1, 2, 5}, {0, 1, 5, 4}},  // 001: v0 carries 0-4 and 0-5
      {{1, 3, 4, 5}, {0, 1, 2, 5}, {0, 1, 5, 3}},  // 101: v1 carries 1-3 and 1-5
      {{0, 3, 4, 5}, {0, 1, 2, 4}, {0, 2, 5, 4}},  // 011: v0 carries 0-4 and 0-5
      {{-1, -1, -1, -1}, {-1, -1, -1, -1}, {-1, -1, -1, -1}},  // 111: impossible
  };
  if (configuration < 0 || configuration > 7)
    throw Error("prism split configuration must be in 0..7, got " + std::to_string(configuration));
  if (configuration == kImpossibleSplitLow || configuration == kImpossibleSplitHigh)
    throw Error("prism split configuration " + std::to_string(configuration) +
                " turns every quad diagonal the same way round the prism; no three tets fill it");
  std::array<std::array<int, 4>, 3> tets{};
  for (int t = 0; t < 3; ++t)
    for (int k = 0; k < 4; ++k) tets[t][k] = kTable[configuration][t][k];
  return tets;
}

}  // namespace spacemesh
