// A closed triangle surface in chart coordinates: the boundary of a chart domain.
#pragma once

#include <string>
#include <vector>

#include "spacemesh/meshing/space_mesh.h"

namespace spacemesh {

struct TriangleSurface {
  std::vector<Vec3> vertices;
  std::vector<Tri> faces;
  std::string source;  // file name or generator, for messages
};

// Problems found on a surface, each with the offending face (or vertex) ids.
struct SurfaceReport {
  bool closed = true;
  bool manifold = true;
  bool self_intersecting = false;
  bool consistently_oriented = true;  // every edge of two faces is traversed once each way
  std::vector<int32_t> border_faces;  // faces with an edge that has no partner
  // Faces on an edge that both its faces traverse the same way; a single flipped face appears
  // once per edge it shares, so it leads the list.
  std::vector<int32_t> misoriented_faces;
  std::vector<int32_t> non_manifold_faces;  // faces on an edge shared by more than two faces
  std::vector<std::pair<int32_t, int32_t>> intersecting_pairs;
  bool ok() const {
    return closed && manifold && consistently_oriented && !self_intersecting && !empty;
  }
  bool empty = false;
  std::string describe() const;  // one paragraph naming the offenders
};

// Checks a surface with CGAL Polygon_mesh_processing before it is handed to TetGen.
SurfaceReport check_surface(const TriangleSurface& surface);

// Whether every vertex of `inner` lies strictly inside the closed surface `outer` (CGAL
// Side_of_triangle_mesh), and `inner` does not intersect `outer`.
bool surface_inside(const TriangleSurface& inner, const TriangleSurface& outer);

// Whether two closed surfaces cross or touch (CGAL Polygon_mesh_processing::do_intersect on their
// triangles; coinciding surfaces touch everywhere). Surfaces that are disjoint, nested or not,
// do not intersect.
bool surfaces_intersect(const TriangleSurface& a, const TriangleSurface& b);

// A point strictly inside a closed surface (for TetGen's hole list).
Vec3 interior_point(const TriangleSurface& surface);

// Generators of chart boundaries.
TriangleSurface make_icosphere(double radius, int subdivisions);
TriangleSurface make_box_surface(const Vec3& lo, const Vec3& hi, int cells_per_side);

}  // namespace spacemesh
