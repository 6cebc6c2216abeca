#include "spacemesh/meshing/space_mesh.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "face_key.h"

namespace spacemesh {

std::vector<Tet> glued_tets(const SpaceMesh& mesh) {
  std::vector<Tet> tets = mesh.tets;
  if (mesh.glued_vertex.empty()) return tets;
  for (Tet& t : tets)
    for (int32_t& v : t) v = mesh.glued_vertex[v];
  return tets;
}

bool is_glued_face(const SpaceMesh& mesh, int32_t t, int f) {
  if (mesh.glued_vertex.empty() || static_cast<size_t>(t) >= mesh.neighbors.size()) return false;
  const int32_t other = mesh.neighbors[t][f];
  if (other == kNoNeighbor) return false;
  // A face shared without gluing names the same three vertex ids on both sides.
  for (int k = 0; k < 3; ++k) {
    const int32_t v = mesh.tets[t][kTetFaceVertices[f][k]];
    if (std::find(mesh.tets[other].begin(), mesh.tets[other].end(), v) == mesh.tets[other].end())
      return true;
  }
  return false;
}

void compute_neighbors(SpaceMesh& mesh) {
  const size_t n = mesh.tets.size();
  mesh.neighbors.assign(n, Tet{kNoNeighbor, kNoNeighbor, kNoNeighbor, kNoNeighbor});
  std::vector<FaceSlot> slots = sorted_face_slots(glued_tets(mesh));
  for (size_t i = 0; i < slots.size();) {
    size_t j = i + 1;
    while (j < slots.size() && slots[j].key == slots[i].key) ++j;
    if (j - i >= 2) {  // pair the first two; a third one is a manifoldness violation
      const FaceSlot& a = slots[i];
      const FaceSlot& b = slots[i + 1];
      mesh.neighbors[a.tet][a.face] = b.tet;
      mesh.neighbors[b.tet][b.face] = a.tet;
    }
    i = j;
  }
}

void rebuild_boundary_faces(SpaceMesh& mesh, int32_t default_id) {
  std::unordered_map<FaceKey, int32_t, FaceKeyHash> old_ids;
  old_ids.reserve(mesh.boundary_faces.size() * 2);
  // Faces that gluing closed are no longer boundary; an old tag on them is simply not reused.
  for (const BoundaryFace& f : mesh.boundary_faces)
    old_ids[make_face_key(f.vertices[0], f.vertices[1], f.vertices[2])] = f.boundary_id;
  mesh.boundary_faces.clear();
  for (size_t t = 0; t < mesh.tets.size(); ++t) {
    for (int f = 0; f < 4; ++f) {
      if (mesh.neighbors[t][f] != kNoNeighbor) continue;
      BoundaryFace face;
      for (int k = 0; k < 3; ++k) face.vertices[k] = mesh.tets[t][kTetFaceVertices[f][k]];
      face.tet = static_cast<int32_t>(t);
      face.local_face = static_cast<int8_t>(f);
      auto it = old_ids.find(make_face_key(face.vertices[0], face.vertices[1], face.vertices[2]));
      face.boundary_id = it == old_ids.end() ? default_id : it->second;
      mesh.boundary_faces.push_back(face);
    }
  }
}

double chart_volume(const SpaceMesh& mesh, int32_t t) {
  const Tet& v = mesh.tets[t];
  Eigen::Matrix3d m;
  for (int k = 0; k < 3; ++k)
    for (int c = 0; c < 3; ++c) m(c, k) = mesh.chart[v[k + 1]][c] - mesh.chart[v[0]][c];
  return m.determinant() / 6.0;
}

size_t orient_tets_positively(SpaceMesh& mesh) {
  size_t flipped = 0;
  for (size_t t = 0; t < mesh.tets.size(); ++t) {
    if (chart_volume(mesh, static_cast<int32_t>(t)) < 0) {
      std::swap(mesh.tets[t][2], mesh.tets[t][3]);
      if (t < mesh.neighbors.size()) std::swap(mesh.neighbors[t][2], mesh.neighbors[t][3]);
      // Swapping vertices 2 and 3 swaps edges (0,2) <-> (0,3) and (1,2) <-> (1,3).
      if (t < mesh.edge_lengths.size()) {
        std::swap(mesh.edge_lengths[t][tet_edge_index(0, 2)],
                  mesh.edge_lengths[t][tet_edge_index(0, 3)]);
        std::swap(mesh.edge_lengths[t][tet_edge_index(1, 2)],
                  mesh.edge_lengths[t][tet_edge_index(1, 3)]);
      }
      ++flipped;
    }
  }
  return flipped;
}

namespace {
Eigen::Vector4d to_eigen(const Vec4& p) {
  return {p[0], p[1], p[2], p[3]};
}
}  // namespace

double embedding_volume(const SpaceMesh& mesh, int32_t t) {
  // An edge-length mesh's volume is its tets' own: sqrt(CM / 288) from the Cayley-Menger
  // determinant, written out as the Gram determinant of the edges from vertex 0.
  if (mesh.has_edge_lengths()) {
    const TetEdgeLengths& l = mesh.edge_lengths[static_cast<size_t>(t)];
    auto sq = [&](int a, int b) { return l[tet_edge_index(a, b)] * l[tet_edge_index(a, b)]; };
    Eigen::Matrix3d gram;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        gram(i, j) = i == j ? sq(0, i + 1) : 0.5 * (sq(0, i + 1) + sq(0, j + 1) - sq(i + 1, j + 1));
    return std::sqrt(std::max(0.0, gram.determinant())) / 6.0;
  }
  const Tet& v = mesh.tets[t];
  Eigen::Matrix<double, 4, 3> e;
  const Eigen::Vector4d p0 = to_eigen(mesh.embedding[v[0]]);
  for (int k = 0; k < 3; ++k) e.col(k) = to_eigen(mesh.embedding[v[k + 1]]) - p0;
  // QR keeps full precision for nearly flat tets, where the Gram determinant (the square of the
  // volume) would lose half the digits.
  const Eigen::HouseholderQR<Eigen::Matrix<double, 4, 3>> qr(e);
  const auto& r = qr.matrixQR();
  return std::abs(r(0, 0) * r(1, 1) * r(2, 2)) / 6.0;
}

double embedding_area(const SpaceMesh& mesh, const BoundaryFace& face) {
  if (mesh.has_edge_lengths() && face.tet >= 0 &&
      static_cast<size_t>(face.tet) < mesh.edge_lengths.size() && face.local_face >= 0) {
    const TetEdgeLengths& l = mesh.edge_lengths[static_cast<size_t>(face.tet)];
    const int* v = kTetFaceVertices[face.local_face];
    const double a = l[tet_edge_index(v[0], v[1])], b = l[tet_edge_index(v[1], v[2])],
                 c = l[tet_edge_index(v[0], v[2])];
    // Heron's formula in Cayley-Menger form: 16 A^2.
    const double sixteen_a2 = 2 * (a * a * b * b + b * b * c * c + c * c * a * a) - a * a * a * a -
                              b * b * b * b - c * c * c * c;
    return 0.25 * std::sqrt(std::max(0.0, sixteen_a2));
  }
  const Eigen::Vector4d p0 = to_eigen(mesh.embedding[face.vertices[0]]);
  const Eigen::Vector4d a = to_eigen(mesh.embedding[face.vertices[1]]) - p0;
  const Eigen::Vector4d b = to_eigen(mesh.embedding[face.vertices[2]]) - p0;
  const double gram = a.squaredNorm() * b.squaredNorm() - a.dot(b) * a.dot(b);
  return 0.5 * std::sqrt(std::max(0.0, gram));
}

int32_t boundary_id_of(const SpaceMesh& mesh, const std::string& name) {
  for (size_t i = 0; i < mesh.boundary_names.size(); ++i)
    if (mesh.boundary_names[i] == name) return static_cast<int32_t>(i);
  return -1;
}

TetEdgeLengths tet_edge_lengths(const SpaceMesh& mesh, int32_t t) {
  if (!mesh.edge_lengths.empty()) return mesh.edge_lengths[static_cast<size_t>(t)];
  const Tet& v = mesh.tets[static_cast<size_t>(t)];
  TetEdgeLengths lengths{};
  for (int e = 0; e < 6; ++e)
    lengths[e] = norm(
        sub(mesh.embedding[v[kTetEdgeVertices[e][0]]], mesh.embedding[v[kTetEdgeVertices[e][1]]]));
  return lengths;
}

}  // namespace spacemesh
