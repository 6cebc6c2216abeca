// The smooth-quadratic geodesic model (tracer/kernels/walk_smooth_quadratic.h): the P2 normal
// field against the exact normal of a curved graph, the flat walk reproduced on a flat mesh, and
// convergence on the cylinder of smooth_walk_test, whose geodesics are known exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "space_fixtures.h"
#include "spacemesh/meshing/embedding.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/smooth.h"
#include "spacemesh/tracer/walker.h"
#include "test_meshes.h"
#include "tracer_test_util.h"

// The straightforward step, as the reference of the kernel's cheaper one.
namespace spacemesh::kernel_double {
#define SM_REAL double
#include "walk_smooth_quadratic_reference.h"
#undef SM_REAL
}  // namespace spacemesh::kernel_double

namespace spacemesh::test {
namespace {

namespace K = kernel_double;

// Walks every ray in the quadratic model with records built from `normal` (the test meshes name
// no built-in space, so the walkers cannot find the normal themselves).
std::vector<K::sm_ray_hit> walk_quadratic(const PackedMesh& mesh, const ChartNormal& normal,
                                          const std::vector<RayStart>& rays, int32_t max_steps) {
  const auto bases = double_bases(mesh);
  const auto records =
      make_kernel_smooth_quadratic<K::sm_tet_smooth_quadratic>(smooth_quadratic_tets(mesh, normal));
  std::vector<K::sm_ray_hit> hits;
  for (const RayStart& r : rays) {
    K::sm_ray_start start{};
    start.u = r.position[0];
    start.v = r.position[1];
    start.w = r.position[2];
    start.du = r.direction[0];
    start.dv = r.direction[1];
    start.dw = r.direction[2];
    start.max_length = r.max_length;
    start.base = r.base;
    K::sm_ray ray;
    K::sm_ray_init(&ray, start, static_cast<int32_t>(bases.size()));
    while (K::sm_walk_continues(&ray, max_steps))
      K::sm_walk_step_smooth_quadratic(bases.data(), records.data(), mesh.face_boundary.data(),
                                       &ray);
    hits.push_back(K::sm_ray_result(&ray));
  }
  return hits;
}

// w = bumpy(x, y, z) of test_meshes.h: its exact unit normal.
Vec4 bumpy_normal(const Vec3& p) {
  const double gx = 0.39 * std::cos(1.3 * p[0] + 0.4) * std::cos(0.9 * p[1]);
  const double gy = -0.27 * std::sin(1.3 * p[0] + 0.4) * std::sin(0.9 * p[1]);
  const double gz = 0.4 * p[2];
  const double s = 1.0 / std::sqrt(1 + gx * gx + gy * gy + gz * gz);
  return {-gx * s, -gy * s, -gz * s, s};
}

SpaceMesh bumpy_mesh(int cells) {
  SpaceMesh mesh = grid_mesh({-1, -1, -1}, {1, 1, 1}, {cells, cells, cells}, bumpy_embedding);
  for (const Vec3& p : mesh.chart) mesh.vertex_normals.push_back(bumpy_normal(p));
  return mesh;
}

// The largest angle between the exact normal and the interpolated one (the kernel's linear or
// quadratic field, turned into R^4 and normalised) at random points inside every tet.
double max_normal_error(int cells, bool quadratic) {
  const PackedMesh mesh = pack_bases(bumpy_mesh(cells));
  const auto linear = make_kernel_smooth<K::sm_tet_smooth>(smooth_tets(mesh));
  const auto p2 = make_kernel_smooth_quadratic<K::sm_tet_smooth_quadratic>(
      smooth_quadratic_tets(mesh, bumpy_normal));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0, 1);
  double worst = 0;
  for (size_t tet = 0; tet < mesh.tet_count(); ++tet) {
    EXPECT_TRUE(p2[tet].normal[0] > 0);
    const int slot = static_cast<int>(rng() % kBasesPerTet);
    const int32_t base = static_cast<int32_t>(tet * kBasesPerTet + slot);
    double l[4];
    double sum = 0;
    for (double& x : l) sum += (x = unit(rng) + 0.05);
    const K::sm_vec3 p = K::sm_vec(l[1] / sum, l[2] / sum, l[3] / sum);
    K::sm_vec3 t;
    const double alpha = quadratic ? K::sm_interpolated_normal_quadratic(&p2[tet], slot, p, &t)
                                   : K::sm_interpolated_normal(&linear[tet], slot, p, &t);
    const Vec4 facet = tet_facet_normal(mesh, static_cast<int32_t>(tet));
    const Vec4 origin = embedding_point(mesh, base, {0, 0, 0});
    Vec4 n{};
    for (int c = 0; c < 4; ++c) n[c] = alpha * facet[c];
    const double weights[3] = {t.u, t.v, t.w};
    for (int k = 0; k < 3; ++k) {
      Bary corner{0, 0, 0};
      corner[k] = 1;
      const Vec4 edge = sub(embedding_point(mesh, base, corner), origin);
      for (int c = 0; c < 4; ++c) n[c] += weights[k] * edge[c];
    }
    const Vec4 exact = bumpy_normal(chart_point(mesh, base, {p.u, p.v, p.w}));
    const double cosine = std::clamp(dot(n, exact) / norm(n), -1.0, 1.0);
    worst = std::max(worst, std::acos(cosine));
  }
  return worst;
}

// The P2 field interpolates the normal at third order (error ~h^3, the linear field's ~h^2), so
// halving h cuts its worst error about 8x, and it is well below the linear field's.
TEST(SmoothQuadratic, NormalFieldIsThirdOrderOnACurvedGraph) {
  const double q4 = max_normal_error(4, true), q8 = max_normal_error(8, true);
  const double l4 = max_normal_error(4, false), l8 = max_normal_error(8, false);
  std::printf("worst normal error: quadratic %.3g, %.3g; linear %.3g, %.3g (4, 8 cells)\n", q4, q8,
              l4, l8);
  EXPECT_GT(q4 / q8, 5.5);  // third order would be 8 (6.2 measured)
  EXPECT_LT(l4 / l8, 5.0);
  EXPECT_LT(q8, 0.2 * l8);
}

// On a flat space-mesh (a box in a generic 3-plane of R^4) every node normal is the facet normal:
// the turn is the identity and the hinge flat, so the quadratic walk is the flat walk.
TEST(SmoothQuadratic, EqualsTheFlatWalkOnAFlatMesh) {
  const PackedMesh mesh =
      pack_bases(grid_mesh({0, 0, 0}, {2, 1.5, 1}, {8, 6, 4}, rotated_flat_embedding));
  const Vec4 n = tet_facet_normal(mesh, 0);
  const ChartNormal normal = [n](const Vec3&) { return n; };
  for (const SmoothQuadraticTet& r : smooth_quadratic_tets(mesh, normal))
    ASSERT_TRUE(r.walks_smooth());
  std::mt19937 rng(11);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> unit(0.05, 0.3);
  std::vector<RayStart> rays;
  for (int k = 0; k < 2000; ++k) {
    RayStart r;
    r.base = static_cast<int32_t>(rng() % mesh.bases.size());
    r.position = {unit(rng), unit(rng), unit(rng)};
    r.direction = {gauss(rng), gauss(rng), gauss(rng)};
    rays.push_back(r);
  }
  const auto flat = make_cpu_walker(mesh, Precision::kDouble, 1)->walk(rays, 10000);
  const auto quadratic = walk_quadratic(mesh, normal, rays, 10000);
  size_t crossings = 0;
  for (size_t k = 0; k < rays.size(); ++k) {
    ASSERT_EQ(quadratic[k].status, static_cast<int32_t>(flat[k].status));
    ASSERT_EQ(quadratic[k].crossings, flat[k].crossings);
    crossings += flat[k].crossings;
    EXPECT_LT(distance(embedding_point(mesh, quadratic[k].base,
                                       {quadratic[k].u, quadratic[k].v, quadratic[k].w}),
                       embedding_point(mesh, flat[k].base, flat[k].position)),
              1e-12);
    EXPECT_NEAR(quadratic[k].length, flat[k].length, 1e-12);
  }
  EXPECT_GT(crossings, rays.size() * 3);
}

// The cylinder of smooth_walk_test ((x, y, z) -> (R cos(u/R), R sin(u/R), v, z) over a diagonal
// of the chart: an isometry, so the geodesics are straight chart lines): the quadratic model
// converges at least as fast as the linear one and is not worse at the finer mesh.
TEST(SmoothQuadratic, ConvergesOnACylinderAtLeastAsFastAsTheLinearModel) {
  constexpr double kRadius = 0.7;
  auto embed = [](const Vec3& p) {
    const double u = (p[0] + p[1]) / std::sqrt(2.0), v = (p[0] - p[1]) / std::sqrt(2.0);
    return Vec4{kRadius * std::cos(u / kRadius), kRadius * std::sin(u / kRadius), v, p[2]};
  };
  auto jacobian = [](const Vec3& p) {
    const double u = (p[0] + p[1]) / std::sqrt(2.0);
    const Vec4 du{-std::sin(u / kRadius) / std::sqrt(2.0), std::cos(u / kRadius) / std::sqrt(2.0),
                  0, 0};
    return std::array<Vec4, 3>{Vec4{du[0], du[1], 1 / std::sqrt(2.0), 0},
                               Vec4{du[0], du[1], -1 / std::sqrt(2.0), 0}, Vec4{0, 0, 0, 1}};
  };
  const ChartNormal exact_normal = [&](const Vec3& p) { return normal_of_jacobian(jacobian(p)); };
  auto median_errors = [&](int cells) {
    SpaceMesh space = grid_mesh({-1, -1, -1}, {1, 1, 1}, {cells, cells, cells}, embed);
    for (const Vec3& p : space.chart) {
      space.vertex_jacobians.push_back(jacobian(p));
      space.vertex_normals.push_back(exact_normal(p));
    }
    const PackedMesh mesh = pack_bases(space);
    const PointLocator locator(mesh);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> inside(-0.5, 0.5);
    std::normal_distribution<double> gauss;
    std::vector<RayStart> rays;
    std::vector<Vec3> exact;
    while (rays.size() < 400) {
      const Vec3 from{inside(rng), inside(rng), inside(rng)};
      Vec3 dir{gauss(rng), gauss(rng), gauss(rng)};
      const double length = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
      for (double& c : dir) c /= length;
      double t = INFINITY;
      for (int c = 0; c < 3; ++c) t = std::min(t, ((dir[c] > 0 ? 1.0 : -1.0) - from[c]) / dir[c]);
      const auto ray = chart_ray(mesh, locator, from, dir, "dir", LaunchModel::kSmooth);
      if (!ray) continue;
      rays.push_back(*ray);
      exact.push_back({from[0] + t * dir[0], from[1] + t * dir[1], from[2] + t * dir[2]});
    }
    const auto linear =
        make_cpu_walker(mesh, Precision::kDouble, 1, GeodesicModel::kSmooth)->walk(rays, 100000);
    const auto quadratic = walk_quadratic(mesh, exact_normal, rays, 100000);
    std::vector<double> el, eq;
    for (size_t k = 0; k < rays.size(); ++k) {
      el.push_back(linear[k].status == RayStatus::kBoundary
                       ? distance(chart_point(mesh, linear[k].base, linear[k].position), exact[k])
                       : INFINITY);
      eq.push_back(quadratic[k].status == SM_STATUS_BOUNDARY
                       ? distance(chart_point(mesh, quadratic[k].base,
                                              {quadratic[k].u, quadratic[k].v, quadratic[k].w}),
                                  exact[k])
                       : INFINITY);
    }
    std::nth_element(el.begin(), el.begin() + el.size() / 2, el.end());
    std::nth_element(eq.begin(), eq.begin() + eq.size() / 2, eq.end());
    return std::pair{el[el.size() / 2], eq[eq.size() / 2]};
  };
  const auto [linear_coarse, quadratic_coarse] = median_errors(6);
  const auto [linear_fine, quadratic_fine] = median_errors(12);
  std::printf("cylinder median exit error: linear %.3g, %.3g; quadratic %.3g, %.3g (6, 12 cells)\n",
              linear_coarse, linear_fine, quadratic_coarse, quadratic_fine);
  EXPECT_GT(quadratic_coarse / quadratic_fine, 0.9 * (linear_coarse / linear_fine));
  EXPECT_GT(quadratic_coarse / quadratic_fine, 3.0);
  EXPECT_LT(quadratic_fine, 1.05 * linear_fine);
}

// The default model (no geodesics asked for): smooth-quadratic on a built-in space that its
// definition reproduces, with no reason given; smooth, saying why, where the mesh has normals
// but no known space (the test meshes); flat, saying
// why, without normals, and on an edge-length mesh.
TEST(SmoothQuadratic, IsTheDefaultOnABuiltInSpaceWithFallbacksThatSayWhy) {
  const GeodesicChoice hole = default_geodesic_model(blackhole_mesh());
  EXPECT_EQ(hole.model, GeodesicModel::kSmoothQuadratic);
  EXPECT_EQ(hole.reason, "");

  // A mesh of the black hole under another space's name is not reproduced by it.
  PackedMesh renamed = blackhole_mesh();
  renamed.space = "wormhole";
  const GeodesicChoice other = default_geodesic_model(renamed);
  EXPECT_EQ(other.model, GeodesicModel::kSmooth);
  EXPECT_NE(other.reason.find("does not reproduce vertex"), std::string::npos) << other.reason;

  const PackedMesh bumpy = pack_bases(bumpy_mesh(3));
  const GeodesicChoice unnamed = default_geodesic_model(bumpy);
  EXPECT_EQ(unnamed.model, GeodesicModel::kSmooth);
  EXPECT_NE(unnamed.reason.find("smooth-quadratic needs the space's exact definition"),
            std::string::npos)
      << unnamed.reason;
  EXPECT_NE(unnamed.reason.find("smooth geodesics (linear normals) will be used"),
            std::string::npos)
      << unnamed.reason;

  PackedMesh no_normals = blackhole_mesh();
  no_normals.vertex_normals.clear();
  const GeodesicChoice flat = default_geodesic_model(no_normals);
  EXPECT_EQ(flat.model, GeodesicModel::kFlat);
  EXPECT_NE(flat.reason.find("carries no vertex normals"), std::string::npos) << flat.reason;
  PackedMesh metric = no_normals;
  metric.embedding.clear();
  const GeodesicChoice edge_lengths = default_geodesic_model(metric);
  EXPECT_EQ(edge_lengths.model, GeodesicModel::kFlat);
  EXPECT_NE(edge_lengths.reason.find("edge-length mesh"), std::string::npos) << edge_lengths.reason;
}

// The kernel's step (the field evaluated once, on the exit face's six nodes, the exit normal
// carried into the next tet, the turn's divisions side by side) against the straightforward one
// (walk_smooth_quadratic_reference.h: all ten nodes at both ends of every step), step by step from
// the same state on the black hole and the wormhole: the same branches, and the same direction,
// position and length to rounding. Each ray walks on in the kernel's state, so the comparison
// covers whole walks without their divergence (chaotic near the photon sphere) adding up.
void expect_steps_match_reference(const PackedMesh& mesh, unsigned seed) {
  bool thread_safe = true;
  const ChartNormal normal = exact_chart_normal(mesh, &thread_safe);
  const auto bases = double_bases(mesh);
  const auto records = make_kernel_smooth_quadratic<K::sm_tet_smooth_quadratic>(
      smooth_quadratic_tets(mesh, normal, thread_safe));
  const std::vector<RayStart> rays = seeded_rays(mesh, 300, 2.5, 8.0, seed);
  size_t steps = 0, carried = 0, branch_mismatches = 0;
  double worst = 0;
  auto gap = [](const K::sm_vec3& a, const K::sm_vec3& b) {
    const double scale = std::max({1.0, std::abs(b.u), std::abs(b.v), std::abs(b.w)});
    return std::max({std::abs(a.u - b.u), std::abs(a.v - b.v), std::abs(a.w - b.w)}) / scale;
  };
  for (const RayStart& r : rays) {
    K::sm_ray_start start{};
    start.u = r.position[0];
    start.v = r.position[1];
    start.w = r.position[2];
    start.du = r.direction[0];
    start.dv = r.direction[1];
    start.dw = r.direction[2];
    start.base = r.base;
    K::sm_ray ray;
    K::sm_ray_init(&ray, start, static_cast<int32_t>(bases.size()));
    while (K::sm_walk_continues(&ray, 4000)) {
      K::sm_ray reference = ray;
      if (ray.normal_alpha > 0) ++carried;
      K::sm_walk_step_smooth_quadratic(bases.data(), records.data(), mesh.face_boundary.data(),
                                       &ray);
      K::sm_reference_step_quadratic(bases.data(), records.data(), mesh.face_boundary.data(),
                                     &reference);
      ++steps;
      if (ray.base != reference.base || ray.status != reference.status ||
          ray.crossings != reference.crossings) {
        ++branch_mismatches;
        continue;
      }
      worst = std::max({worst, gap(ray.dir, reference.dir), gap(ray.pos, reference.pos),
                        std::abs(ray.length - reference.length) / std::max(1.0, reference.length)});
    }
  }
  std::printf("%s: %zu steps (%zu with a carried normal), worst gap %.3g, %zu branch mismatches\n",
              mesh.space.c_str(), steps, carried, worst, branch_mismatches);
  EXPECT_GT(steps, 5000u);
  EXPECT_GT(carried, steps / 2);  // the carried path is the common one
  EXPECT_LT(worst, 1e-12);
  // A branch (grazing, or the hinge's fallback) may go the other way only where its test sits
  // at rounding distance from zero.
  EXPECT_LE(branch_mismatches, steps / 10000);
}

TEST(SmoothQuadratic, StepEqualsTheStraightforwardEvaluationToRounding) {
  expect_steps_match_reference(blackhole_mesh(), 21);
  expect_steps_match_reference(wormhole_mesh(), 22);
}

}  // namespace
}  // namespace spacemesh::test
