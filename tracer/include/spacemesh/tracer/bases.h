// Packed bases: the tracer's view of a space-mesh. Every tet has 12 bases, one per half-edge
// (dissertation §4.3.1), stored tet-major: base index = 12*tet + 3*face + edge, where `face` is
// the local face (opposite local vertex `face`, listed outward by kTetFaceVertices) and `edge`
// the half-edge kTetFaceVertices[face][edge] -> kTetFaceVertices[face][(edge+1)%3]. Hence
// base / 3 is the half-face (4*tet + face) and base / 12 the tet. See docs/bases_format.md.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "spacemesh/meshing/space_mesh.h"

namespace spacemesh {

inline constexpr int kBasesPerTet = 12;

// One frame, laid out exactly like the kernel's sm_base with SM_REAL = double (walk.h).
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

struct PackedMesh {
  std::vector<PackedBase> bases;            // 12 per tet
  std::vector<Tet> tets;                    // global vertex indices, as in the space-mesh
  std::vector<int32_t> face_boundary;       // per half-face (4 per tet): boundary id, or -1 inside
  std::vector<Vec3> chart;                  // per vertex
  std::vector<Vec4> embedding;              // per vertex
  std::vector<Vec4> vertex_normals;                   // per vertex, or empty (see SpaceMesh)
  std::vector<std::array<Vec4, 3>> vertex_jacobians;  // per vertex, or empty
  std::vector<std::string> boundary_names;  // boundary id -> name
  std::string space;                        // the generator's space name, if known

  size_t tet_count() const { return tets.size(); }
  size_t vertex_count() const { return chart.size(); }
};

// Computes all bases from the R^4 edge lengths (the Gram matrix of each tet's edge vectors) and
// the cpair links from mesh.neighbors. Throws Error for a tet that is degenerate in R^4 or for
// neighbour information that does not match the tets.
PackedMesh pack_bases(const SpaceMesh& mesh);

// Checks sizes, index ranges, the fixed next/prev/pair layout, cpair∘cpair = id (into another
// tet, matching vertices and congruent faces), boundary ids, finite values and d, h, k > 0.
// Throws Error starting with `source` (a file name) and naming what is wrong.
void validate_packed_mesh(const PackedMesh& packed, const std::string& source);

// The .bases file (docs/bases_format.md), written atomically.
void write_bases_file(const PackedMesh& packed, const std::string& path);
void write_bases_file(const SpaceMesh& mesh, const std::string& path);

// Reads and fully validates a .bases file; corrupt or truncated files throw Error.
PackedMesh read_bases_file(const std::string& path);

// Loads what spacetrace can trace: a .bases file, or a .vtu space-mesh (bases computed on load).
PackedMesh load_tracer_mesh(const std::string& path);

// Chart and R^4 positions of a barycentric point (u,v,w) in base `base`.
Vec3 chart_point(const PackedMesh& packed, int32_t base, const std::array<double, 3>& uvw);
Vec4 embedding_point(const PackedMesh& packed, int32_t base, const std::array<double, 3>& uvw);

}  // namespace spacemesh
