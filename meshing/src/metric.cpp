// Metric spaces: edge lengths from a chart metric by Gauss–Legendre quadrature, the metric's
// positive-definiteness checks, and the edge-length geometry of a tet (its chart metric and
// Cayley–Menger determinants).
#include "spacemesh/meshing/metric.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "spacemesh/util/error.h"
#include "spacemesh/util/parallel.h"

namespace spacemesh {

namespace {

Eigen::Matrix3d as_matrix(const MetricComponents& g) {
  Eigen::Matrix3d m;
  m << g[0], g[1], g[2], g[1], g[3], g[4], g[2], g[4], g[5];
  return m;
}

std::string point_text(const Vec3& p) {
  std::ostringstream s;
  s.precision(9);
  s << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return s.str();
}

// Gauss–Legendre nodes and weights on [0, 1] (the [-1, 1] rule mapped), five points.
constexpr double kNodes[kMetricQuadraturePoints] = {
    0.5 - 0.5 * 0.9061798459386640, 0.5 - 0.5 * 0.5384693101056831, 0.5,
    0.5 + 0.5 * 0.5384693101056831, 0.5 + 0.5 * 0.9061798459386640};
constexpr double kWeights[kMetricQuadraturePoints] = {
    0.5 * 0.2369268850561891, 0.5 * 0.4786286704993665, 0.5 * 0.5688888888888889,
    0.5 * 0.4786286704993665, 0.5 * 0.2369268850561891};

MetricComponents evaluate(const Metric& metric, const Vec3& p) {
  MetricComponents g = metric.tensor(p);
  require_positive_definite(g, p);
  return g;
}

}  // namespace

double smallest_eigenvalue(const MetricComponents& g) {
  for (double x : g)
    if (!std::isfinite(x)) return NAN;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(as_matrix(g), Eigen::EigenvaluesOnly);
  return solver.eigenvalues()[0];
}

void require_positive_definite(const MetricComponents& g, const Vec3& point) {
  static const char* kNames[6] = {"g11", "g12", "g13", "g22", "g23", "g33"};
  for (int c = 0; c < 6; ++c)
    if (!std::isfinite(g[c]))
      throw Error("the metric is " + std::string(std::isnan(g[c]) ? "NaN" : "infinite") + " in " +
                  kNames[c] + " at chart point " + point_text(point));
  const double lowest = smallest_eigenvalue(g);
  if (!(lowest > 0)) {
    std::ostringstream s;
    s.precision(6);
    s << "the metric is not positive definite at chart point " << point_text(point)
      << ": its smallest eigenvalue is " << lowest;
    throw Error(s.str());
  }
}

double metric_segment_length(const Metric& metric, const Vec3& a, const Vec3& b) {
  const Eigen::Vector3d d(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
  double length = 0;
  for (int q = 0; q < kMetricQuadraturePoints; ++q) {
    const Vec3 x{a[0] + kNodes[q] * d[0], a[1] + kNodes[q] * d[1], a[2] + kNodes[q] * d[2]};
    length += kWeights[q] * std::sqrt(d.dot(as_matrix(evaluate(metric, x)) * d));
  }
  return length;
}

double metric_relative_variation(const Metric& metric, const std::array<Vec3, 4>& corners) {
  Vec3 centroid{0, 0, 0};
  for (const Vec3& p : corners)
    for (int c = 0; c < 3; ++c) centroid[c] += 0.25 * p[c];
  const Eigen::Matrix3d at_centroid = as_matrix(evaluate(metric, centroid));
  std::array<Vec3, 10> samples;
  for (int k = 0; k < 4; ++k) samples[k] = corners[k];
  for (int e = 0; e < 6; ++e) {
    const Vec3& a = corners[kTetEdgeVertices[e][0]];
    const Vec3& b = corners[kTetEdgeVertices[e][1]];
    samples[4 + e] = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])};
  }
  double worst = 0;
  for (const Vec3& q : samples) {
    // Generalized eigenvalues of (g(q), g(c)): those of g(c)^-1/2 g(q) g(c)^-1/2.
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix3d> solver(
        as_matrix(evaluate(metric, q)), at_centroid, Eigen::EigenvaluesOnly);
    const Eigen::Vector3d lambda = solver.eigenvalues();
    worst = std::max({worst, std::abs(lambda[0] - 1), std::abs(lambda[2] - 1)});
  }
  return worst;
}

void assign_metric_edge_lengths(SpaceMesh& mesh, const Metric& metric) {
  if (!metric) throw Error("assign_metric_edge_lengths: no metric");
  // The vertices first, so that an indefinite metric is named at a vertex where it is.
  for (size_t v = 0; v < mesh.chart.size(); ++v) {
    try {
      evaluate(metric, mesh.chart[v]);
    } catch (const Error& e) {
      throw Error(std::string(e.what()) + " (vertex " + std::to_string(v) + ")");
    }
  }
  // Every edge once: tets that share an edge then share its length exactly.
  std::map<std::pair<int32_t, int32_t>, int32_t> index;
  std::vector<std::pair<int32_t, int32_t>> edges;
  std::vector<std::array<int32_t, 6>> tet_edges(mesh.tets.size());
  for (size_t t = 0; t < mesh.tets.size(); ++t)
    for (int e = 0; e < 6; ++e) {
      int32_t a = mesh.tets[t][kTetEdgeVertices[e][0]], b = mesh.tets[t][kTetEdgeVertices[e][1]];
      if (a > b) std::swap(a, b);
      auto [it, added] = index.emplace(std::pair{a, b}, static_cast<int32_t>(edges.size()));
      if (added) edges.emplace_back(a, b);
      tet_edges[t][e] = it->second;
    }
  std::vector<double> lengths(edges.size());
  parallel_for(
      edges.size(),
      [&](size_t e) {
        try {
          lengths[e] = metric_segment_length(metric, mesh.chart[edges[e].first],
                                             mesh.chart[edges[e].second]);
        } catch (const Error& error) {
          throw Error(std::string(error.what()) + " (on the edge between vertices " +
                      std::to_string(edges[e].first) + " and " + std::to_string(edges[e].second) +
                      ")");
        }
      },
      metric.thread_safe ? 0 : 1);
  mesh.edge_lengths.resize(mesh.tets.size());
  for (size_t t = 0; t < mesh.tets.size(); ++t)
    for (int e = 0; e < 6; ++e) mesh.edge_lengths[t][e] = lengths[tet_edges[t][e]];
}

MetricComponents tet_chart_metric(const std::array<Vec3, 4>& chart, const TetEdgeLengths& l) {
  Eigen::Matrix3d edges;
  for (int k = 0; k < 3; ++k)
    for (int c = 0; c < 3; ++c) edges(c, k) = chart[k + 1][c] - chart[0][c];
  // Gram matrix of the edges from vertex 0 by the polarisation identity.
  auto sq = [&](int a, int b) {
    const double x = l[tet_edge_index(a, b)];
    return x * x;
  };
  Eigen::Matrix3d gram;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      gram(i, j) = i == j ? sq(0, i + 1) : 0.5 * (sq(0, i + 1) + sq(0, j + 1) - sq(i + 1, j + 1));
  const Eigen::Matrix3d inverse = edges.inverse();
  const Eigen::Matrix3d g = inverse.transpose() * gram * inverse;
  return {g(0, 0), g(0, 1), g(0, 2), g(1, 1), g(1, 2), g(2, 2)};
}

double cayley_menger_triangle(double a, double b, double c) {
  const double a2 = a * a, b2 = b * b, c2 = c * c;
  return 2 * (a2 * b2 + b2 * c2 + c2 * a2) - a2 * a2 - b2 * b2 - c2 * c2;
}

double cayley_menger_tet(const TetEdgeLengths& l) {
  Eigen::Matrix<double, 5, 5> m;
  m.setOnes();
  m(0, 0) = 0;
  for (int i = 0; i < 4; ++i) {
    m(i + 1, i + 1) = 0;
    for (int j = i + 1; j < 4; ++j) {
      const double x = l[tet_edge_index(i, j)];
      m(i + 1, j + 1) = m(j + 1, i + 1) = x * x;
    }
  }
  // det(CM) = 288 V^2 for a tet.
  return m.determinant();
}

double relative_cayley_menger(const TetEdgeLengths& l) {
  for (double x : l)
    if (!std::isfinite(x) || !(x > 0)) return -INFINITY;
  double relative = INFINITY;
  for (int f = 0; f < 4; ++f) {
    const int* v = kTetFaceVertices[f];
    const double a = l[tet_edge_index(v[0], v[1])], b = l[tet_edge_index(v[1], v[2])],
                 c = l[tet_edge_index(v[0], v[2])];
    const double mean = (a * a + b * b + c * c) / 3.0;
    // The regular triangle of side s has 16 A^2 = 3 s^4.
    relative = std::min(relative, cayley_menger_triangle(a, b, c) / (3.0 * mean * mean));
  }
  double mean = 0;
  for (double x : l) mean += x * x / 6.0;
  // The regular tet of edge s has 288 V^2 = 4 s^6.
  return std::min(relative, cayley_menger_tet(l) / (4.0 * mean * mean * mean));
}

MetricComponents kerr_slice_metric(double rs, double a, const Vec3& p) {
  const double r2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
  const double r = std::sqrt(r2);
  const double a2 = a * a;
  // rho^2 = r^2 + a^2 cos^2(theta) with cos(theta) = z / r.
  const double rho2 = r2 + a2 * p[2] * p[2] / r2;
  const double delta = r2 - rs * r + a2;
  const double tangential = rho2 / r2;                               // g_thth / r^2
  const double radial = (rho2 / delta - tangential) / r2;            // times p p^T (r^ = p / r)
  const double azimuthal = a2 * (rho2 + rs * r) / (rho2 * r2 * r2);  // times q q^T
  const Vec3 q{-p[1], p[0], 0.0};
  MetricComponents g{};
  int k = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j, ++k)
      g[k] = (i == j ? tangential : 0.0) + radial * p[i] * p[j] + azimuthal * q[i] * q[j];
  return g;
}

}  // namespace spacemesh
