// The interpolated-connection geodesic model's host side (GeodesicModel::kConnection,
// tracer/kernels/walk_connection.h, docs/tracer.md): the metric g_ij and Christoffel symbols
// Gamma^k_ij at every vertex, from the space's own definition, packed per tet for the kernel.
#pragma once

#include <array>
#include <vector>

#include "spacemesh/meshing/embedding.h"
#include "spacemesh/meshing/metric.h"
#include "spacemesh/meshing/packed_bases.h"

namespace spacemesh {

// Central-difference step for the metric's derivatives, relative to max(1, |x|): the truncation
// error (h^2) and the rounding error (eps / h) of the Christoffel symbols are then both near
// 1e-10 relative for a metric that varies on the chart's unit scale.
inline constexpr double kConnectionDifferenceStep = 1e-5;
// The step for the Christoffel symbols' own derivatives (differences of the differenced symbols):
// larger, so that their rounding error (about 1e-10 / h) stays near 1e-6 relative.
inline constexpr double kConnectionSecondDifferenceStep = 1e-4;

// The metric's first derivatives at chart point x by central differences: 18 values, for m = 0..2
// the six components d_m g_ij in MetricComponents order.
std::array<double, 18> metric_gradient(const Metric& metric, const Vec3& x);

// The Christoffel symbols of the second kind at chart point x, Gamma^k_ij = 1/2 g^kl (d_i g_jl +
// d_j g_il - d_l g_ij), from central differences of the metric; 18 values, for k = 0..2 the six
// symmetric pairs ij in MetricComponents order (11 12 13 22 23 33). Error if g is singular there.
std::array<double, 18> christoffel_symbols(const Metric& metric, const Vec3& x);

// The Christoffel symbols' derivatives: 54 values, for m = 0..2 the 18 of christoffel_symbols
// differentiated along chart axis m (central differences, kConnectionSecondDifferenceStep).
std::array<double, 54> christoffel_gradient(const Metric& metric, const Vec3& x);

// The metric g = J^T J that an embedding induces on its chart (J the embedding's Jacobian,
// embedding_jacobian), so that embedded spaces can be walked by the connection model too.
Metric induced_metric(const Embedding& embedding);

// The metric the connection model walks `mesh` with: mesh.metric where set; else the named
// space's (mesh.space, default parameters): its metric for a metric space, the induced metric for
// an embedded one. Checked against the mesh (edge lengths of the first tets, or vertex positions
// for an embedding) so that a mesh made with other parameters is refused. Error naming why.
Metric connection_metric(const PackedMesh& mesh);

// One tet's record in double (walk_connection.h's sm_tet_connection describes the fields).
struct ConnectionTet {
  std::array<double, 12> corner{};
  std::array<double, 9> inverse{};
  std::array<double, 24> metric{};
  std::array<double, 72> christoffel{};
  std::array<double, 72> gradient{};
  std::array<double, 216> christoffel_gradient{};
};

// The records of every tet: the metric and its Christoffel symbols evaluated once per vertex (at
// the vertex's own chart position, so glued copies each get theirs) and copied to its tets.
// Error naming the vertex where the metric is not positive definite or not finite.
std::vector<ConnectionTet> connection_tets(const PackedMesh& mesh, const Metric& metric);

}  // namespace spacemesh
