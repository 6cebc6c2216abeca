// The black hole (Flamm's paraboloid, rs = 1, chart shell 1 <= r <= 10): rotated rays hit
// rotated points, and rays bend toward the hole by the amount the smooth metric predicts.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "space_fixtures.h"
#include "spacemesh/util/error.h"
#include "tracer_test_util.h"

namespace spacemesh::test {
namespace {

constexpr double kRs = 1.0;
constexpr double kOuter = 10.0;

Vec3 rotated(const Eigen::Matrix3d& r, const Vec3& v) {
  const Eigen::Vector3d x = r * Eigen::Vector3d(v[0], v[1], v[2]);
  return {x[0], x[1], x[2]};
}

// Longest chart edge of the tet that holds `base`: the scale below which the mesh cannot
// resolve where a ray lands.
double tet_size(const PackedMesh& mesh, int32_t base) {
  const Tet& t = mesh.tets[base / kBasesPerTet];
  double longest = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b)
      longest = std::max(longest, distance(mesh.chart[t[a]], mesh.chart[t[b]]));
  return longest;
}

// In a curved space the exit direction is a unit R^4 vector in the exit tet's 3-space, and the
// chart vector maps onto it under the tet's affine map.
TEST(BlackHole, ExitDirectionIsAUnitTangentOfTheExitTet) {
  const PackedMesh& mesh = blackhole_mesh();
  const PointLocator locator(mesh);
  std::mt19937 rng(211);
  std::uniform_real_distribution<double> radius(2.5, 8.0);
  std::vector<RayStart> rays;
  for (int n = 0; n < 200; ++n)
    rays.push_back(
        chart_ray(mesh, locator, scale(random_unit(rng), radius(rng)), random_unit(rng)).value());
  const auto hits = make_cpu_walker(mesh)->walk(rays, 20000);
  for (size_t n = 0; n < hits.size(); ++n) {
    const RayHit& hit = hits[n];
    ASSERT_EQ(hit.status, RayStatus::kBoundary) << "ray " << n;
    const TangentDirection exit = exit_direction(mesh, hit);
    const Vec4& d = exit.embedding;
    EXPECT_NEAR(norm(d), 1.0, 1e-12) << "ray " << n;
    // Tangent to the exit tet: d lies in the span of its edge vectors (the residual of the
    // least-squares fit vanishes).
    const Tet& tet = mesh.tets[hit.base / kBasesPerTet];
    Eigen::Matrix<double, 4, 3> edges;
    Eigen::Matrix3d chart_edges;
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 4; ++c) {
        edges(c, k) = mesh.embedding[tet[k + 1]][c] - mesh.embedding[tet[0]][c];
        if (c < 3) chart_edges(c, k) = mesh.chart[tet[k + 1]][c] - mesh.chart[tet[0]][c];
      }
    const Eigen::Vector4d target(d[0], d[1], d[2], d[3]);
    const Eigen::Vector3d weights = edges.colPivHouseholderQr().solve(target);
    EXPECT_LT((edges * weights - target).norm(), 1e-10) << "ray " << n;
    const Vec3& c = exit.chart;
    const Eigen::Vector3d chart_weights = chart_edges.lu().solve(Eigen::Vector3d(c[0], c[1], c[2]));
    EXPECT_LT((edges * chart_weights - target).norm(), 1e-10) << "ray " << n;
  }
}

// Several rays in flight per thread interleave the walks but not their arithmetic: every hit is
// the one-ray-at-a-time walk's, bit for bit, in both models and precisions, for rays that reach a
// boundary, rays cut off at max_steps and rays that never start (a bad base).
size_t differing_hits(const std::vector<RayHit>& one, const std::vector<RayHit>& many) {
  size_t differing = 0;
  for (size_t n = 0; n < one.size(); ++n) {
    const RayHit& a = one[n];
    const RayHit& b = many[n];
    const bool differs = a.status != b.status || a.base != b.base || a.position != b.position ||
                         a.direction != b.direction || a.length != b.length ||
                         a.crossings != b.crossings || a.steps != b.steps ||
                         a.boundary_id != b.boundary_id;
    if (differs && differing == 0)
      ADD_FAILURE() << "ray " << n << ": status " << static_cast<int>(a.status) << " / "
                    << static_cast<int>(b.status) << ", base " << a.base << " / " << b.base
                    << ", steps " << a.steps << " / " << b.steps << ", length " << a.length << " / "
                    << b.length << " pos " << a.position[0] << "/" << b.position[0] << " "
                    << a.position[1] << "/" << b.position[1] << " dir " << a.direction[0] << "/"
                    << b.direction[0] << " bid " << a.boundary_id << "/" << b.boundary_id << " p2 "
                    << a.position[2] << "/" << b.position[2] << " d1 " << a.direction[1] << "/"
                    << b.direction[1] << " d2 " << a.direction[2] << "/" << b.direction[2] << " c "
                    << a.crossings << "/" << b.crossings;
    differing += differs;
  }
  return differing;
}

TEST(BlackHole, RaysInFlightLeaveEveryHitUnchanged) {
  const PackedMesh& mesh = blackhole_mesh();
  std::vector<RayStart> rays = seeded_rays(mesh, 700, 1.05, 9.5, 23);
  RayStart bad = rays.front();
  bad.base = -5;
  rays.insert(rays.begin() + 100, bad);
  struct Config {
    int lanes;
    unsigned threads;
  };
  const Config configs[] = {{3, 1}, {16, 1}, {4, 2}};
  for (const GeodesicModel model : {GeodesicModel::kFlat, GeodesicModel::kSmooth})
    for (const Precision precision : {Precision::kDouble, Precision::kFloat}) {
      const auto one_walker =
          make_cpu_walker(mesh, precision, 1, model, 1, WalkLayout::kBases, CpuSimd::kOff);
      std::vector<std::unique_ptr<Walker>> walkers;
      // The interleaved scalar walks, and the default walker, which walks the double flat rays
      // in SIMD lane groups where the CPU has a target (walk_lanes.h).
      for (const Config& c : configs)
        walkers.push_back(make_cpu_walker(mesh, precision, c.threads, model, c.lanes,
                                          WalkLayout::kBases, CpuSimd::kOff));
      walkers.push_back(make_cpu_walker(mesh, precision, 2, model));
      for (const int32_t max_steps : {20000, 9}) {
        const auto one = one_walker->walk(rays, max_steps);
        for (size_t k = 0; k < walkers.size(); ++k) {
          SCOPED_TRACE(walkers[k]->description() + ", max_steps " + std::to_string(max_steps));
          const auto many = walkers[k]->walk(rays, max_steps);
          ASSERT_EQ(many.size(), one.size());
          EXPECT_EQ(differing_hits(one, many), 0u);
        }
        const RayStatusCounts counts(one);
        EXPECT_EQ(counts[RayStatus::kDegenerate], 1u);  // the bad base
        if (max_steps == 9) {
          EXPECT_GT(counts[RayStatus::kMaxSteps], 100u);
        }
      }
    }
  EXPECT_THROW(make_cpu_walker(mesh, Precision::kDouble, 1, GeodesicModel::kFlat, -1), Error);
}

TEST(BlackHole, RotatedRaysHitRotatedPoints) {
  const PackedMesh& mesh = blackhole_mesh();
  const PointLocator locator(mesh);
  auto walker = make_cpu_walker(mesh);
  std::mt19937 rng(101);
  const std::vector<std::pair<Vec3, Vec3>> base_rays = {
      {{-6, 4, 0.5}, {1, 0, 0}},      // passes the hole at about r = 4
      {{3, -4, 2}, {-0.2, 1, 0.1}},   // a tangential start
      {{0, 0, -7}, {0.02, 0.03, 1}},  // almost radial: falls in
  };
  for (const auto& [from, dir] : base_rays) {
    std::vector<RayStart> rays;
    std::vector<Eigen::Matrix3d> rotations;
    for (int n = 0; n < 24; ++n) {
      const Vec3 axis = random_unit(rng);
      const double angle = std::uniform_real_distribution<double>(0, 2 * M_PI)(rng);
      const Eigen::Matrix3d r =
          Eigen::AngleAxisd(angle, Eigen::Vector3d(axis[0], axis[1], axis[2])).toRotationMatrix();
      rotations.push_back(r);
      rays.push_back(chart_ray(mesh, locator, rotated(r, from), rotated(r, dir)).value());
    }
    const auto hits = walker->walk(rays, 20000);
    // Rotate every hit back; all must agree with their mean to within mesh tolerance.
    std::vector<Vec3> back;
    Vec3 mean{0, 0, 0};
    for (size_t n = 0; n < hits.size(); ++n) {
      ASSERT_EQ(hits[n].status, RayStatus::kBoundary);
      EXPECT_EQ(hits[n].boundary_id, hits[0].boundary_id) << "rotation " << n;
      back.push_back(rotated(Eigen::Matrix3d(rotations[n].transpose()),
                             chart_point(mesh, hits[n].base, hits[n].position)));
      for (int c = 0; c < 3; ++c) mean[c] += back.back()[c] / hits.size();
    }
    double spread = 0, length_spread = 0, tolerance = 0;
    for (size_t n = 0; n < hits.size(); ++n) {
      tolerance = std::max(tolerance, tet_size(mesh, hits[n].base));
      spread = std::max(spread, distance(back[n], mean));
      length_spread = std::max(length_spread, std::abs(hits[n].length - hits[0].length));
    }
    const double radius = std::sqrt(mean[0] * mean[0] + mean[1] * mean[1] + mean[2] * mean[2]);
    std::printf(
        "rotated rays from (%g,%g,%g): hit radius %.3f, spread %.4f (hit tet size %.3f), "
        "length spread %.4f\n",
        from[0], from[1], from[2], radius, spread, tolerance, length_spread);
    // The mesh is not symmetric, so rotated rays cross different tets: they must land within
    // one tet of each other, and their lengths within 3%.
    EXPECT_LT(spread, tolerance);
    EXPECT_LT(length_spread, 0.03 * hits[0].length);
  }
}

// The exact spatial geodesic of the Schwarzschild slice in the plane z = 0, integrated with RK4
// in Hamiltonian form for ds^2 = dr^2 / (1 - rs/r) + r^2 dphi^2. Returns the polar angle where it
// reaches the outer sphere.
double exact_exit_angle(const Vec3& from, const Vec3& dir) {
  double r = std::hypot(from[0], from[1]);
  double phi = std::atan2(from[1], from[0]);
  const double radial = (from[0] * dir[0] + from[1] * dir[1]) / r;
  const double tangential = (from[0] * dir[1] - from[1] * dir[0]) / r;
  const double f = 1 - kRs / r;
  const double speed = std::sqrt(radial * radial / f + tangential * tangential);
  double pr = radial / speed / f;              // p_r = g_rr dr/ds
  const double pphi = r * tangential / speed;  // conserved (Clairaut)
  auto deriv = [&](double rr, double prr, double* dr, double* dpr, double* dphi) {
    *dr = (1 - kRs / rr) * prr;
    *dpr = -0.5 * kRs / (rr * rr) * prr * prr + pphi * pphi / (rr * rr * rr);
    *dphi = pphi / (rr * rr);
  };
  const double h = 1e-4;
  while (r < kOuter) {
    double k1r, k1p, k1f, k2r, k2p, k2f, k3r, k3p, k3f, k4r, k4p, k4f;
    deriv(r, pr, &k1r, &k1p, &k1f);
    deriv(r + h / 2 * k1r, pr + h / 2 * k1p, &k2r, &k2p, &k2f);
    deriv(r + h / 2 * k2r, pr + h / 2 * k2p, &k3r, &k3p, &k3f);
    deriv(r + h * k3r, pr + h * k3p, &k4r, &k4p, &k4f);
    r += h / 6 * (k1r + 2 * k2r + 2 * k3r + k4r);
    pr += h / 6 * (k1p + 2 * k2p + 2 * k3p + k4p);
    phi += h / 6 * (k1f + 2 * k2f + 2 * k3f + k4f);
    if (r < kRs) return NAN;
  }
  return phi;
}

TEST(BlackHole, RaysBendTowardTheHoleAsTheSmoothMetricPredicts) {
  const PackedMesh& mesh = blackhole_mesh();
  const PointLocator locator(mesh);
  auto walker = make_cpu_walker(mesh);
  for (double b : {2.5, 3.5, 5.0}) {
    const Vec3 from{-7, b, 0}, dir{1, 0, 0};
    const RayHit hit = walker->walk({chart_ray(mesh, locator, from, dir).value()}, 20000)[0];
    ASSERT_EQ(hit.status, RayStatus::kBoundary);
    ASSERT_EQ(mesh.boundary_names.at(hit.boundary_id), "outer");
    const Vec3 end = chart_point(mesh, hit.base, hit.position);
    const double mesh_angle = std::atan2(end[1], end[0]);
    const double straight_angle = std::atan2(b, std::sqrt(kOuter * kOuter - b * b));
    const double exact_angle = exact_exit_angle(from, dir);
    std::printf("b = %.1f: exit angle straight %.4f, exact %.4f, mesh %.4f, z %.4f\n", b,
                straight_angle, exact_angle, mesh_angle, end[2]);
    // Bending toward the hole sweeps extra angle around it: the exit angle is smaller.
    EXPECT_LT(exact_angle, straight_angle - 0.1);
    EXPECT_LT(mesh_angle, straight_angle - 0.5 * (straight_angle - exact_angle));
    EXPECT_NEAR(mesh_angle, exact_angle, 0.2 * (straight_angle - exact_angle));
    EXPECT_LT(std::abs(end[2]), tet_size(mesh, hit.base)) << "the ray must stay in its plane";
  }
}

}  // namespace
}  // namespace spacemesh::test
