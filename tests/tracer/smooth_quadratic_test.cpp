// The smooth-quadratic geodesic model (tracer/kernels/walk_smooth_quadratic.h): the P2 normal
// field against the exact normal of a curved graph, the flat walk reproduced on a flat mesh, and
// convergence on the cylinder of smooth_walk_test, whose geodesics are known exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "space_fixtures.h"
#include "spacemesh/meshing/embedding.h"
#include "spacemesh/reference/radial_geodesic.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/navigation.h"
#include "spacemesh/tracer/scene.h"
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
      const auto ray = chart_ray(mesh, locator, from, dir, "dir", LaunchModel::kSmooth,
                                 GeodesicModel::kSmoothQuadratic);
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

// compare_steps_with_reference (below): the kernel's quadratic step against the straightforward
// one.
struct StepComparison {
  size_t steps = 0, carried = 0, unturned = 0, after_unturned = 0, branch_mismatches = 0;
  double worst = 0;
};
StepComparison compare_steps_with_reference(const PackedMesh& mesh,
                                            const std::vector<RayStart>& rays);

// The demo's black hole view (scripts/demo.sh: eye at chart (0, -7, 0), 90 degrees, 640x480)
// on the demo's mesh. Left of the horizon's disk, around pixel (267, 240), the walk used to put
// an orange spike: rays whose exact geodesics turn at areal radius 1.05..1.27 and go back out
// passed a sliver at the horizon (tet 73468 of the 94,737: its 3-plane nearly contains the normal
// there, so its vertex normals are ~90 degrees from its facet normal) that the model walked flat,
// and the flat walk's in-plane direction there, a small remainder of the tangent, pointed down
// into the horizon. Crossed unturned (walk_smooth.h, walk_smooth_quadratic.h), every ray of that
// patch leaves through the outer sphere, as the exact ones do, in both smooth models: this checks
// that for `model` (kSmooth or kSmoothQuadratic) and returns the patch's rays.
std::vector<RayStart> expect_sliver_patch_leaves_outward(const PackedMesh& mesh,
                                                         GeodesicModel model) {
  const SpaceSpec spec =
      parse_spec_file(std::string(SPACEMESH_DATA_DIR) + "/spaces/blackhole.toml");
  const bool quadratic = model == GeodesicModel::kSmoothQuadratic;
  bool thread_safe = true;
  const std::vector<SmoothQuadraticTet> records =
      quadratic ? smooth_quadratic_tets(mesh, exact_chart_normal(mesh, &thread_safe), thread_safe)
                : std::vector<SmoothQuadraticTet>{};
  const std::vector<SmoothTet> linear_records =
      quadratic ? std::vector<SmoothTet>{} : smooth_tets(mesh);
  const auto bases = double_bases(mesh);
  const auto kernel_records = make_kernel_smooth_quadratic<K::sm_tet_smooth_quadratic>(records);
  const auto kernel_linear = make_kernel_smooth<K::sm_tet_smooth>(linear_records);
  auto unturned_tet = [&](int32_t base) {
    const size_t tet = static_cast<size_t>(base / kBasesPerTet);
    return quadratic ? records[tet].unturned() : linear_records[tet].unturned();
  };
  size_t unturned = 0;
  for (size_t t = 0; t < mesh.tet_count(); ++t)
    unturned += unturned_tet(static_cast<int32_t>(t * kBasesPerTet));
  EXPECT_GE(unturned, 1u) << "the demo mesh has no sliver the model crosses unturned";

  const PointLocator locator(mesh);
  CameraSpec view;
  view.eye = {0, -7, 0};
  view.look = {0, 1, 0};
  view.up = {0, 0, 1};
  view.fov_degrees = 90;
  view.width = 640;
  view.height = 480;
  view.launch = LaunchModel::kSmooth;
  const Camera camera(mesh, locator, view);
  // The exact geodesics of the same pixels, from the same frame (bench's exact_view): the frame
  // orthonormal in J^T J at the eye.
  const std::array<Vec4, 3> j = embedding_jacobian(space_embedding(spec), view.eye);
  auto image = [&](const Vec3& v) {
    Vec4 out{0, 0, 0, 0};
    for (int axis = 0; axis < 3; ++axis) out = add(out, scale(j[axis], v[axis]));
    return out;
  };
  auto g = [&](const Vec3& a, const Vec3& b) { return spacemesh::dot(image(a), image(b)); };
  const Vec3 f = scale(view.look, 1 / std::sqrt(g(view.look, view.look)));
  Vec3 u = sub(view.up, scale(f, g(view.up, f)));
  u = scale(u, 1 / std::sqrt(g(u, u)));
  const Vec3 side = cross(view.look, view.up);
  Vec3 r = sub(sub(side, scale(f, g(side, f))), scale(u, g(side, u)));
  r = scale(r, 1 / std::sqrt(g(r, r)));
  const reference::RadialSpace radial =
      reference::radial_space("blackhole", {{"rs", 1.0}, {"r_in", 1.0}, {"r_out", 10.0}});

  std::vector<RayStart> rays;
  std::vector<reference::ExitResult> exact;
  std::vector<Vec3> pixel_dirs;
  for (int y = 226; y < 254; ++y)
    for (int x = 262; x < 272; ++x) {
      rays.push_back(camera.pixel_ray(x, y));
      pixel_dirs.push_back(add(add(f, scale(r, 2.0 * (x + 0.5) / 640 - 1.0)),
                               scale(u, (1.0 - 2.0 * (y + 0.5) / 480) * 0.75)));
      const double sx = 2.0 * (x + 0.5) / 640 - 1.0;
      const double sy = (1.0 - 2.0 * (y + 0.5) / 480) * 0.75;
      exact.push_back(
          reference::exact_exit(radial, view.eye, add(add(f, scale(r, sx)), scale(u, sy))));
    }
  const auto walker = make_cpu_walker(mesh, Precision::kDouble, 1, model);
  const std::vector<RayHit> hits = walker->walk(rays, 100000);
  size_t wrong = 0, past_sliver = 0;
  // The ray of the patch whose segment in the sliver (the kernel's own step) is furthest, at its
  // midpoint, from the line its in-tet direction would walk, and that midpoint.
  std::vector<RayStart> first_pass;
  Vec3 first_pass_mid{0, 0, 0}, first_pass_dir{0, 0, 0};
  double best_miss = 0;
  std::vector<double> degrees;
  for (size_t n = 0; n < rays.size(); ++n) {
    EXPECT_EQ(exact[n].boundary, reference::ExitBoundary::kOuter) << "ray " << n;
    EXPECT_EQ(hits[n].status, RayStatus::kBoundary) << "ray " << n;
    if (hits[n].boundary_id != 0) {
      ++wrong;
      continue;
    }
    degrees.push_back(reference::angle_between(chart_point(mesh, hits[n].base, hits[n].position),
                                               exact[n].point) *
                      180 / M_PI);
    // The kernel's own steps, to see which tets the ray passes.
    K::sm_ray_start start{};
    start.u = rays[n].position[0];
    start.v = rays[n].position[1];
    start.w = rays[n].position[2];
    start.du = rays[n].direction[0];
    start.dv = rays[n].direction[1];
    start.dw = rays[n].direction[2];
    start.base = rays[n].base;
    K::sm_ray ray;
    K::sm_ray_init(&ray, start, static_cast<int32_t>(bases.size()));
    bool sliver = false;
    while (K::sm_walk_continues(&ray, 100000)) {
      const bool in_sliver = unturned_tet(ray.base);
      const Vec3 from = chart_point(mesh, ray.base, to_bary(ray.pos));
      const Vec3 along =
          sub(chart_point(mesh, ray.base,
                          {ray.pos.u + ray.dir.u, ray.pos.v + ray.dir.v, ray.pos.w + ray.dir.w}),
              from);
      if (quadratic)
        K::sm_walk_step_smooth_quadratic(bases.data(), kernel_records.data(),
                                         mesh.face_boundary.data(), &ray);
      else
        K::sm_walk_step_smooth(bases.data(), kernel_linear.data(), mesh.face_boundary.data(), &ray,
                               SM_GEODESIC_SMOOTH);
      if (in_sliver) {
        // How far the segment's midpoint is from the line the in-tet direction would walk.
        const Vec3 mid = scale(add(from, chart_point(mesh, ray.base, to_bary(ray.pos))), 0.5);
        const Vec3 off = sub(mid, from);
        const double s = std::max(0.0, spacemesh::dot(off, along) / spacemesh::dot(along, along));
        const double miss = distance(mid, add(from, scale(along, s)));
        if (miss > best_miss) {
          best_miss = miss;
          first_pass = {rays[n]};
          first_pass_dir = pixel_dirs[n];
          first_pass_mid = mid;
        }
      }
      sliver = sliver || in_sliver;
    }
    past_sliver += sliver;
  }
  // Walked flat, 95 of these 280 rays ended on the horizon in the quadratic model, 88 in the
  // linear one.
  EXPECT_EQ(wrong, 0u);
  EXPECT_GE(past_sliver, 50u) << "the patch no longer passes the sliver: the test shows nothing";
  // These rays turn within 0.27 of the horizon, where the exit moves by ~1/(L - rs) per unit of
  // L: the mirror patch right of the disk, which passes no sliver, has a median of 4.4 degrees.
  if (!degrees.empty()) {
    std::nth_element(degrees.begin(), degrees.begin() + degrees.size() / 2, degrees.end());
    EXPECT_LT(degrees[degrees.size() / 2], 15.0);
    std::printf(
        "%s: %zu of %zu rays on the horizon, %zu past a sliver, median exit %.2f degrees "
        "from the exact one\n",
        geodesic_model_name(model), wrong, rays.size(), past_sliver, degrees[degrees.size() / 2]);
  }

  // Objects see the segment the step walks: a small ball on that ray's segment in the sliver
  // (its chart direction, not the in-tet one) stops the ray there.
  if (first_pass.size() != 1u) {
    ADD_FAILURE() << "no ray of the patch passes a sliver";
    return rays;
  }
  EXPECT_GT(best_miss, 0.02) << "the in-tet line passes the ball too: the check shows nothing";
  SceneObject ball;
  ball.name = "ball";
  ball.shape = ObjectShape::kSphere;
  ball.center = first_pass_mid;
  ball.radius = 0.005;
  walker->set_objects(std::make_shared<const ObjectIndex>(index_objects(mesh, {ball})));
  const RayHit at_ball = walker->walk(first_pass, 100000)[0];
  EXPECT_EQ(at_ball.status, RayStatus::kObject);
  EXPECT_LT(distance(chart_point(mesh, at_ball.base, at_ball.position), first_pass_mid), 0.006);

  // A navigation move from the eye along that pixel's direction crosses a sliver too (the mesh's
  // other one, tet 32044, on this mesh) and mirrors the kernel's step there: move throws where
  // the frame it carries leaves the kernel's direction (mutation: dropping the carried
  // out-of-plane part in navigation.cpp throws). It leaves through the outer sphere.
  const NavigationMesh nav(mesh, model);
  const NavigationState state =
      navigation_state(mesh, locator, {view.eye, first_pass_dir, view.up}, LaunchModel::kSmooth);
  MoveOptions forward;
  forward.distance = 100;
  MoveResult moved;
  EXPECT_NO_THROW(moved = move(nav, state, forward));
  EXPECT_EQ(moved.status, MoveStatus::kBoundary);
  EXPECT_EQ(moved.boundary_id, 0);
  return rays;
}

const PackedMesh& demo_black_hole() {
  static const PackedMesh mesh = [] {
    GenerateOptions options;
    options.quiet = true;
    options.run_checks = false;
    return pack_bases(
        generate_space(parse_spec_file(std::string(SPACEMESH_DATA_DIR) + "/spaces/blackhole.toml"),
                       options)
            .mesh);
  }();
  return mesh;
}

TEST(SmoothQuadratic, RaysPastAHorizonSliverLeaveThroughTheOuterSphereAsTheExactOnesDo) {
  const PackedMesh& mesh = demo_black_hole();
  const std::vector<RayStart> rays =
      expect_sliver_patch_leaves_outward(mesh, GeodesicModel::kSmoothQuadratic);
  // These rays step as the straightforward step does, through the sliver too: an unturned tet
  // drops the normal a smooth neighbour carried in (mutation: keeping it gives the next smooth
  // step another tet's entry normal, a gap of order 1).
  const StepComparison steps = compare_steps_with_reference(mesh, rays);
  EXPECT_GT(steps.unturned, 0u);
  EXPECT_GT(steps.after_unturned, 0u);
  EXPECT_LT(steps.worst, 1e-12);
  EXPECT_LE(steps.branch_mismatches, steps.steps / 10000);
}

// The linear model (walk_smooth.h) crosses the same slivers unturned: its records mark them
// where the vertex normals fail the alignment with the facet normal (tet 73468 among them).
TEST(SmoothWalk, RaysPastAHorizonSliverLeaveThroughTheOuterSphereAsTheExactOnesDo) {
  const PackedMesh& mesh = demo_black_hole();
  EXPECT_TRUE(smooth_tets(mesh)[73468].unturned());
  expect_sliver_patch_leaves_outward(mesh, GeodesicModel::kSmooth);
}

// Rays that graze the horizon (angular momentum 1.0..1.2, turning at areal radius 1.0..1.2) and
// cross an unturned tet there: 16 of 40,000 such rays on the demo mesh used to end degenerate,
// because their direction, unfolded into the next tet, pointed back out of it (an unturned
// tet's exit face is its motion's, which the direction need not point out of). They now go on
// along the motion unfolded. Every one reaches a boundary in both smooth models; their exact
// geodesics all leave through the outer sphere, which about two thirds of them do on this mesh
// (the horizon's slivers are too coarse to decide such a near-critical ray).
TEST(SmoothQuadratic, RaysGrazingTheHorizonThroughAnUnturnedTetAreNotLost) {
  const PackedMesh& mesh = demo_black_hole();
  const std::vector<std::pair<Vec3, Vec3>> grazing = {
      {{-0.8738843298717027, -0.9610531973868975, 2.9626975035943657},
       {-0.1210531612502089, 0.3936849825229307, -0.7508380074153352}},
      {{-2.0140964971635777, -2.175482675724068, 2.361607605094645},
       {0.1873602177161027, 0.629623585504242, -0.5732428746902276}},
      {{-1.1237582017213976, -4.2351706479568, 1.0683580608621859},
       {-0.003954869944792494, 0.8740674364471738, -0.16184478772336405}},
      {{-1.6999197895747984, -1.1793911193342137, 4.954070196091384},
       {0.10597341080040201, 0.2893500876953496, -0.8522635262806116}},
      {{1.4344379603653652, -2.7181125966077193, 2.7890150612768916},
       {-0.5292384713511351, 0.5551576571572272, -0.43428047610951337}},
      {{1.355872256408015, 0.4566699960203653, -3.1696836831778796},
       {-0.060778490483555214, -0.25363052622416665, 0.819291732379971}},
      {{-2.472421292210278, -2.1373610059234323, 1.8825091765242332},
       {0.3441110960649426, 0.6421206351262208, -0.47271066301883663}},
      {{-3.714466028479958, 1.4860386188430752, 3.1371207655265234},
       {0.7690670325860005, -0.26182624524165077, -0.3887190086973903}},
      {{-1.7386515324939344, 0.8121941212929056, -2.7013966539992267},
       {0.6494916751746187, -0.30761401258580484, 0.4609247679152685}},
      {{-0.42443541939705487, -3.755130153203668, 4.138825337219934},
       {-0.10205290421852473, 0.6467537597709897, -0.6313201391981088}},
      {{3.882133155799944, -1.531367424131691, -2.9610456969317602},
       {-0.5513445736943573, 0.19156767989544965, 0.6883360311520301}},
      {{4.578343563900896, -2.072937893670223, -1.3506013229042526},
       {-0.7501033083979283, 0.2769338121953504, 0.42039551002119396}},
      {{4.109337968427034, -1.8873348764355953, -3.573214941085402},
       {-0.5400500142078248, 0.22002346657039143, 0.7019792933217438}},
      {{-1.8597969463654622, -1.8636984502151066, 2.1172872505553593},
       {0.15281845097393665, 0.6143644723464707, -0.581748550844964}},
      {{-4.047839460497884, 1.833297622988581, 3.6758302633851225},
       {0.5089900880282814, -0.2891615057989094, -0.6994760880631847}},
      {{-2.4308246690785045, 1.6470924283623325, -2.129671924571429},
       {0.710781555424943, -0.4197872189681121, 0.2546510571347665}}};
  const reference::RadialSpace radial =
      reference::radial_space("blackhole", {{"rs", 1.0}, {"r_in", 1.0}, {"r_out", 10.0}});
  const PointLocator locator(mesh);
  for (const GeodesicModel model : {GeodesicModel::kSmoothQuadratic, GeodesicModel::kSmooth}) {
    std::vector<RayStart> rays;
    for (const auto& [from, dir] : grazing) {
      ASSERT_EQ(reference::exact_exit(radial, from, dir).boundary, reference::ExitBoundary::kOuter);
      const std::optional<RayStart> start =
          chart_ray(mesh, locator, from, dir, "dir", LaunchModel::kSmooth, model);
      ASSERT_TRUE(start.has_value());
      rays.push_back(*start);
    }
    const auto walker = make_cpu_walker(mesh, Precision::kDouble, 1, model);
    const std::vector<RayHit> hits = walker->walk(rays, 100000);
    size_t outer = 0;
    for (size_t n = 0; n < hits.size(); ++n) {
      EXPECT_EQ(hits[n].status, RayStatus::kBoundary)
          << geodesic_model_name(model) << " ray " << n << ": " << ray_status_name(hits[n].status);
      outer += hits[n].status == RayStatus::kBoundary && hits[n].boundary_id == 0;
    }
    EXPECT_GE(outer, 8u) << geodesic_model_name(model);
    // Navigation mirrors that step: a move along each ray takes the same fallback, and move
    // throws where the frame it carries leaves the kernel's direction.
    const NavigationMesh nav(mesh, model);
    for (const auto& [from, dir] : grazing) {
      const Vec3 up = normalized(cross(dir, Vec3{0, 0, 1}));
      const NavigationState state =
          navigation_state(mesh, locator, {from, dir, up}, LaunchModel::kSmooth);
      MoveOptions forward;
      forward.distance = 100;
      MoveResult moved;
      EXPECT_NO_THROW(moved = move(nav, state, forward)) << geodesic_model_name(model);
      EXPECT_EQ(moved.status, MoveStatus::kBoundary) << geodesic_model_name(model);
    }
  }
}

// A polyhedral space walks flat by default. Its mesh carries normals estimated from the tets
// (the cubic wormhole's folds are 90 degrees, under the 60-degree crease limit at each vertex),
// so the smooth model could run, but it would round off the folds and bend rays that run
// straight in the flat pieces.
TEST(SmoothQuadratic, APolyhedralSpaceWalksFlatByDefaultThoughItsMeshHasNormals) {
  SpaceSpec spec;
  spec.space = "cubic-wormhole";
  GenerateOptions options;
  options.quiet = true;
  options.run_checks = false;
  const PackedMesh mesh = pack_bases(generate_space(spec, options).mesh);
  ASSERT_TRUE(has_vertex_normals(mesh));
  const GeodesicChoice choice = default_geodesic_model(mesh);
  EXPECT_EQ(choice.model, GeodesicModel::kFlat);
  EXPECT_EQ(choice.reason, "");
  // The same mesh under a name this build does not know is judged by what it carries.
  PackedMesh unnamed = mesh;
  unnamed.space = "no-such-space";
  EXPECT_EQ(default_geodesic_model(unnamed).model, GeodesicModel::kSmooth);
}

// The kernel's step (the field evaluated once, on the exit face's six nodes, the exit normal
// carried into the next tet, the turn's divisions side by side) against the straightforward one
// (walk_smooth_quadratic_reference.h: all ten nodes at both ends of every step), step by step from
// the same state: the same branches, and the same direction, position, length and out-of-plane
// part to rounding. Each ray walks on in the kernel's state, so the comparison covers whole walks
// without their divergence (chaotic near the photon sphere) adding up.
StepComparison compare_steps_with_reference(const PackedMesh& mesh,
                                            const std::vector<RayStart>& rays) {
  bool thread_safe = true;
  const ChartNormal normal = exact_chart_normal(mesh, &thread_safe);
  const auto bases = double_bases(mesh);
  const auto records = make_kernel_smooth_quadratic<K::sm_tet_smooth_quadratic>(
      smooth_quadratic_tets(mesh, normal, thread_safe));
  StepComparison out;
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
    bool left_unturned = false;
    while (K::sm_walk_continues(&ray, 4000)) {
      K::sm_ray reference = ray;
      if (ray.normal_alpha > 0) ++out.carried;
      const K::sm_tet_smooth_quadratic& here = records[static_cast<size_t>(ray.base / 12)];
      const bool unturned = here.normal[0] < 0;
      // The first smooth step after an unturned tet: the entry normal the kernel uses there must
      // be this tet's own, not one a smooth neighbour carried into the unturned tet.
      if (left_unturned && here.normal[0] > 0) ++out.after_unturned;
      left_unturned = unturned || (left_unturned && !(here.normal[0] > 0));
      out.unturned += unturned;
      K::sm_walk_step_smooth_quadratic(bases.data(), records.data(), mesh.face_boundary.data(),
                                       &ray);
      K::sm_reference_step_quadratic(bases.data(), records.data(), mesh.face_boundary.data(),
                                     &reference);
      ++out.steps;
      if (ray.base != reference.base || ray.status != reference.status ||
          ray.crossings != reference.crossings) {
        ++out.branch_mismatches;
        continue;
      }
      out.worst =
          std::max({out.worst, gap(ray.dir, reference.dir), gap(ray.pos, reference.pos),
                    std::abs(ray.length - reference.length) / std::max(1.0, reference.length),
                    std::abs(ray.out_of_plane - reference.out_of_plane)});
    }
  }
  std::printf(
      "%s: %zu steps (%zu with a carried normal, %zu in unturned tets, %zu smooth steps "
      "after one), worst gap %.3g, %zu branch mismatches\n",
      mesh.space.c_str(), out.steps, out.carried, out.unturned, out.after_unturned, out.worst,
      out.branch_mismatches);
  return out;
}

void expect_steps_match_reference(const PackedMesh& mesh, unsigned seed) {
  const StepComparison c =
      compare_steps_with_reference(mesh, seeded_rays(mesh, 300, 2.5, 8.0, seed));
  EXPECT_GT(c.steps, 5000u);
  EXPECT_GT(c.carried, c.steps / 2);  // the carried path is the common one
  EXPECT_LT(c.worst, 1e-12);
  // A branch (grazing, or the hinge's fallback) may go the other way only where its test sits
  // at rounding distance from zero.
  EXPECT_LE(c.branch_mismatches, c.steps / 10000);
}

TEST(SmoothQuadratic, StepEqualsTheStraightforwardEvaluationToRounding) {
  expect_steps_match_reference(blackhole_mesh(), 21);
  expect_steps_match_reference(wormhole_mesh(), 22);
}

}  // namespace
}  // namespace spacemesh::test
