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
};

// User embeddings from muparser expressions in x, y, z, r and named parameters. Either `w` alone
// (the map is (x, y, z, w)) or four expressions for (X, Y, Z, W). Parse errors name the
// expression and the character position. Evaluating to NaN or Inf throws an Error naming the
// chart point; callers add the vertex id.
struct ExpressionSpec {
  std::string w;                        // used when `components` is empty
  std::array<std::string, 4> components;  // all four, or all empty
  std::map<std::string, double> parameters;
};
Embedding make_expression_embedding(const ExpressionSpec& spec);

// Evaluates `embedding` at every vertex of `mesh`, filling mesh.embedding. A NaN or Inf names the
// vertex id and its chart point.
void lift_vertices(SpaceMesh& mesh, const Embedding& embedding);

}  // namespace spacemesh
