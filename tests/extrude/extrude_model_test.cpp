// The half-face model: extrusion, schedules and offsets, welding, lone-geometry removal and
// triangulation, including a deliberately inconsistent split that the check must catch.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "spacemesh/meshing/checks.h"
#include "spacemesh/meshing/extrude.h"
#include "spacemesh/util/error.h"

namespace spacemesh {
namespace {

std::multiset<int32_t> corners(const ModelFace& f) {
  return {f.vertices.begin(), f.vertices.begin() + f.corner_count()};
}

// Every pair is symmetric and joins faces with the same corners; no two unpaired faces could have
// been paired; every cell's faces point back at the cell.
void expect_pairs_consistent(const ExtrusionModel& m) {
  std::map<std::multiset<int32_t>, int> unpaired;
  for (size_t f = 0; f < m.faces.size(); ++f) {
    const ModelFace& face = m.faces[f];
    if (face.pair == kNoIndex) {
      EXPECT_EQ(++unpaired[corners(face)], 1) << "two unpaired faces share corners, face " << f;
      continue;
    }
    ASSERT_LT(static_cast<size_t>(face.pair), m.faces.size());
    EXPECT_EQ(m.faces[face.pair].pair, static_cast<int32_t>(f)) << "face " << f;
    EXPECT_EQ(corners(m.faces[face.pair]), corners(face)) << "face " << f;
  }
  for (size_t c = 0; c < m.cells.size(); ++c)
    for (int k = 0; k < m.cells[c].face_count(); ++k) {
      const int32_t f = m.cells[c].faces[k];
      ASSERT_NE(f, kNoIndex) << "cell " << c;
      EXPECT_EQ(m.faces[f].cell, static_cast<int32_t>(c));
    }
}

size_t count_cells(const ExtrusionModel& m, CellKind kind) {
  return std::count_if(m.cells.begin(), m.cells.end(),
                       [&](const ModelCell& c) { return c.kind == kind; });
}

const CheckResult& result_named(const CheckReport& report, const std::string& name) {
  for (const CheckResult& r : report.results)
    if (r.name == name) return r;
  throw std::runtime_error("no check named " + name);
}

TEST(Generators, CircleIcosphereAndCube) {
  const Polyline circle = make_circle(2, 12);
  ASSERT_EQ(circle.points.size(), 12u);
  ASSERT_EQ(circle.edges.size(), 12u);
  for (const Vec4& p : circle.points) EXPECT_NEAR(std::hypot(p[0], p[1]), 2, 1e-12);
  EXPECT_THROW(make_circle(1, 2), Error);

  const ExtrusionModel sphere = make_icosphere_model(3, 1);
  EXPECT_EQ(sphere.faces.size(), 80u);
  EXPECT_EQ(lone_faces(sphere).size(), 80u);
  for (const Vec4& p : sphere.positions) {
    EXPECT_NEAR(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]), 3, 1e-12);
    EXPECT_EQ(p[3], 0);
  }
  const ExtrusionModel cube = make_cube_model(1, 3);
  EXPECT_EQ(cube.faces.size(), 6u * 9 * 2);
  EXPECT_EQ(cube.vertex_count(), 6u * 9 + 2);  // Euler: V = F/2 + 2 for a closed triangulation
}

TEST(Schedules, LinearQuadraticAndExpression) {
  EXPECT_DOUBLE_EQ(linear_scale(0.2)(0.5), 0.6);
  EXPECT_DOUBLE_EQ(quadratic_scale(0.2, StepDensity::kDenseAtStart)(0.5), 1 - 0.8 * 0.25);
  EXPECT_DOUBLE_EQ(quadratic_scale(0.2, StepDensity::kDenseAtEnd)(0.5), 1 - 0.8 * 0.75);
  // Dense at the end: the last step is the smallest.
  const ScaleSchedule s = quadratic_scale(0.1, StepDensity::kDenseAtEnd);
  EXPECT_LT(std::abs(s(1) - s(0.9)), std::abs(s(0.1) - s(0)));
  const ScaleSchedule e = expression_scale("1 - f*t^2", {{"f", 0.5}});
  EXPECT_DOUBLE_EQ(e(0.5), 1 - 0.5 * 0.25);
  try {
    expression_scale("1 - * t");
    FAIL() << "expected a parse error";
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("1 - * t"), std::string::npos) << err.what();
    EXPECT_NE(std::string(err.what()).find("position"), std::string::npos) << err.what();
  }
  EXPECT_THROW(expression_scale("t + q"), Error);  // unknown name
}

TEST(Offsets, FlammBuiltInAndExpressionAgree) {
  const OffsetFunction builtin = flamm_offset(1.5);
  const OffsetFunction user = expression_offset("2*sqrt(rs*(r-rs))", {{"rs", 1.5}});
  for (double r : {1.5, 1.6, 2.0, 7.25}) {
    EXPECT_NEAR(builtin(r, 0), 2 * std::sqrt(1.5 * (r - 1.5)), 1e-12);
    EXPECT_NEAR(user(r, 0.3), builtin(r, 0.3), 1e-12);
  }
  EXPECT_EQ(builtin(1.5 - 1e-15, 1), 0);  // round-off below the horizon clamps to 0
  EXPECT_THROW(expression_offset("sqrt(r)", {{"r", 1}}), Error);  // parameter hides a variable
  const OffsetFunction bad = expression_offset("sqrt(r - 5)");
  EXPECT_THROW(bad(1, 0), Error);  // NaN is reported, not passed on
}

TEST(Extrude, PositionFollowsScaleAndOffsetAlongAnyDirection) {
  ExtrudeOptions o;
  o.direction = {0, 2, 0, 0};  // normalised to +y
  o.center = {1, 0, 0, 0};
  o.scale = linear_scale(0.5);
  o.offset = [](double r, double t) { return 10 * t + r; };
  const Vec4 q = extruded_position({3, 7, 0, 4}, o, 1);
  // perp(p - c) = (2, 0, 0, 4) scaled by 0.5 -> (1, 0, 0, 2); r = sqrt(5); h = 10 + sqrt(5).
  EXPECT_DOUBLE_EQ(q[0], 2);
  EXPECT_DOUBLE_EQ(q[1], 10 + std::sqrt(5.0));
  EXPECT_DOUBLE_EQ(q[2], 0);
  EXPECT_DOUBLE_EQ(q[3], 2);
  ExtrudeOptions keep;  // no offset: the coordinate along the direction is kept
  keep.scale = linear_scale(2);
  const Vec4 k = extruded_position({1, 0, 0, 5}, keep, 1);
  EXPECT_DOUBLE_EQ(k[0], 2);
  EXPECT_DOUBLE_EQ(k[3], 5);
  ExtrudeOptions zero;
  zero.direction = {0, 0, 0, 0};
  EXPECT_THROW(extruded_position({1, 0, 0, 0}, zero, 1), Error);
}

TEST(Extrude, StacksPairedPrismsAndLeavesTheSourceLone) {
  ExtrusionModel m = make_icosphere_model(2, 1);  // 42 vertices, 80 faces
  ExtrudeOptions o;
  o.steps = 3;
  o.scale = linear_scale(0.5);
  const ExtrudeResult r = extrude_faces(m, lone_faces(m), o);
  EXPECT_EQ(m.cells.size(), 240u);
  EXPECT_EQ(m.vertex_count(), 42u * 4);
  EXPECT_EQ(r.bottom_faces.size(), 80u);
  EXPECT_EQ(r.top_faces.size(), 80u);
  EXPECT_EQ(r.top_vertices.size(), 42u);
  expect_pairs_consistent(m);
  // Each source face is paired with the first layer's bottom; the front is open; every quad is
  // shared by two prisms of the same layer.
  for (int32_t f : lone_faces(m)) EXPECT_NE(m.faces[f].pair, kNoIndex);
  for (int32_t f : r.top_faces) EXPECT_EQ(m.faces[f].pair, kNoIndex);
  for (const ModelFace& f : m.faces)
    if (f.is_quad()) {
      EXPECT_NE(f.pair, kNoIndex);
    }
  for (int32_t v : r.top_vertices)
    EXPECT_NEAR(
        std::sqrt(m.positions[v][0] * m.positions[v][0] + m.positions[v][1] * m.positions[v][1] +
                  m.positions[v][2] * m.positions[v][2]),
        1, 1e-12);
  // Extruding the same faces again would put two cells on one side of a face.
  EXPECT_THROW(extrude_faces(m, lone_faces(m), o), Error);
  // A second extrusion from the front continues the stack, paired to it.
  const ExtrudeResult more = extrude_faces(m, r.top_faces, o);
  for (int32_t f : r.top_faces) EXPECT_NE(m.faces[f].pair, kNoIndex);
  EXPECT_EQ(more.cells.size(), 240u);
  expect_pairs_consistent(m);
}

TEST(LoneGeometry, RemovalDropsUnusedFacesAndVertices) {
  ExtrusionModel m = make_icosphere_model(1, 0);  // 12 vertices, 20 faces
  ExtrudeOptions o;
  o.scale = linear_scale(2);
  const ExtrudeResult r = extrude_faces(m, {0}, o);  // one prism over face 0
  const auto lone_before = lone_faces(m).size();
  EXPECT_EQ(lone_before, 20u);
  const LoneGeometryRemoved removed = remove_lone_faces(m);
  EXPECT_EQ(removed.faces, 20u);
  EXPECT_EQ(removed.vertices, 9u);  // the 12 sphere vertices minus face 0's three
  EXPECT_EQ(m.vertex_count(), 6u);
  EXPECT_TRUE(lone_faces(m).empty());
  EXPECT_EQ(m.faces.size(), 5u);
  for (const ModelFace& f : m.faces) EXPECT_EQ(f.pair, kNoIndex);  // the prism is all boundary
  expect_pairs_consistent(m);
  EXPECT_EQ(r.cells.size(), 1u);
  const SpaceMesh mesh = triangulate(m);
  EXPECT_EQ(mesh.tet_count(), 3u);
  EXPECT_EQ(mesh.boundary_faces.size(), 8u);
  EXPECT_EQ(mesh.boundary_names, std::vector<std::string>{"unnamed"});
}

// Icosphere extruded to scale 0 and its last layer welded into an apex: a ball of prisms around a
// core of tets (the hyper-cone's construction).
ExtrusionModel welded_cone(int steps) {
  ExtrusionModel m = make_icosphere_model(1, 0);
  ExtrudeOptions o;
  o.steps = steps;
  o.scale = linear_scale(0);
  const ExtrudeResult r = extrude_faces(m, lone_faces(m), o);
  set_boundary(m, r.bottom_faces, "outer");
  const int32_t apex = weld_vertices(m, r.top_vertices, {0, 0, 0, 0}, {0, 0, 0});
  EXPECT_EQ(apex, r.top_vertices.front());
  return m;
}

TEST(Weld, CollapsedPrismsBecomeTetsWithPairsUpdated) {
  ExtrusionModel m = welded_cone(2);
  EXPECT_EQ(count_cells(m, CellKind::kPrism), 20u);
  EXPECT_EQ(count_cells(m, CellKind::kTet), 20u);
  expect_pairs_consistent(m);
  // The welded cells' sides are now triangles paired with their neighbours' sides, and with the
  // first layer's tops.
  for (const ModelCell& c : m.cells) {
    if (c.kind != CellKind::kTet) continue;
    EXPECT_EQ(c.vertices[3], m.cells.back().vertices[3]);  // one shared apex
    for (int k = 0; k < 4; ++k) {
      const ModelFace& f = m.faces[c.faces[k]];
      EXPECT_FALSE(f.is_quad());
      EXPECT_NE(f.pair, kNoIndex);
    }
  }
  const LoneGeometryRemoved removed = remove_lone_faces(m);
  EXPECT_EQ(removed.faces, 20u);
  EXPECT_EQ(removed.vertices, 11u);  // the apex keeps one of the 12 welded vertices
  expect_pairs_consistent(m);
  const SpaceMesh mesh = triangulate(m);
  EXPECT_EQ(mesh.tet_count(), 20u * 3 + 20);
  EXPECT_EQ(mesh.boundary_faces.size(), 20u);
  for (size_t t = 0; t < mesh.tet_count(); ++t)
    EXPECT_GT(chart_volume(mesh, static_cast<int32_t>(t)), 0);
  for (const BoundaryFace& b : mesh.boundary_faces) EXPECT_EQ(b.boundary_id, 0);
}

TEST(Weld, RefusesToCollapseAPrismIntoAPyramid) {
  ExtrusionModel m = make_icosphere_model(1, 0);
  const ExtrudeResult r = extrude_faces(m, lone_faces(m), ExtrudeOptions{});
  const ModelCell prism = m.cells[r.cells[0]];
  EXPECT_THROW(weld_vertices(m, {prism.vertices[3], prism.vertices[4]}, {0, 0, 0, 0}, {0, 0, 0}),
               Error);
}

TEST(Triangulate, ConformingAndPositiveOnAStackedShell) {
  ExtrusionModel m = make_icosphere_model(2, 1);
  ExtrudeOptions o;
  o.steps = 2;
  o.scale = linear_scale(0.5);  // inward: the table's tets must be mirrored to stay positive
  const ExtrudeResult r = extrude_faces(m, lone_faces(m), o);
  set_boundary(m, r.bottom_faces, "outer");
  set_boundary(m, r.top_faces, "inner");
  remove_lone_faces(m);
  const SpaceMesh mesh = triangulate(m);
  EXPECT_EQ(mesh.tet_count(), 160u * 3);
  ASSERT_EQ(mesh.prisms.prism_vertices.size(), 160u);
  for (size_t t = 0; t < mesh.tet_count(); ++t)
    EXPECT_GT(chart_volume(mesh, static_cast<int32_t>(t)), 0) << "tet " << t;
  // Conforming: the only unmatched faces are the two spheres' triangles.
  EXPECT_EQ(mesh.boundary_faces.size(), 160u);
  EXPECT_EQ(mesh.boundary_names, (std::vector<std::string>{"outer", "inner"}));
  const CheckReport report = check_mesh(mesh);
  EXPECT_TRUE(report.passed()) << report.summary();
  EXPECT_TRUE(result_named(report, "prism_splits").applicable);
}

TEST(Triangulate, OneInconsistentPrismFailsThePrismSplitCheck) {
  ExtrusionModel m = make_icosphere_model(2, 1);
  ExtrudeOptions o;
  o.steps = 2;
  o.scale = linear_scale(0.5);
  extrude_faces(m, lone_faces(m), o);
  remove_lone_faces(m);
  // Prism 7 flips one quad's diagonal, choosing a bit whose flip is still a valid configuration:
  // the prism itself splits fine, but its neighbour across that quad disagrees.
  TriangulateOptions sabotage;
  sabotage.choose_configuration = [](size_t p, const PrismVertices& v) {
    const int c = dompierre_configuration(v);
    if (p != 7) return c;
    for (int q = 0; q < 3; ++q) {
      const int flipped = c ^ (1 << q);
      if (flipped != kImpossibleSplitLow && flipped != kImpossibleSplitHigh) return flipped;
    }
    return c;
  };
  const SpaceMesh bad = triangulate(m, sabotage);
  const CheckReport bad_report = check_mesh(bad);
  const CheckResult& splits = result_named(bad_report, "prism_splits");
  ASSERT_FALSE(splits.passed());
  // Exactly one shared quad disagrees: reported on prism 7 or on its neighbour across that quad.
  EXPECT_EQ(splits.violations, 1u);
  ASSERT_EQ(splits.first_offenders.size(), 1u);
  const auto offender = static_cast<size_t>(splits.first_offenders[0]);
  const auto& sabotaged = bad.prisms.prism_vertices[7];
  const auto& reported = bad.prisms.prism_vertices.at(offender);
  const auto shared = std::count_if(reported.begin(), reported.end(), [&](int32_t v) {
    return std::count(sabotaged.begin(), sabotaged.end(), v) > 0;
  });
  EXPECT_GE(shared, 4) << "offender " << offender << " does not touch prism 7's quads";
  const CheckReport good_report = check_mesh(triangulate(m));
  EXPECT_TRUE(good_report.passed()) << good_report.summary();
}

TEST(Triangulate, RefusesLoneGeometry) {
  ExtrusionModel m = make_icosphere_model(1, 0);
  ExtrudeOptions outward;
  outward.scale = linear_scale(2);
  extrude_faces(m, {0, 1}, outward);
  EXPECT_THROW(triangulate(m), Error);  // 20 lone faces left
  remove_lone_faces(m);
  EXPECT_NO_THROW(triangulate(m));
}

TEST(Triangulate, RejectsAPrismTheChartCannotHold) {
  ExtrusionModel m = make_icosphere_model(1, 0);
  ExtrudeOptions flat;
  flat.chart = [](const Vec3& base, const Vec4&, double) { return base; };  // top on the bottom
  extrude_faces(m, lone_faces(m), flat);
  remove_lone_faces(m);
  EXPECT_THROW(triangulate(m), Error);
}

TEST(Strip, CircleExtrudedWithFlammIsTheDissertations2DBlackHole) {
  const Polyline circle = make_circle(10, 20);
  ExtrudeOptions o;
  o.steps = 15;
  o.direction = {0, 0, 1, 0};
  o.scale = linear_scale(0.1);
  o.offset = flamm_offset(1);
  const Strip strip = extrude_polyline(circle, o);
  EXPECT_EQ(strip.triangles.size(), 20u * 15 * 2);
  EXPECT_EQ(strip.points.size(), 20u * 16);
  for (size_t i = 20; i < strip.points.size(); ++i) {  // every extruded point is on Flamm
    const Vec4& p = strip.points[i];
    EXPECT_NEAR(p[2], 2 * std::sqrt(std::max(0.0, std::hypot(p[0], p[1]) - 1)), 1e-9);
  }
  // Every edge is used by one or two triangles: a strip without holes or folds.
  std::map<std::pair<int32_t, int32_t>, int> uses;
  for (const Tri& t : strip.triangles)
    for (int k = 0; k < 3; ++k) ++uses[std::minmax(t[k], t[(k + 1) % 3])];
  size_t border = 0;
  for (const auto& [edge, n] : uses) {
    EXPECT_LE(n, 2);
    border += n == 1;
  }
  EXPECT_EQ(border, 40u);  // the outer and the inner circle
}

}  // namespace
}  // namespace spacemesh
