// The eight quad-diagonal configurations of a prism, and the global vertex-order rule.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

#include "spacemesh/meshing/extrude.h"
#include "spacemesh/util/error.h"

namespace spacemesh {
namespace {

using Points = std::array<Vec3, 6>;

double det6(const Points& p, const std::array<int, 4>& t) {  // 6 x signed volume
  const Vec3 &o = p[t[0]], &a = p[t[1]], &b = p[t[2]], &c = p[t[3]];
  const double u[3] = {a[0] - o[0], a[1] - o[1], a[2] - o[2]};
  const double v[3] = {b[0] - o[0], b[1] - o[1], b[2] - o[2]};
  const double w[3] = {c[0] - o[0], c[1] - o[1], c[2] - o[2]};
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
         u[2] * (v[0] * w[1] - v[1] * w[0]);
}

bool has_edge(const std::array<int, 4>& t, int a, int b) {
  return std::count(t.begin(), t.end(), a) && std::count(t.begin(), t.end(), b);
}

// A right prism over the triangle (0,0,0) (2,0,0) (0,2,0), height 3: volume exactly 6.
const Points kRightPrism = {{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 3}, {2, 0, 3}, {0, 2, 3}}};

// A frustum: the bottom triangle shrunk by 1/2 toward the point (1, 1, 4), top at z = 2. Its
// quads are planar trapezoids; volume h/3 (A1 + A2 + sqrt(A1 A2)).
Points frustum() {
  const Vec3 bottom[3] = {{0, 0, 0}, {3, 0, 0}, {0.5, 2, 0}};
  const Vec3 apex = {1, 1, 4};
  Points p;
  for (int i = 0; i < 3; ++i) {
    p[i] = bottom[i];
    for (int c = 0; c < 3; ++c) p[i + 3][c] = (bottom[i][c] + apex[c]) / 2;
  }
  return p;
}

TEST(PrismSplit, ImpossibleConfigurationsAreRejected) {
  EXPECT_THROW(prism_split_local(0), Error);
  EXPECT_THROW(prism_split_local(7), Error);
  EXPECT_THROW(prism_split_local(8), Error);
  EXPECT_THROW(prism_split_local(-1), Error);
}

TEST(PrismSplit, SixConfigurationsGiveThreePositiveTetsFillingTheRightPrism) {
  for (int c = 1; c <= 6; ++c) {
    SCOPED_TRACE("configuration " + std::to_string(c));
    double sum = 0;
    for (const auto& t : prism_split_local(c)) {
      const double d = det6(kRightPrism, t);
      EXPECT_GT(d, 0);
      sum += d;
    }
    // Integer coordinates: the determinants are exact, so the sum must be exactly 6 * 6.
    EXPECT_EQ(sum, 36.0);
  }
}

TEST(PrismSplit, SixConfigurationsFillAFrustumWithPlanarQuads) {
  const Points p = frustum();
  const double a1 = 0.5 * 3 * 2, a2 = a1 / 4, h = 2;
  const double volume = h / 3 * (a1 + a2 + std::sqrt(a1 * a2));
  for (int c = 1; c <= 6; ++c) {
    double sum = 0;
    for (const auto& t : prism_split_local(c)) {
      EXPECT_GT(det6(p, t), 0) << "configuration " << c;
      sum += det6(p, t) / 6;
    }
    EXPECT_NEAR(sum, volume, 1e-12 * volume) << "configuration " << c;
  }
}

TEST(PrismSplit, EachConfigurationUsesExactlyItsDiagonals) {
  for (int c = 1; c <= 6; ++c) {
    const auto tets = prism_split_local(c);
    for (int q = 0; q < 3; ++q) {
      const int bit = (c >> q) & 1;
      const auto chosen = quad_diagonal(q, bit);
      const auto other = quad_diagonal(q, 1 - bit);
      const bool uses_chosen = std::any_of(tets.begin(), tets.end(), [&](const auto& t) {
        return has_edge(t, chosen[0], chosen[1]);
      });
      const bool uses_other = std::any_of(
          tets.begin(), tets.end(), [&](const auto& t) { return has_edge(t, other[0], other[1]); });
      EXPECT_TRUE(uses_chosen) << "configuration " << c << " quad " << q;
      EXPECT_FALSE(uses_other) << "configuration " << c << " quad " << q;
    }
  }
}

TEST(PrismSplit, TetsMeetFaceToFaceAndExposeExactlyThePrismBoundary) {
  for (int c = 1; c <= 6; ++c) {
    std::map<std::set<int>, int> face_uses;
    for (const auto& t : prism_split_local(c))
      for (int skip = 0; skip < 4; ++skip) {
        std::set<int> face;
        for (int k = 0; k < 4; ++k)
          if (k != skip) face.insert(t[k]);
        ++face_uses[face];
      }
    // Expected boundary: both triangles and the two halves of every quad along its diagonal.
    std::set<std::set<int>> boundary = {{0, 1, 2}, {3, 4, 5}};
    for (int q = 0; q < 3; ++q) {
      const int a = q, b = (q + 1) % 3;
      const std::set<int> corners = {a, b, a + 3, b + 3};
      const auto d = quad_diagonal(q, (c >> q) & 1);
      for (int corner : corners)
        if (corner != d[0] && corner != d[1]) boundary.insert({d[0], d[1], corner});
    }
    size_t interior = 0;
    for (const auto& [face, uses] : face_uses) {
      if (boundary.count(face)) {
        EXPECT_EQ(uses, 1) << "configuration " << c;
      } else {
        EXPECT_EQ(uses, 2) << "configuration " << c;  // shared by two tets, never dangling
        ++interior;
      }
    }
    EXPECT_EQ(interior, 2u) << "configuration " << c;
    for (const auto& face : boundary) EXPECT_EQ(face_uses.count(face), 1u);
  }
}

TEST(DompierreRule, NeverPicksAnImpossibleConfigurationForAnyVertexOrder) {
  std::array<int32_t, 6> ids = {0, 1, 2, 3, 4, 5};
  std::set<int> seen;
  do {
    const int c = dompierre_configuration(ids);
    ASSERT_NE(c, kImpossibleSplitLow);
    ASSERT_NE(c, kImpossibleSplitHigh);
    seen.insert(c);
    // Every quad's diagonal passes through the quad's smallest id.
    for (int q = 0; q < 3; ++q) {
      const int a = q, b = (q + 1) % 3;
      const int32_t smallest = std::min({ids[a], ids[b], ids[a + 3], ids[b + 3]});
      const auto d = quad_diagonal(q, (c >> q) & 1);
      EXPECT_TRUE(ids[d[0]] == smallest || ids[d[1]] == smallest);
    }
  } while (std::next_permutation(ids.begin(), ids.end()));
  EXPECT_EQ(seen.size(), 6u);  // and every valid configuration occurs
}

TEST(DompierreRule, TwoPrismsSharingAQuadPickTheSameDiagonal) {
  // Prism A = (10 20 30 | 11 21 31); prism B = (20 10 40 | 21 11 41) shares the quad over edge
  // (10, 20), walked the other way round. Repeat with the shared ids made smallest in turn.
  for (int32_t low : {10, 20, 11, 21}) {
    auto relabel = [&](int32_t v) { return v == low ? 1 : v; };
    const PrismVertices a = {relabel(10), relabel(20), 30, relabel(11), relabel(21), 31};
    const PrismVertices b = {relabel(20), relabel(10), 40, relabel(21), relabel(11), 41};
    const auto da = quad_diagonal(0, dompierre_configuration(a) & 1);
    const auto db = quad_diagonal(0, dompierre_configuration(b) & 1);
    std::set<int32_t> ea = {a[da[0]], a[da[1]]}, eb = {b[db[0]], b[db[1]]};
    EXPECT_EQ(ea, eb) << "smallest shared id " << low;
  }
}

}  // namespace
}  // namespace spacemesh
