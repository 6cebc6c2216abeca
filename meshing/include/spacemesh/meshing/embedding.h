// Embeddings: maps from chart coordinates to R^4.
#pragma once

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "spacemesh/meshing/space_mesh.h"

namespace spacemesh {

// A chart -> R^4 map. `linear` lets refinement skip the deviation test for affine maps.
struct Embedding {
  std::function<Vec4(const Vec3&)> map;
  // d map / d chart at a chart point (columns for x, y, z); empty: central differences of `map`.
  std::function<std::array<Vec4, 3>(const Vec3&)> jacobian;
  bool linear = false;
  // Whether `map` may be called from several threads at once (built-in formulas: yes; muparser
  // expressions keep evaluation state in the parser: no). Per-vertex and per-tet passes over the
  // embedding run in parallel only when it is.
  bool thread_safe = true;
  // The unit normal at a chart point, oriented as SpaceMesh::vertex_normals; empty: from the
  // Jacobian. Given where the normal has a limit but the Jacobian does not (the black hole's
  // horizon, where dw/dr is unbounded and the normal is horizontal).
  std::function<Vec4(const Vec3&)> normal;
};

// User embeddings from muparser expressions in x, y, z, r and named parameters. Either `w` alone
// (the map is (x, y, z, w)) or four expressions for (X, Y, Z, W). Parse errors name the
// expression and the character position. Evaluating to NaN or Inf throws an Error naming the
// chart point; callers add the vertex id.
struct ExpressionSpec {
  std::string w;                          // used when `components` is empty
  std::array<std::string, 4> components;  // all four, or all empty
  std::map<std::string, double> parameters;
};
Embedding make_expression_embedding(const ExpressionSpec& spec);

// Evaluates `embedding` at every vertex of `mesh`, filling mesh.embedding. A NaN or Inf names the
// vertex id and its chart point.
void lift_vertices(SpaceMesh& mesh, const Embedding& embedding);

// The Jacobian of `embedding` at a chart point: its `jacobian`, else central differences of `map`
// with a step of cbrt(machine epsilon) times max(1, |coordinate|) per axis, which balances the
// O(step^2) truncation error against the O(epsilon/step) rounding error. Non-finite where the
// map is (a step outside its domain gives NaN).
std::array<Vec4, 3> embedding_jacobian(const Embedding& embedding, const Vec3& point);

// The unit normal of the 3-space spanned by the Jacobian's columns, oriented so that
// (J_x, J_y, J_z, n) is positively oriented in R^4; all-NaN where the columns are not finite or
// nearly dependent (relative volume below 1e-12).
Vec4 normal_of_jacobian(const std::array<Vec4, 3>& jacobian);

// Fills mesh.vertex_jacobians and mesh.vertex_normals from the embedding at every vertex (NaN
// entries where the space has no smooth normal, e.g. the hypercone's apex).
void lift_vertex_frames(SpaceMesh& mesh, const Embedding& embedding);

// Vertex normals estimated from the mesh alone: the volume-weighted mean of the facet normals of
// the incident tets (a tet's facet normal is the unit R^4 vector orthogonal to its edges, oriented
// so that (v1-v0, v2-v0, v3-v0, n) is positive, which matches the smooth normal's orientation for
// chart-positive tets). All-NaN at a vertex where some incident facet normal is more than
// kNormalCreaseDegrees from the mean: a crease or an apex, where no single normal fits.
inline constexpr double kNormalCreaseDegrees = 60.0;
std::vector<Vec4> estimate_vertex_normals(const SpaceMesh& mesh);

// The facet normal of a tet from its four R^4 corners (see estimate_vertex_normals), not
// normalised: its length is six times the tet's 3-volume.
Vec4 facet_normal_unnormalized(const Vec4& p0, const Vec4& p1, const Vec4& p2, const Vec4& p3);

}  // namespace spacemesh
