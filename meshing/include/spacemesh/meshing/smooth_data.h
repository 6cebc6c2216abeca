// The smooth space at the vertices of a space-mesh (SpaceMesh::vertex_normals and
// vertex_jacobians): the rules every reader and check applies to them, and the R^4 geometry they
// are measured with.
#pragma once

#include <array>
#include <string>

#include "spacemesh/meshing/embedding.h"
#include "spacemesh/util/vec.h"

namespace spacemesh {

// A stored normal is unit within this (|n| - 1); files keep doubles, so genuine normals meet it
// by nine orders of magnitude and a corrupt or unnormalised one does not.
inline constexpr double kNormalUnitTolerance = 1e-6;
// A stored normal is orthogonal to each Jacobian column J within this, relative to |J|:
// |n . J| <= 1e-6 |J|.
inline constexpr double kNormalJacobianTolerance = 1e-6;

// The unit normal of the 3-flat spanned by a, b, c in R^4, oriented so that (a, b, c, n) is
// positively oriented; all zero where a, b, c are linearly dependent.
Vec4 hyperplane_normal(const Vec4& a, const Vec4& b, const Vec4& c);

// What is wrong with one vertex's smooth data, or "" if nothing. Either pointer may be null (that
// array is absent). A vertex without a smooth normal stores all-NaN in both arrays; a vertex
// whose Jacobian is undefined but whose normal has a limit (the black hole's horizon) stores
// all-NaN in the Jacobian only. Otherwise every entry is finite, the normal is unit
// (kNormalUnitTolerance), orthogonal to the Jacobian's columns (kNormalJacobianTolerance) and
// oriented with them (det(J_x, J_y, J_z, n) > 0).
std::string vertex_smooth_data_problem(const Vec4* normal, const std::array<Vec4, 3>* jacobian);

// embedding_jacobian (the Jacobian of a space at a chart point) is declared in embedding.h.

}  // namespace spacemesh
