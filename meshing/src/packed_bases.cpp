#include "spacemesh/meshing/packed_bases.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "spacemesh/meshing/embedding.h"
#include "spacemesh/meshing/smooth_data.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/parallel.h"

namespace spacemesh {

static_assert(sizeof(PackedBase) == 64, "PackedBase is the .bases record (docs/bases_format.md)");

BaseVertices base_vertices(int slot) {
  const int face = slot / 3;
  const int edge = slot % 3;
  return {kTetFaceVertices[face][edge], kTetFaceVertices[face][(edge + 1) % 3],
          kTetFaceVertices[face][(edge + 2) % 3], face};
}

namespace {

// Slot of the half-edge from local vertex `from` to local vertex `to` in local face `face`.
int slot_of_half_edge(int face, int from, int to) {
  for (int edge = 0; edge < 3; ++edge)
    if (kTetFaceVertices[face][edge] == from && kTetFaceVertices[face][(edge + 1) % 3] == to)
      return face * 3 + edge;
  return -1;
}

// next/prev/pair are fixed by the layout; computed once.
const std::array<SlotLinks, kBasesPerTet>& canonical_links() {
  static const std::array<SlotLinks, kBasesPerTet> links = [] {
    std::array<SlotLinks, kBasesPerTet> result{};
    for (int slot = 0; slot < kBasesPerTet; ++slot) {
      const int face = slot / 3;
      const int edge = slot % 3;
      const BaseVertices v = base_vertices(slot);
      // The other face holding edge ab is the one opposite c; it runs the edge as b->a.
      result[slot] = {face * 3 + (edge + 1) % 3, face * 3 + (edge + 2) % 3,
                      slot_of_half_edge(v.c, v.b, v.a)};
    }
    return result;
  }();
  return links;
}

// The frame of one slot from the R^4 positions of the tet's vertices, written out as the
// dissertation's construction (§4.3.1): with the edge vectors B = b-a, C = c-a, E = e-a,
//   d = |B|, g = C.B / d, h = sqrt(|C|^2 - g^2),
//   i = E.B / d, j = (E.C - g i) / h, k = sqrt(|E|^2 - i^2 - j^2),
// which is the Cholesky factor of the Gram matrix of (B, C, E). Spelled out rather than through
// a general 3x3 factorisation because it runs 12 times per tet on every load (validation
// recomputes it), where the general routine dominated pack_bases.
// The Cholesky factor of a slot's Gram matrix (bb = B.B, cb = C.B, ...), with the tet's size
// setting the degeneracy floor.
bool frame_of_gram(double bb, double cc, double ee, double cb, double eb, double ec,
                   PackedBase& out) {
  // A tet that is flat in R^4 has a (near-)zero pivot; relative to its size it is degenerate.
  const double scale = std::sqrt(bb + cc + ee);
  const double floor = 1e-12 * scale;
  if (!(bb > 0)) return false;
  out.d = std::sqrt(bb);
  out.g = cb / out.d;
  const double hh = cc - out.g * out.g;
  if (!(hh > 0)) return false;
  out.h = std::sqrt(hh);
  out.i = eb / out.d;
  out.j = (ec - out.g * out.i) / out.h;
  const double kk = ee - out.i * out.i - out.j * out.j;
  if (!(kk > 0)) return false;
  out.k = std::sqrt(kk);
  return std::isfinite(out.k) && std::isfinite(out.j) && out.d > floor && out.h > floor &&
         out.k > floor;
}

bool frame_of_slot(const std::array<Vec4, 4>& corners, int slot, PackedBase& out) {
  const BaseVertices v = base_vertices(slot);
  double edge_b[4], edge_c[4], edge_e[4];
  for (int n = 0; n < 4; ++n) {
    edge_b[n] = corners[v.b][n] - corners[v.a][n];
    edge_c[n] = corners[v.c][n] - corners[v.a][n];
    edge_e[n] = corners[v.e][n] - corners[v.a][n];
  }
  auto dot = [](const double* x, const double* y) {
    return x[0] * y[0] + x[1] * y[1] + x[2] * y[2] + x[3] * y[3];
  };
  return frame_of_gram(dot(edge_b, edge_b), dot(edge_c, edge_c), dot(edge_e, edge_e),
                       dot(edge_c, edge_b), dot(edge_e, edge_b), dot(edge_e, edge_c), out);
}

// The same frame from the tet's six edge lengths alone: the Gram matrix of the edges from a by
// the polarisation identity, B.C = (|ab|^2 + |ac|^2 - |bc|^2) / 2.
bool frame_of_slot(const TetEdgeLengths& lengths, int slot, PackedBase& out) {
  const BaseVertices v = base_vertices(slot);
  auto sq = [&](int x, int y) {
    const double l = lengths[tet_edge_index(x, y)];
    return l * l;
  };
  const double ab = sq(v.a, v.b), ac = sq(v.a, v.c), ae = sq(v.a, v.e);
  return frame_of_gram(ab, ac, ae, 0.5 * (ab + ac - sq(v.b, v.c)), 0.5 * (ab + ae - sq(v.b, v.e)),
                       0.5 * (ac + ae - sq(v.c, v.e)), out);
}

std::array<Vec4, 4> tet_corners(const std::vector<Vec4>& embedding, const Tet& tet) {
  return {embedding[tet[0]], embedding[tet[1]], embedding[tet[2]], embedding[tet[3]]};
}

// The vertex's gluing representative (itself where nothing is glued).
inline int32_t representative(const std::vector<int32_t>& glued, int32_t v) {
  return glued.empty() ? v : glued[v];
}

// The half-edge b->a (global vertex ids, compared by gluing representative) with third vertex c
// in tet `tet`, or -1.
int32_t find_matching_base(const std::vector<Tet>& tets, const std::vector<int32_t>& glued,
                           int32_t tet, int32_t global_a, int32_t global_b, int32_t global_c) {
  const Tet& v = tets[tet];
  global_a = representative(glued, global_a);
  global_b = representative(glued, global_b);
  global_c = representative(glued, global_c);
  for (int slot = 0; slot < kBasesPerTet; ++slot) {
    const BaseVertices local = base_vertices(slot);
    if (representative(glued, v[local.a]) == global_b &&
        representative(glued, v[local.b]) == global_a &&
        representative(glued, v[local.c]) == global_c)
      return tet * kBasesPerTet + slot;
  }
  return -1;
}

std::string describe_tet(const Tet& v) {
  std::ostringstream s;
  s << "(" << v[0] << ", " << v[1] << ", " << v[2] << ", " << v[3] << ")";
  return s.str();
}

// validate_packed_mesh, with the frame recomputation optional (pack_bases has just made them).
void validate_packed_structure(const PackedMesh& packed, const std::string& source,
                               bool recompute_frames);

}  // namespace

SlotLinks slot_links(int slot) {
  if (slot < 0 || slot >= kBasesPerTet)
    throw Error("slot must be in 0.." + std::to_string(kBasesPerTet - 1) + ", got " +
                std::to_string(slot));
  return canonical_links()[slot];
}

PackedMesh pack_bases(const SpaceMesh& mesh) {
  const size_t tet_count = mesh.tets.size();
  const bool intrinsic = mesh.has_edge_lengths();
  if (intrinsic && mesh.edge_lengths.size() != tet_count)
    throw Error("space-mesh has " + std::to_string(mesh.edge_lengths.size()) +
                " edge-length records for " + std::to_string(tet_count) + " tets");
  if (!intrinsic && mesh.embedding.size() != mesh.chart.size())
    throw Error("space-mesh has " + std::to_string(mesh.chart.size()) + " chart positions but " +
                std::to_string(mesh.embedding.size()) + " embedding positions");
  if (mesh.neighbors.size() != tet_count)
    throw Error("space-mesh has no neighbour information (compute_neighbors was not run)");
  PackedMesh packed;
  packed.tets = mesh.tets;
  packed.chart = mesh.chart;
  // An intrinsic mesh's frames come from its lengths; an embedding beside them would be checked
  // against frames it did not make, so the packed mesh carries none.
  if (!intrinsic) packed.embedding = mesh.embedding;
  packed.boundary_names = mesh.boundary_names;
  packed.space = mesh.metadata.space;
  packed.glued_vertex = mesh.glued_vertex;
  if (!mesh.glued_vertex.empty() && mesh.glued_vertex.size() != mesh.chart.size())
    throw Error("space-mesh has " + std::to_string(mesh.glued_vertex.size()) +
                " gluing entries for " + std::to_string(mesh.chart.size()) + " vertices");
  for (int32_t g : mesh.glued_vertex)
    if (g < 0 || static_cast<size_t>(g) >= mesh.chart.size())
      throw Error("space-mesh glues a vertex to " + std::to_string(g) + ", out of range");
  packed.bases.resize(tet_count * kBasesPerTet);
  packed.face_boundary.assign(tet_count * 4, -1);

  for (const Tet& tet : mesh.tets)
    for (int32_t vertex : tet)
      if (vertex < 0 || static_cast<size_t>(vertex) >= mesh.chart.size())
        throw Error("space-mesh tet " + describe_tet(tet) + " names vertex " +
                    std::to_string(vertex) + ", out of range");

  // The smooth space at the vertices: the definition's where it came with the mesh, else normals
  // estimated from the mesh (and no Jacobians: the launch is then affine).
  for (const auto& [count, what] : {std::pair{mesh.vertex_normals.size(), "vertex normals"},
                                    std::pair{mesh.vertex_jacobians.size(), "vertex Jacobians"}})
    if (count != 0 && count != mesh.chart.size())
      throw Error("space-mesh has " + std::to_string(count) + " " + what + " for " +
                  std::to_string(mesh.chart.size()) + " vertices");
  // Normals are estimated only from an embedding: an intrinsic mesh has none (the smooth model
  // then falls back to flat).
  packed.vertex_normals = !mesh.vertex_normals.empty() ? mesh.vertex_normals
                          : intrinsic                  ? std::vector<Vec4>{}
                                                       : estimate_vertex_normals(mesh);
  packed.vertex_jacobians = mesh.vertex_jacobians;

  const auto& links = canonical_links();
  // Tets are independent (each writes only its own 12 bases), so they are packed in parallel;
  // the first error is the serial loop's.
  parallel_for(tet_count, [&](size_t t) {
    const Tet& tet = mesh.tets[t];
    const std::array<Vec4, 4> corners =
        intrinsic ? std::array<Vec4, 4>{} : tet_corners(mesh.embedding, tet);
    const int32_t first = static_cast<int32_t>(t) * kBasesPerTet;
    for (int slot = 0; slot < kBasesPerTet; ++slot) {
      PackedBase& base = packed.bases[first + slot];
      if (intrinsic ? !frame_of_slot(mesh.edge_lengths[t], slot, base)
                    : !frame_of_slot(corners, slot, base))
        throw Error("space-mesh tet " + std::to_string(t) + " " + describe_tet(tet) +
                    (intrinsic ? " has edge lengths that no tet of non-zero volume has"
                               : " is degenerate in R^4 (zero volume)") +
                    "; the tracer cannot build its frames");
      base.next = first + links[slot].next;
      base.prev = first + links[slot].prev;
      base.pair = first + links[slot].pair;
      base.cpair = -1;
      const int face = slot / 3;
      const int32_t neighbor = mesh.neighbors[t][face];
      if (neighbor == kNoNeighbor) continue;
      if (neighbor < 0 || static_cast<size_t>(neighbor) >= tet_count)
        throw Error("space-mesh neighbour " + std::to_string(neighbor) + " of tet " +
                    std::to_string(t) + " is out of range");
      const BaseVertices v = base_vertices(slot);
      base.cpair =
          find_matching_base(mesh.tets, mesh.glued_vertex, neighbor, tet[v.a], tet[v.b], tet[v.c]);
      if (base.cpair < 0)
        throw Error("space-mesh tets " + std::to_string(t) + " and " + std::to_string(neighbor) +
                    " are neighbours but do not share face " + std::to_string(face) +
                    " with opposite orientation (inconsistently oriented tets?)");
    }
  });
  for (const BoundaryFace& face : mesh.boundary_faces) {
    if (face.tet < 0 || static_cast<size_t>(face.tet) >= tet_count || face.local_face < 0 ||
        face.local_face > 3)
      throw Error("space-mesh boundary face names tet " + std::to_string(face.tet) + " face " +
                  std::to_string(face.local_face) + ", out of range");
    packed.face_boundary[4 * face.tet + face.local_face] = face.boundary_id;
  }
  // Boundary half-faces the mesh did not tag still end rays; they get boundary 0.
  for (size_t t = 0; t < tet_count; ++t)
    for (int face = 0; face < 4; ++face)
      if (mesh.neighbors[t][face] == kNoNeighbor && packed.face_boundary[4 * t + face] < 0)
        packed.face_boundary[4 * t + face] = 0;
  // The frames were just computed by frame_of_slot; recomputing them to compare would be a
  // tautology, so only the structure is checked here.
  validate_packed_structure(packed, "space-mesh", /*recompute_frames=*/false);
  return packed;
}

void validate_packed_mesh(const PackedMesh& packed, const std::string& source) {
  validate_packed_structure(packed, source, /*recompute_frames=*/true);
}

namespace {

void validate_packed_structure(const PackedMesh& packed, const std::string& source,
                               bool recompute_frames) {
  auto fail = [&](const std::string& what) { throw Error(source + ": " + what); };
  const size_t tet_count = packed.tets.size();
  const size_t vertex_count = packed.chart.size();
  if (packed.bases.size() != tet_count * kBasesPerTet)
    fail(std::to_string(packed.bases.size()) + " bases for " + std::to_string(tet_count) +
         " tets (need 12 per tet)");
  if (packed.face_boundary.size() != tet_count * 4)
    fail(std::to_string(packed.face_boundary.size()) + " face boundary ids for " +
         std::to_string(tet_count) + " tets (need 4 per tet)");
  // No embedding at all is an intrinsic (edge-length) mesh.
  const bool intrinsic = packed.embedding.empty();
  if (!intrinsic && packed.embedding.size() != vertex_count)
    fail(std::to_string(vertex_count) + " chart positions but " +
         std::to_string(packed.embedding.size()) + " embedding positions");
  if (tet_count == 0) fail("the mesh has no tets");
  if (!packed.vertex_normals.empty() && packed.vertex_normals.size() != vertex_count)
    fail(std::to_string(packed.vertex_normals.size()) + " vertex normals for " +
         std::to_string(vertex_count) + " vertices (need one per vertex, or none)");
  if (!packed.vertex_jacobians.empty() && packed.vertex_jacobians.size() != vertex_count)
    fail(std::to_string(packed.vertex_jacobians.size()) + " vertex Jacobians for " +
         std::to_string(vertex_count) + " vertices (need one per vertex, or none)");
  for (size_t p = 0; p < packed.vertex_normals.size() || p < packed.vertex_jacobians.size(); ++p) {
    const std::string problem = vertex_smooth_data_problem(
        packed.vertex_normals.empty() ? nullptr : &packed.vertex_normals[p],
        packed.vertex_jacobians.empty() ? nullptr : &packed.vertex_jacobians[p]);
    if (!problem.empty()) fail("vertex " + std::to_string(p) + ": " + problem);
  }
  if (tet_count * kBasesPerTet > static_cast<size_t>(INT32_MAX))
    fail("too many tets for 32-bit base indices");
  const std::vector<int32_t>& glued = packed.glued_vertex;
  if (!glued.empty() && glued.size() != vertex_count)
    fail(std::to_string(glued.size()) + " gluing entries for " + std::to_string(vertex_count) +
         " vertices (need one per vertex, or none)");
  for (size_t p = 0; p < glued.size(); ++p)
    if (glued[p] < 0 || static_cast<size_t>(glued[p]) >= vertex_count ||
        glued[glued[p]] != glued[p])
      fail("vertex " + std::to_string(p) + " is glued to " + std::to_string(glued[p]) +
           ", which is out of range or not its own representative");
  for (size_t p = 0; p < vertex_count; ++p) {
    for (double x : packed.chart[p])
      if (!std::isfinite(x))
        fail("chart position of vertex " + std::to_string(p) + " is not finite");
    for (double x : intrinsic ? Vec4{} : packed.embedding[p])
      if (!std::isfinite(x))
        fail("embedding position of vertex " + std::to_string(p) + " is not finite");
  }
  for (size_t t = 0; t < tet_count; ++t)
    for (int32_t vertex : packed.tets[t])
      if (vertex < 0 || static_cast<size_t>(vertex) >= vertex_count)
        fail("tet " + std::to_string(t) + " names vertex " + std::to_string(vertex) +
             ", out of range [0, " + std::to_string(vertex_count) + ")");

  const auto& links = canonical_links();
  const int32_t base_count = static_cast<int32_t>(packed.bases.size());
  // Per tet in parallel (every check reads only), reporting the serial loop's first failure.
  parallel_for(tet_count, [&](size_t tet_index) {
    const int32_t tet = static_cast<int32_t>(tet_index);
    const std::array<Vec4, 4> corners =
        intrinsic ? std::array<Vec4, 4>{} : tet_corners(packed.embedding, packed.tets[tet]);
    // Without an embedding the frames must all be those of one set of six lengths (slot 0's).
    const TetEdgeLengths lengths =
        intrinsic && recompute_frames ? packed_edge_lengths(packed, tet) : TetEdgeLengths{};
    for (int slot = 0; slot < kBasesPerTet; ++slot) {
      const int32_t index = tet * kBasesPerTet + slot;
      const PackedBase& base = packed.bases[index];
      // Built only for a message: a string per base would cost more than the checks.
      auto name_of = [&] {
        return "base " + std::to_string(index) + " (tet " + std::to_string(tet) + ")";
      };
      for (double x : {base.d, base.g, base.h, base.i, base.j, base.k})
        if (!std::isfinite(x)) fail(name_of() + " has a non-finite frame value");
      if (!(base.d > 0) || !(base.h > 0) || !(base.k > 0))
        fail(name_of() + " has d, h, k = " + std::to_string(base.d) + ", " +
             std::to_string(base.h) + ", " + std::to_string(base.k) + "; all must be > 0");
      const int32_t first = tet * kBasesPerTet;
      if (base.next != first + links[slot].next || base.prev != first + links[slot].prev ||
          base.pair != first + links[slot].pair)
        fail(name_of() + " has next/prev/pair " + std::to_string(base.next) + "/" +
             std::to_string(base.prev) + "/" + std::to_string(base.pair) +
             " that break the tet-major layout");
      // Frames must be those of the stored embedding: recompute and compare.
      PackedBase expected{};
      if (recompute_frames) {
        if (intrinsic ? !frame_of_slot(lengths, slot, expected)
                      : !frame_of_slot(corners, slot, expected))
          fail("tet " + std::to_string(tet) + " is degenerate" + (intrinsic ? "" : " in R^4"));
        const double tolerance = 1e-9 * (expected.d + std::abs(expected.g) + expected.h +
                                         std::abs(expected.i) + std::abs(expected.j) + expected.k);
        if (std::abs(base.d - expected.d) > tolerance ||
            std::abs(base.g - expected.g) > tolerance ||
            std::abs(base.h - expected.h) > tolerance ||
            std::abs(base.i - expected.i) > tolerance ||
            std::abs(base.j - expected.j) > tolerance || std::abs(base.k - expected.k) > tolerance)
          fail(name_of() + (intrinsic ? " has a frame that does not match the edge lengths of its "
                                        "other frames"
                                      : " has a frame that does not match the R^4 positions of "
                                        "its tet"));
      }

      const int32_t boundary = packed.face_boundary[index / 3];
      if (base.cpair == -1) {
        if (boundary < 0)
          fail(name_of() + " is on the boundary (cpair = -1) but its face has no boundary id");
        if (!packed.boundary_names.empty() &&
            static_cast<size_t>(boundary) >= packed.boundary_names.size())
          fail(name_of() + " has boundary id " + std::to_string(boundary) + " but there are only " +
               std::to_string(packed.boundary_names.size()) + " boundary names");
        continue;
      }
      if (base.cpair < 0 || base.cpair >= base_count)
        fail(name_of() + " has cpair " + std::to_string(base.cpair) + ", out of range");
      if (boundary != -1)
        fail(name_of() + " has a neighbour (cpair " + std::to_string(base.cpair) +
             ") but its face has boundary id " + std::to_string(boundary));
      const PackedBase& other = packed.bases[base.cpair];
      if (base.cpair / kBasesPerTet == tet) fail(name_of() + " has cpair in its own tet");
      if (other.cpair != index)
        fail(name_of() + " has cpair " + std::to_string(base.cpair) + " whose cpair is " +
             std::to_string(other.cpair) + " (cpair∘cpair must be the identity)");
      const BaseVertices here = base_vertices(slot);
      const BaseVertices there = base_vertices(base.cpair % kBasesPerTet);
      const Tet& here_tet = packed.tets[tet];
      const Tet& there_tet = packed.tets[base.cpair / kBasesPerTet];
      auto rep = [&](int32_t v) { return representative(glued, v); };
      if (rep(here_tet[here.a]) != rep(there_tet[there.b]) ||
          rep(here_tet[here.b]) != rep(there_tet[there.a]) ||
          rep(here_tet[here.c]) != rep(there_tet[there.c]))
        fail(name_of() + " and its cpair " + std::to_string(base.cpair) +
             " do not run the same edge in opposite directions on the same face");
      // Without an embedding nothing else makes a shared face congruent: its three lengths must
      // agree on both sides (ab = ba, ac = bc', bc = ac').
      if (intrinsic && recompute_frames) {
        const double ac = std::hypot(base.g, base.h), bc = std::hypot(base.g - base.d, base.h);
        const double ac2 = std::hypot(other.g, other.h),
                     bc2 = std::hypot(other.g - other.d, other.h);
        const double tolerance = 1e-9 * (base.d + ac + bc);
        if (std::abs(base.d - other.d) > tolerance || std::abs(ac - bc2) > tolerance ||
            std::abs(bc - ac2) > tolerance)
          fail(name_of() + " and its cpair " + std::to_string(base.cpair) +
               " give their shared face different edge lengths");
      }
      // Across a glued face the two sides are separate copies: the walk's passage assumes they
      // are congruent (same d and h of the shared triangle), which is checked here.
      if (here_tet[here.a] != there_tet[there.b] && (std::abs(base.d - other.d) > 1e-9 * base.d ||
                                                     std::abs(base.h - other.h) > 1e-9 * base.h))
        fail(name_of() + " and its cpair " + std::to_string(base.cpair) +
             " lie on a glued face whose two sides are not congruent (edge " +
             std::to_string(base.d) + " vs " + std::to_string(other.d) + ")");
      if (packed.bases[base.next].cpair != other.prev)
        fail(name_of() +
             ": the cpair links of its face are not consistent (cpair(next) != "
             "prev(cpair))");
    }
  });
}

}  // namespace

Vec3 chart_point(const PackedMesh& packed, int32_t base, const std::array<double, 3>& uvw) {
  const BaseVertices v = base_vertices(base % kBasesPerTet);
  const Tet& tet = packed.tets[base / kBasesPerTet];
  const double weights[4] = {1.0 - uvw[0] - uvw[1] - uvw[2], uvw[0], uvw[1], uvw[2]};
  const int locals[4] = {v.a, v.b, v.c, v.e};
  Vec3 result{0, 0, 0};
  for (int n = 0; n < 4; ++n)
    for (int c = 0; c < 3; ++c) result[c] += weights[n] * packed.chart[tet[locals[n]]][c];
  return result;
}

Vec4 embedding_point(const PackedMesh& packed, int32_t base, const std::array<double, 3>& uvw) {
  if (packed.embedding.empty()) return Vec4{NAN, NAN, NAN, NAN};
  const BaseVertices v = base_vertices(base % kBasesPerTet);
  const Tet& tet = packed.tets[base / kBasesPerTet];
  const double weights[4] = {1.0 - uvw[0] - uvw[1] - uvw[2], uvw[0], uvw[1], uvw[2]};
  const int locals[4] = {v.a, v.b, v.c, v.e};
  Vec4 result{0, 0, 0, 0};
  for (int n = 0; n < 4; ++n)
    for (int c = 0; c < 4; ++c) result[c] += weights[n] * packed.embedding[tet[locals[n]]][c];
  return result;
}

TetEdgeLengths packed_edge_lengths(const PackedMesh& packed, int32_t tet) {
  // Slot 0 is the half-edge 1->2 of face (1, 2, 3) with apex 0: a = 1, b = 2, c = 3, e = 0 at
  // (0,0,0), (d,0,0), (g,h,0), (i,j,k).
  const PackedBase& f = packed.bases[static_cast<size_t>(tet) * kBasesPerTet];
  const BaseVertices v = base_vertices(0);
  Vec3 at[4];
  at[v.a] = {0, 0, 0};
  at[v.b] = {f.d, 0, 0};
  at[v.c] = {f.g, f.h, 0};
  at[v.e] = {f.i, f.j, f.k};
  TetEdgeLengths lengths{};
  for (int e = 0; e < 6; ++e)
    lengths[e] = norm(sub(at[kTetEdgeVertices[e][0]], at[kTetEdgeVertices[e][1]]));
  return lengths;
}

std::array<Vec4, 4> tet_corner_positions(const PackedMesh& packed, int32_t tet) {
  const Tet& t = packed.tets[static_cast<size_t>(tet)];
  if (!packed.embedding.empty())
    return {packed.embedding[t[0]], packed.embedding[t[1]], packed.embedding[t[2]],
            packed.embedding[t[3]]};
  const PackedBase& f = packed.bases[static_cast<size_t>(tet) * kBasesPerTet];
  const BaseVertices v = base_vertices(0);
  std::array<Vec4, 4> at{};
  at[v.a] = {0, 0, 0, 0};
  at[v.b] = {f.d, 0, 0, 0};
  at[v.c] = {f.g, f.h, 0, 0};
  at[v.e] = {f.i, f.j, f.k, 0};
  return at;
}

}  // namespace spacemesh
