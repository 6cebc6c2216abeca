// The smooth geodesic model's host side: which model a walk and a launch use, and the per-tet
// records (vertex normals in each tet's own terms, and the hinges to its neighbours) that the
// kernel's smooth step reads (tracer/kernels/walk_smooth.h, docs/tracer.md).
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "spacemesh/meshing/packed_bases.h"

namespace spacemesh {

// How a ray bends between tets. kFlat is the dissertation's piecewise-flat walk (straight in each
// tet, unfolded across each face); kSmooth turns the direction by the interpolated vertex normals
// in every tet, following the smooth hypersurface; kSmoothUnlifted is the same turn applied to the
// in-tet direction without first lifting it to the smooth tangent space (a measured variant);
// kSmoothQuadratic is kSmooth with a quadratic (P2) normal field from the vertex normals and the
// exact normals at the edges' chart midpoints (CPU walkers and OpenCL; walk_smooth_quadratic.h).
// kConnection integrates the geodesic equation in the chart with the metric and Christoffel
// symbols interpolated from the vertices (intrinsic: it needs the mesh's metric, no embedding;
// CPU walkers and OpenCL, one ray per work-item; walk_connection.h, tracer/connection.h).
enum class GeodesicModel { kFlat, kSmooth, kSmoothUnlifted, kSmoothQuadratic, kConnection };
// How a chart direction becomes a ray. kAffine maps it through the start tet's affine chart map
// (the dissertation's launch); kSmooth takes the exact tangent J(p) v of the space, with J
// interpolated from the vertex Jacobians, and projects it orthogonally onto the start tet.
enum class LaunchModel { kAffine, kSmooth };

// "flat" | "smooth" | "smooth-unlifted" | "smooth-quadratic" | "connection"; Error naming
// `parameter` otherwise.
GeodesicModel parse_geodesic_model(const std::string& text, const std::string& parameter);
// "affine" | "smooth"; Error naming `parameter` otherwise.
LaunchModel parse_launch_model(const std::string& text, const std::string& parameter);
const char* geodesic_model_name(GeodesicModel model);
const char* launch_model_name(LaunchModel model);

// Whether `launch` can start rays that `geodesics` walks; a usage Error naming `parameter`
// otherwise. The connection model reads a ray's barycentric direction as the chart velocity
// sum_q dl_q X_q, so it needs the chart-linear (affine) launch: the smooth launch's direction is
// the exact tangent projected onto the start tet's secant plane in R^4, which differs from the
// chart velocity by O(h) (on the hypercone's 16822-tet shell, 4 degrees at a start point, and
// exits 0.15 off in the chart). chart_ray and Camera call this; every other pair is accepted.
void require_launch_fits(LaunchModel launch, GeodesicModel geodesics,
                         const std::string& parameter = "launch");

// Whether the mesh has a finite unit normal at some vertex (so that the smooth model can bend
// rays somewhere), and a Jacobian per vertex (so that the smooth launch can run).
bool has_vertex_normals(const PackedMesh& mesh);
bool has_vertex_jacobians(const PackedMesh& mesh);

// The geodesic model a walk takes where none is asked for. The connection where the mesh's space
// measures it better (SpaceInfo::connection_default: the hypercone, the wormhole and
// blackhole-isotropic, docs/ fidelity.md) and connection_metric takes the mesh (the space's default
// parameters). Otherwise, on an embedded mesh: smooth-quadratic where the mesh is a built-in space
// that its exact definition reproduces (exact_chart_normal accepts it), else smooth where the mesh
// has vertex normals, else flat. On an edge-length mesh (a metric space, no embedding): connection
// where connection_metric finds its metric (the mesh's own, or the named space's with default
// parameters that give the mesh's edge lengths), else flat.
// `connection_refused` non-empty says what the caller does that the connection cannot (a clause
// after "the connection model", e.g. kConnectionRefusesObjects): where the connection would be
// the default, the next of the models above is taken instead (smooth-quadratic on the hypercone
// and the wormhole, flat on an edge-length mesh), with a reason naming the clause.
// `reason` is empty where the default is the best model for the mesh and otherwise says, in one
// line, why the better models are not used.
struct GeodesicChoice {
  GeodesicModel model = GeodesicModel::kFlat;
  std::string reason;
};
GeodesicChoice default_geodesic_model(const PackedMesh& mesh,
                                      const std::string& connection_refused = {});
// The connection_refused clauses of what the connection model does not do yet: walk objects
// (the walkers refuse set_objects) and fly the camera (NavigationMesh refuses it).
inline constexpr const char* kConnectionRefusesObjects = "does not walk a scene with objects yet";
inline constexpr const char* kConnectionRefusesNavigation =
    "does not walk the camera's navigation yet";

// One tet's smooth record in double (walk_smooth.h's sm_tet_smooth describes the fields). A tet
// walks flat (normal and tangent all zero) where a vertex has no normal. Where every vertex has
// one but a vertex normal is more than acos(kMinNormalAlignment) from the tet's facet normal, it
// is unturned (normal[0] = kSmoothUnturned, normal[1..3] and tangent the chart map of the ray's
// R^4 tangent; flat where the mesh has no vertex Jacobians there): the kernel crosses it keeping
// the ray's R^4 tangent, as the quadratic model's unturned tets. Its hinges are always set.
inline constexpr double kMinNormalAlignment = 0.1;
inline constexpr double kSmoothUnturned = -1.0;  // SM_SMOOTH_UNTURNED
struct SmoothTet {
  std::array<double, 4> normal{};
  std::array<double, 16> tangent{};
  std::array<double, 4> hinge_cos{1, 1, 1, 1};
  std::array<double, 4> hinge_sin{};
  // Bit f: the exit normal at face f may be carried into the neighbour through the hinge.
  int32_t carry = 0;
  bool walks_smooth() const { return normal[0] > 0; }
  bool unturned() const { return normal[0] == kSmoothUnturned; }
};
// The records of every tet from the packed mesh's vertex normals (all flat without them).
std::vector<SmoothTet> smooth_tets(const PackedMesh& mesh);

// One tet's quadratic-normal record in double (walk_smooth_quadratic.h's sm_tet_smooth_quadratic
// describes the fields): nodes 0..3 the vertices, 4..9 the edge midpoints (0,1), (0,2), (0,3),
// (1,2), (1,3), (2,3). Flat (normal all zero) where a vertex has no normal. Unturned
// (normal[0] = kQuadraticUnturned, the hinges set, the rest zero) where every vertex has one but a
// vertex or midpoint normal is more than acos(kMinNormalAlignment) from the facet normal: the
// kernel crosses such a tet keeping the ray's R^4 tangent (walk_smooth_quadratic.h).
inline constexpr double kQuadraticUnturned = kSmoothUnturned;  // SM_QUADRATIC_UNTURNED
struct SmoothQuadraticTet {
  std::array<double, 10> normal{};
  std::array<double, 40> tangent{};
  std::array<double, 4> hinge_cos{1, 1, 1, 1};
  std::array<double, 4> hinge_sin{};
  // SmoothTet's carry: the faces where the exit normal goes on into the neighbour (the field on
  // a face depends only on its six nodes, the same vectors on both sides of such a face).
  int32_t carry = 0;
  bool walks_smooth() const { return normal[0] > 0; }
  // The kernel crosses the tet unturned through its hinges (walk_smooth_quadratic.h).
  bool unturned() const { return normal[0] == kQuadraticUnturned; }
};
// The unit normal of the smooth space at a chart point (all-NaN or non-finite where it has none).
using ChartNormal = std::function<Vec4(const Vec3&)>;
// The records of every tet: the vertex normals of the packed mesh and `normal` at the chart
// midpoint of every edge (called from several threads at once when `thread_safe`).
std::vector<SmoothQuadraticTet> smooth_quadratic_tets(const PackedMesh& mesh,
                                                      const ChartNormal& normal,
                                                      bool thread_safe = true);
// The exact normal of the mesh's named built-in space (its `space`, default parameters), checked
// against the mesh: the embedding must reproduce every vertex to 1e-9 (relative), else (an
// unnamed space, other parameters, an expression) an Error saying that smooth-quadratic needs the
// space's exact definition. Sets *thread_safe from the embedding.
ChartNormal exact_chart_normal(const PackedMesh& mesh, bool* thread_safe);

// The unit facet normal of tet t (orthogonal to its R^4 edges; (v1-v0, v2-v0, v3-v0, N) positive).
Vec4 tet_facet_normal(const PackedMesh& mesh, int32_t tet);

}  // namespace spacemesh
