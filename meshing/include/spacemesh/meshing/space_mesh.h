// The space-mesh data model: a tetrahedral mesh of a 3D chart domain whose vertices are also
// placed in R^4 by an embedding. Connectivity (tets, neighbours, boundary faces) is kept apart
// from geometry (chart and embedding coordinates) so algorithms can take only what they need.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "spacemesh/util/vec.h"

namespace spacemesh {

using Tet = std::array<int32_t, 4>;
using Tri = std::array<int32_t, 3>;

// Local face f of a tet is the face opposite local vertex f. kTetFaceVertices[f] lists it so that
// its normal (right-hand rule) points out of a positively oriented tet.
inline constexpr int kTetFaceVertices[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

inline constexpr int32_t kNoNeighbor = -1;

// The six edges of a tet in VTK's order (vtkTetra::GetEdgeArray): edge e joins local vertices
// kTetEdgeVertices[e][0] and [1]. SpaceMesh::edge_lengths and the .vtu's edge_lengths cell
// array list a tet's lengths in this order.
inline constexpr int kTetEdgeVertices[6][2] = {{0, 1}, {1, 2}, {0, 2}, {0, 3}, {1, 3}, {2, 3}};
using TetEdgeLengths = std::array<double, 6>;

// The index (0..5) of the edge joining local vertices a and b (a != b, both in 0..3).
constexpr int tet_edge_index(int a, int b) {
  const int lo = a < b ? a : b, hi = a < b ? b : a;
  return lo == 0 ? (hi == 1 ? 0 : hi == 2 ? 2 : 3) : lo == 1 ? (hi == 2 ? 1 : 4) : 5;
}

// A triangle on the boundary of the mesh, oriented outward.
struct BoundaryFace {
  Tri vertices{};
  int32_t tet = -1;         // the tet it belongs to
  int8_t local_face = -1;   // which local face of that tet
  int32_t boundary_id = 0;  // index into SpaceMesh::boundary_names
};

// Everything needed to reproduce a mesh: the generator, its parameters and options, and the spec
// (TOML text) that produced it.
struct MeshMetadata {
  std::string space;                           // e.g. "blackhole"
  std::map<std::string, double> parameters;    // e.g. rs = 1
  std::map<std::string, std::string> options;  // e.g. max_volume = "0.01", chart = "..."
  std::string spec_toml;                       // the full spec, reproducible with --spec
};

// Optional record of how tets were produced from prisms by extrusion (see meshing/extrude.h).
// prism_vertices[p] = (bottom a,b,c, top a',b',c'); tet_prism[t] = the prism that tet t came from.
struct PrismRecord {
  std::vector<std::array<int32_t, 6>> prism_vertices;
  std::vector<int32_t> tet_prism;
};

struct SpaceMesh {
  // Geometry, one entry per vertex.
  std::vector<Vec3> chart;      // coordinates in the chart that was tetrahedralized
  std::vector<Vec4> embedding;  // position in R^4
  // The separate `w` point array of a file read back (a copy of embedding[v][3] for viewers);
  // empty for meshes built in memory. The checks compare the two.
  std::vector<double> stored_w;
  // The smooth space at each vertex, where its definition gives it (empty otherwise): the unit
  // normal of the embedded hypersurface in R^4 and the embedding's Jacobian (the R^4 images of
  // the chart axes x, y, z). Smooth geodesics and the smooth launch use them.
  std::vector<Vec4> vertex_normals;
  std::vector<std::array<Vec4, 3>> vertex_jacobians;
  // Intrinsic geometry: per tet, its six edge lengths in kTetEdgeVertices order, or empty. A
  // metric space (meshing/metric.h) has these and no embedding, since no map into R^4 need exist.
  // When present the bases come from them (a tet's frames depend only on its edge lengths), and
  // `embedding` may be empty.
  std::vector<TetEdgeLengths> edge_lengths;

  // Connectivity.
  std::vector<Tet> tets;       // positively oriented in the chart (VTK convention)
  std::vector<Tet> neighbors;  // neighbors[t][f]: tet across local face f, or kNoNeighbor
  std::vector<BoundaryFace> boundary_faces;
  std::vector<std::string> boundary_names;  // boundary id -> name ("outer", "inner", ...)

  PrismRecord prisms;  // empty unless built from prisms
  MeshMetadata metadata;

  // Gluing (docs/gluing.md): per vertex, the representative of the vertices glued to it (itself
  // for a representative), or empty when nothing is glued. Glued copies keep their own chart and
  // R^4 positions (a periodic box keeps both sides of each glued face), so every tet's frames
  // come from its own corners; faces match, and so neighbours are found, by representatives.
  std::vector<int32_t> glued_vertex;

  size_t vertex_count() const { return chart.size(); }
  size_t tet_count() const { return tets.size(); }
  bool has_embedding() const { return !embedding.empty(); }
  bool has_edge_lengths() const { return !edge_lengths.empty(); }
};

// The six edge lengths of tet t: the stored ones where the mesh has edge lengths, else the R^4
// distances between its embedded corners.
TetEdgeLengths tet_edge_lengths(const SpaceMesh& mesh, int32_t t);

// The vertex that `v` is glued to (its representative), or v itself when nothing is glued.
inline int32_t glue_representative(const SpaceMesh& mesh, int32_t v) {
  return mesh.glued_vertex.empty() ? v : mesh.glued_vertex[v];
}
// The tets with every vertex replaced by its representative: the glued (quotient) topology.
std::vector<Tet> glued_tets(const SpaceMesh& mesh);
// Whether local face f of tet t is glued: it has a neighbour whose face has other vertex ids.
bool is_glued_face(const SpaceMesh& mesh, int32_t t, int f);

// Recomputes `neighbors` from `tets` by matching faces (by representatives, so glued faces
// become neighbours). Faces shared by more than two tets are
// left unmatched beyond the first pair; check_mesh reports them.
void compute_neighbors(SpaceMesh& mesh);

// Rebuilds `boundary_faces` from the unmatched faces, keeping the boundary id of any face whose
// vertex triple was already tagged, and giving `default_id` to the rest.
void rebuild_boundary_faces(SpaceMesh& mesh, int32_t default_id = 0);

// Makes every tet positively oriented in the chart by swapping two vertices where needed.
// Returns how many tets were flipped.
size_t orient_tets_positively(SpaceMesh& mesh);

// Signed volume of tet t in the chart: positive for the VTK convention.
double chart_volume(const SpaceMesh& mesh, int32_t t);

// Unsigned 3-volume of tet t in R^4 (Gram determinant of its edge vectors).
double embedding_volume(const SpaceMesh& mesh, int32_t t);

// Area of a boundary face in R^4.
double embedding_area(const SpaceMesh& mesh, const BoundaryFace& face);

// Index of a boundary by name, or -1.
int32_t boundary_id_of(const SpaceMesh& mesh, const std::string& name);

}  // namespace spacemesh

namespace spacemesh {

// Renumbers the tets along a Morton (Z-order) curve through their chart centroids, so that tets
// close in space are close in memory. A ray walks from a tet to a face neighbour, and in a frame
// neighbouring rays walk neighbouring tets, so this order turns most of the tracer's neighbour
// reads into cache hits (docs/performance.md gives the gain). Neighbours, boundary faces and the
// prism record follow the new numbering; vertices keep theirs (the prism splits depend on the
// global vertex order). Returns the permutation: new tet n was old tet order[n].
std::vector<int32_t> reorder_tets_for_locality(SpaceMesh& mesh);

}  // namespace spacemesh
