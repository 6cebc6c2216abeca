// Surfaces: generators are closed and outward; the surfaces space meshes between surfaces read
// with OpenMesh; bad surfaces are reported with their offending faces before TetGen sees them.
#include "spacemesh/meshing/surface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "spacemesh/io/surface_io.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/util/error.h"

namespace spacemesh {
namespace {

double signed_volume(const TriangleSurface& s) {
  double v = 0;
  for (const Tri& f : s.faces) {
    const Vec3 &a = s.vertices[f[0]], &b = s.vertices[f[1]], &c = s.vertices[f[2]];
    v += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
          a[2] * (b[0] * c[1] - b[1] * c[0])) /
         6.0;
  }
  return v;
}

std::string temp_file(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("spacemesh_test_" + name)).string();
}

TEST(Surfaces, GeneratorsAreClosedAndOutward) {
  const TriangleSurface ico = make_icosphere(2.0, 2);
  EXPECT_TRUE(check_surface(ico).ok()) << check_surface(ico).describe();
  EXPECT_EQ(ico.faces.size(), 20u * 16u);
  EXPECT_GT(signed_volume(ico), 0.9 * 4.0 / 3.0 * M_PI * 8.0);
  const TriangleSurface box = make_box_surface({0, 0, 0}, {1, 2, 3}, 3);
  EXPECT_TRUE(check_surface(box).ok());
  EXPECT_NEAR(signed_volume(box), 6.0, 1e-12);
}

TEST(Surfaces, OpenSurfaceNamesBorderFaces) {
  TriangleSurface s = make_box_surface({0, 0, 0}, {1, 1, 1}, 1);
  s.faces.erase(s.faces.begin() + 4);
  const SurfaceReport r = check_surface(s);
  EXPECT_FALSE(r.closed);
  EXPECT_FALSE(r.border_faces.empty());
  EXPECT_NE(r.describe().find("open"), std::string::npos);
}

// An open cube with one flipped face is open and inconsistently oriented, not "non-manifold"
// (issue 12, item 13), and the flipped face leads the list.
TEST(Surfaces, FlippedFaceIsReportedAsInconsistentlyOriented) {
  TriangleSurface s = make_box_surface({0, 0, 0}, {1, 1, 1}, 1);
  s.faces.erase(s.faces.begin() + 4);
  std::swap(s.faces[7][1], s.faces[7][2]);
  const SurfaceReport r = check_surface(s);
  EXPECT_FALSE(r.closed);
  EXPECT_TRUE(r.manifold);
  EXPECT_FALSE(r.consistently_oriented);
  ASSERT_FALSE(r.misoriented_faces.empty());
  EXPECT_EQ(r.misoriented_faces[0], 7);
  const std::string text = r.describe();
  EXPECT_NE(text.find("open"), std::string::npos) << text;
  EXPECT_NE(text.find("inconsistently oriented"), std::string::npos) << text;
  EXPECT_EQ(text.find("non-manifold"), std::string::npos) << text;
  // Closed, with the flip alone, the same.
  TriangleSurface closed = make_box_surface({0, 0, 0}, {1, 1, 1}, 1);
  std::swap(closed.faces[3][0], closed.faces[3][1]);
  const SurfaceReport c = check_surface(closed);
  EXPECT_TRUE(c.closed);
  EXPECT_FALSE(c.ok());
  EXPECT_EQ(c.misoriented_faces.at(0), 3);
  EXPECT_EQ(c.describe().find("non-manifold"), std::string::npos) << c.describe();
}

TEST(Surfaces, SelfIntersectionNamesFacePairs) {
  TriangleSurface a = make_box_surface({0, 0, 0}, {1, 1, 1}, 1);
  const TriangleSurface b = make_box_surface({0.5, 0.5, 0.5}, {1.5, 1.5, 1.5}, 1);
  const auto offset = int32_t(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (Tri f : b.faces) a.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  const SurfaceReport r = check_surface(a);
  EXPECT_TRUE(r.self_intersecting);
  EXPECT_FALSE(r.intersecting_pairs.empty());
}

TEST(Surfaces, MeshesBetweenOuterAndInnerSurfacesReadByOpenMesh) {
  const std::string outer = temp_file("outer.off"), inner = temp_file("inner.obj");
  write_surface(make_box_surface({-2, -2, -2}, {2, 2, 2}, 2), outer);
  write_surface(make_icosphere(1.0, 2), inner);
  SpaceSpec spec;
  spec.space = "surfaces";
  spec.outer_surface = outer;
  spec.inner_surfaces = {inner};
  spec.w_expression = "0.1*x";
  size_t previous = 0;
  for (double max_volume : {0.2, 0.05}) {  // two resolutions
    spec.resolution.max_volume = max_volume;
    GenerateOptions options;
    options.quiet = true;
    const GenerateResult r = generate_space(spec, options, read_surface);
    EXPECT_TRUE(r.checks.passed()) << r.checks.summary();
    EXPECT_EQ(r.mesh.boundary_names, (std::vector<std::string>{"outer", "inner_1"}));
    EXPECT_GT(r.mesh.tets.size(), previous);
    previous = r.mesh.tets.size();
    double volume = 0;
    for (size_t t = 0; t < r.mesh.tets.size(); ++t) volume += chart_volume(r.mesh, int32_t(t));
    // The box minus the inscribed polyhedral sphere (level 2, a little under 4/3 pi).
    EXPECT_NEAR(volume, 64.0 - 4.0 / 3.0 * M_PI, 0.15);
    EXPECT_LT(volume, 64.0 - 3.9);
    for (const Vec4& e : r.mesh.embedding) EXPECT_NEAR(e[3], 0.1 * e[0], 1e-15);
  }
  std::filesystem::remove(outer);
  std::filesystem::remove(inner);
}

TEST(Surfaces, InnerSurfacePokingOutIsRejected) {
  const std::string outer = temp_file("outer2.off"), inner = temp_file("inner2.off");
  write_surface(make_box_surface({-1, -1, -1}, {1, 1, 1}, 1), outer);
  write_surface(make_icosphere(1.2, 1), inner);
  SpaceSpec spec;
  spec.space = "surfaces";
  spec.outer_surface = outer;
  spec.inner_surfaces = {inner};
  try {
    generate_space(spec, {}, read_surface);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(inner), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not strictly inside"), std::string::npos) << e.what();
  }
  std::filesystem::remove(outer);
  std::filesystem::remove(inner);
}

// Two holes that cross each other (or the same file given twice) used to reach TetGen, which
// crashed in its memory pool; they are refused first, naming both files.
TEST(Surfaces, CrossingOrRepeatedInnerSurfacesAreRejected) {
  const std::string outer = temp_file("outer3.off"), a = temp_file("inner3a.off"),
                    b = temp_file("inner3b.off");
  write_surface(make_box_surface({-3, -3, -3}, {3, 3, 3}, 2), outer);
  write_surface(make_icosphere(1.0, 2), a);
  TriangleSurface shifted = make_icosphere(1.0, 2);
  for (Vec3& p : shifted.vertices) p[0] += 0.8;
  write_surface(shifted, b);
  EXPECT_TRUE(surfaces_intersect(read_surface(a), read_surface(b)));
  EXPECT_TRUE(surfaces_intersect(read_surface(a), read_surface(a)));
  TriangleSurface apart = make_icosphere(0.5, 1);
  for (Vec3& p : apart.vertices) p[0] += 2.0;
  EXPECT_FALSE(surfaces_intersect(read_surface(a), apart));
  for (const std::vector<std::string>& inner :
       {std::vector<std::string>{a, b}, std::vector<std::string>{a, a}}) {
    SpaceSpec spec;
    spec.space = "surfaces";
    spec.outer_surface = outer;
    spec.inner_surfaces = inner;
    try {
      generate_space(spec, {}, read_surface);
      FAIL() << "crossing inner surfaces were meshed";
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(inner[0]), std::string::npos) << m;
      EXPECT_NE(m.find(inner[1]), std::string::npos) << m;
      EXPECT_NE(m.find("must not cross"), std::string::npos) << m;
    }
  }
  for (const std::string& f : {outer, a, b}) std::filesystem::remove(f);
}

TEST(Surfaces, OpenSurfaceFileIsReportedBeforeTetGen) {
  const std::string path = temp_file("open.off");
  TriangleSurface s = make_box_surface({0, 0, 0}, {1, 1, 1}, 1);
  s.faces.pop_back();
  write_surface(s, path);
  SpaceSpec spec;
  spec.space = "surfaces";
  spec.outer_surface = path;
  try {
    generate_space(spec, {}, read_surface);
    FAIL();
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("open"), std::string::npos) << m;
    EXPECT_NE(m.find("faces on its border"), std::string::npos) << m;
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace spacemesh
