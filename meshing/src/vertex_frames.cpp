// The smooth space at the vertices: Jacobians and unit normals of the embedded hypersurface, from
// the space's definition or estimated from the mesh.
#include <algorithm>
#include <cmath>
#include <limits>

#include "spacemesh/meshing/embedding.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/parallel.h"

namespace spacemesh {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const Vec4 kNaNVec4{kNaN, kNaN, kNaN, kNaN};

double det3(double a00, double a01, double a02, double a10, double a11, double a12, double a20,
            double a21, double a22) {
  return a00 * (a11 * a22 - a12 * a21) - a01 * (a10 * a22 - a12 * a20) +
         a02 * (a10 * a21 - a11 * a20);
}

// The cofactor vector n of the 4x3 matrix with columns c0, c1, c2: det(c0, c1, c2, x) = n . x, so
// n is orthogonal to the columns, |n| is their 3-volume, and det(c0, c1, c2, n) = |n|^2 > 0.
Vec4 cofactor_normal(const Vec4& c0, const Vec4& c1, const Vec4& c2) {
  Vec4 n{};
  for (int skip = 0; skip < 4; ++skip) {
    int rows[3], k = 0;
    for (int r = 0; r < 4; ++r)
      if (r != skip) rows[k++] = r;
    const double minor = det3(c0[rows[0]], c1[rows[0]], c2[rows[0]], c0[rows[1]], c1[rows[1]],
                              c2[rows[1]], c0[rows[2]], c1[rows[2]], c2[rows[2]]);
    n[skip] = (skip % 2 == 0) ? -minor : minor;
  }
  return n;
}

bool all_finite(const Vec4& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) && std::isfinite(v[3]);
}

}  // namespace

std::array<Vec4, 3> embedding_jacobian(const Embedding& embedding, const Vec3& point) {
  if (embedding.jacobian) return embedding.jacobian(point);
  const double root_epsilon = std::cbrt(std::numeric_limits<double>::epsilon());
  std::array<Vec4, 3> columns{};
  for (int axis = 0; axis < 3; ++axis) {
    const double step = root_epsilon * std::max(1.0, std::abs(point[axis]));
    Vec3 ahead = point, behind = point;
    ahead[axis] += step;
    behind[axis] -= step;
    // The realised step, not the nominal one: point +- step is rounded.
    const double span = ahead[axis] - behind[axis];
    const Vec4 f_ahead = embedding.map(ahead), f_behind = embedding.map(behind);
    for (int c = 0; c < 4; ++c) columns[axis][c] = (f_ahead[c] - f_behind[c]) / span;
  }
  return columns;
}

Vec4 normal_of_jacobian(const std::array<Vec4, 3>& jacobian) {
  for (const Vec4& column : jacobian)
    if (!all_finite(column)) return kNaNVec4;
  const Vec4 n = cofactor_normal(jacobian[0], jacobian[1], jacobian[2]);
  const double volume = norm(n);
  const double column_volume = norm(jacobian[0]) * norm(jacobian[1]) * norm(jacobian[2]);
  if (!(volume > 1e-12 * column_volume) || !std::isfinite(volume)) return kNaNVec4;
  return spacemesh::scale(n, 1.0 / volume);
}

Vec4 facet_normal_unnormalized(const Vec4& p0, const Vec4& p1, const Vec4& p2, const Vec4& p3) {
  return cofactor_normal(sub(p1, p0), sub(p2, p0), sub(p3, p0));
}

void lift_vertex_frames(SpaceMesh& mesh, const Embedding& embedding) {
  const size_t count = mesh.chart.size();
  mesh.vertex_normals.assign(count, kNaNVec4);
  mesh.vertex_jacobians.assign(count, {kNaNVec4, kNaNVec4, kNaNVec4});
  parallel_for(
      count,
      [&](size_t v) {
        const Vec3& p = mesh.chart[v];
        std::array<Vec4, 3> jacobian = embedding_jacobian(embedding, p);
        const bool jacobian_finite =
            all_finite(jacobian[0]) && all_finite(jacobian[1]) && all_finite(jacobian[2]);
        Vec4 normal = embedding.normal ? embedding.normal(p) : normal_of_jacobian(jacobian);
        if (!all_finite(normal) || !(std::abs(norm(normal) - 1.0) < 1e-6)) normal = kNaNVec4;
        // A normal without a Jacobian is kept (the smooth walk needs only the normal); a
        // Jacobian without a normal is not (the contract: no normal, no smooth data).
        if (jacobian_finite && all_finite(normal)) mesh.vertex_jacobians[v] = jacobian;
        mesh.vertex_normals[v] = normal;
      },
      embedding.thread_safe ? 0 : 1);
}

std::vector<Vec4> estimate_vertex_normals(const SpaceMesh& mesh) {
  const size_t count = mesh.embedding.size();
  std::vector<Vec4> facet(mesh.tets.size());
  std::vector<Vec4> sum(count, Vec4{0, 0, 0, 0});
  for (size_t t = 0; t < mesh.tets.size(); ++t) {
    const Tet& tet = mesh.tets[t];
    for (int32_t v : tet)
      if (v < 0 || static_cast<size_t>(v) >= count)
        throw Error("space-mesh tet " + std::to_string(t) + " names vertex " + std::to_string(v) +
                    ", out of range");
    facet[t] = facet_normal_unnormalized(mesh.embedding[tet[0]], mesh.embedding[tet[1]],
                                         mesh.embedding[tet[2]], mesh.embedding[tet[3]]);
    for (int32_t v : tet) sum[v] = add(sum[v], facet[t]);
  }
  std::vector<Vec4> normals(count, kNaNVec4);
  for (size_t v = 0; v < count; ++v) {
    const double length = norm(sum[v]);
    if (length > 0 && std::isfinite(length)) normals[v] = spacemesh::scale(sum[v], 1.0 / length);
  }
  const double min_cos = std::cos(kNormalCreaseDegrees * M_PI / 180.0);
  for (size_t t = 0; t < mesh.tets.size(); ++t) {
    const double length = norm(facet[t]);
    for (int32_t v : mesh.tets[t])
      if (!(dot(normals[v], facet[t]) > min_cos * length)) normals[v] = kNaNVec4;
  }
  return normals;
}

}  // namespace spacemesh
