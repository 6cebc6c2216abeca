// Things inside the space: the objects of a scene (util/scene.h, which io reads from scene files)
// binned per tet for the walk kernel, which stops a ray at the first object surface it meets, and
// what such a ray hit (docs/scenes.md).
//
// An object given in chart coordinates is the region of the space that those chart points fill:
// it is deformed by the space exactly as the space is (curved space has no rigid bodies), and
// its surface is intersected exactly, tet by tet, with the ray's straight chart segment there.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/util/scene.h"
#include "spacemesh/util/vec.h"

namespace spacemesh {

struct RayHit;

// The outward unit chart normal of `object` at the chart point `p` on (or very near) its surface.
// For a disc this is its own normal; a caller that wants the side facing a ray flips it.
Vec3 object_normal(const SceneObject& object, const Vec3& p);

// The rows of the inverse of the matrix whose columns are `object.axes`. For an ellipsoid they are
// the map W that sends it to the unit ball (u = W (p - center), the surface is |u| = 1); for a box
// its slab normals (its faces are n_a . (p - center) = +-half_size[a]): a chart box's axes
// themselves (they are orthonormal), a placed local box's the inverse of its frame.
std::array<Vec3, 3> object_inverse_axes(const SceneObject& object);

// The orthonormal tangent frame of a tet: three chart vectors, orthonormal in the metric
// G = J^T J of the tet's affine chart-to-R^4 map J (constant in the tet), made by Gram-Schmidt
// of the chart axes x, y, z in G, so frame[0] is along chart x and frame[1] in the chart xy plane.
// In columns, E = L^-T for the Cholesky factor G = L L^T.
std::array<Vec3, 3> tet_tangent_frame(const PackedMesh& mesh, int32_t tet);

// Where a frame = "local" object went: the tet that holds its centre, and whether the placed
// object's chart region leaves that tet (it is exact in the tet's flat geometry only).
struct LocalPlacement {
  int32_t tet = -1;
  bool overflows = false;
};
// A frame = "local" object placed in the chart through tet_tangent_frame of the tet that holds
// its centre: a sphere of metric radius r becomes the ellipsoid {c + r E u : |u| <= 1}, which is
// {p : (p - c)^T G (p - c) <= r^2}; a box's axes become E R (R its rotation, in the tet's frame),
// so the box is a chart parallelepiped with metric edge lengths `size`; a mesh's vertex
// c + R (s v) becomes c + E R (s v). Throws Error naming the object and the key 'center' when the
// centre is in no tet. A chart object is returned as it is (placement->tet = -1).
SceneObject place_local_object(const PackedMesh& mesh, const SceneObject& object,
                               LocalPlacement* placement);
// The same with a locator of `mesh` that the caller keeps (one for many objects).
class PointLocator;
SceneObject place_local_object(const PackedMesh& mesh, const PointLocator& locator,
                               const SceneObject& object, LocalPlacement* placement);

// A sphere in the chart that holds the whole object (used to bin it into tets).
struct BoundingSphere {
  Vec3 center{};
  double radius = 0;
};
BoundingSphere object_bounds(const SceneObject& object);

// A mesh object's triangles in a bounding volume hierarchy, so a ray tests the few triangles
// near it, not all of them. Node k is a leaf when count > 0 (triangles faces[first ..
// first + count)); otherwise its children are nodes k + 1 and `first`. Node 0 is the root.
struct MeshBvhNode {
  Vec3 lo{}, hi{};
  int32_t first = 0, count = 0;
};
struct MeshBvh {
  std::vector<MeshBvhNode> nodes;
  std::vector<int32_t> faces;  // face ids of the object, in leaf order
};
// Empty for an object that is not a mesh. Leaves hold at most 4 triangles.
MeshBvh build_mesh_bvh(const SceneObject& object);

// The objects binned per tet for the walk: tet t's candidates are
// tet_objects[tet_start[t] .. tet_start[t + 1]), every object whose bounding sphere reaches the
// tet (its chart box first, then the exact distance from the sphere's centre to the tet), so a
// ray tests only the few objects near the tets it walks. tet_chart holds each tet's four chart
// vertices (12 numbers, local vertex order), which the kernel maps its barycentric segment with.
struct ObjectIndex {
  std::vector<SceneObject> objects;
  std::vector<int32_t> tet_start;    // tet count + 1 (all zero without objects)
  std::vector<int32_t> tet_objects;  // object ids
  std::vector<std::array<double, 12>> tet_chart;
  std::vector<MeshBvh> meshes;  // per object; empty for the analytic shapes
  // Per object: where a frame = "local" one was placed (tet -1 for a chart object).
  std::vector<LocalPlacement> placements;
  bool empty() const { return objects.empty(); }
};
// `objects` as a scene gives them: frame = "local" ones are placed here (place_local_object),
// against this mesh, and `objects` of the index are the placed, chart-only objects.
ObjectIndex index_objects(const PackedMesh& mesh, std::vector<SceneObject> objects);

// An object's surface as chart triangles, for export (spacetrace scene-export): a mesh's own
// triangles, the others tessellated (a sphere as an icosphere of 1280 triangles, a box as 12, a
// cylinder and a disc with 64 segments around).
struct ObjectSurface {
  std::vector<Vec3> vertices;
  std::vector<std::array<int32_t, 3>> faces;
};
ObjectSurface object_surface(const SceneObject& object);

// Per object of `index`: the id of a boundary of the space that it overlaps, or -1. A sphere
// overlaps a boundary face that passes closer to its centre than its radius; every other shape
// when its chart box meets the face (a conservative test). Such an object is cut off where it
// crosses the boundary, since rays end there.
std::vector<int32_t> objects_on_boundaries(const PackedMesh& mesh, const ObjectIndex& index);

// What a ray that ended on an object hit: the object, the hit point in the chart and in R^4, the
// chart normal (unit, on the side the ray came from) and the same normal as a unit R^4 tangent of
// the hit tet (orthogonal to the surface in the space's metric), and the cosine between the ray's
// arrival direction and that normal in the metric (the headlight's Lambert factor, in [0, 1]).
struct ObjectHit {
  int32_t object = -1;
  Vec3 chart{};
  Vec4 embedding{};
  Vec3 normal{};
  Vec4 normal_embedding{};
  double cosine = 0;
};
// Throws Error when `hit` is not an object hit of `index`.
ObjectHit object_hit(const PackedMesh& mesh, const ObjectIndex& index, const RayHit& hit);

}  // namespace spacemesh
