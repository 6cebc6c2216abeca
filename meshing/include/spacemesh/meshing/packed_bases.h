// Packed bases: the intrinsic geometry of a space-mesh, as the tracer walks it. Every tet has
// 12 bases, one per half-edge
// (dissertation §4.3.1), stored tet-major: base index = 12*tet + 3*face + edge, where `face` is
// the local face (opposite local vertex `face`, listed outward by kTetFaceVertices) and `edge`
// the half-edge kTetFaceVertices[face][edge] -> kTetFaceVertices[face][(edge+1)%3]. Hence
// base / 3 is the half-face (4*tet + face) and base / 12 the tet. See docs/bases_format.md.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "spacemesh/meshing/metric.h"
#include "spacemesh/meshing/space_mesh.h"

namespace spacemesh {

inline constexpr int kBasesPerTet = 12;

// One frame: the .bases file's 64-byte record (docs/bases_format.md). The walk kernel's sm_base
// adds the reciprocals and the apex-height ratio the tracer derives from it.
struct PackedBase {
  double d, g, h;      // b = (d,0,0), c = (g,h,0)
  double i, j, k;      // apex e = (i,j,k)
  int32_t next, prev;  // b->c and c->a in the same face
  int32_t pair;        // b->a in the other face of the same tet holding edge ab
  int32_t cpair;       // b->a in the face-adjacent tet, or -1 on the boundary
};

// The local vertices (0..3) of the tet that a base slot (0..11) names: half-edge a->b of face
// (a,b,c), apex e. Barycentric (u,v,w) are the weights of b, c, e; a gets 1-u-v-w.
struct BaseVertices {
  int a, b, c, e;
};
BaseVertices base_vertices(int slot);

// The links every tet's bases share, fixed by the slot layout: next (b->c) and prev (c->a) in the
// same face, and pair (b->a in the other face holding edge ab), as slots 0..11 of the same tet.
// The walk kernel has the same tables (sm_slot_next/prev/pair); the tracer tests that they agree.
struct SlotLinks {
  int next, prev, pair;
};
SlotLinks slot_links(int slot);

struct PackedMesh {
  std::vector<PackedBase> bases;       // 12 per tet
  std::vector<Tet> tets;               // global vertex indices, as in the space-mesh
  std::vector<int32_t> face_boundary;  // per half-face (4 per tet): boundary id, or -1 inside
  std::vector<Vec3> chart;             // per vertex
  std::vector<Vec4> embedding;         // per vertex, or empty for an intrinsic (edge-length) mesh
  std::vector<Vec4> vertex_normals;    // per vertex, or empty (see SpaceMesh)
  std::vector<std::array<Vec4, 3>> vertex_jacobians;  // per vertex, or empty
  std::vector<std::string> boundary_names;            // boundary id -> name
  std::string space;                                  // the generator's space name, if known
  // Per vertex, its gluing representative (SpaceMesh::glued_vertex), or empty: a cpair across a
  // glued face links half-edges whose vertices are glued copies rather than the same ids.
  std::vector<int32_t> glued_vertex;
  // The chart metric where the caller knows it (space_metric, or an induced one); empty
  // otherwise. pack_bases leaves it empty; the connection geodesic model (tracer/connection.h)
  // needs it.
  Metric metric;

  size_t tet_count() const { return tets.size(); }
  size_t vertex_count() const { return chart.size(); }
  bool has_embedding() const { return !embedding.empty(); }
};

// Computes all bases from the R^4 edge lengths (the Gram matrix of each tet's edge vectors) and
// the cpair links from mesh.neighbors. Throws Error for a tet that is degenerate in R^4 or for
// neighbour information that does not match the tets.
// A mesh with edge lengths (SpaceMesh::edge_lengths) is packed from those instead, and its
// packed embedding is left empty: the tracer then walks the intrinsic geometry alone.
PackedMesh pack_bases(const SpaceMesh& mesh);

// Checks sizes, index ranges, the fixed next/prev/pair layout, cpair∘cpair = id (into another
// tet, matching vertices, or glued copies of them, and congruent faces), the gluing map, boundary
// ids, finite values and d, h, k > 0. Throws Error starting with `source` (a file name) and naming
// what is wrong.
void validate_packed_mesh(const PackedMesh& packed, const std::string& source);

// The four corners of a tet placed isometrically: its R^4 positions where the mesh has an
// embedding, else the frame of base slot 0 laid out in R^3 x {0} (vertex 1 at the origin, 2 on
// the x axis, 3 in the xy plane). Without an embedding only differences within one tet mean
// anything, which is all the launch, the camera frame and exit directions need.
std::array<Vec4, 4> tet_corner_positions(const PackedMesh& packed, int32_t tet);

// The six edge lengths of a packed tet (kTetEdgeVertices order), read off its slot-0 frame.
TetEdgeLengths packed_edge_lengths(const PackedMesh& packed, int32_t tet);

// Chart and R^4 positions of a barycentric point (u,v,w) in base `base`.
Vec3 chart_point(const PackedMesh& packed, int32_t base, const std::array<double, 3>& uvw);
// embedding_point needs an embedding (all-NaN without one; callers check has_embedding()).
Vec4 embedding_point(const PackedMesh& packed, int32_t base, const std::array<double, 3>& uvw);

}  // namespace spacemesh
