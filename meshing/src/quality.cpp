#include "spacemesh/meshing/quality.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "spacemesh/util/parallel.h"

namespace spacemesh {

namespace {

// Edge vectors of tet t expressed in a 3D orthonormal frame of the tet's own hyperplane in R^4:
// the columns of the Cholesky factor R of the Gram matrix E^T E (E = Q R).
bool local_edges(const SpaceMesh& mesh, int32_t t, Eigen::Matrix3d& local) {
  if (mesh.has_edge_lengths()) {
    // The same factor from the lengths: R^T R is the Gram matrix of the edges from vertex 0.
    const TetEdgeLengths& l = mesh.edge_lengths[static_cast<size_t>(t)];
    auto sq = [&](int a, int b) { return l[tet_edge_index(a, b)] * l[tet_edge_index(a, b)]; };
    Eigen::Matrix3d gram;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        gram(i, j) = i == j ? sq(0, i + 1) : 0.5 * (sq(0, i + 1) + sq(0, j + 1) - sq(i + 1, j + 1));
    Eigen::LLT<Eigen::Matrix3d> llt(gram);
    if (llt.info() != Eigen::Success) return false;
    local = llt.matrixU();
    return std::abs(local.determinant()) > 0;
  }
  const Tet& v = mesh.tets[t];
  Eigen::Matrix<double, 4, 3> e;
  for (int k = 0; k < 3; ++k)
    for (int c = 0; c < 4; ++c) e(c, k) = mesh.embedding[v[k + 1]][c] - mesh.embedding[v[0]][c];
  Eigen::HouseholderQR<Eigen::Matrix<double, 4, 3>> qr(e);
  local = qr.matrixQR().topRows<3>().triangularView<Eigen::Upper>();
  return std::abs(local.determinant()) > 0;
}

}  // namespace

TetQuality tet_quality(const SpaceMesh& mesh, int32_t t) {
  TetQuality q;
  Eigen::Matrix3d m;
  if (!local_edges(mesh, t, m)) {
    q.radius_edge_ratio = std::numeric_limits<double>::infinity();
    q.min_dihedral_deg = 0;
    return q;
  }
  // Vertices in local coordinates: p0 = 0, p1..p3 = columns of m.
  Eigen::Vector3d p[4] = {Eigen::Vector3d::Zero(), m.col(0), m.col(1), m.col(2)};
  // Circumcentre c: |c - p_i| = |c| for i = 1..3  <=>  p_i . c = |p_i|^2 / 2.
  Eigen::Matrix3d rows = m.transpose();
  Eigen::Vector3d rhs(0.5 * m.col(0).squaredNorm(), 0.5 * m.col(1).squaredNorm(),
                      0.5 * m.col(2).squaredNorm());
  const Eigen::Vector3d centre = rows.partialPivLu().solve(rhs);
  double shortest = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) shortest = std::min(shortest, (p[a] - p[b]).norm());
  q.radius_edge_ratio = centre.norm() / shortest;
  // Dihedral angle at edge (a,b) between faces (a,b,c) and (a,b,d): angle between the
  // components of (c - a) and (d - a) orthogonal to the edge.
  double min_angle = M_PI;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) {
      int others[2], n = 0;
      for (int k = 0; k < 4; ++k)
        if (k != a && k != b) others[n++] = k;
      const Eigen::Vector3d edge = (p[b] - p[a]).normalized();
      Eigen::Vector3d u = p[others[0]] - p[a], w = p[others[1]] - p[a];
      u -= u.dot(edge) * edge;
      w -= w.dot(edge) * edge;
      const double c = std::clamp(u.dot(w) / (u.norm() * w.norm()), -1.0, 1.0);
      min_angle = std::min(min_angle, std::acos(c));
    }
  q.min_dihedral_deg = min_angle * 180.0 / M_PI;
  return q;
}

std::vector<TetQuality> all_tet_qualities(const SpaceMesh& mesh) {
  std::vector<TetQuality> q(mesh.tets.size());
  parallel_for(q.size(), [&](size_t t) { q[t] = tet_quality(mesh, static_cast<int32_t>(t)); });
  return q;
}

}  // namespace spacemesh
