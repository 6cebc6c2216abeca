// 2D spaces (issue 16): generation, checks, the 2D .vtu, and the door-in/door-out walk against
// straight lines (flat) and the exact geodesics of Flamm's paraboloid (Clairaut's relation, by
// the radial quadrature reference in its equatorial plane, which is the same 2D geometry).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <set>
#include <string>

#include "spacemesh/io/vtu_2d_io.h"
#include "spacemesh/io/vtu_io.h"
#include "spacemesh/meshing/space_mesh_2d.h"
#include "spacemesh/reference/radial_geodesic.h"
#include "spacemesh/tracer/view2d.h"
#include "spacemesh/tracer/walker2d.h"
#include "spacemesh/util/error.h"

namespace spacemesh {
namespace {

std::string temp_path(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return (std::filesystem::temp_directory_path() /
          ("twod_" + std::string(info->name()) + "_" + name))
      .string();
}

bool has_failed(const Check2DReport& r, const std::string& name, const std::string& text = "") {
  for (const Check2DItem& i : r.items)
    if (i.name == name) return !i.passed && i.detail.find(text) != std::string::npos;
  return false;
}

SpaceMesh2D flat_disc(double h) {
  Space2DOptions o;
  o.space = "flat";
  o.max_edge = h;
  return generate_space_2d(o);
}

SpaceMesh2D flamm(double h, double r_out = 10) {
  Space2DOptions o;
  o.space = "blackhole";
  o.parameters = {{"rs", 1}, {"r_in", 1}, {"r_out", r_out}};
  o.max_edge = h;
  return generate_space_2d(o);
}

double max_lifted_edge(const SpaceMesh2D& m) {
  double longest = 0;
  for (const auto& t : m.triangles)
    for (int e = 0; e < 3; ++e)
      longest = std::max(longest, norm(sub(m.embedding[t[e]], m.embedding[t[(e + 1) % 3]])));
  return longest;
}

TEST(Generate2D, FlatDiscAndBoxPassTheChecks) {
  const SpaceMesh2D disc = flat_disc(0.2);
  const Check2DReport r = check_space_mesh_2d(disc);
  EXPECT_TRUE(r.passed()) << r.summary();
  EXPECT_EQ(r.boundary_loops, 1);
  EXPECT_LE(max_lifted_edge(disc), 0.2 + 1e-12);
  for (const Vec2& p : disc.chart) EXPECT_LE(std::hypot(p[0], p[1]), 1 + 1e-12);
  Space2DOptions o;
  o.space = "flat";
  o.domain = "box:-1,-0.5,2,0.5";
  o.max_edge = 0.25;
  const SpaceMesh2D box = generate_space_2d(o);
  const Check2DReport rb = check_space_mesh_2d(box);
  EXPECT_TRUE(rb.passed()) << rb.summary();
  EXPECT_EQ(rb.boundary_loops, 1);
}

TEST(Generate2D, FlammParaboloidIsLiftedAndRefinedInR3) {
  const SpaceMesh2D m = flamm(0.5);
  const Check2DReport r = check_space_mesh_2d(m);
  EXPECT_TRUE(r.passed()) << r.summary();
  EXPECT_EQ(r.boundary_loops, 2);
  // The size bound holds for the lifted edges, which near the horizon are much longer than
  // their chart edges.
  EXPECT_LE(max_lifted_edge(m), 0.5 * (1 + 1e-9));
  for (size_t v = 0; v < m.chart.size(); ++v) {
    const double r_chart = std::hypot(m.chart[v][0], m.chart[v][1]);
    EXPECT_GE(r_chart, 1 - 1e-12);
    EXPECT_LE(r_chart, 10 + 1e-12);
    EXPECT_NEAR(m.embedding[v][2], 2 * std::sqrt(std::max(0.0, r_chart - 1)), 1e-12);
  }
  // Boundary edges lie on their circles, with their ids.
  for (size_t t = 0; t < m.triangles.size(); ++t)
    for (int e = 0; e < 3; ++e) {
      const int32_t id = m.edge_boundary[t][e];
      if (id < 0) continue;
      const double radius = id == 0 ? 10 : 1;
      for (int32_t v : {m.triangles[t][e], m.triangles[t][(e + 1) % 3]})
        EXPECT_NEAR(std::hypot(m.chart[v][0], m.chart[v][1]), radius, 1e-12);
    }
}

TEST(Generate2D, BadParametersAreRefusedByName) {
  Space2DOptions o;
  o.space = "blackhole";
  o.parameters = {{"r_in", 0.5}};
  EXPECT_THROW(generate_space_2d(o), Error);
  o.parameters = {{"k", 1}};
  try {
    generate_space_2d(o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no parameter 'k'"), std::string::npos) << e.what();
  }
  o.parameters.clear();
  o.max_edge = 1e-4;  // about 2e10 triangles: refused before the mesher allocates
  try {
    generate_space_2d(o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("would make about"), std::string::npos) << e.what();
  }
  o.max_edge = 0;
  o.space = "klein";
  EXPECT_THROW(generate_space_2d(o), Error);
  const auto refused = [](const std::string& space, const std::map<std::string, double>& p,
                          const std::string& text, double h = 0) {
    Space2DOptions bad;
    bad.space = space;
    bad.parameters = p;
    bad.max_edge = h;
    try {
      generate_space_2d(bad);
      ADD_FAILURE() << space << " accepted bad parameters";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  refused("torus", {{"R", 1}, {"a", 1}}, "R must be > a");
  refused("torus", {{"rs", 1}}, "no parameter 'rs'");
  refused("torus", {}, "would make about", 1e-4);
  refused("wormhole", {{"r_out", 0.5}}, "r_out must be > rs");
  refused("hypercone", {{"k", -1}}, "k must be >= 0");
  refused("hypercone", {{"r_in", 2}}, "r_out must be > r_in");
  o.space = "flat";
  o.parameters.clear();
  o.domain = "disc:-1";
  EXPECT_THROW(generate_space_2d(o), Error);
}

// Two triangles of a unit square, in the conventions of SpaceMesh2D.
SpaceMesh2D square() {
  SpaceMesh2D m;
  m.chart = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (const Vec2& p : m.chart) m.embedding.push_back({p[0], p[1], 0});
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.edge_boundary = {{0, 0, -1}, {-1, 0, 0}};
  m.boundary_names = {"outer"};
  return m;
}

TEST(Check2D, CatchesEachKindOfBrokenSurface) {
  EXPECT_TRUE(check_space_mesh_2d(square()).passed()) << check_space_mesh_2d(square()).summary();
  {
    SpaceMesh2D m = square();  // a flipped triangle
    m.triangles[1] = {0, 3, 2};
    const Check2DReport r = check_space_mesh_2d(m);
    EXPECT_TRUE(has_failed(r, "consistent_orientation", "same sense")) << r.summary();
    EXPECT_TRUE(has_failed(r, "chart_orientation")) << r.summary();
  }
  {
    SpaceMesh2D m = square();  // a third triangle on edge (0, 2)
    m.chart.push_back({2, 2});
    m.embedding.push_back({0.5, 0.5, 1});
    m.triangles.push_back({0, 4, 2});
    m.edge_boundary.push_back({0, 0, -1});
    const Check2DReport r = check_space_mesh_2d(m);
    EXPECT_TRUE(has_failed(r, "manifold", "in 3 triangles")) << r.summary();
  }
  {
    SpaceMesh2D m = square();  // two fans meeting at vertex 2 (a bow tie)
    m.chart.push_back({2, 1});
    m.chart.push_back({2, 2});
    m.embedding.push_back({2, 1, 0});
    m.embedding.push_back({2, 2, 0});
    m.triangles.push_back({2, 4, 5});
    m.edge_boundary.push_back({0, 0, 0});
    const Check2DReport r = check_space_mesh_2d(m);
    EXPECT_TRUE(has_failed(r, "manifold", "vertex 2")) << r.summary();
  }
  {
    SpaceMesh2D m = square();  // collapsed in R^3
    m.embedding[2] = {0.5, 0.5, 0};
    m.embedding[1] = {0.25, 0.25, 0};
    const Check2DReport r = check_space_mesh_2d(m);
    EXPECT_TRUE(has_failed(r, "nondegenerate", "triangle 0")) << r.summary();
  }
  {
    SpaceMesh2D m = square();  // a boundary edge without an id
    m.edge_boundary[0][0] = -1;
    EXPECT_TRUE(has_failed(check_space_mesh_2d(m), "boundary_ids"));
  }
  {
    SpaceMesh2D m = square();
    m.triangles[0][2] = 9;
    EXPECT_TRUE(has_failed(check_space_mesh_2d(m), "indices", "vertex 9"));
  }
}

TEST(Check2D, AMoebiusStripIsNamedNonOrientable) {
  // A strip of 2 x n squares whose ends are glued with a half twist.
  const int n = 6;
  SpaceMesh2D m;
  m.boundary_names = {"edge"};
  for (int i = 0; i < n; ++i)
    for (int s = 0; s < 2; ++s) {
      const double a = 2 * M_PI * i / n, w = s ? 0.3 : -0.3;
      m.chart.push_back({static_cast<double>(i), static_cast<double>(s)});
      m.embedding.push_back({(1 + w * std::cos(a / 2)) * std::cos(a),
                             (1 + w * std::cos(a / 2)) * std::sin(a), w * std::sin(a / 2)});
    }
  for (int i = 0; i < n; ++i) {
    const int a0 = 2 * i, a1 = 2 * i + 1;
    // The last column meets the first with its two sides swapped: the twist.
    const int b0 = i + 1 < n ? 2 * (i + 1) : 1, b1 = i + 1 < n ? 2 * (i + 1) + 1 : 0;
    m.triangles.push_back({a0, b0, b1});
    m.triangles.push_back({a0, b1, a1});
    m.edge_boundary.push_back({0, -1, -1});
    m.edge_boundary.push_back({-1, 0, -1});
  }
  const Check2DReport r = check_space_mesh_2d(m);
  EXPECT_TRUE(has_failed(r, "consistent_orientation", "Moebius")) << r.summary();
}

TEST(Vtu2D, RoundTripsAndIsToldFromA3DFile) {
  const SpaceMesh2D m = flamm(2);
  const std::string path = temp_path("bh2.vtu");
  write_vtu_2d(m, path);
  EXPECT_TRUE(is_vtu_2d(path));
  const SpaceMesh2D back = read_vtu_2d(path);
  EXPECT_EQ(back.chart, m.chart);
  EXPECT_EQ(back.embedding, m.embedding);
  EXPECT_EQ(back.triangles, m.triangles);
  EXPECT_EQ(back.edge_boundary, m.edge_boundary);
  EXPECT_EQ(back.boundary_names, m.boundary_names);
  EXPECT_EQ(back.space, "blackhole");
  EXPECT_EQ(back.parameters.at("r_out"), 10);
  EXPECT_EQ(back.max_edge, 2);
  try {
    read_vtu(path);  // the 3D reader
    FAIL() << "a 2D file read as 3D";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is a 2D space-mesh"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

// A written file with one header name changed (same length, so the appended data still lines
// up), or cut short: each is refused with the file and the missing part named.
TEST(Vtu2D, BrokenFilesAreRefusedByName) {
  const std::string path = temp_path("good.vtu");
  write_vtu_2d(flamm(2), path);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const auto variant = [&](const std::string& name, const std::string& from,
                           const std::string& to) {
    std::string text = bytes;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    const std::string out = temp_path(name);
    std::ofstream(out, std::ios::binary) << text;
    return out;
  };
  const auto message = [](const std::string& file) {
    try {
      read_vtu_2d(file);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string no_chart = variant("no_chart.vtu", "Name=\"chart\"", "Name=\"chxrt\"");
  EXPECT_NE(message(no_chart).find("point data \"chart\" must exist"), std::string::npos)
      << message(no_chart);
  const std::string no_ids =
      variant("no_ids.vtu", "Name=\"edge_boundary_id\"", "Name=\"edge_boundary_ix\"");
  EXPECT_NE(message(no_ids).find("\"edge_boundary_id\" must exist"), std::string::npos)
      << message(no_ids);
  const std::string no_dim = variant("no_dim.vtu", "Name=\"dim\"", "Name=\"dix\"");
  EXPECT_FALSE(is_vtu_2d(no_dim));
  EXPECT_NE(message(no_dim).find("is not a 2D space-mesh"), std::string::npos) << message(no_dim);
  const std::string cut = temp_path("cut.vtu");
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_NE(message(cut).find(cut), std::string::npos) << message(cut);
  EXPECT_NE(message(temp_path("missing.vtu")).find("no such file"), std::string::npos);
  // What VTK itself would crash on or allocate gigabytes for (the 3D reader's guards, found by
  // tests/fuzz): an unknown array type, a stray element, a huge count.
  const std::string bad_type =
      variant("bad_type.vtu", "type=\"Float64\" Name=\"chart\"", "type=\"FLoat64\" Name=\"chart\"");
  EXPECT_NE(message(bad_type).find("unknown type \"FLoat64\""), std::string::npos)
      << message(bad_type);
  const std::string stray = variant("stray.vtu", "<PointData>", "<PointData><DaArray/>");
  EXPECT_NE(message(stray).find("unexpected XML element <DaArray>"), std::string::npos)
      << message(stray);
  const std::string huge = variant("huge.vtu", "NumberOfCells=\"", "NumberOfCells=\"99999999");
  EXPECT_NE(message(huge).find("declares NumberOfCells"), std::string::npos) << message(huge);
  for (const std::string& f : {path, no_chart, no_ids, no_dim, cut, bad_type, stray, huge})
    std::filesystem::remove(f);
}

TEST(Walk2D, FlatRaysAreStraightTo1e12) {
  const SpaceMesh2D m = flat_disc(0.1);
  const SurfaceWalker walker(m);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  int traced = 0;
  double worst_line = 0, worst_dir = 0, worst_length = 0;
  while (traced < 200) {
    const Vec2 from{0.6 * u(rng), 0.6 * u(rng)};
    const double a = M_PI * u(rng);
    const Vec2 dir{std::cos(a), std::sin(a)};
    const Ray2DHit hit = walker.trace(from, dir, 100000);
    ASSERT_EQ(hit.status, Ray2DStatus::kBoundary);
    EXPECT_EQ(hit.boundary, 0);
    const Vec2 d{hit.chart[0] - from[0], hit.chart[1] - from[1]};
    worst_line = std::max(worst_line, std::abs(d[0] * dir[1] - d[1] * dir[0]));
    worst_dir = std::max(
        worst_dir, std::hypot(hit.chart_direction[0] - dir[0], hit.chart_direction[1] - dir[1]));
    worst_length = std::max(worst_length, std::abs(hit.length - std::hypot(d[0], d[1])));
    EXPECT_GT(hit.crossings, 0);
    ++traced;
  }
  EXPECT_LT(worst_line, 1e-12);
  EXPECT_LT(worst_dir, 1e-12);
  EXPECT_LT(worst_length, 1e-12);
  // Off the surface, and a zero direction.
  EXPECT_EQ(walker.trace({1.5, 0}, {1, 0}, 100).status, Ray2DStatus::kOutside);
  EXPECT_EQ(walker.trace({0.1, 0}, {0, 0}, 100).status, Ray2DStatus::kDegenerate);
}

// The mean chart distance between the walked exit point and the exact one, over 9 rays from
// r = 4 on Flamm's paraboloid cut at r_out = 6, at 30..150 degrees from the outward radial. All
// leave by the outer circle (L = 4 sin(a) >= 2 keeps them off the horizon); rays near the
// critical angular momentum L = rs, whose exit points are arbitrarily sensitive to the start
// direction, are left to the study below.
double flamm_exit_error(double h, bool matched_launch = false) {
  const SpaceMesh2D m = flamm(h, 6);
  const SurfaceWalker walker(m);
  const reference::RadialSpace exact{reference::RadialProfile::blackhole(1), 1, 6};
  double sum = 0;
  int n = 0;
  for (double deg = 30; deg <= 150; deg += 15) {
    const double a = deg * M_PI / 180;
    const Vec2 from{4 * std::cos(0.3), 4 * std::sin(0.3)};
    // The direction at angle `a` from the outward radial, in the chart.
    const Vec2 dir{std::cos(0.3 + a), std::sin(0.3 + a)};
    Ray2DHit hit = walker.trace(from, dir, 1000000);
    Vec3 ref_dir{dir[0], dir[1], 0};
    if (matched_launch) {
      // The same angle a from the radial, measured on the surface in both: the walk turns the
      // pushed-forward radial by a, the reference gets the chart vector at metric angle a.
      const double sqrt_a = std::sqrt(4.0 / 3.0);  // A = r / (r - rs) at r = 4
      hit = walker.trace_turned(from, {std::cos(0.3), std::sin(0.3)}, a, 1000000);
      ref_dir = {std::cos(a) / sqrt_a * std::cos(0.3) - std::sin(a) * std::sin(0.3),
                 std::cos(a) / sqrt_a * std::sin(0.3) + std::sin(a) * std::cos(0.3), 0};
    }
    EXPECT_EQ(hit.status, Ray2DStatus::kBoundary);
    const reference::ExitResult ref = reference::exact_exit(exact, {from[0], from[1], 0}, ref_dir);
    EXPECT_EQ(hit.boundary, static_cast<int32_t>(ref.boundary)) << "at " << deg << " degrees";
    sum += std::hypot(hit.chart[0] - ref.point[0], hit.chart[1] - ref.point[1]);
    ++n;
  }
  return sum / n;
}

// The walk itself (the piecewise-flat surface's geodesics) against the exact ones, launched at
// the same angle from the radial on both. The affine launch (a chart vector pushed forward by the
// start triangle's linear map) adds a first-order, mesh-dependent error on top; the study below
// measures both (docs/spaces_2d.md).
TEST(Walk2D, FlammExitPointsConvergeToTheExactGeodesic) {
  std::vector<double> e;
  for (double h : {0.5, 0.25, 0.125}) e.push_back(flamm_exit_error(h, true));
  const double order = std::log2(e[0] / e[2]) / 2;
  std::printf("Flamm mean exit error (chart): h=0.5 %.3g, h=0.25 %.3g, h=0.125 %.3g; order %.2f\n",
              e[0], e[1], e[2], order);
  EXPECT_LT(e[1], e[0]);
  EXPECT_LT(e[2], e[1]);
  EXPECT_GT(order, 1.2);  // measured 1.46 (1.6 then 1.3)
  EXPECT_LT(e[2], 0.002);
}

}  // namespace
}  // namespace spacemesh

namespace spacemesh {
namespace {

// The fidelity study behind docs/spaces_2d.md (slow at the finest levels, so not in ctest):
//   build/tests/twod/twod_tests --gtest_also_run_disabled_tests --gtest_filter='*Study*'
TEST(Walk2D, DISABLED_FlammConvergenceStudy) {
  for (double h : {0.5, 0.25, 0.125, 0.0625})
    std::printf(
        "r_out 6, mean exit error: h %.4f  pushed-forward launch %.4g  matched launch %.4g\n", h,
        flamm_exit_error(h), flamm_exit_error(h, true));
  const reference::RadialSpace exact{reference::RadialProfile::blackhole(1), 1, 10};
  std::printf("%8s %8s %10s %12s %12s\n", "h", "tris", "rays", "max_err", "mean_err");
  double previous_max = 0, previous_mean = 0;
  for (double h : {1.0, 0.5, 0.25, 0.125, 0.0625}) {
    const SpaceMesh2D m = flamm(h);
    const SurfaceWalker walker(m);
    double worst = 0, sum = 0;
    int n = 0;
    for (double r0 : {3.0, 5.0, 7.0})
      for (double deg = 10; deg < 180; deg += 10) {
        const double a = deg * M_PI / 180, phi = 0.3 + 0.1 * r0;
        const Vec2 from{r0 * std::cos(phi), r0 * std::sin(phi)};
        const Vec2 dir{std::cos(phi + a), std::sin(phi + a)};
        const Ray2DHit hit = walker.trace(from, dir, 1000000);
        const reference::ExitResult ref =
            reference::exact_exit(exact, {from[0], from[1], 0}, {dir[0], dir[1], 0});
        const double e = std::hypot(hit.chart[0] - ref.point[0], hit.chart[1] - ref.point[1]);
        worst = std::max(worst, e);
        sum += e;
        ++n;
      }
    std::printf("%8.4f %8zu %10d %12.4g %12.4g", h, m.triangles.size(), n, worst, sum / n);
    if (previous_max > 0)
      std::printf("   orders: max %.2f mean %.2f", std::log2(previous_max / worst),
                  std::log2(previous_mean / (sum / n)));
    std::printf("\n");
    previous_max = worst;
    previous_mean = sum / n;
  }
}

}  // namespace
}  // namespace spacemesh

// The other 2D spaces (issue 16): the wormhole's two sheets, the cone and the torus.
namespace spacemesh {
namespace {

SpaceMesh2D space_2d(const std::string& space, double h,
                     const std::map<std::string, double>& parameters = {}) {
  Space2DOptions o;
  o.space = space;
  o.parameters = parameters;
  o.max_edge = h;
  return generate_space_2d(o);
}

// Proper radial distance from the throat to areal radius r on Flamm's paraboloid (rs = 1).
double flamm_proper_radius(double r) {
  return std::sqrt(r * (r - 1)) + std::log(std::sqrt(r) + std::sqrt(r - 1));
}

TEST(Generate2D, WormholeIsOneSurfaceWithBothSheets) {
  const SpaceMesh2D m = space_2d("wormhole", 1.0);
  const Check2DReport r = check_space_mesh_2d(m);
  EXPECT_TRUE(r.passed()) << r.summary();
  EXPECT_EQ(r.boundary_loops, 2);  // one mouth per sheet
  EXPECT_LE(max_lifted_edge(m), 1.0 + 1e-12);
  double lowest = 0, highest = 0, smallest_areal = 1e9;
  for (const Vec3& e : m.embedding) {
    lowest = std::min(lowest, e[2]);
    highest = std::max(highest, e[2]);
    smallest_areal = std::min(smallest_areal, std::hypot(e[0], e[1]));
  }
  EXPECT_NEAR(highest, 6, 1e-9);        // w = 2 sqrt(rs (r_out - rs)) on sheet A's mouth
  EXPECT_NEAR(lowest, -6, 1e-9);        // and minus that on sheet B's
  EXPECT_GE(smallest_areal, 1 - 1e-9);  // nothing inside the throat's areal radius rs
  for (const Vec3& e : m.embedding) EXPECT_LE(std::hypot(e[0], e[1]), 10 + 1e-9);
}

// A radial ray on sheet A goes down through the throat and out of sheet B's mouth, along the
// meridian: its length is the proper distance from its start to the throat plus the throat to
// the mouth (Flamm's paraboloid, both sheets).
TEST(Walk2D, WormholeRadialRayPassesThroughTheThroat) {
  const SpaceMesh2D m = space_2d("wormhole", 0.5);
  const SurfaceWalker walker(m);
  const double rho0 = 5, areal0 = rho0 * std::pow(1 + 1 / (4 * rho0), 2);
  double lowest = 1e9;
  const Ray2DHit hit =
      walker.trace_turned({rho0, 0}, {-1, 0}, 0, 100000, [&](const SurfacePoint& p, double) {
        lowest = std::min(lowest, walker.embedding_point(p)[2]);
      });
  ASSERT_EQ(hit.status, Ray2DStatus::kBoundary);
  EXPECT_EQ(m.boundary_names.at(hit.boundary), "mouth_b");
  EXPECT_NEAR(lowest, -6, 1e-6);  // it reached sheet B's mouth, at w = -6
  const double exact = flamm_proper_radius(areal0) + flamm_proper_radius(10);
  EXPECT_NEAR(hit.length, exact, 0.005 * exact);
  // Along the meridian: the exit's areal radius is r_out, at (nearly) the start's angle.
  EXPECT_NEAR(std::hypot(hit.embedding[0], hit.embedding[1]), 10, 0.01);  // on a chord
  EXPECT_LT(std::abs(std::atan2(hit.chart[1], hit.chart[0])), 0.05);
}

// The cone z = k r unrolls to a flat sector of angle 2 pi / c, c = sqrt(1 + k^2): a point at chart
// radius r and angle phi lands at radius r c and angle phi / c, and geodesics are straight lines
// there. The exact exit point of a ray at surface angle `alpha` from the outward radial is where
// that line meets the circle of radius r_out c.
Vec2 cone_exact_exit(double k, double r0, double phi0, double alpha, double r_out) {
  const double c = std::sqrt(1 + k * k);
  const double psi0 = phi0 / c;
  const double px = r0 * c * std::cos(psi0), py = r0 * c * std::sin(psi0);
  const double dx = std::cos(psi0 + alpha), dy = std::sin(psi0 + alpha);
  const double pd = px * dx + py * dy, s_out = r_out * c;
  const double t = -pd + std::sqrt(pd * pd - (px * px + py * py) + s_out * s_out);
  const double qx = px + t * dx, qy = py + t * dy;
  const double swept = std::atan2(px * qy - py * qx, px * qx + py * qy);  // < pi: one sheet
  const double phi1 = (psi0 + swept) * c;
  return {r_out * std::cos(phi1), r_out * std::sin(phi1)};
}

double cone_exit_error(double h) {
  const double k = 1, r0 = 0.5, phi0 = 0.4;
  const SpaceMesh2D m = space_2d("hypercone", h, {{"k", k}});
  const SurfaceWalker walker(m);
  double sum = 0;
  int n = 0;
  // 30..150 degrees: the line passes the apex at r0 c sin(alpha) >= r0 c / 2, well clear of it.
  for (double deg = 30; deg <= 150; deg += 20) {
    const double alpha = deg * M_PI / 180;
    const Ray2DHit hit = walker.trace_turned({r0 * std::cos(phi0), r0 * std::sin(phi0)},
                                             {std::cos(phi0), std::sin(phi0)}, alpha, 100000);
    EXPECT_EQ(hit.status, Ray2DStatus::kBoundary);
    const Vec2 exact = cone_exact_exit(k, r0, phi0, alpha, 1);
    sum += std::hypot(hit.chart[0] - exact[0], hit.chart[1] - exact[1]);
    ++n;
  }
  return sum / n;
}

TEST(Walk2D, ConeExitPointsConvergeToTheUnrolledStraightLine) {
  const SpaceMesh2D m = space_2d("hypercone", 0.2);
  const Check2DReport r = check_space_mesh_2d(m);
  EXPECT_TRUE(r.passed()) << r.summary();
  EXPECT_EQ(r.boundary_loops, 1);
  // The apex is a vertex, at the cone's tip.
  EXPECT_TRUE(std::any_of(m.embedding.begin(), m.embedding.end(),
                          [](const Vec3& e) { return norm(e) == 0; }));
  std::vector<double> e;
  for (double h : {0.2, 0.1, 0.05}) e.push_back(cone_exit_error(h));
  std::printf("cone mean exit error (chart): h=0.2 %.3g, h=0.1 %.3g, h=0.05 %.3g; order %.2f\n",
              e[0], e[1], e[2], std::log2(e[0] / e[2]) / 2);
  EXPECT_LT(e[1], e[0]);
  EXPECT_LT(e[2], e[1]);
  EXPECT_LT(e[2], 0.01);
}

// The torus is closed: glued across both seams (shared vertices), no boundary, Euler
// characteristic 0, and its chart reported in the fundamental domain [0, 2 pi)^2.
TEST(Generate2D, TorusIsClosedAndPeriodic) {
  const SpaceMesh2D m = space_2d("torus", 0.5);
  const Check2DReport r = check_space_mesh_2d(m);
  EXPECT_TRUE(r.passed()) << r.summary();
  EXPECT_EQ(r.boundary_loops, 0);
  std::set<std::pair<int32_t, int32_t>> edges;
  for (const auto& t : m.triangles)
    for (int e = 0; e < 3; ++e)
      edges.insert({std::min(t[e], t[(e + 1) % 3]), std::max(t[e], t[(e + 1) % 3])});
  EXPECT_EQ(static_cast<long>(m.chart.size()) - static_cast<long>(edges.size()) +
                static_cast<long>(m.triangles.size()),
            0);
  EXPECT_LE(max_lifted_edge(m), 0.5 + 1e-12);
  for (const Vec2& p : m.chart)
    for (int d = 0; d < 2; ++d) {
      EXPECT_GE(p[d], 0);
      EXPECT_LT(p[d], 2 * M_PI);
    }
  // The period survives the file; without it the seam's triangles would be inside out.
  const std::string path = temp_path("torus.vtu");
  write_vtu_2d(m, path);
  const SpaceMesh2D back = read_vtu_2d(path);
  std::filesystem::remove(path);
  EXPECT_EQ(back.period[0], 2 * M_PI);
  EXPECT_EQ(back.period[1], 2 * M_PI);
  EXPECT_TRUE(check_space_mesh_2d(back).passed());
  // A chart point is found from any of its copies.
  const SurfaceWalker walker(m);
  const auto a = walker.locate({0.3, 0.01}), b = walker.locate({0.3 + 2 * M_PI, 0.01 - 4 * M_PI});
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->triangle, b->triangle);
  EXPECT_NEAR(walker.chart_point(*b)[0], 0.3, 1e-12);
}

// The outer equator is a geodesic of the torus of revolution: the walk started along it stays on
// it (|z| and the distance from the axis within the tessellation error) and comes back to its
// start after one turn, of length 2 pi (R + a).
double torus_equator_error(double h, double* length_error) {
  const double big = 3, a = 1;
  const SpaceMesh2D m = space_2d("torus", h, {{"R", big}, {"a", a}});
  const SurfaceWalker walker(m);
  double worst = 0, previous_u = 0.5, turned = 0, turn_length = -1, previous_length = 0;
  walker.trace_turned({0.5, 0}, {1, 0}, 0, 100000, [&](const SurfacePoint& p, double length) {
    const Vec3 e = walker.embedding_point(p);
    if (turn_length >= 0) return;
    worst = std::max({worst, std::abs(e[2]), std::abs(std::hypot(e[0], e[1]) - (big + a))});
    const Vec2 c = walker.chart_point(p);
    double du = c[0] - previous_u;
    du -= 2 * M_PI * std::round(du / (2 * M_PI));
    if (turned + du >= 2 * M_PI)  // back at u = 0.5: interpolate the length there
      turn_length = previous_length + (length - previous_length) * (2 * M_PI - turned) / du;
    turned += du;
    previous_u = c[0];
    previous_length = length;
  });
  EXPECT_GT(turn_length, 0) << "the walk did not go once round";
  *length_error = std::abs(turn_length - 2 * M_PI * (big + a));
  return worst;
}

TEST(Walk2D, TorusOuterEquatorIsAClosedGeodesic) {
  double length_coarse = 0, length_fine = 0;
  const double coarse = torus_equator_error(0.5, &length_coarse);
  const double fine = torus_equator_error(0.25, &length_fine);
  std::printf("torus outer equator: off it by %.3g, %.3g; length error %.3g, %.3g (h 0.5, 0.25)\n",
              coarse, fine, length_coarse, length_fine);
  // The polyhedral equator runs between vertex rows dv / 2 away: a (1 - cos(dv / 2)) inside.
  EXPECT_LT(coarse, 0.03);
  EXPECT_LT(fine, 0.008);
  EXPECT_LT(length_coarse, 0.01 * 2 * M_PI * 4);
  EXPECT_LT(length_fine, length_coarse);
}

}  // namespace
}  // namespace spacemesh

// The 1D view from inside (spacetrace render on a 2D mesh).
namespace spacemesh {
namespace {

// From the centre of the unit disc, every column's ray reaches the outer circle after length 1,
// in the direction the column looks (the disc is flat: its rays are straight to rounding), and
// the panorama's columns cross the 16 stripes of the hit's angle: 16 changes of colour round it.
TEST(View2D, FlatDiscPanoramaSeesTheOuterCircleAllRound) {
  const SpaceMesh2D disc = flat_disc(0.2);
  const SurfaceWalker walker(disc);
  View2DOptions o;
  o.eye = {1e-3, 2e-3};  // off the vertex at the centre, if there is one
  o.look = {1, 0};
  o.fov_degrees = 360;
  o.width = 160;
  o.height = 5;
  const View2D view = render_view_2d(walker, o);
  ASSERT_EQ(view.columns.size(), 160u);
  EXPECT_EQ(view.image.width, 160);
  EXPECT_EQ(view.image.height, 5);
  int changes = 0;
  for (int c = 0; c < o.width; ++c) {
    const Ray2DHit& hit = view.columns[c];
    ASSERT_EQ(hit.status, Ray2DStatus::kBoundary) << "column " << c;
    EXPECT_EQ(hit.boundary, 0);
    // The column looks at angle turn from +x (counter-clockwise); the first is at +180 - 1.125.
    const double turn = view.turns[c];
    EXPECT_NEAR(turn, M_PI - (c + 0.5) * 2 * M_PI / 160, 1e-12);
    const double seen = std::atan2(hit.chart[1] - o.eye[1], hit.chart[0] - o.eye[0]);
    EXPECT_NEAR(std::remainder(seen - turn, 2 * M_PI), 0, 1e-9) << "column " << c;
    EXPECT_LT(std::abs(std::hypot(hit.chart[0], hit.chart[1]) - 1), 0.01);  // on a chord
    for (int r = 1; r < o.height; ++r)
      EXPECT_EQ(std::vector<uint8_t>(view.image.at(c, r), view.image.at(c, r) + 3),
                std::vector<uint8_t>(view.image.at(c, 0), view.image.at(c, 0) + 3));
    const int next = (c + 1) % o.width;
    // A stripe's edge (light 1, dark 0.7); not the chord-length differences of the depth shade.
    changes += std::abs(view.image.at(c, 0)[0] - view.image.at(next, 0)[0]) > 10;
    // Orange (boundary 0): red > green > blue.
    EXPECT_GT(view.image.at(c, 0)[0], view.image.at(c, 0)[1]);
    EXPECT_GT(view.image.at(c, 0)[1], view.image.at(c, 0)[2]);
  }
  EXPECT_EQ(changes, 16);
  // A 60 degree view is the middle sixth of the panorama, centred on `look`.
  o.fov_degrees = 60;
  o.width = 3;
  const View2D narrow = render_view_2d(walker, o);
  EXPECT_NEAR(narrow.turns[0], M_PI / 6 - M_PI / 18, 1e-12);
  EXPECT_NEAR(narrow.turns[1], 0, 1e-12);
  o.eye = {2, 0};
  EXPECT_THROW(render_view_2d(walker, o), Error);
}

// On the torus nothing is reached: every column runs to its step bound (dark grey).
TEST(View2D, TorusViewReachesNoBoundary) {
  const SpaceMesh2D m = space_2d("torus", 0.6, {{"R", 2}, {"a", 1}});
  const SurfaceWalker walker(m);
  View2DOptions o;
  o.eye = {0.2, 0.1};
  o.width = 8;
  o.height = 1;
  o.max_steps = 200;
  const View2D view = render_view_2d(walker, o);
  for (int c = 0; c < 8; ++c) {
    EXPECT_EQ(view.columns[c].status, Ray2DStatus::kMaxSteps);
    EXPECT_EQ(view.image.at(c, 0)[0], 40);
  }
}

}  // namespace
}  // namespace spacemesh

// expr: z = f(x, y) over a planar domain.
namespace spacemesh {
namespace {

SpaceMesh2D expr_surface(const std::string& f, const std::string& domain, double h,
                         const std::map<std::string, double>& parameters = {}) {
  Space2DOptions o;
  o.space = "expr";
  o.expression = f;
  o.domain = domain;
  o.parameters = parameters;
  o.max_edge = h;
  return generate_space_2d(o);
}

TEST(Generate2D, ExprLiftsEveryVertexByItsExpression) {
  const SpaceMesh2D m = expr_surface("c*(x^2 + y^2) + 0.1*x", "annulus:0.5,2", 0.3, {{"c", 0.25}});
  const Check2DReport r = check_space_mesh_2d(m);
  EXPECT_TRUE(r.passed()) << r.summary();
  EXPECT_EQ(r.boundary_loops, 2);
  EXPECT_LE(max_lifted_edge(m), 0.3 + 1e-12);
  for (size_t v = 0; v < m.chart.size(); ++v) {
    const Vec2& p = m.chart[v];
    EXPECT_EQ(m.embedding[v][0], p[0]);
    EXPECT_EQ(m.embedding[v][1], p[1]);
    EXPECT_NEAR(m.embedding[v][2], 0.25 * (p[0] * p[0] + p[1] * p[1]) + 0.1 * p[0], 1e-12);
  }
  EXPECT_EQ(m.parameters.at("c"), 0.25);
  // A steep surface gets more triangles than its chart would: the edge bound is in R^3.
  EXPECT_GT(expr_surface("3*x", "box:0,0,1,1", 0.2).triangles.size(),
            2 * expr_surface("0", "box:0,0,1,1", 0.2).triangles.size());
  // Bad expressions and domains are refused by name.
  const auto refused = [](const std::string& f, const std::string& domain,
                          const std::string& text) {
    try {
      expr_surface(f, domain, 0.3);
      ADD_FAILURE() << f << " on " << domain << " accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  refused("sqrt(x)", "disc:1", "is NaN at chart point");
  refused("x +", "disc:1", "expression w");
  refused("", "disc:1", "needs an expression");
  refused("x", "annulus:2,1", "needs 0 < R0 < R1");
}

// A tilted plane is flat: its geodesics are straight lines in R^3, so the exit tangent in R^3 is
// the start's, and the exit point lies on the line from the start.
TEST(Walk2D, ExprTiltedPlaneRaysAreStraightInR3) {
  const SpaceMesh2D m = expr_surface("0.5*x - 0.25*y", "disc:1", 0.15);
  const SurfaceWalker walker(m);
  double worst = 0;
  for (int k = 0; k < 12; ++k) {
    const double a = 2 * M_PI * k / 12 + 0.1;
    const Vec2 from{0.2, -0.1};
    const Ray2DHit hit = walker.trace(from, {std::cos(a), std::sin(a)}, 100000);
    ASSERT_EQ(hit.status, Ray2DStatus::kBoundary);
    const Vec3 start{from[0], from[1], 0.5 * from[0] - 0.25 * from[1]};
    const Vec3 tangent =
        scale(Vec3{std::cos(a), std::sin(a), 0.5 * std::cos(a) - 0.25 * std::sin(a)},
              1 / std::sqrt(1 + std::pow(0.5 * std::cos(a) - 0.25 * std::sin(a), 2)));
    worst = std::max(worst, norm(sub(hit.embedding_direction, tangent)));
    const Vec3 d = sub(hit.embedding, start);
    worst = std::max(worst, norm(sub(d, scale(tangent, dot(d, tangent)))));
    worst = std::max(worst, std::abs(hit.length - norm(d)));
  }
  EXPECT_LT(worst, 1e-12);
}

}  // namespace
}  // namespace spacemesh
