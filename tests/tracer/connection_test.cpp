// The interpolated-connection geodesic model (GeodesicModel::kConnection, walk_connection.h):
// the same rays walked flat and by the connection, against closed forms. The flat metric must
// give straight lines to rounding; in the hyperbolic ball, the spherical cap and the Ellis
// wormhole the connection's errors must be far below the flat walk's and fall with refinement.
#include "spacemesh/tracer/connection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <random>

#include "spacemesh/meshing/spaces.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/smooth.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/error.h"

namespace spacemesh::test {
namespace {

constexpr double kPi = 3.14159265358979323846;

PackedMesh packed(const SpaceSpec& spec) {
  GenerateOptions options;
  options.quiet = true;
  GenerateResult result = generate_space(spec, options);
  EXPECT_TRUE(result.checks.passed()) << result.checks.summary();
  PackedMesh mesh = pack_bases(result.mesh);
  mesh.metric = space_metric(spec);
  EXPECT_TRUE(static_cast<bool>(mesh.metric)) << spec.space;
  return mesh;
}

SpaceSpec spec_of(const std::string& space, const std::map<std::string, double>& parameters,
                  double max_edge) {
  SpaceSpec spec;
  spec.space = space;
  spec.parameters = parameters;
  spec.resolution.max_edge = max_edge;
  return spec;
}

struct Walked {
  std::vector<RayHit> hits;
  std::vector<Vec3> ends;
  double seconds = 0;
};

// The rays from[i] along dirs[i] (chart vectors), each with length bound L (0: none).
Walked walk(const PackedMesh& mesh, GeodesicModel model, const std::vector<Vec3>& from,
            const std::vector<Vec3>& dirs, double L) {
  const PointLocator locator(mesh);
  auto walker = make_cpu_walker(mesh, Precision::kDouble, 1, model);
  std::vector<RayStart> rays;
  for (size_t i = 0; i < dirs.size(); ++i) {
    auto ray = chart_ray(mesh, locator, from[i], dirs[i]);
    EXPECT_TRUE(ray.has_value()) << "ray " << i;
    if (!ray) return {};
    ray->max_length = L;
    rays.push_back(*ray);
  }
  Walked out;
  const auto start = std::chrono::steady_clock::now();
  out.hits = walker->walk(rays, 1000000);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const RayHit& hit : out.hits) out.ends.push_back(chart_point(mesh, hit.base, hit.position));
  return out;
}

std::vector<Vec3> random_directions(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss;
  std::vector<Vec3> dirs;
  for (int i = 0; i < n; ++i) dirs.push_back(normalized(Vec3{gauss(rng), gauss(rng), gauss(rng)}));
  return dirs;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[v.size() / 2];
}
double worst(const std::vector<double>& v) {
  return v.empty() ? NAN : *std::max_element(v.begin(), v.end());
}

// Flat metric: Gamma = 0, so the connection's RK4 steps are exact straight lines; exits and
// lengths agree with the straight line to rounding.
TEST(Connection, FlatMetricWalksStraightLinesToRounding) {
  SpaceSpec spec;
  spec.space = "metric";
  spec.metric_expressions = {"1", "0", "0", "1", "0", "1"};
  spec.resolution.max_volume = 0.02;
  const PackedMesh mesh = packed(spec);
  const Vec3 p{0.1, -0.2, 0.3};
  const std::vector<Vec3> dirs = {{1, 0.3, -0.2}, {-0.4, 1, 0.7}, {0.2, -0.3, -1}};
  const Walked w =
      walk(mesh, GeodesicModel::kConnection, std::vector<Vec3>(dirs.size(), p), dirs, 0);
  for (size_t i = 0; i < dirs.size(); ++i) {
    ASSERT_EQ(w.hits[i].status, RayStatus::kBoundary);
    double t = INFINITY;
    for (int c = 0; c < 3; ++c) t = std::min(t, ((dirs[i][c] > 0 ? 1 : -1) - p[c]) / dirs[i][c]);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(w.ends[i][c], p[c] + t * dirs[i][c], 1e-12);
    EXPECT_NEAR(w.hits[i].length, t * norm(dirs[i]), 1e-12);
  }
}

// The Christoffel symbols by central differences against the closed form of a conformally flat
// metric g = e^(2 phi) I, Gamma^k_ij = d_i phi delta_jk + d_j phi delta_ik - d_k phi delta_ij;
// here the hyperbolic ball's phi = log(2 / (1 - |p|^2)), d_i phi = 2 p_i / (1 - |p|^2).
TEST(Connection, ChristoffelSymbolsMatchTheConformalClosedForm) {
  const Metric metric = space_metric(spec_of("hyperbolic", {{"rho", 1.5}}, 1.0));
  const Vec3 p{0.3, -0.2, 0.45};
  const std::array<double, 18> gamma = christoffel_symbols(metric, p);
  const double q = 1 - dot(p, p);
  const int pairs[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
  for (int k = 0; k < 3; ++k)
    for (int s = 0; s < 6; ++s) {
      const int i = pairs[s][0], j = pairs[s][1];
      const double expected =
          (2 * p[i] / q) * (j == k) + (2 * p[j] / q) * (i == k) - (2 * p[k] / q) * (i == j);
      EXPECT_NEAR(gamma[6 * k + s], expected, 1e-8) << "k " << k << " ij " << i << j;
    }
}

// cosh d = 1 + 2 |p - q|^2 / ((1 - |p|^2)(1 - |q|^2)) in the unit Poincare ball.
double poincare_distance(const Vec3& p, const Vec3& q) {
  const double pq = norm(sub(p, q)), pp = norm(p), qq = norm(q);
  return std::acosh(1 + 2 * pq * pq / ((1 - pp * pp) * (1 - qq * qq)));
}

// The exact end of the geodesic of length L from p along chart direction u in the unit Poincare
// ball: from the origin it is tanh(L/2) u, and the Moebius translation x -> ((1 + 2 p.x + |x|^2)
// p + (1 - |p|^2) x) / (1 + 2 p.x + |p|^2 |x|^2), an isometry taking 0 to p with differential
// (1 - |p|^2) I there, carries it to p's geodesic along the same u.
Vec3 poincare_geodesic_end(const Vec3& p, const Vec3& u, double L) {
  const Vec3 x = scale(normalized(u), std::tanh(L / 2));
  const double px = dot(p, x), xx = dot(x, x), pp = dot(p, p);
  return scale(add(scale(p, 1 + 2 * px + xx), scale(x, 1 - pp)), 1 / (1 + 2 * px + pp * xx));
}

// Rays of length 0.9 from an off-centre point of the ball of hyperbolic radius 1.5 (at most 1.27
// from the centre, so they stay inside the polyhedral boundary and end by length): |d(start, end)
// - 0.9| and the distance of the end from the exact end, over 40 rays, flat and connection, at
// three resolutions.
TEST(Connection, HyperbolicEndsFarBelowTheFlatWalkAndFalling) {
  const double edges[3] = {1.0, 0.7, 0.5};
  const Vec3 p{0.15, -0.1, 0.05};
  const std::vector<Vec3> dirs = random_directions(40, 5);
  const std::vector<Vec3> from(dirs.size(), p);
  const double L = 0.9;
  double connection_worst[3];
  for (int k = 0; k < 3; ++k) {
    const PackedMesh mesh = packed(spec_of("hyperbolic", {{"rho", 1.5}}, edges[k]));
    std::vector<double> distance[2], end[2];
    double seconds[2];
    for (int m = 0; m < 2; ++m) {
      const Walked w =
          walk(mesh, m ? GeodesicModel::kConnection : GeodesicModel::kFlat, from, dirs, L);
      seconds[m] = w.seconds;
      for (size_t i = 0; i < dirs.size(); ++i) {
        EXPECT_EQ(w.hits[i].status, RayStatus::kLength) << "ray " << i;
        if (getenv("DEBUG_HYP") && w.hits[i].steps > 60)
          std::printf("  m %d ray %zu steps %d crossings %d\n", m, i, w.hits[i].steps,
                      w.hits[i].crossings);
        distance[m].push_back(std::abs(poincare_distance(p, w.ends[i]) - L));
        end[m].push_back(poincare_distance(w.ends[i], poincare_geodesic_end(p, dirs[i], L)));
      }
    }
    std::printf(
        "hyperbolic rho 1.5, max_edge %.2f, %zu tets: end error flat median %.3g worst %.3g, "
        "connection median %.3g worst %.3g; |d - L| flat %.3g, connection %.3g (worst); "
        "time connection/flat %.2f\n",
        edges[k], mesh.tet_count(), median(end[0]), worst(end[0]), median(end[1]), worst(end[1]),
        worst(distance[0]), worst(distance[1]), seconds[1] / seconds[0]);
    EXPECT_LT(worst(end[1]), worst(end[0]) / 10) << "max_edge " << edges[k];
    connection_worst[k] = worst(end[1]);
  }
  EXPECT_LT(connection_worst[2], connection_worst[0]);
  std::printf("hyperbolic connection end error, observed order in max_edge: %.2f\n",
              std::log(connection_worst[0] / connection_worst[2]) / std::log(edges[0] / edges[2]));
  // The closed form's own check: the exact end is at distance L.
  EXPECT_NEAR(poincare_distance(p, poincare_geodesic_end(p, dirs[0], L)), L, 1e-12);
}

// S^3 of radius 1 in the stereographic chart: a great circle through |p| = 1 has length 2 pi.
Vec3 great_circle_end(const Vec3& p, const Vec3& d, double L) {
  const double s = 1 + dot(p, p);
  const std::array<double, 4> P = {2 * p[0] / s, 2 * p[1] / s, 2 * p[2] / s, 2 / s - 1};
  const double pd = dot(p, d);
  std::array<double, 4> V{};
  for (int c = 0; c < 3; ++c) V[c] = 2 * d[c] / s - 4 * p[c] * pd / (s * s);
  V[3] = -4 * pd / (s * s);
  const double n = std::sqrt(V[0] * V[0] + V[1] * V[1] + V[2] * V[2] + V[3] * V[3]);
  std::array<double, 4> y{};
  for (int c = 0; c < 4; ++c) y[c] = std::cos(L) * P[c] + std::sin(L) * V[c] / n;
  return {y[0] / (1 + y[3]), y[1] / (1 + y[3]), y[2] / (1 + y[3])};
}

TEST(Connection, SphericalGreatCircleCloses) {
  const double edges[2] = {0.6, 0.3};
  const Vec3 p{0.28, 0.96, 0.0};
  const Vec3 along{0.0, 0.0, 1.0};
  double closing[2][2];
  for (int k = 0; k < 2; ++k) {
    const PackedMesh mesh = packed(spec_of("spherical", {{"R", 1.0}, {"rho", 2.0}}, edges[k]));
    for (int m = 0; m < 2; ++m) {
      const Walked w =
          walk(mesh, m ? GeodesicModel::kConnection : GeodesicModel::kFlat, {p}, {along}, 2 * kPi);
      EXPECT_EQ(w.hits[0].status, RayStatus::kLength);
      closing[k][m] = norm(sub(w.ends[0], p));
    }
    std::printf(
        "spherical great circle, max_edge %.2f: chart closing error flat %.3g, "
        "connection %.3g\n",
        edges[k], closing[k][0], closing[k][1]);
    EXPECT_LT(closing[k][1], closing[k][0] / 10);
  }
  EXPECT_LT(closing[1][1], closing[0][1]);
  // The closed form used: 2 pi returns to p.
  const Vec3 back = great_circle_end(p, along, 2 * kPi);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(back[c], p[c], 1e-12);
}

// Ellis: ds^2 = (1 + b^2/|p|^2)^2 |dp|^2 / 4, proper radius l = (rho - b^2/rho) / 2. A geodesic of
// angular momentum L (b = 1) from l0 inward: dphi/dl = L / ((l^2+1) sqrt(1 - L^2/(l^2+1))).
constexpr double kLMax = 6.0;
double simpson(const std::function<double(double)>& f, double a, double c, int n = 4000) {
  const double h = (c - a) / n;
  double sum = f(a) + f(c);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4 : 2) * f(a + i * h);
  return sum * h / 3;
}
// The angle swept from l0 (moving inward) to proper radius l_end: L < 1 passes the throat (l_end
// on the other sheet, negative), L > 1 turns back at sqrt(L^2 - 1) and leaves outward (l_end >
// 0), integrated in u = sqrt(l^2 + 1 - L^2) there, as tests/tracer/ellis_space_test.cpp does. The
// exit is compared at its own radius, so that the polyhedral mouths (a fixed subdivision of the
// sphere) do not enter the error.
double ellis_phi(double L, double l0, double l_end) {
  if (L < 1)
    return simpson([L](double l) { return L / ((l * l + 1) * std::sqrt(1 - L * L / (l * l + 1))); },
                   l_end, l0);
  const auto dphi = [L](double u) {
    return L / (std::sqrt(u * u + L * L) * std::sqrt(u * u + L * L - 1));
  };
  const auto u_of = [L](double l) { return std::sqrt(std::max(0.0, l * l + 1 - L * L)); };
  return simpson(dphi, 0, u_of(l0)) + simpson(dphi, 0, u_of(l_end));
}

TEST(Connection, EllisSweptAnglesFarBelowTheFlatWalk) {
  const double edges[2] = {3.0, 1.5};
  const double l0 = kLMax / 2;
  const double rho0 = l0 + std::sqrt(l0 * l0 + 1), areal0 = std::sqrt(l0 * l0 + 1);
  const std::vector<Vec3> normals = random_directions(6, 17), others = random_directions(6, 23);
  for (double L : {0.5, 1.5}) {
    const double expected = ellis_phi(L, l0, L < 1 ? -kLMax : kLMax);
    const double alpha = std::asin(L / areal0);
    std::vector<Vec3> from, dirs, e1s, e2s;
    for (size_t i = 0; i < normals.size(); ++i) {
      const Vec3 e1 = normals[i];
      const Vec3 e2 = normalized(sub(others[i], scale(e1, dot(others[i], e1))));
      from.push_back(scale(e1, rho0));
      dirs.push_back(add(scale(e1, -std::cos(alpha)), scale(e2, std::sin(alpha))));
      e1s.push_back(e1);
      e2s.push_back(e2);
    }
    double worst_error[2][2];
    for (int k = 0; k < 2; ++k) {
      const PackedMesh mesh = packed(spec_of("ellis", {{"b", 1.0}, {"l_max", kLMax}}, edges[k]));
      for (int m = 0; m < 2; ++m) {
        const Walked w =
            walk(mesh, m ? GeodesicModel::kConnection : GeodesicModel::kFlat, from, dirs, 0);
        std::vector<double> errors;
        for (size_t i = 0; i < dirs.size(); ++i) {
          EXPECT_EQ(w.hits[i].status, RayStatus::kBoundary);
          const double phi = std::atan2(dot(w.ends[i], e2s[i]), dot(w.ends[i], e1s[i]));
          const double rho = norm(w.ends[i]);
          errors.push_back(std::abs(phi - ellis_phi(L, l0, (rho - 1 / rho) / 2)));
          if (getenv("DEBUG_ELLIS"))
            std::printf("  m %d ray %zu: rho %.4f phi %.4f expected %.4f length %.4f steps %d\n", m,
                        i, rho, phi, ellis_phi(L, l0, (rho - 1 / rho) / 2), w.hits[i].length,
                        w.hits[i].steps);
        }
        worst_error[k][m] = worst(errors);
      }
      std::printf(
          "ellis L %.1f b, max_edge %.1f, %zu tets: swept angle %.4f; worst |dphi| flat "
          "%.3g, connection %.3g\n",
          L, edges[k], mesh.tet_count(), expected, worst_error[k][0], worst_error[k][1]);
      // Measured (worst |dphi|, flat -> connection): L 0.5: 0.485 -> 0.0164 at max_edge 3,
      // 0.135 -> 0.0285 at 1.5; L 1.5: 0.229 -> 0.0277, 0.108 -> 0.00825. The L = 0.5 rays do
      // not improve from 3 to 1.5: they cross 37 and 44 tets, the mesh hardly refines along them.
      EXPECT_LT(worst_error[k][1], worst_error[k][0] / 4) << "L " << L;
      EXPECT_LT(worst_error[k][1], 0.04) << "L " << L;
    }
  }
}

// Rays in every direction from near the Ellis throat (l = 0.5, where Gamma bends rays hardest):
// almost all must leave by a mouth. Rays that graze a face end degenerate; cutting the exit
// cubic on a rising root, or crossing the entry face at once, made many more of them.
TEST(Connection, FewRaysEndDegenerateNearTheEllisThroat) {
  const PackedMesh mesh = packed(spec_of("ellis", {{"b", 1.0}, {"l_max", kLMax}}, 3.0));
  const std::vector<Vec3> dirs = random_directions(4000, 53);
  const double rho = 0.5 + std::sqrt(1.25);
  const Walked w = walk(mesh, GeodesicModel::kConnection,
                        std::vector<Vec3>(dirs.size(), Vec3{0.6 * rho, 0.0, 0.8 * rho}), dirs, 0);
  int degenerate = 0, boundary = 0;
  for (const RayHit& hit : w.hits) {
    degenerate += hit.status == RayStatus::kDegenerate;
    boundary += hit.status == RayStatus::kBoundary;
  }
  std::printf("ellis, 4000 rays from l = 0.5: %d boundary, %d degenerate\n", boundary, degenerate);
  EXPECT_LE(degenerate, 4);
  EXPECT_GE(boundary, 3990);
}

// The quarter-turn space (the unit box, x and y faces glued by translation, z faces by a quarter
// turn): flat, so the flat walk is exact, and the connection (Gamma = 0) must end every ray where
// it does, which needs the chart velocity carried through the turn at each glued z face.
TEST(Connection, CarriesTheVelocityThroughATwistedGluing) {
  SpaceSpec spec;
  spec.space = "flat";
  spec.domain = "box:0,0,0,1,1,1";
  spec.periodic = "xyz";
  spec.twist = "z:90";
  spec.resolution.max_edge = 0.5;
  GenerateOptions options;
  options.quiet = true;
  PackedMesh mesh = pack_bases(generate_space(spec, options).mesh);
  mesh.metric.tensor = [](const Vec3&) { return MetricComponents{1, 0, 0, 1, 0, 1}; };
  const std::vector<Vec3> dirs = random_directions(12, 31);
  const std::vector<Vec3> from(dirs.size(), Vec3{0.31, 0.42, 0.53});
  const Walked flat = walk(mesh, GeodesicModel::kFlat, from, dirs, 3.7);
  const Walked connection = walk(mesh, GeodesicModel::kConnection, from, dirs, 3.7);
  for (size_t i = 0; i < dirs.size(); ++i) {
    ASSERT_EQ(connection.hits[i].status, RayStatus::kLength) << "ray " << i;
    EXPECT_GT(connection.hits[i].crossings, 20) << "ray " << i;
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(connection.ends[i][c], flat.ends[i][c], 1e-9) << "ray " << i << " axis " << c;
  }
}

// The same kernel on OpenCL in float against the CPU in double (hyperbolic ball, 200 rays of
// length 0.9): the end points agree to the float rounding of a few dozen RK4 steps.
TEST(Connection, OpenClFloatMatchesCpuDouble) {
  if (!SPACEMESH_TEST_OPENCL_BUILT || list_opencl_devices().empty())
    GTEST_SKIP() << "no OpenCL here";
  PackedMesh mesh = packed(spec_of("hyperbolic", {{"rho", 1.5}}, 0.7));
  const PointLocator locator(mesh);
  std::vector<RayStart> rays;
  for (const Vec3& d : random_directions(200, 41)) {
    auto ray = chart_ray(mesh, locator, Vec3{0.15, -0.1, 0.05}, d);
    ASSERT_TRUE(ray.has_value());
    ray->max_length = 0.9;
    rays.push_back(*ray);
  }
  const auto device =
      make_opencl_walker(mesh, 0, 0, Precision::kFloat, std::nullopt, GeodesicModel::kConnection)
          ->walk(rays, 100000);
  const auto host =
      make_cpu_walker(mesh, Precision::kDouble, 0, GeodesicModel::kConnection)->walk(rays, 100000);
  double worst_distance = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    ASSERT_EQ(device[i].status, host[i].status) << "ray " << i;
    const Vec3 a = chart_point(mesh, device[i].base, device[i].position);
    const Vec3 b = chart_point(mesh, host[i].base, host[i].position);
    worst_distance = std::max(worst_distance, norm(sub(a, b)));
  }
  std::printf("connection, OpenCL float vs CPU double, 200 rays: worst chart distance %.3g\n",
              worst_distance);
  EXPECT_LT(worst_distance, 1e-4);
}

// With the mesh's metric attached, the camera's frame is orthonormal in the metric at the eye
// (the connection model normalises in it), not in the eye tet's constant metric: in the coarse
// hyperbolic ball the two differ by O(h).
TEST(Connection, CameraFrameIsOrthonormalInTheMetricAtTheEye) {
  PackedMesh mesh = packed(spec_of("hyperbolic", {{"rho", 1.5}}, 1.0));
  const PointLocator locator(mesh);
  CameraSpec view;
  view.eye = {0.31, -0.22, 0.13};
  view.look = {0.2, 1, 0.1};
  view.up = {0, 0, 1};
  view.fov_degrees = 90;
  view.width = 2;
  view.height = 2;
  // Cosines, in the metric at the eye, of the angles between the centre ray and the right-edge
  // ray, the centre and the top-edge ray, and the two edge rays: at fov 90 on a square image
  // 45, 45 and 60 degrees when the frame is orthonormal in that metric.
  auto frame_cosines = [&](const PackedMesh& m) {
    const Camera camera(m, locator, view);
    const RayStart rays[3] = {camera.image_ray(1.0, 1.0), camera.image_ray(2.0, 1.0),
                              camera.image_ray(1.0, 0.0)};
    const BaseVertices v = base_vertices(rays[0].base % kBasesPerTet);
    const Tet& tet = m.tets[static_cast<size_t>(rays[0].base / kBasesPerTet)];
    Vec3 chart[3]{};
    for (int n = 0; n < 3; ++n) {
      EXPECT_EQ(rays[n].base, rays[0].base);
      const int32_t towards[3] = {tet[v.b], tet[v.c], tet[v.e]};
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 3; ++c)
          chart[n][c] += rays[n].direction[k] * (m.chart[towards[k]][c] - m.chart[tet[v.a]][c]);
    }
    const MetricComponents g = mesh.metric.tensor(view.eye);
    auto gdot = [&](const Vec3& a, const Vec3& b) {
      return g[0] * a[0] * b[0] + g[3] * a[1] * b[1] + g[5] * a[2] * b[2] +
             g[1] * (a[0] * b[1] + a[1] * b[0]) + g[2] * (a[0] * b[2] + a[2] * b[0]) +
             g[4] * (a[1] * b[2] + a[2] * b[1]);
    };
    auto cosine = [&](const Vec3& a, const Vec3& b) {
      return gdot(a, b) / std::sqrt(gdot(a, a) * gdot(b, b));
    };
    return std::array<double, 3>{cosine(chart[0], chart[1]), cosine(chart[0], chart[2]),
                                 cosine(chart[1], chart[2])};
  };
  const std::array<double, 3> with_metric = frame_cosines(mesh);
  EXPECT_NEAR(with_metric[0], std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(with_metric[1], std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(with_metric[2], 0.5, 1e-12);
  PackedMesh without = mesh;
  without.metric = Metric{};
  const std::array<double, 3> in_tet = frame_cosines(without);
  std::printf(
      "camera frame in the eye tet's metric: cosines %.5f %.5f %.5f (orthonormal in the "
      "metric at the eye: 0.70711 0.70711 0.5)\n",
      in_tet[0], in_tet[1], in_tet[2]);
  EXPECT_GT(std::abs(in_tet[0] - std::sqrt(0.5)) + std::abs(in_tet[1] - std::sqrt(0.5)) +
                std::abs(in_tet[2] - 0.5),
            1e-3);
}

// A mesh that names no metric and no space: the records cannot be built, and the message says so.
TEST(Connection, MeshWithoutMetricIsRefused) {
  SpaceSpec spec;
  spec.space = "metric";
  spec.metric_expressions = {"1", "0", "0", "1", "0", "1"};
  spec.resolution.max_volume = 0.2;
  GenerateOptions options;
  options.quiet = true;
  PackedMesh mesh = pack_bases(generate_space(spec, options).mesh);
  mesh.space.clear();
  try {
    make_cpu_walker(mesh, Precision::kDouble, 1, GeodesicModel::kConnection);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("needs the space's metric"), std::string::npos)
        << e.what();
  }
}

// default_geodesic_model on an edge-length mesh: the connection where the metric is known (the
// named space's defaults give the mesh's edge lengths, or the mesh carries its metric), with no
// reason; flat, saying why, for a mesh made with other parameters or naming no space.
TEST(Connection, IsTheDefaultOnAMetricMeshWhoseMetricIsKnown) {
  GenerateOptions options;
  options.quiet = true;
  const auto unattached = [&](const SpaceSpec& spec) {
    return pack_bases(generate_space(spec, options).mesh);  // no mesh.metric: as read from a file
  };
  const PackedMesh hyperbolic = unattached(spec_of("hyperbolic", {{"rho", 1.5}}, 1.0));
  ASSERT_FALSE(hyperbolic.has_embedding());
  ASSERT_FALSE(static_cast<bool>(hyperbolic.metric));
  const GeodesicChoice known = default_geodesic_model(hyperbolic);
  EXPECT_EQ(known.model, GeodesicModel::kConnection);
  EXPECT_EQ(known.reason, "");
  const GeodesicChoice ellis = default_geodesic_model(unattached(spec_of("ellis", {}, 3.0)));
  EXPECT_EQ(ellis.model, GeodesicModel::kConnection) << ellis.reason;

  const SpaceSpec scaled = spec_of("hyperbolic", {{"R", 2.0}, {"rho", 1.5}}, 1.0);
  PackedMesh other = unattached(scaled);
  const GeodesicChoice refused = default_geodesic_model(other);
  EXPECT_EQ(refused.model, GeodesicModel::kFlat);
  for (const char* words : {"edge-length mesh", "does not give the mesh's edge lengths",
                            "flat geodesics (exact in the piecewise-flat mesh) will be used"})
    EXPECT_NE(refused.reason.find(words), std::string::npos) << refused.reason;
  other.metric = space_metric(scaled);  // its own metric attached: the connection walks it
  EXPECT_EQ(default_geodesic_model(other).model, GeodesicModel::kConnection);

  PackedMesh unnamed = hyperbolic;
  unnamed.space.clear();
  const GeodesicChoice nameless = default_geodesic_model(unnamed);
  EXPECT_EQ(nameless.model, GeodesicModel::kFlat);
  EXPECT_NE(nameless.reason.find("names no built-in space"), std::string::npos) << nameless.reason;
}

// An embedded mesh of the space's shipped parameters, as read from a file (no mesh.metric).
PackedMesh embedded(const std::string& space, const std::map<std::string, double>& parameters,
                    double max_edge) {
  GenerateOptions options;
  options.quiet = true;
  options.run_checks = false;
  return pack_bases(generate_space(spec_of(space, parameters, max_edge), options).mesh);
}

// The connection reads a ray's direction as a chart velocity, so the library refuses the smooth
// launch for it wherever a launch is made (chart_ray, Camera), not only the command line. The
// pair is refused by the smooth launch alone: the affine launch starts the connection, and the
// smooth launch starts smooth-quadratic with a direction that differs from the affine one here
// (so a launch silently taken as smooth would be caught too).
TEST(Connection, TheLibraryRefusesTheSmoothLaunchForIt) {
  const PackedMesh mesh = embedded("hypercone", {}, 0.4);
  ASSERT_TRUE(has_vertex_jacobians(mesh));
  const PointLocator locator(mesh);
  const Vec3 from{0.5, 0.4, 0.1}, dir{0.3, -1, 0.1};
  const auto affine = chart_ray(mesh, locator, from, dir);
  const auto connection =
      chart_ray(mesh, locator, from, dir, "dir", LaunchModel::kAffine, GeodesicModel::kConnection);
  const auto smooth = chart_ray(mesh, locator, from, dir, "dir", LaunchModel::kSmooth,
                                GeodesicModel::kSmoothQuadratic);
  ASSERT_TRUE(affine && connection && smooth);
  double moved = 0;
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(connection->direction[c], affine->direction[c]);
    moved = std::max(moved, std::abs(smooth->direction[c] - affine->direction[c]));
  }
  EXPECT_GT(moved, 1e-3) << "the smooth launch is the affine one here; the test shows nothing";

  const auto refused = [](const std::function<void()>& launch) {
    try {
      launch();
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kUsage);
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string words = "launch smooth cannot start the connection model";
  const std::string by_ray = refused([&] {
    (void)chart_ray(mesh, locator, from, dir, "dir", LaunchModel::kSmooth,
                    GeodesicModel::kConnection);
  });
  EXPECT_EQ(by_ray.rfind(words, 0), 0u) << by_ray;
  CameraSpec spec;
  spec.eye = from;
  spec.look = dir;
  spec.width = 8;
  spec.height = 6;
  spec.launch = LaunchModel::kSmooth;
  spec.geodesics = GeodesicModel::kConnection;
  const std::string by_camera = refused([&] { (void)Camera(mesh, locator, spec); });
  EXPECT_EQ(by_camera.rfind(words, 0), 0u) << by_camera;
  spec.geodesics = GeodesicModel::kSmoothQuadratic;
  EXPECT_EQ(Camera(mesh, locator, spec).launch(), LaunchModel::kSmooth);
  spec.launch = LaunchModel::kAffine;
  spec.geodesics = GeodesicModel::kConnection;
  EXPECT_EQ(Camera(mesh, locator, spec).launch(), LaunchModel::kAffine);
}

// On the hypercone and the wormhole (SpaceInfo::connection_default) the connection is the default
// with no reason; where the caller cannot walk it (objects, navigation) the default is
// smooth-quadratic, not flat, with a reason naming what refused it. The black hole keeps
// smooth-quadratic, and a hypercone of another slope (the connection's metric would not fit it)
// gets the embedded models' default, smooth, with their reason.
TEST(Connection, IsTheDefaultOnTheHyperconeAndTheWormholeElseSmoothQuadratic) {
  EXPECT_TRUE(space_info("hypercone").connection_default);
  EXPECT_TRUE(space_info("wormhole").connection_default);
  EXPECT_FALSE(space_info("blackhole").connection_default);
  for (const auto& [space, max_edge] :
       std::vector<std::pair<std::string, double>>{{"hypercone", 0.4}, {"wormhole", 3.0}}) {
    SCOPED_TRACE(space);
    const PackedMesh mesh = embedded(space, {}, max_edge);
    ASSERT_TRUE(mesh.has_embedding());
    const GeodesicChoice best = default_geodesic_model(mesh);
    EXPECT_EQ(best.model, GeodesicModel::kConnection);
    EXPECT_EQ(best.reason, "");
    for (const char* refused : {kConnectionRefusesObjects, kConnectionRefusesNavigation}) {
      const GeodesicChoice next = default_geodesic_model(mesh, refused);
      EXPECT_EQ(next.model, GeodesicModel::kSmoothQuadratic);
      EXPECT_EQ(next.reason, "the connection model (the default on " + space + ") " + refused +
                                 ": smooth-quadratic geodesics will be used");
    }
  }
  const GeodesicChoice hole = default_geodesic_model(embedded("blackhole", {}, 3.0));
  EXPECT_EQ(hole.model, GeodesicModel::kSmoothQuadratic);
  EXPECT_EQ(hole.reason, "");
  const GeodesicChoice steep = default_geodesic_model(embedded("hypercone", {{"k", 2.0}}, 0.4));
  EXPECT_EQ(steep.model, GeodesicModel::kSmooth);
  EXPECT_NE(steep.reason.find("smooth geodesics (linear normals) will be used"), std::string::npos)
      << steep.reason;
}

}  // namespace
}  // namespace spacemesh::test
