// Host-compiled unit tests of the shared walk kernel (tracer/kernels/walk.h, double instance).
#include <gtest/gtest.h>

#include <random>

#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/error.h"
#include "test_meshes.h"
#include "tracer_test_util.h"

namespace spacemesh::test {
namespace {

namespace K = kernel_double;

// One tet with a generic position in R^4 (not in any coordinate 3-plane).
SpaceMesh single_tet() {
  SpaceMesh mesh;
  mesh.chart = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.embedding = {
      {0.1, -0.2, 0.3, 0.0}, {1.2, 0.1, 0.2, 0.4}, {0.3, 0.9, -0.1, 0.2}, {0.0, 0.2, 1.1, -0.3}};
  mesh.tets = {{0, 1, 2, 3}};
  compute_neighbors(mesh);
  rebuild_boundary_faces(mesh, 0);
  mesh.boundary_names = {"outer"};
  return mesh;
}

TEST(WalkKernel, FramesReproduceTheSixR4EdgeLengths) {
  const PackedMesh mesh = pack_bases(single_tet());
  for (int slot = 0; slot < kBasesPerTet; ++slot) {
    const PackedBase& b = mesh.bases[slot];
    const BaseVertices v = base_vertices(slot);
    const auto& e = mesh.embedding;
    const double pa[3] = {0, 0, 0}, pb[3] = {b.d, 0, 0}, pc[3] = {b.g, b.h, 0},
                 pe[3] = {b.i, b.j, b.k};
    auto local = [](const double* x, const double* y) {
      return std::sqrt((x[0] - y[0]) * (x[0] - y[0]) + (x[1] - y[1]) * (x[1] - y[1]) +
                       (x[2] - y[2]) * (x[2] - y[2]));
    };
    EXPECT_NEAR(local(pa, pb), distance(e[v.a], e[v.b]), 1e-12);
    EXPECT_NEAR(local(pa, pc), distance(e[v.a], e[v.c]), 1e-12);
    EXPECT_NEAR(local(pa, pe), distance(e[v.a], e[v.e]), 1e-12);
    EXPECT_NEAR(local(pb, pc), distance(e[v.b], e[v.c]), 1e-12);
    EXPECT_NEAR(local(pb, pe), distance(e[v.b], e[v.e]), 1e-12);
    EXPECT_NEAR(local(pc, pe), distance(e[v.c], e[v.e]), 1e-12);
    EXPECT_GT(b.h, 0);
    EXPECT_GT(b.k, 0);
  }
}

TEST(WalkKernel, CartesianAndBarycentricAreInverse) {
  const PackedMesh mesh = pack_bases(single_tet());
  const auto bases = double_bases(mesh);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> any(-2, 2);
  for (const auto& b : bases)
    for (int n = 0; n < 20; ++n) {
      const K::sm_vec3 x{any(rng), any(rng), any(rng)};
      const K::sm_vec3 back = K::sm_to_cartesian(&b, K::sm_to_barycentric(&b, x));
      EXPECT_NEAR(back.u, x.u, 1e-12);
      EXPECT_NEAR(back.v, x.v, 1e-12);
      EXPECT_NEAR(back.w, x.w, 1e-12);
    }
}

TEST(WalkKernel, SingleTetExitsThroughTheFaceItAimsAt) {
  const PackedMesh mesh = pack_bases(single_tet());
  auto walker = make_cpu_walker(mesh, Precision::kDouble, 1);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.05, 1.0);
  for (int face = 0; face < 4; ++face)
    for (int trial = 0; trial < 10; ++trial) {
      // A random interior start and a random target point inside face `face`.
      std::array<double, 4> start{}, target{};
      double start_sum = 0, target_sum = 0;
      for (int n = 0; n < 4; ++n) {
        start_sum += start[n] = unit(rng);
        target_sum += target[n] = n == face ? 0.0 : unit(rng);
      }
      for (int n = 0; n < 4; ++n) {
        start[n] /= start_sum;
        target[n] /= target_sum;
      }
      std::array<double, 4> delta{};
      for (int n = 0; n < 4; ++n) delta[n] = target[n] - start[n];
      for (int slot = 0; slot < kBasesPerTet; ++slot) {
        RayStart ray;
        ray.base = slot;
        ray.position = weights_to_slot(start, slot);
        ray.direction = weights_to_slot(delta, slot);
        const RayHit hit = walker->walk({ray}, 10)[0];
        ASSERT_EQ(hit.status, RayStatus::kBoundary);
        EXPECT_EQ(hit.base / 3, face) << "slot " << slot;
        EXPECT_EQ(hit.crossings, 0);
        EXPECT_EQ(hit.steps, 1);
        const Vec4 expected = embedding_point(mesh, face * 3, weights_to_slot(target, face * 3));
        EXPECT_LT(distance(embedding_point(mesh, hit.base, hit.position), expected), 1e-12);
        // The direction spans exactly start -> target, so the length is their R^4 distance.
        const Vec4 from = embedding_point(mesh, slot, ray.position);
        EXPECT_NEAR(hit.length, distance(from, expected), 1e-12);
      }
    }
}

// Applies rotation `op` (0 next, 1 prev, 2 pair) to a ray state in place.
void rotate(const std::vector<K::sm_base>& bases, int op, int32_t& base, Bary& p, Bary& d) {
  (void)bases;
  if (op == 0) {
    p = to_bary(K::sm_position_to_next(to_vec(p)));
    d = to_bary(K::sm_direction_to_next(to_vec(d)));
    base = K::sm_next(base);
  } else if (op == 1) {
    p = to_bary(K::sm_position_to_prev(to_vec(p)));
    d = to_bary(K::sm_direction_to_prev(to_vec(d)));
    base = K::sm_prev(base);
  } else {
    p = to_bary(K::sm_position_to_pair(to_vec(p)));
    d = to_bary(K::sm_direction_to_pair(to_vec(d)));
    base = K::sm_pair(base);
  }
}

// The kernel implies next, prev and pair from the slot (walk.h); they must be exactly the links
// pack_bases stores, in every tet, and the exit table their compositions.
TEST(WalkKernel, SlotTablesMatchThePackedLinks) {
  const PackedMesh mesh = pack_bases(grid_mesh({0, 0, 0}, {2, 1, 1}, {2, 1, 1}));
  ASSERT_EQ(mesh.bases.size(), 12u * 12u);
  for (int32_t n = 0; n < static_cast<int32_t>(mesh.bases.size()); ++n) {
    const PackedBase& b = mesh.bases[n];
    EXPECT_EQ(K::sm_next(n), b.next) << "base " << n;
    EXPECT_EQ(K::sm_prev(n), b.prev) << "base " << n;
    EXPECT_EQ(K::sm_pair(n), b.pair) << "base " << n;
    const int slot = n % kBasesPerTet, first = n - slot;
    EXPECT_EQ(first + K::sm_exit_slot[4 * slot + SM_EXIT_BASE], n);
    EXPECT_EQ(first + K::sm_exit_slot[4 * slot + SM_EXIT_PAIR], b.pair);
    EXPECT_EQ(first + K::sm_exit_slot[4 * slot + SM_EXIT_PREV_PAIR], mesh.bases[b.prev].pair);
    EXPECT_EQ(first + K::sm_exit_slot[4 * slot + SM_EXIT_NEXT_PAIR], mesh.bases[b.next].pair);
  }
  // meshing states the same tables without the kernel (packed_bases.h's slot_links).
  for (int slot = 0; slot < kBasesPerTet; ++slot) {
    const SlotLinks links = slot_links(slot);
    EXPECT_EQ(links.next, K::sm_slot_next[slot]) << "slot " << slot;
    EXPECT_EQ(links.prev, K::sm_slot_prev[slot]) << "slot " << slot;
    EXPECT_EQ(links.pair, K::sm_slot_pair[slot]) << "slot " << slot;
  }
  EXPECT_THROW(slot_links(kBasesPerTet), Error);
}

// The precomputed reciprocals and apex-height ratio are what the division-free passage assumes.
TEST(WalkKernel, KernelRecordsHoldReciprocalsAndTheApexRatio) {
  const PackedMesh mesh = pack_bases(grid_mesh({0, 0, 0}, {2, 2, 2}, {2, 2, 2}, bumpy_embedding));
  const auto bases = double_bases(mesh);
  for (size_t n = 0; n < bases.size(); ++n) {
    EXPECT_DOUBLE_EQ(bases[n].inv_d * mesh.bases[n].d, 1.0);
    EXPECT_DOUBLE_EQ(bases[n].inv_h * mesh.bases[n].h, 1.0);
    const int32_t c = mesh.bases[n].cpair;
    if (c < 0)
      EXPECT_EQ(bases[n].k_ratio, 0.0);
    else
      EXPECT_DOUBLE_EQ(bases[n].k_ratio, mesh.bases[n].k / mesh.bases[c].k);
  }
}

TEST(WalkKernel, RotationsComposeToTheIdentity) {
  const PackedMesh mesh = pack_bases(single_tet());
  const auto bases = double_bases(mesh);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> any(-1, 1);
  const std::vector<std::vector<int>> cycles = {
      {0, 0, 0}, {1, 1, 1}, {0, 1}, {1, 0}, {2, 2}, {1, 2, 1, 2, 1, 2}, {0, 2, 0, 2, 0, 2}};
  for (int slot = 0; slot < kBasesPerTet; ++slot)
    for (const auto& cycle : cycles) {
      const Bary p0{any(rng), any(rng), any(rng)}, d0{any(rng), any(rng), any(rng)};
      int32_t base = slot;
      Bary p = p0, d = d0;
      for (int op : cycle) rotate(bases, op, base, p, d);
      ASSERT_EQ(base, slot);
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(p[c], p0[c], 1e-14);
        EXPECT_NEAR(d[c], d0[c], 1e-14);
      }
    }
  // Random sequences: the R^4 point and vector never change, and the Cartesian norm (the walk's
  // length measure) agrees with the R^4 norm in every base; back at the start, all is as it was.
  for (int trial = 0; trial < 200; ++trial) {
    const int32_t start = trial % kBasesPerTet;
    const Bary p0{any(rng), any(rng), any(rng)}, d0{any(rng), any(rng), any(rng)};
    const Vec4 point = embedding_point(mesh, start, p0);
    const Vec4 vector = r4_direction(mesh, start, d0);
    int32_t base = start;
    Bary p = p0, d = d0;
    for (int step = 0; step < 30; ++step) {
      rotate(bases, static_cast<int>(rng() % 3), base, p, d);
      EXPECT_LT(distance(embedding_point(mesh, base, p), point), 1e-12);
      EXPECT_LT(distance(r4_direction(mesh, base, d), vector), 1e-12);
      EXPECT_NEAR(K::sm_cartesian_norm(&bases[base], to_vec(d)), norm(vector), 1e-12);
    }
    if (base == start) {
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(p[c], p0[c], 1e-12);
    }
  }
}

// Tangential and normal parts of an R^4 vector relative to a face (a, b, c) of `base`.
struct Split {
  Vec4 tangential, normal;
};
Split split_at_face(const PackedMesh& mesh, int32_t base, const Vec4& v) {
  const Vec4 e1 = r4_direction(mesh, base, {1, 0, 0});
  const Vec4 e2 = r4_direction(mesh, base, {0, 1, 0});
  // Gram-Schmidt on the face's edge vectors.
  const double n1 = norm(e1);
  Vec4 q1{}, q2{};
  for (int c = 0; c < 4; ++c) q1[c] = e1[c] / n1;
  const double proj = dot(e2, q1);
  for (int c = 0; c < 4; ++c) q2[c] = e2[c] - proj * q1[c];
  const double n2 = norm(q2);
  for (int c = 0; c < 4; ++c) q2[c] /= n2;
  Split s{};
  const double a = dot(v, q1), b = dot(v, q2);
  for (int c = 0; c < 4; ++c) {
    s.tangential[c] = a * q1[c] + b * q2[c];
    s.normal[c] = v[c] - s.tangential[c];
  }
  return s;
}

void check_passage(const SpaceMesh& space, bool same_hyperplane) {
  const PackedMesh mesh = pack_bases(space);
  const auto bases = double_bases(mesh);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> any(-1, 1), unit(0, 1);
  int checked = 0;
  for (int32_t h = 0; h < static_cast<int32_t>(bases.size()); h += 7) {
    const int32_t c = bases[h].cpair;
    if (c < 0) continue;
    Bary d{any(rng), any(rng), -0.1 - unit(rng)};  // heading out through the base face
    double u = unit(rng), v = unit(rng);
    if (u + v > 1) {
      u = 1 - u;
      v = 1 - v;
    }
    const Bary p{u, v, 0};
    const Bary p2 = to_bary(K::sm_position_passage(to_vec(p)));
    const Bary d2 = to_bary(K::sm_direction_passage(&bases[h], &bases[c], to_vec(d)));
    // The same point of the shared face, seen from both tets.
    EXPECT_LT(distance(embedding_point(mesh, h, p), embedding_point(mesh, c, p2)), 1e-12);
    EXPECT_GT(d2[2], 0) << "the ray must head into the new tet";
    const Vec4 before = r4_direction(mesh, h, d);
    const Vec4 after = r4_direction(mesh, c, d2);
    if (same_hyperplane) {
      EXPECT_LT(distance(before, after), 1e-12);
    } else {
      // The face is unfolded: the in-face part is untouched, the part normal to the face keeps
      // its length and still points away from the tet the ray left.
      const Split s1 = split_at_face(mesh, h, before), s2 = split_at_face(mesh, c, after);
      EXPECT_LT(distance(s1.tangential, s2.tangential), 1e-12);
      EXPECT_NEAR(norm(s1.normal), norm(s2.normal), 1e-12);
      const Vec4 apex_h = r4_direction(mesh, h, {0, 0, 1});
      const Vec4 apex_c = r4_direction(mesh, c, {0, 0, 1});
      EXPECT_LT(dot(s1.normal, apex_h), 0);
      EXPECT_GT(dot(s2.normal, apex_c), 0);
    }
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

TEST(WalkKernel, PassagePreservesTheR4DirectionInFlatSpace) {
  check_passage(grid_mesh({0, 0, 0}, {1, 1, 1}, {3, 3, 3}, rotated_flat_embedding), true);
}

TEST(WalkKernel, PassageUnfoldsTheDirectionAcrossCurvedFaces) {
  check_passage(grid_mesh({-1, -1, -1}, {1, 1, 1}, {3, 3, 3}, bumpy_embedding), false);
}

TEST(WalkKernel, BarycentricCoordinatesStayInTheSimplex) {
  const SpaceMesh space = grid_mesh({-1, -1, -1}, {1, 1, 1}, {5, 5, 5}, bumpy_embedding);
  const PackedMesh mesh = pack_bases(space);
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> unit(0.02, 1), any(-1, 1);
  for (int trial = 0; trial < 300; ++trial) {
    RayStart ray;
    ray.base = static_cast<int32_t>(rng() % mesh.bases.size());
    double a = unit(rng), b = unit(rng), c = unit(rng), s = a + b + c + unit(rng);
    ray.position = {a / s, b / s, c / s};
    ray.direction = {any(rng), any(rng), any(rng)};
    const TracedPath path = trace_path(mesh, ray, 100000);
    ASSERT_EQ(path.hit.status, RayStatus::kBoundary);
    ASSERT_EQ(path.points.size(), static_cast<size_t>(path.hit.crossings) + 2);
    for (size_t n = 1; n < path.points.size(); ++n) {
      const Bary& p = path.points[n].position;
      EXPECT_EQ(p[2], 0.0);  // every recorded point lies on its base face
      EXPECT_GE(p[0], 0.0);
      EXPECT_GE(p[1], 0.0);
      EXPECT_LE(p[0] + p[1], 1.0);
      EXPECT_GE(path.points[n].length, path.points[n - 1].length);
    }
    // The end is on the box boundary.
    const Vec3 end = chart_point(mesh, path.hit.base, path.hit.position);
    double outermost = 0;
    for (double x : end) outermost = std::max(outermost, std::abs(x));
    EXPECT_NEAR(outermost, 1.0, 1e-12);
  }
}

TEST(WalkKernel, RaysThroughVerticesEdgesAndAlongFacesAreDeterministicAndStraight) {
  // Grid planes at multiples of 0.25; rays that pass exactly through grid vertices, run along
  // cell diagonals (edges) or inside grid planes (faces).
  const SpaceMesh space = grid_mesh({-1, -1, -1}, {1, 1, 1}, {8, 8, 8}, rotated_flat_embedding);
  const PackedMesh mesh = pack_bases(space);
  auto walker = make_cpu_walker(mesh, Precision::kDouble, 1);
  struct Case {
    Vec3 from, dir;
  };
  const std::vector<Case> cases = {
      {{0.1, 0.05, 0.02}, {0.4, 0.45, 0.48}},  // through the vertex (0.5, 0.5, 0.5)
      {{0.0, 0.0, 0.0}, {1, 1, 1}},            // starts on a vertex, runs along edges
      {{0.0, 0.25, 0.1}, {1, 0, 0.3}},         // inside the grid plane y = 0.25
      {{0.3, 0.5, 0.5}, {1, 0, 0}},            // along a grid line (edges)
      {{-0.5, -0.5, 0.13}, {1, 1, 0}},         // along face diagonals in z = 0.13
  };
  for (const Case& test_case : cases) {
    // Locate the start by brute force: any tet that contains it.
    RayStart ray;
    bool found = false;
    for (size_t t = 0; t < mesh.tet_count() && !found; ++t) {
      // Solve for weights in chart coordinates (slot 0 frame, via the chart of its vertices).
      const BaseVertices v = base_vertices(0);
      const Tet& tet = mesh.tets[t];
      const Vec3& a = mesh.chart[tet[v.a]];
      double m[3][3];
      const int others[3] = {v.b, v.c, v.e};
      for (int col = 0; col < 3; ++col)
        for (int row = 0; row < 3; ++row) m[row][col] = mesh.chart[tet[others[col]]][row] - a[row];
      auto solve = [&](const Vec3& rhs) {  // Cramer's rule
        auto det = [](double x[3][3]) {
          return x[0][0] * (x[1][1] * x[2][2] - x[1][2] * x[2][1]) -
                 x[0][1] * (x[1][0] * x[2][2] - x[1][2] * x[2][0]) +
                 x[0][2] * (x[1][0] * x[2][1] - x[1][1] * x[2][0]);
        };
        Bary out{};
        const double d = det(m);
        for (int col = 0; col < 3; ++col) {
          double mm[3][3];
          for (int r = 0; r < 3; ++r)
            for (int cc = 0; cc < 3; ++cc) mm[r][cc] = cc == col ? rhs[r] : m[r][cc];
          out[col] = det(mm) / d;
        }
        return out;
      };
      const Bary p =
          solve({test_case.from[0] - a[0], test_case.from[1] - a[1], test_case.from[2] - a[2]});
      if (p[0] < -1e-12 || p[1] < -1e-12 || p[2] < -1e-12 || p[0] + p[1] + p[2] > 1 + 1e-12)
        continue;
      ray.base = static_cast<int32_t>(t) * kBasesPerTet;
      ray.position = p;
      ray.direction = solve(test_case.dir);
      found = true;
    }
    ASSERT_TRUE(found);
    const RayHit first = walker->walk({ray}, 100000)[0];
    const RayHit second = walker->walk({ray}, 100000)[0];
    ASSERT_EQ(first.status, RayStatus::kBoundary);
    EXPECT_EQ(first.base, second.base);
    EXPECT_EQ(first.position, second.position);
    EXPECT_EQ(first.crossings, second.crossings);
    // Straight-line answer in the chart (the embedding is an isometry of the chart).
    double t_exit = INFINITY;
    for (int c = 0; c < 3; ++c) {
      if (test_case.dir[c] > 0)
        t_exit = std::min(t_exit, (1 - test_case.from[c]) / test_case.dir[c]);
      if (test_case.dir[c] < 0)
        t_exit = std::min(t_exit, (-1 - test_case.from[c]) / test_case.dir[c]);
    }
    Vec3 expected{};
    for (int c = 0; c < 3; ++c) expected[c] = test_case.from[c] + t_exit * test_case.dir[c];
    EXPECT_LT(distance(chart_point(mesh, first.base, first.position), expected), 1e-9);
    const double dir_norm =
        std::sqrt(test_case.dir[0] * test_case.dir[0] + test_case.dir[1] * test_case.dir[1] +
                  test_case.dir[2] * test_case.dir[2]);
    EXPECT_NEAR(first.length, t_exit * dir_norm, 1e-9);
  }
}

TEST(WalkKernel, ZeroDirectionIsDegenerateAndTheStepCapIsMaxSteps) {
  const PackedMesh mesh = pack_bases(grid_mesh({0, 0, 0}, {1, 1, 1}, {4, 4, 4}));
  auto walker = make_cpu_walker(mesh, Precision::kDouble, 1);
  RayStart zero;
  zero.base = (21 * 6) * kBasesPerTet + 5;  // a tet of the interior cell (1, 1, 1)
  zero.position = {0.2, 0.2, 0.2};
  RayStart capped = zero;
  capped.direction = {0.3, 0.2, 0.1};
  RayStart bad_base = capped;
  bad_base.base = static_cast<int32_t>(mesh.bases.size());
  const auto hits = walker->walk({zero, capped, bad_base}, 1);
  EXPECT_EQ(hits[0].status, RayStatus::kDegenerate);
  EXPECT_EQ(hits[1].status, RayStatus::kMaxSteps);
  EXPECT_EQ(hits[1].steps, 1);
  EXPECT_EQ(hits[2].status, RayStatus::kDegenerate);
}

}  // namespace
}  // namespace spacemesh::test
