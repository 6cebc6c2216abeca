// Metric spaces: a Riemannian 3-space given by its metric tensor g_ij(x) on a chart, meshed by
// edge lengths rather than by an embedding (docs/metric_spaces.md). A tet's frames depend only on
// its six edge lengths, so any metric can be walked, including ones no map into R^4 can hold
// (hyperbolic space).
#pragma once

#include <array>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "spacemesh/meshing/space_mesh.h"

namespace spacemesh {

// The symmetric metric's independent components, in the order of --metric:
// (g11, g12, g13, g22, g23, g33), i.e. g_xx, g_xy, g_xz, g_yy, g_yz, g_zz.
using MetricComponents = std::array<double, 6>;

struct Metric {
  std::function<MetricComponents(const Vec3&)> tensor;  // empty: not a metric space
  bool thread_safe = true;          // false for muparser expressions (see Embedding)
  std::vector<std::string> source;  // the six expressions, where it came from them
  explicit operator bool() const { return static_cast<bool>(tensor); }
};

// Gauss–Legendre points used for a chart segment's metric length. Five points integrate a
// polynomial integrand of degree 9 exactly; the integrand sqrt(d^T g(x) d) is smooth along an
// edge, so the error falls as h^10 and is far below the mesh's own O(h^2).
inline constexpr int kMetricQuadraturePoints = 5;

// The metric length of the chart segment a -> b: the integral over t in [0, 1] of
// sqrt((b - a)^T g(a + t (b - a)) (b - a)), by kMetricQuadraturePoints-point Gauss–Legendre. The
// metric is checked at every quadrature point (require_positive_definite).
double metric_segment_length(const Metric& metric, const Vec3& a, const Vec3& b);

// Throws Error unless g is finite and positive definite, naming the chart point and the smallest
// eigenvalue (Eigen's self-adjoint solver).
void require_positive_definite(const MetricComponents& g, const Vec3& point);

// The metric's relative variation over a chart tet, the quantity `tolerance` bounds on a metric
// space: with c the tet's chart centroid, the largest |lambda - 1| over the generalized
// eigenvalues lambda of g(q) against g(c), q over the four vertices and six edge midpoints. That
// is the spectral norm of g(c)^-1/2 g(q) g(c)^-1/2 - I: the metric length of any chart vector at
// q is within a factor sqrt(1 +- T) of its length in the centroid's metric, so T bounds how far
// the tet's one constant metric is from the true one anywhere it was sampled. It does not depend
// on the chart's scale or on a linear change of chart. Throws Error where the metric fails
// (require_positive_definite).
double metric_relative_variation(const Metric& metric, const std::array<Vec3, 4>& corners);

// Smallest eigenvalue of g (NaN if g is not finite).
double smallest_eigenvalue(const MetricComponents& g);

// Fills mesh.edge_lengths from the metric: every edge once (so tets sharing an edge get the same
// length), with the metric checked at every vertex and quadrature point. Errors name the vertex
// or chart point.
void assign_metric_edge_lengths(SpaceMesh& mesh, const Metric& metric);

// A metric from six muparser expressions in x, y, z, r and parameters, as the expr space's
// embedding takes them (make_expression_embedding). Parse errors name the component (g11 ...).
Metric make_expression_metric(const std::vector<std::string>& components,
                              const std::map<std::string, double>& parameters);

// The spatial metric of Kerr's t = const slice in Boyer-Lindquist coordinates (space kerr-slice,
// docs/metric_spaces.md), in the Cartesian-like chart p with r = |p| the BL radius and the polar
// axis along z; rs = 2M and a is the spin (|a| < M). With rho^2 = r^2 + a^2 cos^2(theta),
// Delta = r^2 - rs r + a^2 and the flat frame (r^, theta^, phi^):
//   g = (rho^2/r^2) I + (rho^2/Delta - rho^2/r^2) r^ r^T
//       + a^2 (rho^2 + rs r) / (rho^2 r^4) q q^T,   q = (-y, x, 0),
// the last term being (g_phiphi/(r sin theta)^2 - rho^2/r^2) phi^ phi^T written without the
// axis' 0/0. Only a^2 enters: the spin's sense lives in g_t phi, which a spatial slice drops. For
// a = 0 it is the Schwarzschild slice I + rs/(r - rs) r^ r^T in areal coordinates. Positive
// definite for r > r_+ = M + sqrt(M^2 - a^2); NaN components at r = 0.
MetricComponents kerr_slice_metric(double rs, double a, const Vec3& p);

// The constant metric of a tet in its chart coordinates implied by its edge lengths: with E the
// chart edge vectors (v1-v0, v2-v0, v3-v0) as columns and M their Gram matrix from the lengths,
// G = E^-T M E^-1. Components in MetricComponents order.
MetricComponents tet_chart_metric(const std::array<Vec3, 4>& chart, const TetEdgeLengths& lengths);

// Cayley–Menger determinants, signed so that each is positive exactly when the lengths are
// realisable with non-zero size: 16 A^2 for a triangle of sides a, b, c, and 288 V^2 for a tet
// of six lengths in kTetEdgeVertices order.
double cayley_menger_triangle(double a, double b, double c);
double cayley_menger_tet(const TetEdgeLengths& lengths);

// The smallest of a tet's five Cayley–Menger determinants (four faces, the tet), each divided by
// its value for the regular simplex of the same mean squared edge: 1 for a regular tet, <= 0 for
// lengths no tet has. -inf for a non-finite or non-positive length.
double relative_cayley_menger(const TetEdgeLengths& lengths);

}  // namespace spacemesh
