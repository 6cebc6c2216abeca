// Scene files: what parses, with every path resolved against the file's folder; the errors are
// rows of tests/bad_input (they name the file, the object and the key).
#include "spacemesh/io/scene_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "spacemesh/io/image_io.h"
#include "spacemesh/util/error.h"

namespace spacemesh {
namespace {

TEST(SceneFile, ReadsTheSpaceCameraSkyAndEveryShape) {
  const Scene scene = parse_scene_text(R"([space]
mesh = "meshes/box.vtu"
[camera]
eye = [0.0, -0.9, 0]
look = [0, 1, 0]
fov = 70
size = [32, 24]
[sky]
shade = "texture:sky.png"
[[objects]]
name = "ball"
shape = "sphere"
center = [0.5, 0.0, 0.0]   # chart coordinates
radius = 0.2
color = [1.0, 0.2, 0.2]
[[objects]]
name = "crate"
shape = "box"
center = [0.3, 0.0, 0.0]
size = [0.1, 0.2, 0.3]
rotation = [0.0, 0.0, 90.0]
[[objects]]
name = "corners"
shape = "box"
min = [-0.5, -0.5, -0.5]
max = [-0.4, -0.3, -0.2]
[[objects]]
name = "pole"
shape = "pole"
from = [0.0, 0.5, -1.0]
to = [0.0, 0.5, 1.0]
radius = 0.05
[[objects]]
name = "plate"
shape = "disc"
center = [0.0, 0.0, -0.5]
normal = [0.0, 0.0, 2.0]
radius = 0.4
)",
                                       "test.toml", "/scenes");
  EXPECT_EQ(scene.space_mesh, "/scenes/meshes/box.vtu");
  EXPECT_TRUE(scene.space_spec.empty());
  EXPECT_EQ(*scene.eye, (Vec3{0, -0.9, 0}));
  EXPECT_EQ(*scene.fov_degrees, 70);
  EXPECT_EQ(*scene.width, 32);
  EXPECT_EQ(*scene.height, 24);
  EXPECT_FALSE(scene.up.has_value());
  EXPECT_EQ(*scene.shade, "texture:/scenes/sky.png");
  ASSERT_EQ(scene.objects.size(), 5u);
  const SceneObject& ball = scene.objects[0];
  EXPECT_EQ(ball.name, "ball");
  EXPECT_EQ(ball.shape, ObjectShape::kSphere);
  EXPECT_EQ(ball.center, (Vec3{0.5, 0, 0}));
  EXPECT_EQ(ball.radius, 0.2);
  EXPECT_EQ(ball.color, (Vec3{1.0, 0.2, 0.2}));
  // Rotated a quarter turn about z: the box's own x axis is the chart's y.
  const SceneObject& crate = scene.objects[1];
  EXPECT_EQ(crate.half_size, (Vec3{0.05, 0.1, 0.15}));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(crate.axes[0][c], (Vec3{0, 1, 0})[c], 1e-15);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(crate.axes[1][c], (Vec3{-1, 0, 0})[c], 1e-15);
  const SceneObject& corners = scene.objects[2];
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(corners.center[c], (Vec3{-0.45, -0.4, -0.35})[c], 1e-15);
    EXPECT_NEAR(corners.half_size[c], (Vec3{0.05, 0.1, 0.15})[c], 1e-15);
  }
  EXPECT_EQ(scene.objects[3].shape, ObjectShape::kCylinder);  // a pole is a cylinder
  EXPECT_EQ(scene.objects[4].normal, (Vec3{0, 0, 1}));        // normalised
  EXPECT_EQ(scene.objects[4].color, (Vec3{0.8, 0.8, 0.8}));   // the default grey
}

TEST(SceneFile, ASpaceIsAMeshOrASpecNotBoth) {
  const Scene scene = parse_scene_text("[space]\nspec = \"../spaces/blackhole.toml\"\n",
                                       "test.toml", "/data/scenes");
  EXPECT_EQ(scene.space_spec, "/data/spaces/blackhole.toml");
  try {
    parse_scene_text("[space]\nspec = \"a.toml\"\nmesh = \"a.vtu\"\n", "test.toml", "");
    FAIL() << "both were accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("test.toml: space: key 'spec': a space is either"),
              std::string::npos)
        << e.what();
  }
}

// frame = "local" is read as such (the tracer places the object in its tet's frame); "chart" and
// no frame at all are today's chart objects. Every object records where it came from.
TEST(SceneFile, AnObjectsFrameIsChartUnlessItSaysLocal) {
  const Scene scene = parse_scene_text(R"([[objects]]
name = "plain"
shape = "sphere"
center = [0.1, 0.1, 0.1]
radius = 0.2
[[objects]]
name = "charted"
shape = "box"
frame = "chart"
center = [0.1, 0.1, 0.1]
size = [0.1, 0.1, 0.1]
[[objects]]
name = "metric"
shape = "sphere"
frame = "local"
center = [0.1, 0.2, 0.3]
radius = 0.05
)",
                                       "frames.toml", "");
  ASSERT_EQ(scene.objects.size(), 3u);
  EXPECT_EQ(scene.objects[0].frame, ObjectFrame::kChart);
  EXPECT_EQ(scene.objects[1].frame, ObjectFrame::kChart);
  EXPECT_EQ(scene.objects[2].frame, ObjectFrame::kLocal);
  EXPECT_EQ(scene.objects[2].radius, 0.05);
  EXPECT_EQ(scene.objects[2].origin, "frames.toml: objects[2] 'metric'");
}

TEST(SceneFile, AnUnknownFrameOrABadLocalObjectIsRefusedNamingTheKey) {
  auto message = [](const std::string& text) {
    try {
      parse_scene_text(text, "bad.toml", "");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("[[objects]]\nname = \"b\"\nshape = \"sphere\"\nframe = \"metric\"\n"
                    "center = [0, 0, 0]\nradius = 1\n"),
            "bad.toml: objects[0] 'b': key 'frame': unknown frame 'metric' (known: chart, local)");
  EXPECT_EQ(message("[[objects]]\nname = \"p\"\nshape = \"pole\"\nframe = \"local\"\n"
                    "from = [0, 0, 0]\nto = [0, 0, 1]\nradius = 1\n"),
            "bad.toml: objects[0] 'p': key 'from': a pole of frame = \"local\" takes center, axis "
            "and length (metric), not from and to");
  EXPECT_EQ(message("[[objects]]\nname = \"p\"\nshape = \"cylinder\"\nframe = \"local\"\n"
                    "center = [0, 0, 0]\naxis = [0, 0, 1]\nlength = 0.1\n"),
            "bad.toml: objects[0] 'p': key 'radius': missing (the cylinder's metric radius)");
  EXPECT_EQ(message("[[objects]]\nname = \"p\"\nshape = \"cylinder\"\nframe = \"local\"\n"
                    "center = [0, 0, 0]\naxis = [0, 0, 0]\nlength = 0.1\nradius = 1\n"),
            "bad.toml: objects[0] 'p': key 'axis': must not be the zero vector");
  EXPECT_EQ(message("[[objects]]\nname = \"p\"\nshape = \"cylinder\"\nframe = \"local\"\n"
                    "center = [0, 0, 0]\naxis = [0, 0, 1]\nlength = -1\nradius = 1\n"),
            "bad.toml: objects[0] 'p': key 'length': must be > 0, got -1");
  // A chart cylinder is still its two ends.
  EXPECT_NE(
      message("[[objects]]\nname = \"p\"\nshape = \"cylinder\"\n"
              "center = [0, 0, 0]\naxis = [0, 0, 1]\nlength = 1\nradius = 1\n")
          .find("bad.toml: objects[0] 'p': key 'axis': unknown key (allowed for a cylinder: "),
      std::string::npos);
  EXPECT_EQ(message("[[objects]]\nname = \"b\"\nshape = \"sphere\"\nframe = 1\n"
                    "center = [0, 0, 0]\nradius = 1\n"),
            "bad.toml: objects[0] 'b': key 'frame': must be a string, got an integer");
  EXPECT_EQ(message("[[objects]]\nname = \"c\"\nshape = \"box\"\nframe = \"local\"\n"
                    "min = [0, 0, 0]\nmax = [1, 1, 1]\n"),
            "bad.toml: objects[0] 'c': key 'min': a box of frame = \"local\" takes center and size "
            "(metric edge lengths), not min and max");
}

// A local pole is its centre, a metric axis and length (read as the offsets of its ends from the
// centre, scene.h) and a metric radius; a local disc keeps its keys, its normal in the tet frame.
TEST(SceneFile, ALocalPoleAndALocalDiscAreRead) {
  const Scene scene = parse_scene_text(R"([[objects]]
name = "pole"
shape = "pole"
frame = "local"
center = [0.1, 0.2, 0.3]
axis = [0, 3, 4]
length = 0.5
radius = 0.02
[[objects]]
name = "plate"
shape = "disc"
frame = "local"
center = [0.3, 0.2, 0.1]
normal = [0, 0, 2]
radius = 0.04
)",
                                       "local.toml", "");
  ASSERT_EQ(scene.objects.size(), 2u);
  const SceneObject& pole = scene.objects[0];
  EXPECT_EQ(pole.shape, ObjectShape::kCylinder);
  EXPECT_EQ(pole.frame, ObjectFrame::kLocal);
  EXPECT_EQ(pole.center, (Vec3{0.1, 0.2, 0.3}));
  EXPECT_NEAR(pole.from[1], -0.15, 1e-15);
  EXPECT_NEAR(pole.from[2], -0.2, 1e-15);
  EXPECT_NEAR(pole.to[1], 0.15, 1e-15);
  EXPECT_NEAR(pole.to[2], 0.2, 1e-15);
  EXPECT_EQ(pole.from[0], 0);
  EXPECT_EQ(pole.radius, 0.02);
  const SceneObject& plate = scene.objects[1];
  EXPECT_EQ(plate.shape, ObjectShape::kDisc);
  EXPECT_EQ(plate.frame, ObjectFrame::kLocal);
  EXPECT_EQ(plate.normal, (Vec3{0, 0, 1}));
  EXPECT_EQ(plate.radius, 0.04);
}

TEST(SceneFile, AnEmptySceneHasNoObjects) {
  EXPECT_TRUE(parse_scene_text("", "empty.toml", "").objects.empty());
}

// A mesh object: its surface read with OpenMesh, relative to the scene's folder, and placed in the
// chart: scaled, rotated like a box, then moved to its centre.
TEST(SceneFile, AMeshObjectIsReadAndPlacedInTheChart) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("scene_mesh_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "shapes");
  std::ofstream(dir / "shapes" / "tri.off") << "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                               "3 0 1 2\n3 1 0 3\n";
  const Scene scene = parse_scene_text(R"([[objects]]
name = "wedge"
shape = "mesh"
file = "shapes/tri.off"
center = [1.0, 0.0, 0.0]
scale = 2.0
rotation = [0.0, 0.0, 90.0]
color = [0.1, 0.2, 0.3]
[[objects]]
name = "squashed"
shape = "mesh"
file = "shapes/tri.off"
scale = [1.0, 3.0, 0.5]
)",
                                       "mesh.toml", dir.string());
  std::filesystem::remove_all(dir);
  ASSERT_EQ(scene.objects.size(), 2u);
  const SceneObject& o = scene.objects[0];
  EXPECT_EQ(o.shape, ObjectShape::kMesh);
  EXPECT_EQ(o.file, (dir / "shapes" / "tri.off").string());
  ASSERT_EQ(o.mesh_vertices.size(), 4u);
  ASSERT_EQ(o.mesh_faces.size(), 2u);
  const Vec3 expected[4] = {{1, 0, 0}, {1, 2, 0}, {-1, 0, 0}, {1, 0, 2}};
  for (int v = 0; v < 4; ++v)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(o.mesh_vertices[v][c], expected[v][c], 1e-12) << v;
  EXPECT_EQ(o.color, (Vec3{0.1, 0.2, 0.3}));
  const SceneObject& q = scene.objects[1];
  EXPECT_EQ(q.mesh_vertices[2], (Vec3{0, 3, 0}));
  EXPECT_EQ(q.mesh_vertices[3], (Vec3{0, 0, 0.5}));
}

// Checker and texture colours: the checker's size and second colour, the texture read (relative to
// the scene's folder) into the object; every shape takes them.
TEST(SceneFile, CheckerAndTextureObjectsAreRead) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("scene_pattern_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "maps");
  RgbImage image;
  image.width = 4;
  image.height = 2;
  image.pixels.assign(3 * 8, 0);
  image.at(3, 1)[0] = 200;
  write_png(image, (dir / "maps" / "two.png").string());
  const Scene scene = parse_scene_text(R"([[objects]]
name = "ball"
shape = "sphere"
center = [0.0, 0.0, 0.0]
radius = 1.0
color = [1.0, 0.0, 0.0]
checker = { size = 0.25, color2 = [0.0, 0.0, 1.0] }
[[objects]]
name = "crate"
shape = "box"
min = [0.0, 0.0, 0.0]
max = [1.0, 1.0, 1.0]
checker = { size = 2 }
[[objects]]
name = "globe"
shape = "disc"
center = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
radius = 1.0
texture = "maps/two.png"
)",
                                       "pattern.toml", dir.string());
  std::filesystem::remove_all(dir);
  ASSERT_EQ(scene.objects.size(), 3u);
  const SceneObject& ball = scene.objects[0];
  EXPECT_EQ(ball.pattern, SceneObject::Pattern::kChecker);
  EXPECT_EQ(ball.checker_size, 0.25);
  EXPECT_EQ(ball.checker_color2, (Vec3{0, 0, 1}));
  EXPECT_EQ(ball.color, (Vec3{1, 0, 0}));
  const SceneObject& crate = scene.objects[1];
  EXPECT_EQ(crate.pattern, SceneObject::Pattern::kChecker);
  EXPECT_EQ(crate.checker_size, 2.0);
  EXPECT_EQ(crate.checker_color2, (SceneObject{}.checker_color2));  // the default
  const SceneObject& globe = scene.objects[2];
  EXPECT_EQ(globe.pattern, SceneObject::Pattern::kTexture);
  EXPECT_EQ(globe.texture_file, (dir / "maps" / "two.png").string());
  ASSERT_TRUE(globe.texture);
  EXPECT_EQ(globe.texture->width, 4);
  EXPECT_EQ(globe.texture->height, 2);
  EXPECT_EQ(globe.texture->at(3, 1)[0], 200);
  EXPECT_EQ(globe.texture->at(2, 1)[0], 0);
  EXPECT_EQ(SceneObject{}.pattern, SceneObject::Pattern::kPlain);
}

// Every bad checker or texture names the file, the object and the key (the CLI rows of
// tests/bad_input check the exit status).
TEST(SceneFile, BadCheckersAndTexturesNameTheObjectAndKey) {
  const std::string head =
      "[[objects]]\nname = \"ball\"\nshape = \"sphere\"\n"
      "center = [0.0, 0.0, 0.0]\nradius = 1.0\n";
  const std::pair<std::string, std::string> cases[] = {
      {"checker = { size = -1 }", "key 'checker.size': must be > 0, got -1"},
      {"checker = { size = 0 }", "key 'checker.size': must be > 0, got 0"},
      {"checker = { size = nan }", "key 'checker.size': must be a finite number"},
      {"checker = { size = inf }", "key 'checker.size': must be a finite number"},
      {"checker = { size = \"big\" }", "key 'checker.size': must be a number, got a string"},
      {"checker = { color2 = [0.0, 0.0, 0.0] }", "key 'checker.size': missing"},
      {"checker = { size = 1, colour2 = [0.0, 0.0, 0.0] }",
       "key 'checker.colour2': unknown key (allowed in checker: color2, size)"},
      {"checker = { size = 1, color2 = [0.0, 2.0, 0.0] }",
       "key 'checker.color2': every channel must be in [0, 1], got 2"},
      {"checker = \"stripes\"", "key 'checker': must be a table { size = S, color2 = [r, g, b] }"},
      {"texture = \"no_such_map.png\"", "key 'texture': "},
      {"texture = 3", "key 'texture': must be a string, got an integer"},
      {"texture = \"\"", "key 'texture': must name an image file"},
      {"checker = { size = 1 }\ntexture = \"a.png\"",
       "key 'texture': an object takes either checker or texture, not both"},
      {"pattern = \"checker\"",
       "key 'pattern': unknown key (allowed for a sphere: center, checker, "
       "color, frame, name, radius, shape, texture)"},
  };
  for (const auto& [line, message] : cases) {
    try {
      parse_scene_text(head + line + "\n", "bad.toml", "/nonexistent_dir");
      ADD_FAILURE() << line << ": accepted";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("bad.toml: objects[0] 'ball': " + message, 0), 0u)
          << line << ": " << what;
      if (line.find("no_such_map") != std::string::npos) {
        EXPECT_NE(what.find("/nonexistent_dir/no_such_map.png: no such image file"),
                  std::string::npos)
            << what;
      }
    }
  }
}

}  // namespace
}  // namespace spacemesh
