// Each check rejects a mesh broken in exactly the way it looks for, and passes a good one.
#include "spacemesh/meshing/checks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_meshes.h"

namespace spacemesh {
namespace {

using testing::cube_grid;

const CheckResult& result(const CheckReport& r, const std::string& name) {
  for (const CheckResult& c : r.results)
    if (c.name == name) return c;
  static CheckResult missing;
  ADD_FAILURE() << "no check named " << name;
  return missing;
}

TEST(Checks, GoodGridPassesEveryCheck) {
  const CheckReport r = check_mesh(cube_grid(3));
  EXPECT_TRUE(r.passed()) << r.summary();
  EXPECT_FALSE(result(r, "prism_splits").applicable);
}

TEST(Checks, FlippedTetFailsOrientation) {
  SpaceMesh m = cube_grid(2);
  std::swap(m.tets[5][1], m.tets[5][2]);
  const CheckReport r = check_mesh(m);
  EXPECT_FALSE(r.passed());
  const CheckResult& o = result(r, "chart_orientation");
  EXPECT_EQ(o.violations, 1u);
  EXPECT_EQ(o.first_offenders, std::vector<int64_t>{5});
  EXPECT_GT(result(r, "orientation_consistency").violations, 0u);
}

TEST(Checks, FaceInThreeTetsFailsFaceManifold) {
  SpaceMesh m = cube_grid(2);
  // Find an interior face and glue a third tet onto it, with a new apex.
  int32_t t = -1, f = -1;
  for (size_t i = 0; i < m.tets.size() && t < 0; ++i)
    for (int k = 0; k < 4; ++k)
      if (m.neighbors[i][k] >= 0) {
        t = int32_t(i);
        f = k;
        break;
      }
  ASSERT_GE(t, 0);
  m.chart.push_back({0.4, 0.45, 0.5});
  m.embedding.push_back({0.4, 0.45, 0.5, 0.0});
  Tet extra{m.tets[t][kTetFaceVertices[f][0]], m.tets[t][kTetFaceVertices[f][1]],
            m.tets[t][kTetFaceVertices[f][2]], int32_t(m.chart.size() - 1)};
  m.tets.push_back(extra);
  orient_tets_positively(m);
  const CheckReport r = check_mesh(m);
  EXPECT_EQ(result(r, "face_manifold").violations, 1u);
  EXPECT_FALSE(r.passed());
}

TEST(Checks, DegenerateTetInR4FailsNonDegeneracy) {
  SpaceMesh m = cube_grid(2);
  // Lift one vertex so that tet 0 becomes flat in R^4 while its chart stays fine: put its fourth
  // vertex's embedding on the plane of the other three.
  const Tet& t = m.tets[0];
  for (int c = 0; c < 4; ++c)
    m.embedding[t[3]][c] = (m.embedding[t[0]][c] + m.embedding[t[1]][c] + m.embedding[t[2]][c]) / 3;
  const CheckReport r = check_mesh(m);
  const CheckResult& d = result(r, "embedding_nondegenerate");
  EXPECT_GT(d.violations, 0u);
  EXPECT_NE(std::find(d.first_offenders.begin(), d.first_offenders.end(), 0),
            d.first_offenders.end());
  EXPECT_TRUE(result(r, "chart_orientation").passed());
}

TEST(Checks, HoleInBoundaryFailsBoundary) {
  SpaceMesh m = cube_grid(2);
  m.boundary_faces.erase(m.boundary_faces.begin() + 3);
  const CheckReport r = check_mesh(m);
  EXPECT_GT(result(r, "boundary").violations, 0u);
  EXPECT_FALSE(r.passed());
}

TEST(Checks, BoundaryFaceWithUnknownTagFails) {
  SpaceMesh m = cube_grid(2);
  m.boundary_faces[0].boundary_id = 7;
  EXPECT_GT(result(check_mesh(m), "boundary").violations, 0u);
}

TEST(Checks, NaNCoordinateFailsFinite) {
  SpaceMesh m = cube_grid(2);
  m.embedding[4][3] = std::nan("");
  const CheckReport r = check_mesh(m);
  const CheckResult& f = result(r, "finite_coordinates");
  EXPECT_EQ(f.violations, 1u);
  EXPECT_EQ(f.first_offenders, std::vector<int64_t>{4});
}

TEST(Checks, PinchedVertexFailsVertexManifold) {
  // Two unit cubes that share only the corner (1,1,1).
  SpaceMesh a = cube_grid(1), b = cube_grid(1);
  const int32_t corner_a = 7, corner_b = 0;  // (1,1,1) in a, (0,0,0) in b
  SpaceMesh m = a;
  std::vector<int32_t> map(b.chart.size());
  for (size_t v = 0; v < b.chart.size(); ++v) {
    if (int32_t(v) == corner_b) {
      map[v] = corner_a;
      continue;
    }
    Vec3 p = b.chart[v];
    for (double& c : p) c += 1.0;
    m.chart.push_back(p);
    m.embedding.push_back({p[0], p[1], p[2], 0.0});
    map[v] = int32_t(m.chart.size() - 1);
  }
  for (Tet t : b.tets) {
    for (int32_t& v : t) v = map[v];
    m.tets.push_back(t);
  }
  compute_neighbors(m);
  rebuild_boundary_faces(m, 0);
  const CheckReport r = check_mesh(m);
  const CheckResult& v = result(r, "vertex_manifold");
  EXPECT_EQ(v.violations, 1u);
  EXPECT_EQ(v.first_offenders, std::vector<int64_t>{corner_a});
  EXPECT_TRUE(result(r, "face_manifold").passed());
}

TEST(Checks, OutOfRangeIndexIsCaughtBeforeOtherChecks) {
  SpaceMesh m = cube_grid(1);
  m.tets[2][1] = 1000;
  const CheckReport r = check_mesh(m);
  EXPECT_EQ(result(r, "tet_indices").violations, 1u);
  EXPECT_FALSE(r.passed());
}

// Two prisms over the triangles (0,1,2) and (3,1,2) of the unit square, bottom z = 0 (ids 0-3),
// top z = 1 (ids 4-7). They share the quad (1,2,6,5).
SpaceMesh two_prisms(const std::array<int32_t, 3>& second) {
  SpaceMesh m;
  const Vec3 base[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  for (int layer = 0; layer < 2; ++layer)
    for (const Vec3& p : base) {
      m.chart.push_back({p[0], p[1], double(layer)});
      m.embedding.push_back({p[0], p[1], double(layer), 0.0});
    }
  // The staircase split of prism (a,b,c | A,B,C) uses diagonals aB, bC and aC.
  auto staircase = [&](int32_t a, int32_t b, int32_t c, int32_t prism) {
    const int32_t A = a + 4, B = b + 4, C = c + 4;
    m.tets.push_back({a, b, c, C});
    m.tets.push_back({a, b, C, B});
    m.tets.push_back({a, B, C, A});
    m.prisms.prism_vertices.push_back({a, b, c, A, B, C});
    for (int i = 0; i < 3; ++i) m.prisms.tet_prism.push_back(prism);
  };
  staircase(0, 1, 2, 0);  // shared quad (b,c,C,B) = (1,2,6,5): diagonal 1-6
  staircase(second[0], second[1], second[2], 1);
  orient_tets_positively(m);
  compute_neighbors(m);
  m.boundary_names = {"outer"};
  rebuild_boundary_faces(m, 0);
  return m;
}

TEST(Checks, ConsistentPrismSplitsPass) {
  const CheckReport r = check_mesh(two_prisms({3, 1, 2}));  // shared quad is (b,c,C,B): 1-6
  EXPECT_TRUE(result(r, "prism_splits").applicable);
  EXPECT_TRUE(r.passed()) << r.summary();
}

TEST(Checks, InconsistentPrismSplitFails) {
  const CheckReport r = check_mesh(two_prisms({2, 3, 1}));  // shared quad is (c,a,A,C): 2-5
  EXPECT_GT(result(r, "prism_splits").violations, 0u) << r.summary();
  EXPECT_FALSE(r.passed());
}

// --- vertex_normals: the smooth data, where a mesh carries it. -----------------------------------

using testing::curved_graph_grid;

TEST(VertexNormals, NotApplicableWithoutSmoothData) {
  const CheckReport report = check_mesh(cube_grid(2));
  const CheckResult& c = result(report, "vertex_normals");
  EXPECT_FALSE(c.applicable);
  EXPECT_TRUE(c.passed());
}

TEST(VertexNormals, ExactNormalsOfACurvedGraphPass) {
  const CheckReport r = check_mesh(curved_graph_grid(4));
  const CheckResult& c = result(r, "vertex_normals");
  EXPECT_TRUE(c.applicable);
  EXPECT_TRUE(r.passed()) << r.summary();
  EXPECT_NE(c.note.find("largest angle"), std::string::npos) << c.note;
}

TEST(VertexNormals, AllNaNMarksAVertexWithoutANormalAndPasses) {
  SpaceMesh m = curved_graph_grid(3);
  m.vertex_normals[7].fill(NAN);
  for (Vec4& column : m.vertex_jacobians[7]) column.fill(NAN);
  const CheckReport report = check_mesh(m);
  const CheckResult& c = result(report, "vertex_normals");
  EXPECT_TRUE(c.passed()) << c.note;
  EXPECT_NE(c.note.find("1 vertices without a smooth normal"), std::string::npos) << c.note;
}

// Each corruption of vertex 5's data must be reported with exactly that vertex.
void expect_only_vertex_5_fails(const SpaceMesh& m, const char* what) {
  const CheckReport r = check_mesh(m);
  const CheckResult& c = result(r, "vertex_normals");
  EXPECT_EQ(c.violations, 1u) << what << "\n" << r.summary();
  EXPECT_EQ(c.first_offenders, std::vector<int64_t>{5}) << what;
  EXPECT_FALSE(r.passed()) << what;
}

TEST(VertexNormals, CorruptedNormalsFailByVertex) {
  const SpaceMesh good = curved_graph_grid(3);
  SpaceMesh m = good;
  m.vertex_normals[5] = scale(m.vertex_normals[5], -1.0);
  expect_only_vertex_5_fails(m, "flipped normal");
  m = good;
  m.vertex_normals[5] = scale(m.vertex_normals[5], 1.001);
  expect_only_vertex_5_fails(m, "non-unit normal");
  m = good;
  m.vertex_normals[5][1] = NAN;
  expect_only_vertex_5_fails(m, "one NaN component");
  m = good;
  m.vertex_normals[5][0] = INFINITY;
  expect_only_vertex_5_fails(m, "an infinite component");
  m = good;
  m.vertex_normals[5].fill(NAN);  // the Jacobian still says the vertex has a normal
  expect_only_vertex_5_fails(m, "NaN normal with a finite Jacobian");
  m = good;
  m.vertex_jacobians[5][2][3] += 0.1;  // J_z no longer orthogonal to n
  expect_only_vertex_5_fails(m, "Jacobian not orthogonal to the normal");
}

TEST(VertexNormals, UnitButWrongNormalFailsTheFacetAngle) {
  // A unit normal that is no normal of the space here: 40 degrees off, turned in the (x, w)
  // plane. With the Jacobians dropped only the angle to the tets' R^4 normals can catch it.
  SpaceMesh m = curved_graph_grid(3);
  m.vertex_jacobians.clear();
  const Vec4 n = m.vertex_normals[5];
  const double a = 40 * M_PI / 180;
  m.vertex_normals[5] = normalized(Vec4{n[0] * std::cos(a) - n[3] * std::sin(a), n[1], n[2],
                                        n[0] * std::sin(a) + n[3] * std::cos(a)});
  expect_only_vertex_5_fails(m, "normal turned by 40 degrees");
}

TEST(VertexNormals, WrongCountIsReported) {
  SpaceMesh m = curved_graph_grid(2);
  m.vertex_normals.pop_back();
  const CheckReport report = check_mesh(m);
  const CheckResult& c = result(report, "vertex_normals");
  EXPECT_FALSE(c.passed());
  EXPECT_NE(c.note.find("for " + std::to_string(m.chart.size()) + " vertices"), std::string::npos)
      << c.note;
}

}  // namespace
}  // namespace spacemesh
