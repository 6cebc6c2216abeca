// Gluing (docs/gluing.md): the flat 3-torus and the periodic slab, meshed by
// `spacemesh generate flat --periodic`, walked by the unchanged kernel, and rays that end by
// length (sm_ray_start.max_length) on the CPU and OpenCL walkers.
#include "spacemesh/meshing/periodic.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "chart_walk_fixtures.h"
#include "spacemesh/io/bases_file.h"
#include "spacemesh/io/vtu_io.h"
#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/error.h"

namespace spacemesh {
namespace {

using test::distance_modulo;
using test::walk_one;

// The unit 3-torus (or a slab) at 4 x 4 x 4 cells: 384 tets.
SpaceMesh periodic_box(const std::string& axes, const std::string& domain = "box:0,0,0,1,1,1") {
  SpaceSpec spec;
  spec.space = "flat";
  spec.domain = domain;
  spec.periodic = axes;
  spec.resolution.max_edge = 0.5;  // cells of 0.25: diagonal 0.433
  GenerateOptions options;
  options.quiet = true;
  GenerateResult result = generate_space(spec, options);
  EXPECT_TRUE(result.checks.passed()) << result.checks.summary();
  return std::move(result.mesh);
}

size_t glued_face_pairs(const SpaceMesh& mesh) {
  size_t faces = 0;
  for (size_t t = 0; t < mesh.tets.size(); ++t)
    for (int f = 0; f < 4; ++f) faces += is_glued_face(mesh, static_cast<int32_t>(t), f);
  return faces / 2;
}

const CheckResult& check_named(const CheckReport& report, const std::string& name) {
  for (const CheckResult& r : report.results)
    if (r.name == name) return r;
  throw Error("no check " + name);
}

TEST(Periodic, TorusIsClosedAndEveryGluedFaceIsPairedOnce) {
  const SpaceMesh mesh = periodic_box("xyz");
  EXPECT_EQ(mesh.tets.size(), 384u);
  EXPECT_TRUE(mesh.boundary_faces.empty());
  // Each of the three face pairs of the box carries 4 x 4 squares of 2 triangles.
  EXPECT_EQ(glued_face_pairs(mesh), 3u * 32u);
  const CheckReport report = check_mesh(mesh);
  const CheckResult& glued = check_named(report, "glued_faces");
  EXPECT_TRUE(glued.applicable);
  EXPECT_EQ(glued.violations, 0u);
  EXPECT_NE(glued.note.find("96 glued face pairs"), std::string::npos) << glued.note;
}

TEST(Periodic, SlabKeepsItsSideFacesAsBoundary) {
  const SpaceMesh mesh = periodic_box("x");
  EXPECT_EQ(glued_face_pairs(mesh), 32u);
  // The y and z faces: 4 sides of 4 x 4 squares of 2 triangles.
  EXPECT_EQ(mesh.boundary_faces.size(), 4u * 32u);
}

TEST(Periodic, RayAlongXReturnsAfterOnePeriod) {
  const PackedMesh packed = pack_bases(periodic_box("xyz"));
  const Vec3 p{0.3, 0.4, 0.45};
  for (GeodesicModel model : {GeodesicModel::kFlat, GeodesicModel::kSmooth}) {
    const RayHit hit = walk_one(packed, p, {1, 0, 0}, 1.0, model);
    ASSERT_EQ(hit.status, RayStatus::kLength);
    EXPECT_NEAR(hit.length, 1.0, 1e-12);
    const Vec3 end = chart_point(packed, hit.base, hit.position);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(end[c], p[c], 1e-9) << "axis " << c;
    EXPECT_GE(hit.crossings, 8);  // it went round, through the glued faces
  }
}

TEST(Periodic, GenericRayEndsAtTheStraightLineModuloTheLattice) {
  const PackedMesh packed = pack_bases(periodic_box("xyz"));
  const Vec3 p{0.3, 0.4, 0.45};
  const Vec3 d = normalized(Vec3{1, 0.37, 0.21});
  const double length = 2.5;
  const RayHit hit = walk_one(packed, p, d, length);
  ASSERT_EQ(hit.status, RayStatus::kLength);
  const Vec3 end = chart_point(packed, hit.base, hit.position);
  const Vec3 expected = add(p, scale(d, length));
  EXPECT_LT(distance_modulo(end, expected, {true, true, true}), 1e-9);
  // Hits are in the fundamental domain.
  for (int c = 0; c < 3; ++c) {
    EXPECT_GE(end[c], -1e-12);
    EXPECT_LE(end[c], 1 + 1e-12);
  }
}

TEST(Periodic, SlabRaysAcrossTheUngluedAxesStillHitTheBoundary) {
  const PackedMesh packed = pack_bases(periodic_box("x"));
  const Vec3 p{0.3, 0.4, 0.45};
  const RayHit along_y = walk_one(packed, p, {0, 1, 0}, 0);
  EXPECT_EQ(along_y.status, RayStatus::kBoundary);
  EXPECT_NEAR(along_y.length, 0.6, 1e-9);
  const RayHit along_z = walk_one(packed, p, {0, 0, -1}, 0);
  EXPECT_EQ(along_z.status, RayStatus::kBoundary);
  EXPECT_NEAR(along_z.length, 0.45, 1e-9);
  // Along x it goes round and round until its length runs out.
  const RayHit along_x = walk_one(packed, p, {1, 0, 0}, 3.0);
  EXPECT_EQ(along_x.status, RayStatus::kLength);
  EXPECT_NEAR(chart_point(packed, along_x.base, along_x.position)[0], 0.3, 1e-9);
}

TEST(Periodic, VtuAndBasesCarryTheGluing) {
  const SpaceMesh mesh = periodic_box("xy");
  const std::string stem =
      (std::filesystem::temp_directory_path() / ("periodic_test_" + std::to_string(::getpid())))
          .string();
  write_vtu(mesh, stem + ".vtu");
  const SpaceMesh back = read_vtu(stem + ".vtu");
  EXPECT_EQ(back.glued_vertex, mesh.glued_vertex);
  EXPECT_EQ(back.neighbors, mesh.neighbors);
  EXPECT_EQ(back.boundary_faces.size(), mesh.boundary_faces.size());
  EXPECT_TRUE(check_mesh(back).passed());
  write_bases_file(mesh, stem + ".bases");
  const PackedMesh packed = read_bases_file(stem + ".bases");
  EXPECT_EQ(packed.glued_vertex, mesh.glued_vertex);
  const RayHit hit = walk_one(packed, {0.3, 0.4, 0.45}, {1, 1, 0}, std::sqrt(2.0));
  EXPECT_EQ(hit.status, RayStatus::kLength);
  const Vec3 end = chart_point(packed, hit.base, hit.position);
  EXPECT_LT(distance_modulo(end, {0.3, 0.4, 0.45}, {true, true, false}), 1e-9);
  std::filesystem::remove(stem + ".vtu");
  std::filesystem::remove(stem + ".bases");
}

TEST(Periodic, BrokenGluingIsRejected) {
  SpaceMesh mesh = periodic_box("xyz");
  // Without the gluing map the cross-face links name vertices the neighbour does not have.
  SpaceMesh unglued = mesh;
  unglued.glued_vertex.clear();
  EXPECT_THROW(pack_bases(unglued), Error);
  // A glued copy moved off its place: the two sides of its faces are no longer congruent.
  SpaceMesh moved = mesh;
  for (size_t v = 0; v < moved.chart.size(); ++v)
    if (moved.glued_vertex[v] != static_cast<int32_t>(v)) {
      moved.chart[v][1] += 0.01;
      moved.embedding[v][1] += 0.01;
      break;
    }
  EXPECT_GT(check_named(check_mesh(moved), "glued_faces").violations, 0u);
  EXPECT_THROW(pack_bases(moved), Error);
}

// A glued copy whose gluing map names the representative of another vertex of the same glued
// face: that face's partner still matches it three times over (one representative twice), but a
// representative of the partner is met by none of its vertices. The check counts the face as bad
// (it used to read an unset vertex there and could crash).
TEST(Periodic, GluingMapToTheWrongRepresentativeIsAViolationNotACrash) {
  SpaceMesh mesh = periodic_box("xyz");
  int32_t copy = -1, twin = -1;
  for (size_t t = 0; t < mesh.tets.size() && copy < 0; ++t)
    for (int f = 0; f < 4 && copy < 0; ++f) {
      if (!is_glued_face(mesh, static_cast<int32_t>(t), f)) continue;
      for (int k = 0; k < 3 && copy < 0; ++k) {
        const int32_t v = mesh.tets[t][kTetFaceVertices[f][k]];
        if (mesh.glued_vertex[v] == v) continue;
        copy = v;
        twin = mesh.tets[t][kTetFaceVertices[f][(k + 1) % 3]];
      }
    }
  ASSERT_GE(copy, 0);
  mesh.glued_vertex[copy] = mesh.glued_vertex[twin];
  const CheckReport report = check_mesh(mesh);
  const CheckResult& glued = check_named(report, "glued_faces");
  EXPECT_TRUE(glued.applicable);
  EXPECT_GT(glued.violations, 0u) << glued.note;
}

TEST(Periodic, BadRequestsAreRefused) {
  auto refused = [](const std::string& space, const std::string& domain, const std::string& axes,
                    double max_edge, const std::string& words) {
    SpaceSpec spec;
    spec.space = space;
    spec.domain = domain;
    spec.periodic = axes;
    spec.resolution.max_edge = max_edge;
    GenerateOptions options;
    options.quiet = true;
    try {
      generate_space(spec, options);
      ADD_FAILURE() << "accepted " << space << " " << domain << " " << axes;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      EXPECT_EQ(e.kind(), ErrorKind::kInvalidInput);
    }
  };
  refused("flat", "ball:1", "xyz", 0.5, "box domain");
  refused("flat", "box:0,0,0,1,1,1", "xyz", 1.0, "too small");
  refused("flat", "box:0,0,0,1,1,1", "xw", 0.5, "periodic must be one of");
  refused("hypercone", "", "xyz", 0.5, "periodic");
}

TEST(MaxLength, OpenClAgreesWithTheCpuOnLengthEndedRays) {
  if (list_opencl_devices().empty()) GTEST_SKIP() << "no OpenCL platform on this machine";
  const PackedMesh packed = pack_bases(periodic_box("xyz"));
  const PointLocator locator(packed);
  std::vector<RayStart> rays;
  for (int n = 0; n < 16; ++n) {
    auto ray = chart_ray(packed, locator, {0.3, 0.4, 0.45}, {1, 0.1 * n, 0.37 - 0.05 * n});
    ASSERT_TRUE(ray.has_value());
    ray->max_length = 0.5 + 0.2 * n;
    rays.push_back(*ray);
  }
  const auto cpu = make_cpu_walker(packed, Precision::kDouble)->walk(rays, 100000);
  const auto device = make_opencl_walker(packed, 0, 0, Precision::kFloat)->walk(rays, 100000);
  for (size_t n = 0; n < rays.size(); ++n) {
    ASSERT_EQ(cpu[n].status, RayStatus::kLength);
    ASSERT_EQ(device[n].status, RayStatus::kLength) << "ray " << n;
    EXPECT_NEAR(device[n].length, rays[n].max_length, 1e-5);
    const Vec3 a = chart_point(packed, cpu[n].base, cpu[n].position);
    const Vec3 b = chart_point(packed, device[n].base, device[n].position);
    EXPECT_LT(distance_modulo(a, b, {true, true, true}), 1e-4) << "ray " << n;
  }
}

}  // namespace
}  // namespace spacemesh
