// Twisted gluing (docs/gluing.md): the unit box with its z faces glued by a quarter turn (the
// quarter-turn space) or a half turn (the half-turn space) about the box's vertical centre line
// and its x and y faces by translation, meshed by `spacemesh generate flat --periodic xyz --twist`,
// checked, and walked by the unchanged kernel. In the universal cover (R^3) a point above the top
// face, (x, y, 1 + s), is the point (R(x, y), s) of the box, R the turn about (0.5, 0.5).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "chart_walk_fixtures.h"
#include "spacemesh/io/bases_file.h"
#include "spacemesh/io/vtu_io.h"
#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/meshing/periodic.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/error.h"

namespace spacemesh {
namespace {

using test::distance_modulo;
using test::walk_one;

SpaceSpec twisted_spec(const std::string& twist, const std::string& axes = "xyz",
                       const std::string& domain = "box:0,0,0,1,1,1", double max_edge = 0.5) {
  SpaceSpec spec;
  spec.space = "flat";
  spec.domain = domain;
  spec.periodic = axes;
  spec.twist = twist;
  spec.resolution.max_edge = max_edge;  // 0.5: cells of 0.25, 4 x 4 x 4
  return spec;
}

SpaceMesh twisted_box(const std::string& twist) {
  GenerateOptions options;
  options.quiet = true;
  GenerateResult result = generate_space(twisted_spec(twist), options);
  EXPECT_TRUE(result.checks.passed()) << result.checks.summary();
  return std::move(result.mesh);
}

const CheckResult& check_named(const CheckReport& report, const std::string& name) {
  for (const CheckResult& r : report.results)
    if (r.name == name) return r;
  throw Error("no check " + name);
}

// (x, y) turned by `quarter_turns` quarter turns counterclockwise about (0.5, 0.5).
Vec3 turned(const Vec3& p, int quarter_turns) {
  Vec3 q = p;
  for (int n = 0; n < ((quarter_turns % 4) + 4) % 4; ++n) q = {1.0 - q[1], q[0], q[2]};
  return q;
}

// A point of the universal cover as the point of the box it is glued to: whole z periods taken
// off with a turn each, then x and y modulo 1.
Vec3 in_fundamental_domain(Vec3 p, int quarter_turns) {
  const double periods = std::floor(p[2]);
  p[2] -= periods;
  p = turned(p, quarter_turns * static_cast<int>(periods));
  for (int c = 0; c < 2; ++c) p[c] -= std::floor(p[c]);
  return p;
}

// Box points are compared modulo the x and y lattice (z is not wrapped: the tests keep their end
// points away from the z faces).
constexpr std::array<bool, 3> kGluedXY{true, true, false};

TEST(TwistedGluing, QuarterTurnSpaceIsClosedAndItsPairingChecks) {
  const SpaceMesh mesh = twisted_box("z:90");
  EXPECT_EQ(mesh.tets.size(), 384u);
  // The turned top face met the bottom face triangle for triangle: nothing is left as boundary.
  EXPECT_TRUE(mesh.boundary_faces.empty());
  const CheckReport report = check_mesh(mesh);
  EXPECT_TRUE(report.passed()) << report.summary();
  EXPECT_NE(check_named(report, "glued_faces").note.find("96 glued face pairs"), std::string::npos);
  const CheckResult& map = check_named(report, "gluing_map");
  EXPECT_TRUE(map.applicable);
  EXPECT_NE(map.note.find("twist z:90"), std::string::npos) << map.note;
  EXPECT_TRUE(check_named(report, "glued_orientation").applicable);
  // A top-face vertex is glued to the bottom vertex at its turned place.
  for (size_t v = 0; v < mesh.chart.size(); ++v) {
    const Vec3& p = mesh.chart[v];
    if (std::abs(p[2] - 1) > 1e-12 || p[0] >= 1 - 1e-12 || p[1] >= 1 - 1e-12) continue;
    const Vec3 expected = in_fundamental_domain(turned({p[0], p[1], 0}, 1), 0);
    const Vec3& rep = mesh.chart[mesh.glued_vertex[v]];
    EXPECT_LT(distance_modulo(rep, expected, kGluedXY), 1e-12) << "vertex " << v;
    EXPECT_NEAR(rep[2], 0, 1e-12);
  }
}

TEST(TwistedGluing, RayAlongZInTheQuarterTurnSpaceReturnsAfterFourPeriods) {
  const PackedMesh packed = pack_bases(twisted_box("z:90"));
  const Vec3 p{0.3, 0.2, 0.45};
  for (GeodesicModel model : {GeodesicModel::kFlat, GeodesicModel::kSmooth})
    for (int periods = 1; periods <= 4; ++periods) {
      const RayHit hit = walk_one(packed, p, {0, 0, 1}, periods, model);
      ASSERT_EQ(hit.status, RayStatus::kLength);
      EXPECT_NEAR(hit.length, periods, 1e-12);
      const Vec3 end = chart_point(packed, hit.base, hit.position);
      // After n periods the ray is at R^n p: (0.8, 0.3), (0.7, 0.8), (0.2, 0.7), then p again.
      const Vec3 expected = turned(p, periods);
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(end[c], expected[c], 1e-9) << periods << " periods, axis " << c;
      // Its direction is R^n (0, 0, 1) = (0, 0, 1) in the chart of the tet it ends in.
      const Vec3 d = normalized(exit_direction(packed, hit).chart);
      EXPECT_NEAR(d[2], 1, 1e-9);
      EXPECT_GE(hit.crossings, 8 * periods);
    }
}

TEST(TwistedGluing, TiltedRayIsTurnedWithItsPosition) {
  // One crossing of the top face: the end point is the turned image of the straight line's, and
  // the direction is turned with it (its x component becomes y).
  const PackedMesh packed = pack_bases(twisted_box("z:90"));
  const Vec3 p{0.3, 0.2, 0.45};
  const Vec3 d = normalized(Vec3{0.31, 0.07, 1});
  const double length = 1.0 / d[2];  // exactly one z period
  const RayHit hit = walk_one(packed, p, d, length);
  ASSERT_EQ(hit.status, RayStatus::kLength);
  const Vec3 end = chart_point(packed, hit.base, hit.position);
  const Vec3 expected = in_fundamental_domain(add(p, scale(d, length)), 1);
  EXPECT_LT(distance_modulo(end, expected, kGluedXY), 1e-9);
  const Vec3 out = normalized(exit_direction(packed, hit).chart);
  const Vec3 turned_d{-d[1], d[0], d[2]};
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(out[c], turned_d[c], 1e-9) << "axis " << c;
}

TEST(TwistedGluing, GenericRayEndsAtTheStraightLineInTheUniversalCover) {
  const PackedMesh packed = pack_bases(twisted_box("z:90"));
  const Vec3 p{0.3, 0.2, 0.45};
  const Vec3 d = normalized(Vec3{0.43, -0.29, 0.61});
  for (double length : {1.7, 3.3, 6.1}) {
    const RayHit hit = walk_one(packed, p, d, length);
    ASSERT_EQ(hit.status, RayStatus::kLength);
    const Vec3 end = chart_point(packed, hit.base, hit.position);
    const Vec3 expected = in_fundamental_domain(add(p, scale(d, length)), 1);
    ASSERT_GT(std::abs(expected[2] - 0.5), 0.02);  // away from the z faces: no wrap ambiguity
    EXPECT_LT(distance_modulo(end, expected, kGluedXY), 1e-9) << "length " << length;
  }
}

TEST(TwistedGluing, RayAlongXReturnsAfterOnePeriodAsInTheTorus) {
  const PackedMesh packed = pack_bases(twisted_box("z:90"));
  const Vec3 p{0.3, 0.2, 0.45};
  for (const Vec3& dir : {Vec3{1, 0, 0}, Vec3{0, -1, 0}}) {
    const RayHit hit = walk_one(packed, p, dir, 1.0);
    ASSERT_EQ(hit.status, RayStatus::kLength);
    const Vec3 end = chart_point(packed, hit.base, hit.position);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(end[c], p[c], 1e-9) << "axis " << c;
  }
}

TEST(TwistedGluing, RayAlongZInTheHalfTurnSpaceReturnsAfterTwoPeriods) {
  const SpaceMesh mesh = twisted_box("z:180");
  EXPECT_TRUE(mesh.boundary_faces.empty());
  const PackedMesh packed = pack_bases(mesh);
  const Vec3 p{0.3, 0.2, 0.45};
  const RayHit once = walk_one(packed, p, {0, 0, 1}, 1.0);
  const Vec3 half = chart_point(packed, once.base, once.position);
  EXPECT_NEAR(half[0], 0.7, 1e-9);
  EXPECT_NEAR(half[1], 0.8, 1e-9);
  EXPECT_NEAR(half[2], 0.45, 1e-9);
  const RayHit twice = walk_one(packed, p, {0, 0, 1}, 2.0);
  const Vec3 back = chart_point(packed, twice.base, twice.position);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(back[c], p[c], 1e-9) << "axis " << c;
  // Going down is the same turn the other way: after one period also at (0.7, 0.8).
  const RayHit down = walk_one(packed, p, {0, 0, -1}, 1.0);
  const Vec3 below = chart_point(packed, down.base, down.position);
  EXPECT_NEAR(below[0], 0.7, 1e-9);
  EXPECT_NEAR(below[1], 0.8, 1e-9);
}

TEST(TwistedGluing, CheckRejectsAMisTurnedPairing) {
  GenerateOptions options;
  options.quiet = true;
  // The pairing of the 270 degree turn under the record of a 90 degree one: every face still
  // matches and keeps its orientation, but the copies sit at the wrong turned places.
  SpaceMesh wrong_turn = generate_space(twisted_spec("z:270"), options).mesh;
  wrong_turn.metadata.options["twist"] = "z:90";
  const CheckReport turned_report = check_mesh(wrong_turn);
  EXPECT_EQ(check_named(turned_report, "glued_faces").violations, 0u);
  EXPECT_EQ(check_named(turned_report, "glued_orientation").violations, 0u);
  EXPECT_GT(check_named(turned_report, "gluing_map").violations, 0u);
  // A translation-only record of the quarter-turn pairing is refused likewise.
  SpaceMesh untwisted_record = twisted_box("z:90");
  untwisted_record.metadata.options.erase("twist");
  EXPECT_GT(check_named(check_mesh(untwisted_record), "gluing_map").violations, 0u);

  // The top face glued to the bottom by the reflection (x, y) -> (y, x): its Union Jack pattern
  // still lands triangle on triangle and congruently, but the two tets at each glued face are on
  // the same side of it.
  SpaceMesh reflected = twisted_box("z:90");
  std::map<std::array<long, 3>, int32_t> at;
  auto key = [](const Vec3& p) {
    return std::array<long, 3>{std::lround(p[0] * 4), std::lround(p[1] * 4), std::lround(p[2] * 4)};
  };
  for (size_t v = 0; v < reflected.chart.size(); ++v)
    at[key(reflected.chart[v])] = static_cast<int32_t>(v);
  for (size_t v = 0; v < reflected.chart.size(); ++v) {
    const Vec3& p = reflected.chart[v];
    if (std::abs(p[2] - 1) > 1e-12) continue;
    Vec3 image{p[1], p[0], 0};
    for (int c = 0; c < 2; ++c)
      if (image[c] > 1 - 1e-12) image[c] = 0;
    reflected.glued_vertex[v] = at.at(key(image));
  }
  compute_neighbors(reflected);
  rebuild_boundary_faces(reflected, 0);
  ASSERT_TRUE(reflected.boundary_faces.empty());  // the faces are all paired
  const CheckReport reflected_report = check_mesh(reflected);
  EXPECT_EQ(check_named(reflected_report, "glued_faces").violations, 0u);
  EXPECT_GT(check_named(reflected_report, "glued_orientation").violations, 0u);
  EXPECT_GT(check_named(reflected_report, "gluing_map").violations, 0u);
}

TEST(TwistedGluing, OpenClTurnsLikeTheCpu) {
  if (list_opencl_devices().empty()) GTEST_SKIP() << "no OpenCL platform on this machine";
  const PackedMesh packed = pack_bases(twisted_box("z:90"));
  const PointLocator locator(packed);
  std::vector<RayStart> rays;
  for (int n = 0; n < 8; ++n) {
    auto ray = chart_ray(packed, locator, {0.3, 0.2, 0.45}, {0.05 * n, 0.3 - 0.04 * n, 1});
    ASSERT_TRUE(ray.has_value());
    ray->max_length = 0.9 + 0.4 * n;  // up to four z periods
    rays.push_back(*ray);
  }
  const auto cpu = make_cpu_walker(packed, Precision::kDouble)->walk(rays, 100000);
  const auto device = make_opencl_walker(packed, 0, 0, Precision::kFloat)->walk(rays, 100000);
  for (size_t n = 0; n < rays.size(); ++n) {
    ASSERT_EQ(device[n].status, RayStatus::kLength) << "ray " << n;
    const Vec3 a = chart_point(packed, cpu[n].base, cpu[n].position);
    const Vec3 b = chart_point(packed, device[n].base, device[n].position);
    EXPECT_LT(distance_modulo(a, b, kGluedXY), 1e-4) << "ray " << n;
  }
}

TEST(TwistedGluing, SpecFileTwistIsReadRecordedAndRoundTrips) {
  const std::string stem =
      (std::filesystem::temp_directory_path() / ("twisted_test_" + std::to_string(::getpid())))
          .string();
  {
    std::ofstream spec(stem + ".toml");
    spec << "space = \"flat\"\ndomain = \"box:0,0,0,1,1,1\"\nperiodic = \"xyz\"\n"
            "twist = \"z:90\"\n[resolution]\nmax_edge = 0.5\n";
  }
  const SpaceSpec spec = parse_spec_file(stem + ".toml");
  EXPECT_EQ(spec.twist, "z:90");
  EXPECT_EQ(parse_spec_text(spec_to_toml(spec), "written").twist, "z:90");
  GenerateOptions options;
  options.quiet = true;
  const GenerateResult result = generate_space(spec, options);
  ASSERT_TRUE(result.checks.passed()) << result.checks.summary();
  EXPECT_EQ(result.mesh.metadata.options.at("twist"), "z:90");
  // The .vtu keeps the pairing and its record: read back, the mesh checks and walks the same.
  write_vtu(result.mesh, stem + ".vtu");
  const SpaceMesh back = read_vtu(stem + ".vtu");
  EXPECT_EQ(back.glued_vertex, result.mesh.glued_vertex);
  const CheckReport report = check_mesh(back);
  EXPECT_TRUE(report.passed()) << report.summary();
  EXPECT_TRUE(check_named(report, "gluing_map").applicable);
  write_bases_file(back, stem + ".bases");
  const PackedMesh packed = read_bases_file(stem + ".bases");
  const RayHit hit = walk_one(packed, {0.3, 0.2, 0.45}, {0, 0, 1}, 1.0);
  const Vec3 end = chart_point(packed, hit.base, hit.position);
  EXPECT_NEAR(end[0], 0.8, 1e-9);
  EXPECT_NEAR(end[1], 0.3, 1e-9);
  for (const char* ext : {".toml", ".vtu", ".bases"}) std::filesystem::remove(stem + ext);

  std::ofstream bad(stem + ".toml");
  bad << "space = \"flat\"\nperiodic = \"xyz\"\ntwist = \"z:45\"\n";
  bad.close();
  try {
    parse_spec_file(stem + ".toml");
    ADD_FAILURE() << "accepted twist z:45";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("twist"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("z:45"), std::string::npos) << e.what();
  }
  std::filesystem::remove(stem + ".toml");
}

TEST(TwistedGluing, TwistedGridsHaveEvenXAndYCounts) {
  // max_edge 0.6: cells of at most 0.346, 3 per axis; the twisted grid takes 4 in x and y.
  GenerateOptions options;
  options.quiet = true;
  const GenerateResult result =
      generate_space(twisted_spec("z:90", "xyz", "box:0,0,0,1,1,1", 0.6), options);
  EXPECT_EQ(result.mesh.metadata.options.at("periodic_cells"), "4,4,3");
  EXPECT_TRUE(result.checks.passed()) << result.checks.summary();
  EXPECT_TRUE(result.mesh.boundary_faces.empty());
}

TEST(TwistedGluing, BadTwistsAreRefused) {
  auto refused = [](const SpaceSpec& spec, const std::string& words) {
    GenerateOptions options;
    options.quiet = true;
    try {
      generate_space(spec, options);
      ADD_FAILURE() << "accepted " << spec.domain << " " << spec.periodic << " " << spec.twist;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  refused(twisted_spec("z:90", "xyz", "box:0,0,0,1,2,1"), "square in x and y");
  refused(twisted_spec("z:90", "xy"), "periodic must include z");
  refused(twisted_spec("z:90", "xz"), "both x and y or neither");
  refused(twisted_spec("z:90", ""), "give periodic");
  refused(twisted_spec("z:45"), "twist must be z:90, z:180, z:270 or z:-90");
  // A half turn maps a rectangle onto itself, so it needs no square.
  GenerateOptions options;
  options.quiet = true;
  const GenerateResult half =
      generate_space(twisted_spec("z:180", "xyz", "box:0,0,0,1,1.5,1"), options);
  EXPECT_TRUE(half.checks.passed()) << half.checks.summary();
  EXPECT_TRUE(half.mesh.boundary_faces.empty());
}

}  // namespace
}  // namespace spacemesh
