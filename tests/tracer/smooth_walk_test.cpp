// The smooth geodesic model (tracer/kernels/walk_smooth.h) and its data: the per-tet records
// against an independent R^4 computation of one turn, the flat walk reproduced on flat meshes,
// tets without normals walking flat, the vertex normals and Jacobians of the built-in spaces,
// the smooth launch, and convergence on a curved mesh whose geodesics are known exactly.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <random>

#include "spacemesh/meshing/embedding.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/smooth.h"
#include "spacemesh/tracer/walker.h"
#include "test_meshes.h"
#include "tracer_test_util.h"

namespace spacemesh::test {
namespace {

namespace K = kernel_double;

Eigen::Vector4d eig(const Vec4& v) {
  return {v[0], v[1], v[2], v[3]};
}

// w = bumpy(x, y, z) of test_meshes.h and its gradient.
Vec3 bumpy_gradient(const Vec3& p) {
  return {0.39 * std::cos(1.3 * p[0] + 0.4) * std::cos(0.9 * p[1]),
          -0.27 * std::sin(1.3 * p[0] + 0.4) * std::sin(0.9 * p[1]), 0.4 * p[2]};
}

Vec4 graph_normal(const Vec3& gradient) {
  const double s = 1.0 / std::sqrt(1 + gradient[0] * gradient[0] + gradient[1] * gradient[1] +
                                   gradient[2] * gradient[2]);
  return {-gradient[0] * s, -gradient[1] * s, -gradient[2] * s, s};
}

SpaceMesh bumpy_mesh_with_exact_normals(int cells) {
  SpaceMesh mesh = grid_mesh({-1, -1, -1}, {1, 1, 1}, {cells, cells, cells}, bumpy_embedding);
  for (const Vec3& p : mesh.chart) {
    const Vec3 g = bumpy_gradient(p);
    mesh.vertex_normals.push_back(graph_normal(g));
    mesh.vertex_jacobians.push_back(
        {Vec4{1, 0, 0, g[0]}, Vec4{0, 1, 0, g[1]}, Vec4{0, 0, 1, g[2]}});
  }
  return mesh;
}

// The interpolated (unnormalised) normal at a point given as a base and barycentric position.
Eigen::Vector4d interpolated_normal(const PackedMesh& mesh, int32_t base, const Bary& p) {
  const BaseVertices v = base_vertices(base % kBasesPerTet);
  const Tet& tet = mesh.tets[base / kBasesPerTet];
  const double weights[4] = {1 - p[0] - p[1] - p[2], p[0], p[1], p[2]};
  const int locals[4] = {v.a, v.b, v.c, v.e};
  Eigen::Vector4d n = Eigen::Vector4d::Zero();
  for (int k = 0; k < 4; ++k) n += weights[k] * eig(mesh.vertex_normals[tet[locals[k]]]);
  return n;
}

// The unit normal of a tet's 3-plane through Eigen's null space (independent of the library's
// cofactor formula), signed to agree with `near`.
Eigen::Vector4d plane_normal(const PackedMesh& mesh, int32_t tet, const Eigen::Vector4d& near) {
  const Tet& t = mesh.tets[tet];
  Eigen::Matrix<double, 3, 4> rows;
  for (int k = 0; k < 3; ++k)
    rows.row(k) = (eig(mesh.embedding[t[k + 1]]) - eig(mesh.embedding[t[0]])).transpose();
  Eigen::Vector4d n = Eigen::FullPivLU<Eigen::Matrix<double, 3, 4>>(rows).kernel().col(0);
  n.normalize();
  return n.dot(near) < 0 ? Eigen::Vector4d(-n) : n;
}

TEST(SmoothWalk, SlotVertexTableMatchesTheBaseLayout) {
  for (int slot = 0; slot < kBasesPerTet; ++slot) {
    const BaseVertices v = base_vertices(slot);
    EXPECT_EQ(K::sm_slot_vertices[4 * slot + 0], v.a);
    EXPECT_EQ(K::sm_slot_vertices[4 * slot + 1], v.b);
    EXPECT_EQ(K::sm_slot_vertices[4 * slot + 2], v.c);
    EXPECT_EQ(K::sm_slot_vertices[4 * slot + 3], v.e);
  }
}

// One crossing of the kernel against the formula written out in R^4: with the unit normals a at
// the entry point and b at the exit point, D' = D - ((a+b).D / (1+a.b)) (a+b) + 2 (a.D) b, then
// the component of D' in the next tet's 3-plane; the lifted model first replaces D by the vector
// D + s N (N the tet's normal) orthogonal to a.
void check_one_turn(GeodesicModel model) {
  const PackedMesh mesh = pack_bases(bumpy_mesh_with_exact_normals(4));
  const auto bases = double_bases(mesh);
  const auto smooth = make_kernel_smooth<K::sm_tet_smooth>(smooth_tets(mesh));
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  int checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int32_t tet = static_cast<int32_t>(rng() % mesh.tet_count());
    if (!smooth_tets(mesh)[tet].walks_smooth()) continue;
    const int slot = static_cast<int>(rng() % kBasesPerTet);
    const int32_t base = tet * kBasesPerTet + slot;
    std::uniform_real_distribution<double> unit(0.05, 0.3);
    const Bary start{unit(rng), unit(rng), unit(rng)};
    const Bary dir{normal(rng), normal(rng), normal(rng)};
    K::sm_ray_start s{start[0], start[1], start[2], dir[0], dir[1], dir[2], base, 0, 0};
    K::sm_ray ray;
    K::sm_ray_init(&ray, s, static_cast<int32_t>(bases.size()));
    K::sm_walk_step_smooth(
        bases.data(), smooth.data(), mesh.face_boundary.data(), &ray,
        model == GeodesicModel::kSmooth ? SM_GEODESIC_SMOOTH : SM_GEODESIC_SMOOTH_UNLIFTED);
    if (ray.status != SM_STATUS_RUNNING) continue;  // left through the boundary
    ASSERT_EQ(ray.crossings, 1);
    const int32_t next = ray.base;
    const Bary exit_position = to_bary(ray.pos);
    const Eigen::Vector4d a = interpolated_normal(mesh, base, start).normalized();
    const Eigen::Vector4d b = interpolated_normal(mesh, next, exit_position).normalized();
    const Eigen::Vector4d n0 = plane_normal(mesh, tet, a);
    const Eigen::Vector4d n1 = plane_normal(mesh, next / kBasesPerTet, b);
    Eigen::Vector4d d = eig(r4_direction(mesh, base, dir));
    if (model == GeodesicModel::kSmooth) d -= (d.dot(a) / n0.dot(a)) * n0;
    Eigen::Vector4d turned = d - ((a + b).dot(d) / (1 + a.dot(b))) * (a + b) + 2 * a.dot(d) * b;
    const Eigen::Vector4d expected = turned - turned.dot(n1) * n1;
    const Eigen::Vector4d got = eig(r4_direction(mesh, next, to_bary(ray.dir)));
    EXPECT_LT((got - expected).norm(), 1e-12 * expected.norm())
        << "tet " << tet << " slot " << slot << ": got " << got.transpose() << ", expected "
        << expected.transpose();
    // The turn is not the identity: the mesh is curved.
    const Eigen::Vector4d unfolded = d - d.dot(n1) * n1;
    if ((a - b).norm() > 1e-3) {
      EXPECT_GT((got - unfolded).norm(), 1e-9 * d.norm());
    }
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(SmoothWalk, OneCrossingTurnsAsTheFormulaThenProjects) {
  check_one_turn(GeodesicModel::kSmooth);
}

TEST(SmoothWalk, UnliftedVariantTurnsTheInTetDirectionItself) {
  check_one_turn(GeodesicModel::kSmoothUnlifted);
}

// On a flat space-mesh (a box in a generic 3-plane of R^4, so the normals are not trivial), every
// normal is the facet normal, the turn is the identity and the hinge flat: the smooth walk is
// the flat walk up to rounding.
TEST(SmoothWalk, EqualsTheFlatWalkOnAFlatMesh) {
  const PackedMesh mesh =
      pack_bases(grid_mesh({0, 0, 0}, {2, 1.5, 1}, {8, 6, 4}, rotated_flat_embedding));
  ASSERT_TRUE(has_vertex_normals(mesh));
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(0.05, 0.3);
  std::vector<RayStart> rays;
  for (int n = 0; n < 2000; ++n) {
    RayStart r;
    r.base = static_cast<int32_t>(rng() % mesh.bases.size());
    r.position = {unit(rng), unit(rng), unit(rng)};
    r.direction = {normal(rng), normal(rng), normal(rng)};
    rays.push_back(r);
  }
  const auto flat = make_cpu_walker(mesh, Precision::kDouble, 1)->walk(rays, 10000);
  for (GeodesicModel model : {GeodesicModel::kSmooth, GeodesicModel::kSmoothUnlifted}) {
    const auto smooth = make_cpu_walker(mesh, Precision::kDouble, 1, model)->walk(rays, 10000);
    size_t crossings = 0;
    for (size_t n = 0; n < rays.size(); ++n) {
      ASSERT_EQ(smooth[n].status, flat[n].status);
      ASSERT_EQ(smooth[n].crossings, flat[n].crossings);
      crossings += flat[n].crossings;
      EXPECT_LT(distance(embedding_point(mesh, smooth[n].base, smooth[n].position),
                         embedding_point(mesh, flat[n].base, flat[n].position)),
                1e-12);
      EXPECT_NEAR(smooth[n].length, flat[n].length, 1e-12);
    }
    EXPECT_GT(crossings, rays.size() * 3);
  }
}

// Smooth hits carry their exit direction as flat ones do: the kernel's own entry point (what
// OpenCL runs) and the host walk loop (CPU walker, trace_path) agree bit for bit on it, the chart
// and R^4 directions are the unit images of the barycentric one, and the bent direction differs
// from the flat walk's on the same ray.
TEST(SmoothWalk, HitsReportTheExitDirectionOnEveryPath) {
  const PackedMesh mesh = pack_bases(bumpy_mesh_with_exact_normals(5));
  ASSERT_TRUE(has_vertex_normals(mesh));
  const auto bases = make_kernel_bases<K::sm_base>(mesh.bases);
  const auto smooth = make_kernel_smooth<K::sm_tet_smooth>(smooth_tets(mesh));
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(0.05, 0.3);
  std::vector<RayStart> rays;
  for (int n = 0; n < 300; ++n) {
    RayStart r;
    r.base = static_cast<int32_t>(rng() % mesh.bases.size());
    r.position = {unit(rng), unit(rng), unit(rng)};
    r.direction = {normal(rng), normal(rng), normal(rng)};
    rays.push_back(r);
  }
  const int32_t max_steps = 10000;
  const auto hits =
      make_cpu_walker(mesh, Precision::kDouble, 1, GeodesicModel::kSmooth)->walk(rays, max_steps);
  const auto flat = make_cpu_walker(mesh, Precision::kDouble, 1)->walk(rays, max_steps);
  size_t boundary = 0, bent = 0;
  for (size_t n = 0; n < rays.size(); ++n) {
    const RayStart& r = rays[n];
    const K::sm_ray_start start{r.position[0],
                                r.position[1],
                                r.position[2],
                                r.direction[0],
                                r.direction[1],
                                r.direction[2],
                                r.base,
                                0,
                                0};
    const K::sm_ray_hit kernel = K::sm_walk_ray_model(
        bases.data(), smooth.data(), mesh.face_boundary.data(), static_cast<int32_t>(bases.size()),
        start, max_steps, SM_GEODESIC_SMOOTH);
    const RayHit& hit = hits[n];
    ASSERT_EQ(static_cast<int32_t>(hit.status), kernel.status);
    EXPECT_EQ(hit.direction, (Bary{kernel.du, kernel.dv, kernel.dw}));
    const TracedPath path = trace_path(mesh, r, max_steps, GeodesicModel::kSmooth);
    EXPECT_EQ(path.hit.direction, hit.direction);
    EXPECT_EQ(path.hit.position, hit.position);
    if (hit.status != RayStatus::kBoundary) continue;
    ++boundary;
    EXPECT_EQ(path.points.back().base, hit.base);
    const Vec4 r4 = r4_direction(mesh, hit.base, hit.direction);
    const double length = norm(r4);
    ASSERT_GT(length, 0);
    const Vec4 exit = exit_direction(mesh, hit).embedding;
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(exit[c], r4[c] / length, 1e-12);
    EXPECT_NEAR(norm(exit), 1.0, 1e-12);
    if (flat[n].status == RayStatus::kBoundary &&
        distance(exit, exit_direction(mesh, flat[n]).embedding) > 1e-6)
      ++bent;
  }
  EXPECT_GT(boundary, rays.size() / 2);
  EXPECT_GT(bent, boundary / 2);
}

// A vertex without a normal makes its tets walk flat: one smooth step there is one flat step.
// Inside the cubic wormhole's tunnel, where the extrusion's creases turn rays hard, some rays
// meet a face almost tangentially and their turn carries them back into the tet they were
// leaving. The walk keeps them going inside that tet; before, it lost them as degenerate (83 of
// the 3072 pixels of the regression view were red).
TEST(SmoothWalk, GrazingRaysTurnedBackIntoTheirTetAreNotLost) {
  SpaceSpec spec = parse_spec_file(std::string(SPACEMESH_DATA_DIR) + "/spaces/cubic-wormhole.toml");
  GenerateOptions options;
  options.quiet = true;
  options.run_checks = false;
  const PackedMesh mesh = pack_bases(generate_space(spec, options).mesh);
  const PointLocator locator(mesh);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> any(-1, 1);
  std::vector<RayStart> rays;
  for (int n = 0; n < 3000; ++n) {
    // About the regression view's directions: along the tunnel (+y), fanned out widely.
    const Vec3 dir{any(rng), 1.0, any(rng)};
    rays.push_back(chart_ray(mesh, locator, {3.75, 0, 0}, dir, "direction", LaunchModel::kSmooth,
                             GeodesicModel::kSmooth)
                       .value());
  }
  const auto hits =
      make_cpu_walker(mesh, Precision::kDouble, 1, GeodesicModel::kSmooth)->walk(rays, 20000);
  const RayStatusCounts counts(hits);
  EXPECT_EQ(counts[RayStatus::kDegenerate], 0u);
  EXPECT_GT(counts[RayStatus::kBoundary], rays.size() * 9 / 10);
}

// The extruded black hole's base mesh is symmetric about the coordinate planes, which hold many
// of its faces and edges; a piecewise-flat mesh carries its curvature on those edges, and flat-walk
// rays running close to and along such a plane are deflected coherently towards it, so from an eye
// on the plane it shows as a band through the image (the "cross-shaped seam", issue 12, explained
// in docs/extrusion.md). The smooth model follows the interpolated normals instead: across the
// plane z = 0 the exit height changes smoothly and monotonically with the launch elevation.
TEST(SmoothWalk, ExtrudedBlackHoleShowsNoSeamAcrossItsSymmetryPlane) {
  SpaceSpec spec;
  spec.space = "blackhole-extruded";
  GenerateOptions options;
  options.quiet = true;
  options.run_checks = false;
  const PackedMesh mesh = pack_bases(generate_space(spec, options).mesh);
  const PointLocator locator(mesh);
  std::vector<RayStart> rays;
  std::vector<double> elevations;
  for (int i = -10; i <= 10; ++i) {
    elevations.push_back(0.004 * i);
    rays.push_back(chart_ray(mesh, locator, {0, -7, 0}, {0.3, 1, elevations.back()}, "direction",
                             LaunchModel::kSmooth, GeodesicModel::kSmooth)
                       .value());
  }
  const auto hits =
      make_cpu_walker(mesh, Precision::kDouble, 1, GeodesicModel::kSmooth)->walk(rays, 20000);
  std::vector<double> height;  // exit z over exit radius
  for (const RayHit& hit : hits) {
    ASSERT_EQ(hit.status, RayStatus::kBoundary);
    const Vec3 c = chart_point(mesh, hit.base, hit.position);
    height.push_back(c[2] / std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]));
  }
  // The mesh is mirror symmetric in z, so the ray at elevation 0 exits at height ~0 and the fan
  // maps monotonically (the lensing reverses it: rays launched up leave low).
  EXPECT_NEAR(height[10], 0, 1e-4);  // (a ray along faces in the plane: ties broken by rounding)
  for (size_t i = 1; i < height.size(); ++i)
    EXPECT_LT(height[i], height[i - 1]) << "elevation " << elevations[i];
  // And smoothly: no step between neighbours more than twice the mean step.
  const double mean_step = (height.front() - height.back()) / (height.size() - 1);
  for (size_t i = 1; i < height.size(); ++i)
    EXPECT_LT(height[i - 1] - height[i], 2 * mean_step) << "elevation " << elevations[i];
}

TEST(SmoothWalk, TetsTouchingAVertexWithoutNormalWalkFlat) {
  SpaceMesh space = bumpy_mesh_with_exact_normals(3);
  const int32_t apex = space.tets[20][1];
  space.vertex_normals[apex] = {NAN, NAN, NAN, NAN};
  // No normal means no Jacobian either (the normal follows from it).
  if (!space.vertex_jacobians.empty()) space.vertex_jacobians[apex].fill({NAN, NAN, NAN, NAN});
  const PackedMesh mesh = pack_bases(space);
  const auto records = smooth_tets(mesh);
  const auto bases = double_bases(mesh);
  const auto smooth = make_kernel_smooth<K::sm_tet_smooth>(records);
  int flat_tets = 0;
  for (size_t t = 0; t < mesh.tet_count(); ++t) {
    const bool touches = std::count(mesh.tets[t].begin(), mesh.tets[t].end(), apex) > 0;
    EXPECT_EQ(records[t].walks_smooth(), !touches) << "tet " << t;
    if (!touches) continue;
    ++flat_tets;
    K::sm_ray_start s{0.2, 0.25, 0.3, 0.3, -0.5, 0.4, static_cast<int32_t>(t * 12 + 4), 0, 0};
    K::sm_ray by_flat, by_smooth;
    K::sm_ray_init(&by_flat, s, static_cast<int32_t>(bases.size()));
    K::sm_ray_init(&by_smooth, s, static_cast<int32_t>(bases.size()));
    K::sm_walk_step(bases.data(), mesh.face_boundary.data(), &by_flat);
    K::sm_walk_step_smooth(bases.data(), smooth.data(), mesh.face_boundary.data(), &by_smooth,
                           SM_GEODESIC_SMOOTH);
    EXPECT_EQ(by_flat.base, by_smooth.base);
    EXPECT_EQ(by_flat.dir.u, by_smooth.dir.u);
    EXPECT_EQ(by_flat.dir.v, by_smooth.dir.v);
    EXPECT_EQ(by_flat.dir.w, by_smooth.dir.w);
  }
  EXPECT_GT(flat_tets, 0);
}

// The entry normal a smooth step carries from the previous tet's exit (walk_smooth.h) is the
// normal the step would interpolate at its entry point: checked after every step of random walks
// on the bumpy mesh (exact normals everywhere) and on the cubic wormhole (creases, flat tets,
// grazing rays, glued faces), and the carrying walk ends where a walk that interpolates at every
// step ends.
void check_carried_normals(const PackedMesh& mesh, const std::vector<RayStart>& rays,
                           int32_t max_steps, double walk_tolerance, double min_carried_share,
                           double min_agreeing_share) {
  const auto bases = make_kernel_bases<K::sm_base>(mesh.bases);
  const auto smooth = make_kernel_smooth<K::sm_tet_smooth>(smooth_tets(mesh));
  const auto near = [](double a, double b) { return std::abs(a - b) <= 1e-12 * (1 + std::abs(b)); };
  size_t carried = 0, smooth_steps = 0, agreeing = 0;
  for (const RayStart& r : rays) {
    const K::sm_ray_start start{r.position[0],
                                r.position[1],
                                r.position[2],
                                r.direction[0],
                                r.direction[1],
                                r.direction[2],
                                r.base,
                                0,
                                0};
    K::sm_ray ray, fresh;
    K::sm_ray_init(&ray, start, static_cast<int32_t>(bases.size()));
    K::sm_ray_init(&fresh, start, static_cast<int32_t>(bases.size()));
    while (K::sm_walk_continues(&ray, max_steps)) {
      K::sm_walk_step_smooth(bases.data(), smooth.data(), mesh.face_boundary.data(), &ray,
                             SM_GEODESIC_SMOOTH);
      if (ray.status != SM_STATUS_RUNNING) break;
      const K::sm_tet_smooth* s = &smooth[static_cast<size_t>(ray.base / kBasesPerTet)];
      if (!(s->normal[0] > 0)) continue;
      ++smooth_steps;
      if (!(ray.normal_alpha > 0)) continue;
      ++carried;
      const K::sm_normal n = K::sm_normal_at(&bases[static_cast<size_t>(ray.base)], s,
                                             ray.base % kBasesPerTet, ray.pos);
      ASSERT_TRUE(near(ray.normal_alpha, n.alpha)) << ray.normal_alpha << " vs " << n.alpha;
      ASSERT_TRUE(near(ray.normal_inv, n.inv)) << ray.normal_inv << " vs " << n.inv;
      ASSERT_TRUE(near(ray.normal_t.u, n.t.u) && near(ray.normal_t.v, n.t.v) &&
                  near(ray.normal_t.w, n.t.w))
          << "tangent at base " << ray.base;
      ASSERT_TRUE(near(ray.normal_c.u, n.c.u) && near(ray.normal_c.v, n.c.v) &&
                  near(ray.normal_c.w, n.c.w))
          << "Cartesian tangent at base " << ray.base;
    }
    // The same ray, interpolating the entry normal at every step.
    while (K::sm_walk_continues(&fresh, max_steps)) {
      fresh.normal_alpha = 0;
      K::sm_walk_step_smooth(bases.data(), smooth.data(), mesh.face_boundary.data(), &fresh,
                             SM_GEODESIC_SMOOTH);
    }
    const double scale = 1 + std::abs(fresh.dir.u) + std::abs(fresh.dir.v) + std::abs(fresh.dir.w);
    const bool same = ray.status == fresh.status && ray.base == fresh.base &&
                      std::abs(ray.pos.u - fresh.pos.u) <= walk_tolerance &&
                      std::abs(ray.pos.v - fresh.pos.v) <= walk_tolerance &&
                      std::abs(ray.pos.w - fresh.pos.w) <= walk_tolerance &&
                      std::abs(ray.dir.u - fresh.dir.u) <= walk_tolerance * scale &&
                      std::abs(ray.dir.v - fresh.dir.v) <= walk_tolerance * scale &&
                      std::abs(ray.dir.w - fresh.dir.w) <= walk_tolerance * scale;
    agreeing += same;
  }
  // Most smooth steps start from a carried normal (not from a fresh interpolation: after a flat
  // tet, a glued face or the launch they do), and the rays end where the interpolating walk ends.
  EXPECT_GE(carried, smooth_steps * min_carried_share);
  EXPECT_GE(agreeing, rays.size() * min_agreeing_share);
}

TEST(SmoothWalk, CarriedEntryNormalIsTheInterpolatedOne) {
  const PackedMesh mesh = pack_bases(bumpy_mesh_with_exact_normals(5));
  std::mt19937 rng(17);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(0.05, 0.3);
  std::vector<RayStart> rays;
  for (int n = 0; n < 400; ++n) {
    RayStart r;
    r.base = static_cast<int32_t>(rng() % mesh.bases.size());
    r.position = {unit(rng), unit(rng), unit(rng)};
    r.direction = {normal(rng), normal(rng), normal(rng)};
    rays.push_back(r);
  }
  check_carried_normals(mesh, rays, 10000, 1e-12, 0.95, 1.0);
}

TEST(SmoothWalk, CarriedEntryNormalIsTheInterpolatedOneInTheCubicWormhole) {
  SpaceSpec spec = parse_spec_file(std::string(SPACEMESH_DATA_DIR) + "/spaces/cubic-wormhole.toml");
  GenerateOptions options;
  options.quiet = true;
  options.run_checks = false;
  const PackedMesh mesh = pack_bases(generate_space(spec, options).mesh);
  const PointLocator locator(mesh);
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> any(-1, 1);
  std::vector<RayStart> rays;
  for (int n = 0; n < 400; ++n)
    rays.push_back(chart_ray(mesh, locator, {3.75, 0, 0}, {any(rng), 1.0, any(rng)}, "direction",
                             LaunchModel::kSmooth, GeodesicModel::kSmooth)
                       .value());
  // Its creases make many tets walk flat, so fewer steps carry; rays that lap the tunnel for
  // thousands of steps amplify rounding into visible differences, so the per-step check is the
  // tight one here.
  check_carried_normals(mesh, rays, 20000, 1e-9, 0.8, 0.95);
}

// Normals estimated from the mesh approach the exact ones as the mesh is refined, with the same
// orientation; a crease (w = 2|x|, facets 127 degrees apart) has none.
TEST(VertexNormals, EstimatesConvergeToTheExactNormalsAndCreasesHaveNone) {
  double previous = INFINITY;
  for (int cells : {4, 8}) {
    const SpaceMesh mesh = bumpy_mesh_with_exact_normals(cells);
    const std::vector<Vec4> estimate = estimate_vertex_normals(mesh);
    double worst = 0;
    for (size_t v = 0; v < estimate.size(); ++v) {
      ASSERT_NEAR(norm(estimate[v]), 1.0, 1e-12);
      worst = std::max(worst, std::acos(std::min(1.0, dot(estimate[v], mesh.vertex_normals[v]))));
    }
    EXPECT_LT(worst, 0.2);
    EXPECT_LT(worst, previous * 0.75) << cells << " cells";
    previous = worst;
  }
  const SpaceMesh crease = grid_mesh({-1, -1, -1}, {1, 1, 1}, {4, 4, 4}, [](const Vec3& p) {
    return Vec4{p[0], p[1], p[2], 2 * std::abs(p[0])};
  });
  const std::vector<Vec4> estimate = estimate_vertex_normals(crease);
  for (size_t v = 0; v < estimate.size(); ++v)
    EXPECT_EQ(std::isnan(estimate[v][0]), crease.chart[v][0] == 0) << "vertex " << v;
}

// The built-in spaces' analytic Jacobians against central differences of their maps, and their
// normals: unit, orthogonal to the Jacobian, (J, n) positively oriented.
TEST(VertexNormals, BuiltinJacobiansMatchTheMapsAndNormalsAreOriented) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coordinate(-3, 3);
  for (const char* name : {"flat", "blackhole", "wormhole", "hypercone"}) {
    SpaceSpec spec;
    spec.space = name;
    const Embedding e = space_embedding(spec);
    ASSERT_TRUE(e.jacobian) << name;
    Embedding numeric = e;
    numeric.jacobian = nullptr;
    for (int n = 0; n < 50; ++n) {
      const Vec3 p{coordinate(rng), coordinate(rng), coordinate(rng)};
      if (std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) < 1.2) continue;
      const auto exact = embedding_jacobian(e, p);
      const auto approx = embedding_jacobian(numeric, p);
      for (int axis = 0; axis < 3; ++axis)
        for (int c = 0; c < 4; ++c)
          EXPECT_NEAR(exact[axis][c], approx[axis][c], 1e-7 * (1 + std::abs(exact[axis][c])))
              << name << " axis " << axis;
      const Vec4 normal = e.normal ? e.normal(p) : normal_of_jacobian(exact);
      EXPECT_NEAR(norm(normal), 1.0, 1e-12) << name;
      Eigen::Matrix4d frame;
      for (int axis = 0; axis < 3; ++axis) {
        frame.col(axis) = eig(exact[axis]);
        EXPECT_NEAR(dot(exact[axis], normal), 0.0, 1e-12 * (1 + norm(exact[axis]))) << name;
      }
      frame.col(3) = eig(normal);
      EXPECT_GT(frame.determinant(), 0) << name;
    }
  }
  SpaceSpec cone;
  cone.space = "hypercone";
  EXPECT_TRUE(
      std::isnan(normal_of_jacobian(embedding_jacobian(space_embedding(cone), {0, 0, 0}))[0]));
}

// generate fills the smooth data: the black hole's horizon vertices keep their (horizontal)
// normal but have no Jacobian (dw/dr is unbounded there).
TEST(VertexNormals, GenerateFillsNormalsAndJacobians) {
  SpaceSpec spec;
  spec.space = "blackhole";
  spec.resolution.max_edge = 3.0;
  GenerateOptions options;
  options.quiet = true;
  options.run_checks = false;
  const SpaceMesh mesh = generate_space(spec, options).mesh;
  ASSERT_EQ(mesh.vertex_normals.size(), mesh.vertex_count());
  ASSERT_EQ(mesh.vertex_jacobians.size(), mesh.vertex_count());
  size_t horizon = 0;
  for (size_t v = 0; v < mesh.vertex_count(); ++v) {
    const Vec3& p = mesh.chart[v];
    const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    EXPECT_NEAR(norm(mesh.vertex_normals[v]), 1.0, 1e-9);
    if (r < 1 + 1e-9) {
      ++horizon;
      EXPECT_NEAR(mesh.vertex_normals[v][3], 0.0, 1e-4);
      EXPECT_TRUE(std::isnan(mesh.vertex_jacobians[v][0][0]));
    } else {
      EXPECT_TRUE(std::isfinite(mesh.vertex_jacobians[v][0][3]));
    }
  }
  EXPECT_GT(horizon, 0u);
  const PackedMesh packed = pack_bases(mesh);
  EXPECT_TRUE(has_vertex_normals(packed));
  EXPECT_TRUE(has_vertex_jacobians(packed));
}

// The smooth launch: on a flat mesh it is the affine launch; on a curved one its R^4 direction is
// the orthogonal projection of J(p) v onto the start tet, normalised.
TEST(SmoothLaunch, ProjectsTheExactTangentOntoTheStartTet) {
  SpaceMesh flat_space = grid_mesh({0, 0, 0}, {1, 1, 1}, {3, 3, 3});
  for (size_t v = 0; v < flat_space.vertex_count(); ++v) {
    flat_space.vertex_normals.push_back({0, 0, 0, 1});
    flat_space.vertex_jacobians.push_back({Vec4{1, 0, 0, 0}, Vec4{0, 1, 0, 0}, Vec4{0, 0, 1, 0}});
  }
  const PackedMesh flat = pack_bases(flat_space);
  const PointLocator flat_locator(flat);
  const auto affine = chart_ray(flat, flat_locator, {0.4, 0.3, 0.6}, {1, 2, -0.5});
  const auto smooth = chart_ray(flat, flat_locator, {0.4, 0.3, 0.6}, {1, 2, -0.5}, "dir",
                                LaunchModel::kSmooth, GeodesicModel::kSmooth);
  ASSERT_TRUE(affine && smooth);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(affine->direction[c], smooth->direction[c], 1e-12);

  const PackedMesh curved = pack_bases(bumpy_mesh_with_exact_normals(4));
  const PointLocator locator(curved);
  const Vec3 from{0.13, -0.41, 0.37}, v{0.3, 1.0, -0.6};
  const auto ray =
      chart_ray(curved, locator, from, v, "dir", LaunchModel::kSmooth, GeodesicModel::kSmooth);
  const auto old =
      chart_ray(curved, locator, from, v, "dir", LaunchModel::kAffine, GeodesicModel::kSmooth);
  ASSERT_TRUE(ray && old);
  // J at the start point, interpolated from the vertex Jacobians with the start's weights.
  const BaseVertices bv = base_vertices(ray->base % kBasesPerTet);
  const Tet& tet = curved.tets[ray->base / kBasesPerTet];
  const double weights[4] = {1 - ray->position[0] - ray->position[1] - ray->position[2],
                             ray->position[0], ray->position[1], ray->position[2]};
  const int locals[4] = {bv.a, bv.b, bv.c, bv.e};
  Eigen::Vector4d tangent = Eigen::Vector4d::Zero();
  for (int k = 0; k < 4; ++k)
    for (int axis = 0; axis < 3; ++axis)
      tangent += weights[k] * v[axis] * eig(curved.vertex_jacobians[tet[locals[k]]][axis]);
  const Eigen::Vector4d n = plane_normal(curved, ray->base / kBasesPerTet, {0, 0, 0, 1});
  const Eigen::Vector4d expected = (tangent - tangent.dot(n) * n).normalized();
  const Eigen::Vector4d got = eig(r4_direction(curved, ray->base, ray->direction));
  EXPECT_LT((got - expected).norm(), 1e-12);
  // ... and it is not the affine launch.
  const Eigen::Vector4d affine_direction = eig(r4_direction(curved, old->base, old->direction));
  EXPECT_GT((got - affine_direction).norm(), 1e-4);
}

// A cylinder over a diagonal of the chart, (x, y, z) -> (R cos(u/R), R sin(u/R), v, z) with
// u = (x+y)/sqrt2, v = (x-y)/sqrt2, is an isometry: its geodesics are straight chart lines, so
// every exit point is known exactly. The tets do not line up with the cylinder's rulings, so the
// mesh is curved at its edges. The smooth walk converges at about second order there.
TEST(SmoothWalk, ConvergesOnACylinderWhoseGeodesicsAreKnown) {
  constexpr double kRadius = 0.7;
  auto embed = [](const Vec3& p) {
    const double u = (p[0] + p[1]) / std::sqrt(2.0), v = (p[0] - p[1]) / std::sqrt(2.0);
    return Vec4{kRadius * std::cos(u / kRadius), kRadius * std::sin(u / kRadius), v, p[2]};
  };
  auto median_error = [&](int cells, GeodesicModel model) {
    SpaceMesh space = grid_mesh({-1, -1, -1}, {1, 1, 1}, {cells, cells, cells}, embed);
    for (const Vec3& p : space.chart) {
      const double u = (p[0] + p[1]) / std::sqrt(2.0);
      const Vec4 du{-std::sin(u / kRadius) / std::sqrt(2.0), std::cos(u / kRadius) / std::sqrt(2.0),
                    0, 0};
      const std::array<Vec4, 3> j{Vec4{du[0], du[1], 1 / std::sqrt(2.0), 0},
                                  Vec4{du[0], du[1], -1 / std::sqrt(2.0), 0}, Vec4{0, 0, 0, 1}};
      space.vertex_jacobians.push_back(j);
      space.vertex_normals.push_back(normal_of_jacobian(j));
    }
    const PackedMesh mesh = pack_bases(space);
    const PointLocator locator(mesh);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> inside(-0.5, 0.5);
    std::normal_distribution<double> normal;
    std::vector<RayStart> rays;
    std::vector<Vec3> exact;
    while (rays.size() < 400) {
      const Vec3 from{inside(rng), inside(rng), inside(rng)};
      Vec3 dir{normal(rng), normal(rng), normal(rng)};
      const double length = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
      for (double& c : dir) c /= length;
      // Where the chart line leaves the box [-1, 1]^3.
      double t = INFINITY;
      for (int c = 0; c < 3; ++c) t = std::min(t, ((dir[c] > 0 ? 1.0 : -1.0) - from[c]) / dir[c]);
      const auto ray =
          chart_ray(mesh, locator, from, dir, "dir", LaunchModel::kSmooth, GeodesicModel::kSmooth);
      if (!ray) continue;
      rays.push_back(*ray);
      exact.push_back({from[0] + t * dir[0], from[1] + t * dir[1], from[2] + t * dir[2]});
    }
    const auto hits = make_cpu_walker(mesh, Precision::kDouble, 1, model)->walk(rays, 100000);
    std::vector<double> errors;
    for (size_t n = 0; n < hits.size(); ++n)
      errors.push_back(hits[n].status == RayStatus::kBoundary
                           ? distance(chart_point(mesh, hits[n].base, hits[n].position), exact[n])
                           : INFINITY);
    std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
    return errors[errors.size() / 2];
  };
  const double smooth_coarse = median_error(6, GeodesicModel::kSmooth);
  const double smooth_fine = median_error(12, GeodesicModel::kSmooth);
  const double flat_fine = median_error(12, GeodesicModel::kFlat);
  const double unlifted_fine = median_error(12, GeodesicModel::kSmoothUnlifted);
  std::printf(
      "cylinder median exit error: smooth %.3g (6 cells), %.3g (12 cells); at 12 cells "
      "flat %.3g, smooth-unlifted %.3g\n",
      smooth_coarse, smooth_fine, flat_fine, unlifted_fine);
  EXPECT_GT(smooth_coarse / smooth_fine, 3.0);  // second order would be 4
  // The space is intrinsically flat, so the flat walk converges at second order here too; the
  // smooth walk must not be worse. Turning the in-tet direction without the lift is first order
  // (0.085, 0.039, 0.027 at 6, 12, 18 cells when measured).
  EXPECT_LT(smooth_fine, flat_fine);
  EXPECT_GT(unlifted_fine, 5 * smooth_fine);
}

}  // namespace
}  // namespace spacemesh::test
