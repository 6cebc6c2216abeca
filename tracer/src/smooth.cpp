#include "spacemesh/tracer/smooth.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <memory>

#include "spacemesh/meshing/embedding.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/tracer/connection.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/parallel.h"

namespace spacemesh {

GeodesicModel parse_geodesic_model(const std::string& text, const std::string& parameter) {
  if (text == "flat") return GeodesicModel::kFlat;
  if (text == "smooth") return GeodesicModel::kSmooth;
  if (text == "smooth-unlifted") return GeodesicModel::kSmoothUnlifted;
  if (text == "smooth-quadratic") return GeodesicModel::kSmoothQuadratic;
  if (text == "connection") return GeodesicModel::kConnection;
  throw Error(parameter +
                  " must be flat, smooth, smooth-unlifted, smooth-quadratic or connection, not '" +
                  text + "'",
              ErrorKind::kUsage);
}

LaunchModel parse_launch_model(const std::string& text, const std::string& parameter) {
  if (text == "affine") return LaunchModel::kAffine;
  if (text == "smooth") return LaunchModel::kSmooth;
  throw Error(parameter + " must be affine or smooth, not '" + text + "'", ErrorKind::kUsage);
}

const char* geodesic_model_name(GeodesicModel model) {
  switch (model) {
    case GeodesicModel::kFlat:
      return "flat";
    case GeodesicModel::kSmooth:
      return "smooth";
    case GeodesicModel::kSmoothUnlifted:
      return "smooth-unlifted";
    case GeodesicModel::kSmoothQuadratic:
      return "smooth-quadratic";
    case GeodesicModel::kConnection:
      return "connection";
  }
  return "flat";
}

const char* launch_model_name(LaunchModel model) {
  return model == LaunchModel::kSmooth ? "smooth" : "affine";
}

void require_launch_fits(LaunchModel launch, GeodesicModel geodesics,
                         const std::string& parameter) {
  if (launch == LaunchModel::kSmooth && geodesics == GeodesicModel::kConnection)
    throw Error(parameter +
                    " smooth cannot start the connection model, which walks the chart velocity "
                    "itself and launches along the chart direction (the affine launch)",
                ErrorKind::kUsage);
}

namespace {

bool finite(const Vec4& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) && std::isfinite(v[3]);
}

Eigen::Vector4d to_eigen(const Vec4& p) {
  return {p[0], p[1], p[2], p[3]};
}

// The component of x orthogonal to the plane spanned by the orthonormal f1, f2.
Eigen::Vector4d off_plane(const Eigen::Vector4d& x, const Eigen::Vector4d& f1,
                          const Eigen::Vector4d& f2) {
  return x - x.dot(f1) * f1 - x.dot(f2) * f2;
}

}  // namespace

bool has_vertex_normals(const PackedMesh& mesh) {
  if (mesh.vertex_normals.size() != mesh.vertex_count()) return false;
  for (const Vec4& n : mesh.vertex_normals)
    if (finite(n)) return true;
  return false;
}

bool has_vertex_jacobians(const PackedMesh& mesh) {
  return !mesh.vertex_jacobians.empty() && mesh.vertex_jacobians.size() == mesh.vertex_count();
}

Vec4 tet_facet_normal(const PackedMesh& mesh, int32_t tet) {
  const Tet& v = mesh.tets[tet];
  return normalized(facet_normal_unnormalized(mesh.embedding[v[0]], mesh.embedding[v[1]],
                                              mesh.embedding[v[2]], mesh.embedding[v[3]]));
}

std::vector<SmoothTet> smooth_tets(const PackedMesh& mesh) {
  std::vector<SmoothTet> out(mesh.tet_count());
  if (mesh.vertex_normals.size() != mesh.vertex_count()) return out;
  parallel_for(mesh.tet_count(), [&](size_t t) {
    const Tet& tet = mesh.tets[t];
    Eigen::Vector4d corner[4];
    for (int k = 0; k < 4; ++k) corner[k] = to_eigen(mesh.embedding[tet[k]]);
    Eigen::Matrix<double, 4, 3> edges;
    for (int k = 0; k < 3; ++k) edges.col(k) = corner[k + 1] - corner[0];
    const Eigen::Vector4d facet = to_eigen(tet_facet_normal(mesh, static_cast<int32_t>(t)));
    const Eigen::Matrix3d gram = edges.transpose() * edges;
    const Eigen::LDLT<Eigen::Matrix3d> solver(gram);
    SmoothTet record;
    // A tet with a normal too far from its facet normal keeps normal[] zero (it walks flat) but
    // gets its hinges, which the quadratic model's unturned tets pass through.
    bool aligned = true;
    for (int i = 0; i < 4 && aligned; ++i) {
      const Vec4& n = mesh.vertex_normals[tet[i]];
      const double along = finite(n) ? to_eigen(n).dot(facet) : 0.0;
      aligned = along > kMinNormalAlignment;
      record.normal[i] = along;
      // The tangential part as weight changes at vertices 1..3, and at 0 what keeps the sum 0.
      const Eigen::Vector3d weights =
          solver.solve(edges.transpose() * (to_eigen(n) - along * facet));
      record.tangent[4 * 0 + i] = -weights.sum();
      for (int j = 1; j < 4; ++j) record.tangent[4 * j + i] = weights[j - 1];
    }
    if (!aligned) {
      record.normal = {};
      record.tangent = {};
    }
    for (int face = 0; face < 4; ++face) {
      const int32_t cpair = mesh.bases[t * kBasesPerTet + 3 * face].cpair;
      if (cpair < 0) continue;
      const Eigen::Vector4d q0 = corner[kTetFaceVertices[face][0]];
      const Eigen::Vector4d f1 = (corner[kTetFaceVertices[face][1]] - q0).normalized();
      Eigen::Vector4d f2 = corner[kTetFaceVertices[face][2]] - q0;
      f2 = (f2 - f2.dot(f1) * f1).normalized();
      const Eigen::Vector4d outward = -off_plane(corner[face] - q0, f1, f2).normalized();
      const int32_t other = cpair / kBasesPerTet;
      const BaseVertices there = base_vertices(cpair % kBasesPerTet);
      const Eigen::Vector4d apex = to_eigen(mesh.embedding[mesh.tets[other][there.e]]);
      const Eigen::Vector4d rise = off_plane(apex - q0, f1, f2);
      const double height = rise.norm();
      const Eigen::Vector4d inward = rise / height;
      record.hinge_cos[face] = outward.dot(inward);
      record.hinge_sin[face] = facet.dot(inward) / height;
      // The kernel may carry the exit normal across this face (walk_smooth.h's `carry`) where
      // the neighbour has the same three vertices (glued copies may carry other normals) and
      // its facet normal is the hinge's turn of this one, cos N - (N.m') m, not its opposite.
      bool same_face = true;
      for (int k = 0; k < 3; ++k) {
        const int32_t mine = tet[kTetFaceVertices[face][k]];
        const Tet& theirs = mesh.tets[other];
        same_face = same_face &&
                    (mine == theirs[there.a] || mine == theirs[there.b] || mine == theirs[there.c]);
      }
      const Eigen::Vector4d turned = record.hinge_cos[face] * facet - facet.dot(inward) * outward;
      const Eigen::Vector4d theirs_facet =
          to_eigen(tet_facet_normal(mesh, static_cast<int32_t>(other)));
      if (same_face && turned.dot(theirs_facet) > 0) record.carry |= 1 << face;
    }
    out[t] = record;
  });
  return out;
}

namespace {

// The record of a tet the quadratic model crosses unturned (walk_smooth_quadratic.h): its
// hinges and the map from an R^4 tangent S (as vertex weights and a facet-normal part) to S's
// chart direction as weight changes, through the least-squares inverse of the mean of the
// space's Jacobians at the tet's vertices that have one (at the black hole's horizon they are
// infinite). Flat (all zero) where no vertex has a Jacobian or the tet's chart is degenerate.
SmoothQuadraticTet unturned_record(const PackedMesh& mesh, size_t t, const SmoothTet& lin) {
  SmoothQuadraticTet record;
  if (!has_vertex_jacobians(mesh)) return record;
  const Tet& tet = mesh.tets[t];
  Eigen::Matrix<double, 4, 3> jacobian = Eigen::Matrix<double, 4, 3>::Zero();
  int count = 0;
  for (int k = 0; k < 4; ++k) {
    const std::array<Vec4, 3>& j = mesh.vertex_jacobians[tet[k]];
    if (!finite(j[0]) || !finite(j[1]) || !finite(j[2])) continue;
    for (int a = 0; a < 3; ++a) jacobian.col(a) += to_eigen(j[a]);
    ++count;
  }
  if (count == 0) return record;
  jacobian /= count;
  Eigen::Matrix3d chart_edges;
  for (int k = 0; k < 3; ++k)
    for (int a = 0; a < 3; ++a)
      chart_edges(a, k) = mesh.chart[tet[k + 1]][a] - mesh.chart[tet[0]][a];
  const Eigen::FullPivLU<Eigen::Matrix3d> chart(chart_edges);
  const Eigen::Matrix3d gram = jacobian.transpose() * jacobian;
  if (!chart.isInvertible() || !(gram.determinant() > 0)) return record;
  // Rows 1..3: the weight changes at vertices 1..3 of an R^4 vector's chart direction.
  const Eigen::Matrix<double, 3, 4> to_weights =
      chart.inverse() * gram.inverse() * jacobian.transpose();
  const Eigen::Vector4d facet = to_eigen(tet_facet_normal(mesh, static_cast<int32_t>(t)));
  for (int j = 1; j < 4; ++j) {
    for (int i = 0; i < 4; ++i) {
      const double w = to_weights.row(j - 1).dot(to_eigen(mesh.embedding[tet[i]]));
      record.tangent[4 * j + i] = w;
      record.tangent[4 * 0 + i] -= w;
    }
    record.tangent[16 + j] = to_weights.row(j - 1).dot(facet);
    record.tangent[16 + 0] -= record.tangent[16 + j];
  }
  for (double x : record.tangent)
    if (!std::isfinite(x)) return SmoothQuadraticTet{};
  record.normal[0] = kQuadraticUnturned;
  record.hinge_cos = lin.hinge_cos;
  record.hinge_sin = lin.hinge_sin;
  return record;
}

}  // namespace

// Edges whose end normals are further apart than this keep the linear field (radians). Near the
// black hole's horizon the P2 field overshoots on edges whose normals turn fast; on the default
// black hole (docs/fidelity.md) 30 degrees left 45 wrong-boundary rays of 1000 (the linear field:
// 18), 15 degrees 20, with a median of 1.04e-3 against 0.98e-3; 8 degrees lost most of the gain.
constexpr double kMaxQuadraticEdgeTurn = 15.0 * M_PI / 180.0;

// The quadratic field's records: the linear records' vertex nodes and hinges (a tet the linear
// model walks flat walks flat here too), plus the six edge-midpoint nodes in the same terms.
std::vector<SmoothQuadraticTet> smooth_quadratic_tets(const PackedMesh& mesh,
                                                      const ChartNormal& normal, bool thread_safe) {
  const std::vector<SmoothTet> linear = smooth_tets(mesh);
  std::vector<SmoothQuadraticTet> out(mesh.tet_count());
  if (mesh.chart.size() != mesh.vertex_count() || !normal) return out;
  parallel_for(
      mesh.tet_count(),
      [&](size_t t) {
        const SmoothTet& lin = linear[t];
        const Tet& tet = mesh.tets[t];
        // A tet whose vertices all have normals but whose plane the field cannot use (a node's
        // normal within kMinNormalAlignment of orthogonal to the facet normal) is crossed
        // unturned (walk_smooth_quadratic.h); one without normals walks flat.
        bool normals = true;
        for (int i = 0; i < 4; ++i) normals = normals && finite(mesh.vertex_normals[tet[i]]);
        if (!lin.walks_smooth()) {
          if (normals) out[t] = unturned_record(mesh, t, lin);
          return;
        }
        Eigen::Matrix<double, 4, 3> edges;
        for (int k = 0; k < 3; ++k)
          edges.col(k) = to_eigen(mesh.embedding[tet[k + 1]]) - to_eigen(mesh.embedding[tet[0]]);
        const Eigen::Vector4d facet = to_eigen(tet_facet_normal(mesh, static_cast<int32_t>(t)));
        const Eigen::LDLT<Eigen::Matrix3d> solver(edges.transpose() * edges);
        SmoothQuadraticTet record;
        for (int i = 0; i < 4; ++i) {
          record.normal[i] = lin.normal[i];
          for (int j = 0; j < 4; ++j) record.tangent[10 * j + i] = lin.tangent[4 * j + i];
        }
        static constexpr int kEdge[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
        for (int e = 0; e < 6; ++e) {
          const Vec3& p = mesh.chart[tet[kEdge[e][0]]];
          const Vec3& q = mesh.chart[tet[kEdge[e][1]]];
          const Vec4& ni = mesh.vertex_normals[tet[kEdge[e][0]]];
          const Vec4& nj = mesh.vertex_normals[tet[kEdge[e][1]]];
          Vec4 n = normal({0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]), 0.5 * (p[2] + q[2])});
          // The linear field's value at the midpoint (the raw mean of the end normals, with
          // which the P2 field reproduces the linear one along the edge) where the midpoint has
          // no normal (outside the space's domain: the midpoint of a long chord of the black
          // hole's horizon sphere) or where the end normals are more than kMaxQuadraticEdgeTurn
          // apart (the P2 field's negative vertex weights would overshoot). Decided from the
          // edge alone, so that every tet around the edge agrees and the field stays continuous.
          if (!finite(n) || !(std::abs(norm(n) - 1.0) < 1e-6) ||
              !(dot(ni, nj) > std::cos(kMaxQuadraticEdgeTurn)))
            n = scale(add(ni, nj), 0.5);
          const double along = to_eigen(n).dot(facet);
          if (!(along > kMinNormalAlignment)) {
            out[t] = unturned_record(mesh, t, lin);
            return;
          }
          const int k = 4 + e;
          record.normal[k] = along;
          const Eigen::Vector3d weights =
              solver.solve(edges.transpose() * (to_eigen(n) - along * facet));
          record.tangent[10 * 0 + k] = -weights.sum();
          for (int j = 1; j < 4; ++j) record.tangent[10 * j + k] = weights[j - 1];
        }
        record.hinge_cos = lin.hinge_cos;
        record.hinge_sin = lin.hinge_sin;
        // The edge-midpoint nodes are decided from the edge alone (above), so a face whose three
        // vertices the neighbour shares carries the same six node vectors there as here.
        record.carry = lin.carry;
        out[t] = record;
      },
      thread_safe ? 0 : 1);
  return out;
}

namespace {

// default_geodesic_model without the connection on an embedded mesh.
GeodesicChoice embedded_default_without_connection(const PackedMesh& mesh) {
  GeodesicChoice choice;
  // A polyhedral space is walked exactly by the flat model; the normals its mesh carries are
  // estimated, and smoothing them across its folds would bend rays that run straight.
  bool flat_in_pieces = false;
  try {
    flat_in_pieces = !mesh.space.empty() && space_info(mesh.space).flat_in_pieces;
  } catch (const Error&) {
    // A space name this build does not know: the mesh is judged by what it carries.
  }
  if (flat_in_pieces) {
    choice.model = GeodesicModel::kFlat;
    return choice;
  }
  if (!has_vertex_normals(mesh)) {
    choice.model = GeodesicModel::kFlat;
    choice.reason =
        "the mesh carries no vertex normals (a version-1 .bases file, or a mesh without them): "
        "flat geodesics will be used";
    return choice;
  }
  choice.model = GeodesicModel::kSmooth;
  try {
    bool thread_safe = true;
    (void)exact_chart_normal(mesh, &thread_safe);
    choice.model = GeodesicModel::kSmoothQuadratic;
  } catch (const Error& e) {
    // exact_chart_normal's message begins "geodesics: smooth-quadratic needs ...".
    std::string why = e.what();
    const std::string prefix = "geodesics: ";
    if (why.rfind(prefix, 0) == 0) why = why.substr(prefix.size());
    choice.reason = why + "; smooth geodesics (linear normals) will be used";
  }
  return choice;
}

// Whether the mesh's space (a known name) takes the connection as its default where it runs.
bool connection_is_the_default(const PackedMesh& mesh) {
  if (mesh.space.empty()) return false;
  try {
    return space_info(mesh.space).connection_default;
  } catch (const Error&) {
    return false;  // a space name this build does not know
  }
}

}  // namespace

GeodesicChoice default_geodesic_model(const PackedMesh& mesh,
                                      const std::string& connection_refused) {
  GeodesicChoice choice;
  if (!mesh.has_embedding()) {
    // An edge-length mesh: the connection model where the space's metric is known (the mesh's
    // own, or the named space's with default parameters, checked against the edge lengths).
    try {
      (void)connection_metric(mesh);
      choice.model = GeodesicModel::kConnection;
    } catch (const Error& e) {
      choice.model = GeodesicModel::kFlat;
      std::string why = e.what();
      const std::string prefix = "geodesics connection: ";
      if (why.rfind(prefix, 0) == 0) why = why.substr(prefix.size());
      choice.reason =
          "the mesh is an edge-length mesh (a metric space, no embedding) and the connection "
          "model cannot take its metric (" +
          why + "): flat geodesics (exact in the piecewise-flat mesh) will be used";
      return choice;
    }
    if (!connection_refused.empty()) {
      choice.model = GeodesicModel::kFlat;
      choice.reason = "the connection model (the default on this metric mesh) " +
                      connection_refused +
                      ": flat geodesics (exact in the piecewise-flat mesh) will be used";
    }
    return choice;
  }
  // The spaces where the connection is measured better than smooth-quadratic take it wherever
  // its metric fits the mesh (the induced metric of the space's default parameters); a mesh
  // made with other parameters falls through to the embedded models quietly, as smooth-quadratic
  // needs the same default parameters and says so itself.
  if (connection_is_the_default(mesh)) {
    bool connection_runs = true;
    try {
      (void)connection_metric(mesh);
    } catch (const Error&) {
      connection_runs = false;
    }
    if (connection_runs && connection_refused.empty()) {
      choice.model = GeodesicModel::kConnection;
      return choice;
    }
    if (connection_runs) {
      choice = embedded_default_without_connection(mesh);
      const std::string fallback =
          choice.reason.empty()
              ? std::string(geodesic_model_name(choice.model)) + " geodesics will be used"
              : choice.reason;
      choice.reason = "the connection model (the default on " + mesh.space + ") " +
                      connection_refused + ": " + fallback;
      return choice;
    }
  }
  return embedded_default_without_connection(mesh);
}

ChartNormal exact_chart_normal(const PackedMesh& mesh, bool* thread_safe) {
  const std::string why =
      "geodesics: smooth-quadratic needs the space's exact definition (the normal at the edge "
      "midpoints), ";
  if (mesh.space.empty() || mesh.embedding.size() != mesh.vertex_count() ||
      mesh.chart.size() != mesh.vertex_count())
    throw Error(why + "and this mesh names no built-in space with an embedding");
  SpaceSpec spec;
  spec.space = mesh.space;
  auto embedding = std::make_shared<Embedding>();
  try {
    *embedding = space_embedding(spec);
  } catch (const Error& e) {
    throw Error(why + "and space '" + mesh.space + "' gives none: " + e.what());
  }
  // The default parameters must be the mesh's: the embedding reproduces every vertex.
  for (size_t v = 0; v < mesh.vertex_count(); ++v) {
    const Vec4 x = embedding->map(mesh.chart[v]);
    const Vec4& y = mesh.embedding[v];
    if (!(norm(sub(x, y)) <= 1e-9 * std::max(1.0, norm(y))))
      throw Error(why + "and space '" + mesh.space +
                  "' with its default parameters does not reproduce vertex " + std::to_string(v) +
                  " of this mesh (other parameters?)");
  }
  *thread_safe = embedding->thread_safe;
  return [embedding](const Vec3& p) {
    return embedding->normal ? embedding->normal(p)
                             : normal_of_jacobian(embedding_jacobian(*embedding, p));
  };
}

}  // namespace spacemesh
