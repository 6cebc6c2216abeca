// The `surface` 2D space (issue 16): an imported triangle surface is the space itself. On an
// icosphere read from an OFF file, the walk's geodesics follow great circles, closer the finer
// the sphere; bad surfaces are refused naming the file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <utility>

#include "spacemesh/io/surface_io.h"
#include "spacemesh/io/vtu_2d_io.h"
#include "spacemesh/meshing/space_mesh_2d.h"
#include "spacemesh/tracer/walker2d.h"
#include "spacemesh/util/error.h"

namespace spacemesh {
namespace {

std::string temp_path(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return (std::filesystem::temp_directory_path() /
          ("surface2d_" + std::string(info->name()) + "_" + name))
      .string();
}

Vec3 unit(const Vec3& v) {
  return scale(v, 1 / norm(v));
}

// The icosahedron with each face split into 4^level, every vertex pushed onto the unit sphere;
// faces wound counter-clockwise seen from outside.
TriangleSurface icosphere(int level) {
  const double g = (1 + std::sqrt(5.0)) / 2;
  TriangleSurface s;
  for (const Vec3& v : std::vector<Vec3>{{-1, g, 0},
                                         {1, g, 0},
                                         {-1, -g, 0},
                                         {1, -g, 0},
                                         {0, -1, g},
                                         {0, 1, g},
                                         {0, -1, -g},
                                         {0, 1, -g},
                                         {g, 0, -1},
                                         {g, 0, 1},
                                         {-g, 0, -1},
                                         {-g, 0, 1}})
    s.vertices.push_back(unit(v));
  s.faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int32_t, int32_t>, int32_t> middle;
    const auto mid = [&](int32_t a, int32_t b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      const auto it = middle.find(key);
      if (it != middle.end()) return it->second;
      s.vertices.push_back(unit(add(s.vertices[a], s.vertices[b])));
      return middle[key] = static_cast<int32_t>(s.vertices.size() - 1);
    };
    std::vector<Tri> faces;
    for (const Tri& f : s.faces) {
      const int32_t ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      faces.push_back({f[0], ab, ca});
      faces.push_back({f[1], bc, ab});
      faces.push_back({f[2], ca, bc});
      faces.push_back({ab, bc, ca});
    }
    s.faces = faces;
  }
  return s;
}

void write_off(const TriangleSurface& s, const std::string& path) {
  std::ofstream out(path);
  out.precision(17);
  out << "OFF\n" << s.vertices.size() << " " << s.faces.size() << " 0\n";
  for (const Vec3& v : s.vertices) out << v[0] << " " << v[1] << " " << v[2] << "\n";
  for (const Tri& f : s.faces) out << "3 " << f[0] << " " << f[1] << " " << f[2] << "\n";
}

// The largest angle, over 12 geodesics of length L = 2.5 from several starts and directions,
// between the walk's end (projected to the sphere) and the great-circle point
// cos(L) p + sin(L) v.
double worst_great_circle_error(int level, const std::string& path,
                                Geodesics2D model = Geodesics2D::kFlat) {
  write_off(icosphere(level), path);
  const SpaceMesh2D mesh = surface_space_2d(read_surface(path));
  SurfaceWalker walker(mesh);
  walker.set_geodesics(model);
  const double L = 2.5;
  walker.set_max_length(L);
  double worst = 0;
  for (int i = 0; i < 12; ++i) {
    // Starts spread over the sphere, off the icosahedron's symmetry axes.
    const double z = -0.9 + 1.8 * (i + 0.37) / 12, phi = 2.39996 * i + 0.3;
    const Vec3 s{std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z};
    const auto start = walker.locate_embedding(s);
    EXPECT_TRUE(start.has_value());
    const Vec3 p = unit(walker.embedding_point(*start));
    // A tangent at p, turned by an angle that changes with i.
    const Vec3 a = unit(std::abs(p[2]) < 0.9 ? Vec3{-p[1], p[0], 0} : Vec3{0, -p[2], p[1]});
    const Vec3 b{p[1] * a[2] - p[2] * a[1], p[2] * a[0] - p[0] * a[2], p[0] * a[1] - p[1] * a[0]};
    const double turn = 0.7 * i;
    const Vec3 v = add(scale(a, std::cos(turn)), scale(b, std::sin(turn)));
    const Ray2DHit hit = walker.trace_embedded(*start, v, 0, 100000);
    EXPECT_EQ(hit.status, Ray2DStatus::kLength);
    EXPECT_NEAR(hit.length, L, 1e-12);
    const Vec3 end = unit(hit.embedding);
    const Vec3 exact = add(scale(p, std::cos(L)), scale(v, std::sin(L)));
    worst = std::max(worst, 2 * std::asin(std::min(1.0, 0.5 * norm(sub(end, exact)))));
  }
  std::filesystem::remove(path);
  return worst;
}

TEST(Surface2D, IcosphereGeodesicsFollowGreatCircles) {
  // Measured (the printed line): 0.126, 0.0391, 0.00788 rad at levels 2, 3, 4 (edge h about
  // 0.26, 0.13, 0.066): about 1.8 h^2 to 2.3 h^2, second order. Asserted: below 3 h^2 at each
  // level, and at least a factor 2.5 smaller per refinement.
  const std::string path = temp_path("icosphere.off");
  double previous = 0;
  for (int level = 2; level <= 4; ++level) {
    const double error = worst_great_circle_error(level, path);
    const double h = 1.05 / (1 << level);  // about the icosphere's edge length
    std::printf("level %d (h %.4f): largest angle off the great circle %.5f rad (%.2f h^2)\n",
                level, h, error, error / (h * h));
    EXPECT_LT(error, 3 * h * h) << "level " << level;
    if (level > 2) {
      EXPECT_LT(error, previous / 2.5) << "level " << level;
    }
    previous = error;
  }
}

// The smooth model on an imported surface walks with normals estimated from its triangles (the
// area-weighted mean at each vertex). On the icosphere that is far closer to the great circles.
TEST(Surface2D, SmoothGeodesicsWithEstimatedNormalsFollowGreatCirclesCloser) {
  const std::string path = temp_path("icosphere_smooth.off");
  double previous = 0;
  for (int level = 2; level <= 4; ++level) {
    const double flat = worst_great_circle_error(level, path);
    const double smooth = worst_great_circle_error(level, path, Geodesics2D::kSmooth);
    std::printf("level %d: largest angle off the great circle: flat %.3g, smooth %.3g rad\n", level,
                flat, smooth);
    EXPECT_LT(smooth, flat / 3) << "level " << level;
    if (level > 2) {
      EXPECT_LT(smooth, previous / 3) << "level " << level;
    }
    previous = smooth;
  }
}

TEST(Surface2D, MaxLengthEndsTheWalkInsideATriangle) {
  // On the flat disc the geodesic is a straight line, so the end is exactly length 0.7 along it.
  Space2DOptions options;
  options.space = "flat";
  options.max_edge = 0.2;
  SurfaceWalker walker(generate_space_2d(options));
  walker.set_max_length(0.7);
  const Vec2 from{-0.31, 0.12}, dir{0.6, 0.8};
  const Ray2DHit hit = walker.trace(from, dir, 10000);
  EXPECT_EQ(hit.status, Ray2DStatus::kLength);
  EXPECT_NEAR(hit.length, 0.7, 1e-12);
  EXPECT_NEAR(hit.chart[0], from[0] + 0.7 * dir[0], 1e-12);
  EXPECT_NEAR(hit.chart[1], from[1] + 0.7 * dir[1], 1e-12);
  walker.set_max_length(0);  // no bound: the ray reaches the rim
  EXPECT_EQ(walker.trace(from, dir, 10000).status, Ray2DStatus::kBoundary);
  EXPECT_THROW(walker.set_max_length(-1), Error);
}

TEST(Surface2D, IcosphereIsAClosedSurfaceWithoutChart) {
  const std::string path = temp_path("ico.off");
  write_off(icosphere(1), path);
  const SpaceMesh2D mesh = surface_space_2d(read_surface(path));
  EXPECT_EQ(mesh.space, "surface");
  EXPECT_FALSE(has_chart_2d(mesh));
  EXPECT_EQ(mesh.triangles.size(), 80u);
  EXPECT_EQ(mesh.embedding.size(), 42u);
  const Check2DReport report = check_space_mesh_2d(mesh);
  EXPECT_TRUE(report.passed()) << report.summary();
  EXPECT_EQ(report.boundary_loops, 0);
  for (const auto& b : mesh.edge_boundary) EXPECT_EQ(b, (std::array<int32_t, 3>{-1, -1, -1}));
  // The 2D .vtu keeps it a surface.
  const std::string vtu = temp_path("ico.vtu");
  write_vtu_2d(mesh, vtu);
  const SpaceMesh2D back = read_vtu_2d(vtu);
  EXPECT_EQ(back.space, "surface");
  EXPECT_EQ(back.triangles, mesh.triangles);
  EXPECT_TRUE(check_space_mesh_2d(back).passed());
  std::filesystem::remove(path);
  std::filesystem::remove(vtu);
}

TEST(Surface2D, OpenSurfaceEndsAtItsBoundary) {
  // The upper half of the icosphere (faces whose centroid has z > 0): a cap with one border. A
  // ray from the pole ends on the border, which lies in |z| < the edge length.
  TriangleSurface sphere = icosphere(3);
  TriangleSurface cap;
  cap.source = "cap";
  cap.vertices = sphere.vertices;
  for (const Tri& f : sphere.faces)
    if (sphere.vertices[f[0]][2] + sphere.vertices[f[1]][2] + sphere.vertices[f[2]][2] > 0)
      cap.faces.push_back(f);
  const SpaceMesh2D mesh = surface_space_2d(cap);
  EXPECT_LT(mesh.embedding.size(), sphere.vertices.size());  // the unused ones are dropped
  const Check2DReport report = check_space_mesh_2d(mesh);
  EXPECT_TRUE(report.passed()) << report.summary();
  EXPECT_EQ(report.boundary_loops, 1);
  const SurfaceWalker walker(mesh);
  const auto start = walker.locate_embedding({0.01, 0.02, 1});
  ASSERT_TRUE(start.has_value());
  const Ray2DHit hit = walker.trace_embedded(*start, {1, 0.3, 0}, 0, 10000);
  EXPECT_EQ(hit.status, Ray2DStatus::kBoundary);
  EXPECT_EQ(hit.boundary, 0);
  EXPECT_LT(std::abs(hit.embedding[2]), 0.2);
  // About a quarter of a great circle (the border is near the equator).
  EXPECT_NEAR(hit.length, M_PI / 2, 0.15);
}

TriangleSurface two_triangles() {
  TriangleSurface s;
  s.source = "pair.off";
  s.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.5, 1}};
  s.faces = {{0, 1, 2}, {2, 1, 3}};
  return s;
}

std::string refusal(const TriangleSurface& s) {
  try {
    surface_space_2d(s);
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(Surface2D, BadSurfacesAreRefusedNamingTheFile) {
  EXPECT_EQ(refusal(two_triangles()), "(accepted)");
  TriangleSurface fin = two_triangles();
  fin.faces.push_back({1, 2, 4});  // a third face on edge 1-2
  EXPECT_NE(refusal(fin).find("pair.off: the surface is non-manifold: faces 0, 1 and 2 share"),
            std::string::npos)
      << refusal(fin);
  TriangleSurface flipped = two_triangles();
  flipped.faces[1] = {1, 2, 3};
  EXPECT_NE(refusal(flipped).find("pair.off: faces 0 and 1 traverse their shared edge in the "
                                  "same sense"),
            std::string::npos)
      << refusal(flipped);
  TriangleSurface flat = two_triangles();
  flat.vertices[3] = {-1, 2, 0};  // on the line through 1 and 2
  EXPECT_NE(refusal(flat).find("pair.off: face 1 is degenerate (area"), std::string::npos)
      << refusal(flat);
  TriangleSurface repeated = two_triangles();
  repeated.faces[1] = {2, 1, 1};
  EXPECT_NE(refusal(repeated).find("pair.off: face 1 is degenerate (it repeats a vertex)"),
            std::string::npos)
      << refusal(repeated);
  TriangleSurface bowtie;
  bowtie.source = "bowtie.off";
  bowtie.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  bowtie.faces = {{0, 1, 2}, {0, 3, 4}};
  EXPECT_NE(refusal(bowtie).find("bowtie.off: not a 2D space (manifold): vertex 0 is "
                                 "non-manifold"),
            std::string::npos)
      << refusal(bowtie);
  TriangleSurface empty;
  empty.source = "empty.off";
  EXPECT_NE(refusal(empty).find("empty.off: the surface has no faces"), std::string::npos);
  EXPECT_THROW(read_surface(temp_path("missing.off")), Error);
}

}  // namespace
}  // namespace spacemesh
