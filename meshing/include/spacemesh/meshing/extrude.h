// Extrusion modelling (dissertation ch. 3): build a space-mesh the way a modeller would.
//
//   ExtrusionModel m = make_icosphere_model(10, 2);
//   ExtrudeOptions down;  down.steps = 16;  down.direction = {0, 0, 0, 1};
//   down.scale = quadratic_scale(0.1, StepDensity::kDenseAtEnd);  down.offset = flamm_offset(1);
//   ExtrudeResult r = extrude_faces(m, lone_faces(m), down);
//   set_boundary(m, r.bottom_faces, "outer");  set_boundary(m, r.top_faces, "inner");
//   remove_lone_faces(m);
//   SpaceMesh mesh = triangulate(m);
//
// The model is a small half-face structure: every cell (a prism or, after welding, a tet) owns its
// half-faces, and a half-face is paired with the half-face of the neighbouring cell (or with the
// lone face it was extruded from) that has the same vertices. Faces without a cell are "lone".
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "spacemesh/meshing/space_mesh.h"
#include "spacemesh/meshing/surface.h"

namespace spacemesh {

// ---------------------------------------------------------------------------------------------
// The half-face model

inline constexpr int32_t kNoIndex = -1;

// A triangle (vertices[3] == kNoIndex) or a quad, as one side of a cell or as a lone face.
// Quads list their corners around the quad: (a, b, b', a') for a prism side over edge (a, b).
struct ModelFace {
  std::array<int32_t, 4> vertices{kNoIndex, kNoIndex, kNoIndex, kNoIndex};
  int32_t cell = kNoIndex;      // the cell this half-face bounds; kNoIndex for a lone face
  int32_t pair = kNoIndex;      // the half-face with the same vertices across it, if any
  int32_t boundary = kNoIndex;  // index into ExtrusionModel::boundary_names, if tagged
  bool is_quad() const { return vertices[3] != kNoIndex; }
  int corner_count() const { return is_quad() ? 4 : 3; }
};

enum class CellKind { kPrism, kTet };

// A prism lists (a, b, c, a', b', c'): bottom triangle, then the top vertex above each bottom
// vertex. Its faces are (bottom, top, side over ab, side over bc, side over ca). A tet uses the
// first four vertices and four faces.
struct ModelCell {
  CellKind kind = CellKind::kPrism;
  std::array<int32_t, 6> vertices{kNoIndex, kNoIndex, kNoIndex, kNoIndex, kNoIndex, kNoIndex};
  std::array<int32_t, 5> faces{kNoIndex, kNoIndex, kNoIndex, kNoIndex, kNoIndex};
  int vertex_count() const { return kind == CellKind::kPrism ? 6 : 4; }
  int face_count() const { return kind == CellKind::kPrism ? 5 : 4; }
};

struct ExtrusionModel {
  std::vector<Vec4> positions;  // R^4 position of each vertex
  std::vector<Vec3> chart;      // chart position of each vertex (see ExtrudeOptions::chart)
  std::vector<ModelFace> faces;
  std::vector<ModelCell> cells;
  std::vector<std::string> boundary_names;

  size_t vertex_count() const { return positions.size(); }
  int32_t add_vertex(const Vec4& position, const Vec3& chart_point);
};

// ---------------------------------------------------------------------------------------------
// Generators: lone, outward-oriented triangle faces at w = 0, with chart = xyz.

ExtrusionModel model_from_surface(const TriangleSurface& surface);
ExtrusionModel make_icosphere_model(double radius, int subdivisions);
// The surface of the cube [-half_size, half_size]^3, each side cut into cells_per_side^2 squares.
ExtrusionModel make_cube_model(double half_size, int cells_per_side);

// A regular polygon of `segments` edges in the xy plane: the dissertation's 2D starting curve.
struct Polyline {
  std::vector<Vec4> points;
  std::vector<std::array<int32_t, 2>> edges;  // counter-clockwise seen from +z
};
Polyline make_circle(double radius, int segments);

// Ids of the faces without a cell (what a generator made, or what extrusion left behind).
std::vector<int32_t> lone_faces(const ExtrusionModel& model);

// ---------------------------------------------------------------------------------------------
// Extrusion

// Scale of the front at extrusion parameter t = k / steps (k = 1..steps), relative to the front
// the extrusion started from: scale(0) is 1 by construction.
using ScaleSchedule = std::function<double(double t)>;
// Where the steps crowd: toward the start of the extrusion or toward its end.
enum class StepDensity { kUniform, kDenseAtStart, kDenseAtEnd };
// 1 + (final - 1) * u(t), with u(t) = t, t^2 (dense at start) or 1 - (1 - t)^2 (dense at end).
ScaleSchedule linear_scale(double final_scale);
ScaleSchedule quadratic_scale(double final_scale, StepDensity density);
// A muparser expression in t and the named parameters, e.g. "1 - 0.9*t^2".
ScaleSchedule expression_scale(const std::string& expression,
                               const std::map<std::string, double>& parameters = {});

// Offset along the extrusion direction of a new vertex, given its distance r from the centre
// (measured orthogonally to the direction, after scaling) and t. The offset is absolute: it is
// the new vertex's coordinate along the direction, measured from the centre.
using OffsetFunction = std::function<double(double r, double t)>;
// Flamm's paraboloid: sign * 2 sqrt(rs (r - rs)), clamped to 0 below rs (round-off at the horizon).
OffsetFunction flamm_offset(double rs, double sign = 1);
// from + (to - from) t: a straight tunnel along the direction.
OffsetFunction linear_offset(double from, double to);
// A muparser expression in r, t and the named parameters, e.g. "2*sqrt(rs*(r-rs))".
OffsetFunction expression_offset(const std::string& expression,
                                 const std::map<std::string, double>& parameters = {});

// Chart point of a new vertex from the chart point of the vertex it was extruded from, its new
// R^4 position and t. The chart must keep every prism non-degenerate and consistently oriented
// (triangulate() checks this); the usual choice maps "direction on the start surface" x "a radius
// that grows monotonically along the extrusion".
using ChartRule = std::function<Vec3(const Vec3& base_chart, const Vec4& position, double t)>;
ChartRule chart_from_xyz();  // the xyz of the R^4 position

struct ExtrudeOptions {
  int steps = 1;
  Vec4 direction{0, 0, 0, 1};  // any non-zero R^4 vector; normalised
  Vec4 center{0, 0, 0, 0};     // scaling centre
  ScaleSchedule scale;         // empty: no scaling
  OffsetFunction offset;       // empty: every vertex keeps its coordinate along the direction
  ChartRule chart;             // empty: chart_from_xyz()
};

// The vertex extruded from base position p at parameter t:
//   q = center + s(t) * perp(p - center) + h * direction,  h = offset(|s(t) perp(p - center)|, t)
// where perp removes the component along the direction.
Vec4 extruded_position(const Vec4& base, const ExtrudeOptions& options, double t);

struct ExtrudeResult {
  std::vector<int32_t> cells;         // the new prisms, layer by layer
  std::vector<int32_t> bottom_faces;  // the first layer's bottom half-faces (one per input face)
  std::vector<int32_t> top_faces;     // the last layer's top half-faces: the new front
  std::vector<int32_t> top_vertices;  // the last layer's vertices
};

// Extrudes each selected triangle (a lone face or an unpaired cell face) into `steps` stacked
// prisms. Selected faces that share a vertex share its extruded copies, so the new prisms are
// paired with each other across their quads. Throws Error if a selected face already has a
// neighbour on the side being extruded, or is a quad.
ExtrudeResult extrude_faces(ExtrusionModel& model, const std::vector<int32_t>& faces,
                            const ExtrudeOptions& options);

// Names the boundary that these faces will lie on once the mesh is triangulated.
void set_boundary(ExtrusionModel& model, const std::vector<int32_t>& faces,
                  const std::string& name);

// ---------------------------------------------------------------------------------------------
// Welding and clean-up

// Collapses the selected vertices into one vertex at `position` / `chart_point` and returns its
// id. A prism whose whole top (or bottom) triangle is welded becomes a tet; faces that collapse
// to fewer than three corners are removed; pairs are recomputed. Throws Error if a prism would
// collapse into anything other than a tet (two welded vertices, or welded vertices on both
// triangles). The other selected vertices are left as lone vertices for remove_lone_faces().
int32_t weld_vertices(ExtrusionModel& model, const std::vector<int32_t>& vertices,
                      const Vec4& position, const Vec3& chart_point);

struct LoneGeometryRemoved {
  size_t faces = 0;
  size_t vertices = 0;
};
// Removes the faces without a cell and then the vertices that no face or cell uses (renumbering
// the rest, in order). The cell faces those lone faces were paired with become unpaired, that is,
// boundary.
LoneGeometryRemoved remove_lone_faces(ExtrusionModel& model);

// Recomputes every pair from the faces' vertex sets. Throws Error if three faces share one.
void update_pairs(ExtrusionModel& model);

// ---------------------------------------------------------------------------------------------
// Prism splits and triangulation

// A prism's quads are q0 = (v0 v1 v4 v3), q1 = (v1 v2 v5 v4), q2 = (v2 v0 v3 v5). Bit q of a
// configuration picks quad q's diagonal: 0 = v_q -- v'_{q+1}, 1 = v_{q+1} -- v'_q (indices mod
// 3, v'_i = v_{i+3}). Configurations 0 (000) and 7 (111) turn the same way on every quad; they
// admit no split into tets and are rejected.
using PrismVertices = std::array<int32_t, 6>;
inline constexpr int kImpossibleSplitLow = 0;
inline constexpr int kImpossibleSplitHigh = 7;

// The configuration given by the global vertex-order rule (Dompierre et al. 1999): every quad
// takes the diagonal through its smallest vertex id. A quad shared by two prisms has the same
// corners, so both sides choose the same diagonal; and since the prism's smallest vertex carries
// two diagonals, the configuration is never 000 or 111 (there each vertex carries one).
int dompierre_configuration(const PrismVertices& prism);

// The prism's diagonal endpoints for configuration bit `bit` of quad q (local indices 0..5).
std::array<int, 2> quad_diagonal(int quad, int bit);

// Three tets, in local prism indices 0..5, that fill the prism using the configuration's
// diagonals. For a prism whose tet (v0 v1 v2 v3) is positive, all three are positive. Throws Error
// for configurations 0 and 7 (and outside 0..7).
std::array<std::array<int, 4>, 3> prism_split_local(int configuration);

struct TriangulateOptions {
  // Which configuration each prism uses; empty = dompierre_configuration. A test hook for
  // building deliberately inconsistent meshes.
  std::function<int(size_t prism, const PrismVertices& vertices)> choose_configuration;
};

// Splits every prism into three tets (and copies the tet cells), orients each tet positively in
// the chart and fills neighbours, boundary faces (named by set_boundary; untagged boundary faces
// go to "unnamed") and the prism record. Throws Error naming the prism if the chart cannot hold
// it: a degenerate tet, or tets of mixed orientation.
// Throws Error if lone faces or vertices without a cell remain (see remove_lone_faces).
SpaceMesh triangulate(const ExtrusionModel& model, const TriangulateOptions& options = {});

// ---------------------------------------------------------------------------------------------
// The 2D route of the dissertation's Figure 3.13: a curve extruded into quads, then triangles.

struct Strip {
  std::vector<Vec4> points;
  std::vector<Tri> triangles;
};
// Extrudes every edge of the polyline into `options.steps` quads, each split along the diagonal
// through its smaller vertex id. (Quads have no impossible configuration.) The chart is unused.
Strip extrude_polyline(const Polyline& curve, const ExtrudeOptions& options);

}  // namespace spacemesh
