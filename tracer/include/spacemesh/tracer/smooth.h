// The smooth geodesic model's host side: which model a walk and a launch use, and the per-tet
// records (vertex normals in each tet's own terms, and the hinges to its neighbours) that the
// kernel's smooth step reads (tracer/kernels/walk_smooth.h, docs/tracer.md).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "spacemesh/meshing/packed_bases.h"

namespace spacemesh {

// How a ray bends between tets. kFlat is the dissertation's piecewise-flat walk (straight in each
// tet, unfolded across each face); kSmooth turns the direction by the interpolated vertex normals
// in every tet, following the smooth hypersurface; kSmoothUnlifted is the same turn applied to the
// in-tet direction without first lifting it to the smooth tangent space (a measured variant).
enum class GeodesicModel { kFlat, kSmooth, kSmoothUnlifted };
// How a chart direction becomes a ray. kAffine maps it through the start tet's affine chart map
// (the dissertation's launch); kSmooth takes the exact tangent J(p) v of the space, with J
// interpolated from the vertex Jacobians, and projects it orthogonally onto the start tet.
enum class LaunchModel { kAffine, kSmooth };

// "flat" | "smooth" | "smooth-unlifted"; Error naming `parameter` otherwise.
GeodesicModel parse_geodesic_model(const std::string& text, const std::string& parameter);
// "affine" | "smooth"; Error naming `parameter` otherwise.
LaunchModel parse_launch_model(const std::string& text, const std::string& parameter);
const char* geodesic_model_name(GeodesicModel model);
const char* launch_model_name(LaunchModel model);

// Whether the mesh has a finite unit normal at some vertex (so that the smooth model can bend
// rays somewhere), and a Jacobian per vertex (so that the smooth launch can run).
bool has_vertex_normals(const PackedMesh& mesh);
bool has_vertex_jacobians(const PackedMesh& mesh);

// One tet's smooth record in double (walk_smooth.h's sm_tet_smooth describes the fields). A tet
// walks flat (normal all zero) where a vertex has no normal or where a vertex normal is more than
// acos(kMinNormalAlignment) from the tet's facet normal.
inline constexpr double kMinNormalAlignment = 0.1;
struct SmoothTet {
  std::array<double, 4> normal{};
  std::array<double, 16> tangent{};
  std::array<double, 4> hinge_cos{1, 1, 1, 1};
  std::array<double, 4> hinge_sin{};
  // Bit f: the exit normal at face f may be carried into the neighbour through the hinge.
  int32_t carry = 0;
  bool walks_smooth() const { return normal[0] > 0; }
};
// The records of every tet from the packed mesh's vertex normals (all flat without them).
std::vector<SmoothTet> smooth_tets(const PackedMesh& mesh);

// The unit facet normal of tet t (orthogonal to its R^4 edges; (v1-v0, v2-v0, v3-v0, N) positive).
Vec4 tet_facet_normal(const PackedMesh& mesh, int32_t tet);

}  // namespace spacemesh
