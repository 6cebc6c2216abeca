// Internal: the OpenMesh form of a 2D space-mesh. Points are the R^3 embedding; the chart
// position is a vertex property. Only meshing/src includes this (OpenMesh stays out of public
// headers).
#pragma once

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <string>

#include "spacemesh/meshing/space_mesh_2d.h"

namespace spacemesh::detail {

struct TwoDTraits : public OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
};
using TriMesh2D = OpenMesh::TriMesh_ArrayKernelT<TwoDTraits>;

struct OpenMesh2D {
  TriMesh2D mesh;
  OpenMesh::VPropHandleT<OpenMesh::Vec2d> chart;
  // Triangle index of each OpenMesh face (faces OpenMesh refused are missing), and the triangle
  // OpenMesh refused first (-1: none).
  std::vector<int32_t> face_triangle;
  int32_t refused_triangle = -1;
};

// Builds the half-edge form. A face OpenMesh refuses (a complex edge or vertex: non-manifold, or
// inconsistently oriented) is recorded in refused_triangle and left out.
inline void build_openmesh_2d(const SpaceMesh2D& m, OpenMesh2D& out) {
  out.mesh.add_property(out.chart, "chart");
  std::vector<TriMesh2D::VertexHandle> handles;
  handles.reserve(m.embedding.size());
  for (size_t i = 0; i < m.embedding.size(); ++i) {
    const Vec3& e = m.embedding[i];
    handles.push_back(out.mesh.add_vertex(TriMesh2D::Point(e[0], e[1], e[2])));
    out.mesh.property(out.chart, handles.back()) = OpenMesh::Vec2d(m.chart[i][0], m.chart[i][1]);
  }
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    const auto f = out.mesh.add_face(handles[tri[0]], handles[tri[1]], handles[tri[2]]);
    if (!f.is_valid()) {
      if (out.refused_triangle < 0) out.refused_triangle = static_cast<int32_t>(t);
      continue;
    }
    out.face_triangle.push_back(static_cast<int32_t>(t));
  }
}

}  // namespace spacemesh::detail
