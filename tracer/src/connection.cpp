#include "spacemesh/tracer/connection.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>

#include "spacemesh/meshing/spaces.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/parallel.h"

namespace spacemesh {
namespace {

// The symmetric pair index (MetricComponents order) of i, j.
int pair_index(int i, int j) {
  static const int table[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
  return table[i][j];
}

Eigen::Matrix3d as_matrix(const MetricComponents& g) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = g[pair_index(i, j)];
  return m;
}

}  // namespace

std::array<double, 18> metric_gradient(const Metric& metric, const Vec3& x) {
  const double h = kConnectionDifferenceStep * std::max(1.0, norm(x));
  std::array<double, 18> out{};
  for (int m = 0; m < 3; ++m) {
    Vec3 plus = x, minus = x;
    plus[m] += h;
    minus[m] -= h;
    const MetricComponents a = metric.tensor(plus), b = metric.tensor(minus);
    for (int s = 0; s < 6; ++s) out[6 * m + s] = (a[s] - b[s]) / (2 * h);
  }
  return out;
}

std::array<double, 18> christoffel_symbols(const Metric& metric, const Vec3& x) {
  const std::array<double, 18> gradient = metric_gradient(metric, x);
  // dg[m](i, j) = d_m g_ij.
  std::array<Eigen::Matrix3d, 3> dg;
  for (int m = 0; m < 3; ++m) {
    MetricComponents part{};
    for (int s = 0; s < 6; ++s) part[s] = gradient[6 * m + s];
    dg[m] = as_matrix(part);
  }
  const Eigen::Matrix3d g = as_matrix(metric.tensor(x));
  const Eigen::Matrix3d inverse = g.inverse();
  if (!inverse.allFinite())
    throw Error("geodesics connection: the metric is singular at chart point (" +
                std::to_string(x[0]) + ", " + std::to_string(x[1]) + ", " + std::to_string(x[2]) +
                ")");
  std::array<double, 18> out{};
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 3; ++i)
      for (int j = i; j < 3; ++j) {
        double sum = 0;
        for (int l = 0; l < 3; ++l)
          sum += inverse(k, l) * (dg[i](j, l) + dg[j](i, l) - dg[l](i, j));
        out[6 * k + pair_index(i, j)] = 0.5 * sum;
      }
  return out;
}

std::array<double, 54> christoffel_gradient(const Metric& metric, const Vec3& x) {
  const double h = kConnectionSecondDifferenceStep * std::max(1.0, norm(x));
  std::array<double, 54> out{};
  for (int m = 0; m < 3; ++m) {
    Vec3 plus = x, minus = x;
    plus[m] += h;
    minus[m] -= h;
    const std::array<double, 18> a = christoffel_symbols(metric, plus);
    const std::array<double, 18> b = christoffel_symbols(metric, minus);
    for (int s = 0; s < 18; ++s) out[18 * m + s] = (a[s] - b[s]) / (2 * h);
  }
  return out;
}

Metric induced_metric(const Embedding& embedding) {
  auto shared = std::make_shared<Embedding>(embedding);
  Metric out;
  out.thread_safe = embedding.thread_safe;
  out.tensor = [shared](const Vec3& p) {
    const std::array<Vec4, 3> j = embedding_jacobian(*shared, p);
    MetricComponents g{};
    for (int a = 0; a < 3; ++a)
      for (int b = a; b < 3; ++b) g[pair_index(a, b)] = dot(j[a], j[b]);
    return g;
  };
  return out;
}

Metric connection_metric(const PackedMesh& mesh) {
  if (mesh.metric) return mesh.metric;
  const std::string why = "geodesics connection: needs the space's metric, ";
  if (mesh.space.empty()) throw Error(why + "and this mesh names no built-in space");
  SpaceSpec spec;
  spec.space = mesh.space;
  Metric metric;
  try {
    metric = space_metric(spec);
    if (!metric) {
      const Embedding embedding = space_embedding(spec);
      // The default parameters must be the mesh's: the embedding reproduces every vertex.
      for (size_t v = 0; v < std::min<size_t>(mesh.vertex_count(), mesh.embedding.size()); ++v)
        if (!(norm(sub(embedding.map(mesh.chart[v]), mesh.embedding[v])) <=
              1e-9 * std::max(1.0, norm(mesh.embedding[v]))))
          throw Error("its default parameters do not reproduce vertex " + std::to_string(v) +
                      " (other parameters?)");
      metric = induced_metric(embedding);
    }
  } catch (const Error& e) {
    throw Error(why + "and space '" + mesh.space + "' gives none: " + e.what());
  }
  // A metric space's default parameters must be the mesh's: the metric length of the first tets'
  // edges a->b (the bases' d) matches, to far better than the mesh's own error.
  if (!mesh.has_embedding())
    for (size_t b = 0; b < std::min<size_t>(mesh.bases.size(), 120); b += 12) {
      const Tet& tet = mesh.tets[b / 12];
      const BaseVertices v = base_vertices(0);
      const double length =
          metric_segment_length(metric, mesh.chart[tet[v.a]], mesh.chart[tet[v.b]]);
      if (!(std::abs(length - mesh.bases[b].d) <= 1e-6 * std::max(1.0, length)))
        throw Error(why + "and space '" + mesh.space +
                    "' with its default parameters does not give the mesh's edge lengths (tet " +
                    std::to_string(b / 12) + ": " + std::to_string(length) + " against " +
                    std::to_string(mesh.bases[b].d) + "; other parameters?)");
    }
  return metric;
}

std::vector<ConnectionTet> connection_tets(const PackedMesh& mesh, const Metric& metric) {
  if (!metric) throw Error("geodesics connection: no metric");
  const size_t n = mesh.vertex_count();
  std::vector<MetricComponents> g(n);
  std::vector<std::array<double, 18>> gamma(n), gradient(n);
  std::vector<std::array<double, 54>> gamma_gradient(n);
  std::mutex serial;  // muparser metrics are not thread-safe
  auto at_vertex = [&](size_t v) {
    std::unique_lock<std::mutex> lock(serial, std::defer_lock);
    if (!metric.thread_safe) lock.lock();
    g[v] = metric.tensor(mesh.chart[v]);
    require_positive_definite(g[v], mesh.chart[v]);
    gamma[v] = christoffel_symbols(metric, mesh.chart[v]);
    gradient[v] = metric_gradient(metric, mesh.chart[v]);
    gamma_gradient[v] = christoffel_gradient(metric, mesh.chart[v]);
    for (double x : gamma[v])
      if (!std::isfinite(x))
        throw Error("geodesics connection: the Christoffel symbols are not finite at vertex " +
                    std::to_string(v));
  };
  if (metric.thread_safe)
    parallel_for(n, at_vertex);
  else
    for (size_t v = 0; v < n; ++v) at_vertex(v);
  std::vector<ConnectionTet> out(mesh.tet_count());
  for (size_t t = 0; t < mesh.tet_count(); ++t) {
    const Tet& tet = mesh.tets[t];
    ConnectionTet& r = out[t];
    Eigen::Matrix3d e;
    for (int q = 0; q < 4; ++q) {
      const size_t v = static_cast<size_t>(tet[q]);
      for (int c = 0; c < 3; ++c) r.corner[3 * q + c] = mesh.chart[v][c];
      for (int c = 0; c < 6; ++c) r.metric[6 * q + c] = g[v][c];
      for (int c = 0; c < 18; ++c) r.christoffel[18 * q + c] = gamma[v][c];
      for (int c = 0; c < 18; ++c) r.gradient[18 * q + c] = gradient[v][c];
      for (int c = 0; c < 54; ++c) r.christoffel_gradient[54 * q + c] = gamma_gradient[v][c];
    }
    for (int q = 1; q < 4; ++q)
      for (int c = 0; c < 3; ++c) e(c, q - 1) = r.corner[3 * q + c] - r.corner[c];
    const Eigen::Matrix3d inverse = e.inverse();
    if (!inverse.allFinite())
      throw Error("geodesics connection: tet " + std::to_string(t) + " is flat in the chart");
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c) r.inverse[3 * a + c] = inverse(a, c);
  }
  return out;
}

}  // namespace spacemesh
