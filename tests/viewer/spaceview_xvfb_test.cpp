// spaceview in a window, under Xvfb: a scripted forward move screenshots the view that
// `spacetrace fly` predicts for the same distance, as `spacetrace render` draws it; a live
// re-mesh changes the picture; --samples supersamples the still view as spacetrace render does;
// script errors at run time name the line; the window screenshot shows the panel; --scene draws the
// scene's objects, before and after a flight.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "spacemesh/io/image_io.h"
#include "spaceview_test_support.h"

namespace spacemesh::test {
namespace {

class SpaceviewXvfb : public SpaceviewFixture {
 protected:
  static CommandResult spaceview(const std::string& arguments) {
    return run_command(quoted(XVFB_RUN) + " -a -s '-screen 0 1280x800x24' " + quoted(SPACEVIEW) +
                       " " + arguments);
  }
};

std::string vec(const nlohmann::json& v) {
  std::ostringstream s;
  s.precision(17);
  s << v[0].get<double>() << "," << v[1].get<double>() << "," << v[2].get<double>();
  return s.str();
}

// The fraction of identical pixels between the viewer's screenshot after `moves` and the render
// of the camera that `spacetrace fly --forward D` predicts for the distance D the viewer moved.
double agreement(const std::string& geodesics, const std::string& name) {
  const std::string shot = SpaceviewFixture::file(name + "_view.png");
  const std::string s = SpaceviewFixture::script(
      name + ".txt", "key w 0.5\nwait-refined\nscreenshot " + shot + "\nquit\n");
  const std::string camera = " --eye 0,-4,0.3 --look 0,1,0 --up 0,0,1 --geodesics " + geodesics;
  CommandResult r =
      run_command(quoted(XVFB_RUN) + " -a -s '-screen 0 1280x800x24' " + quoted(SPACEVIEW) + " " +
                  quoted(SpaceviewFixture::mesh()) + camera +
                  " --fov 60 --size 96x54 --device cpu --script " + quoted(s));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return 0;
  const nlohmann::json viewed = nlohmann::json::parse(r.out);
  const double travelled = viewed["travelled"].get<double>();
  EXPECT_GT(travelled, 0.5);
  EXPECT_EQ(viewed["status"], "ok");

  std::ostringstream forward;
  forward.precision(17);
  forward << travelled;
  r = run_command(quoted(SPACETRACE) + " fly " + quoted(SpaceviewFixture::mesh()) + camera +
                  " --forward " + forward.str() + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json flown = nlohmann::json::parse(r.out);
  EXPECT_EQ(flown["tet"], viewed["tet"]);
  double eye_error = 0;
  for (int k = 0; k < 3; ++k)
    eye_error = std::max(eye_error,
                         std::abs(flown["eye"][k].get<double>() - viewed["eye"][k].get<double>()));
  std::cout << geodesics << ": the viewer's eye is " << eye_error << " from fly's\n";
  const std::string rendered = SpaceviewFixture::file(name + "_render.png");
  r = run_command(quoted(SPACETRACE) + " render " + quoted(SpaceviewFixture::mesh()) + " --eye " +
                  vec(flown["eye"]) + " --look " + vec(flown["look"]) + " --up " +
                  vec(flown["up"]) + " --geodesics " + geodesics +
                  " --fov 60 --size 96x54 --device cpu -o " + quoted(rendered));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const RgbImage a = read_image(shot), b = read_image(rendered);
  EXPECT_EQ(a.width, 96);
  EXPECT_EQ(b.width, 96);
  const double pixels = 96 * 54;
  return 1 - differing_pixels(a, b) / pixels;
}

TEST_F(SpaceviewXvfb, ScriptedFlightMatchesTheRenderOfTheFlyPrediction) {
  // Flat geodesics: the viewer's moves in pieces and fly's one move walk the same straight
  // segments, so the two views are the same picture.
  const double flat = agreement("flat", "flat");
  RecordProperty("flat_identical_pixels", std::to_string(flat));
  EXPECT_EQ(flat, 1.0);
  // Smooth geodesics: a flight in pieces differs from one flight by the model's accuracy, which
  // moves the eye by far less than a pixel's footprint.
  const double smooth = agreement("smooth", "smooth");
  RecordProperty("smooth_identical_pixels", std::to_string(smooth));
  std::cout << "identical pixels: flat " << flat << ", smooth " << smooth << "\n";
  EXPECT_GE(smooth, 0.9);
}

// --samples 4: the refined view is spacetrace render --samples 4 of the camera the screenshot
// prints, pixel for pixel (flat geodesics, CPU double, as in the test above), and differs from
// the one-ray view along the checker's edges; `set samples 1` in the script gives render's
// one-ray picture back.
TEST_F(SpaceviewXvfb, SamplesRefineTheStillViewAsSpacetraceRenderDoes) {
  const std::string four = file("samples_4.png"), one = file("samples_1.png");
  const std::string s =
      script("samples.txt", "wait-refined\nscreenshot " + four +
                                "\nset samples 1\nwait-refined\nscreenshot " + one + "\nquit\n");
  const std::string view = " --geodesics flat --fov 60 --size 96x54 --device cpu";
  CommandResult r = spaceview(quoted(mesh()) + " --eye 0,-4,0.3 --look 0,1,0 --up 0,0,1" + view +
                              " --samples 4 --script " + quoted(s));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json shown = nlohmann::json::parse(r.out.substr(0, r.out.find('\n')));
  const std::string camera =
      " --eye " + vec(shown["eye"]) + " --look " + vec(shown["look"]) + " --up " + vec(shown["up"]);
  const std::string render = quoted(SPACETRACE) + " render " + quoted(mesh()) + camera + view;
  r = run_command(render + " --samples 4 -o " + quoted(file("render_4.png")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_command(render + " -o " + quoted(file("render_1.png")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const RgbImage viewed4 = read_image(four), viewed1 = read_image(one);
  const RgbImage rendered4 = read_image(file("render_4.png"));
  const RgbImage rendered1 = read_image(file("render_1.png"));
  ASSERT_EQ(viewed4.width, 96);
  ASSERT_EQ(viewed4.height, 54);
  EXPECT_EQ(differing_pixels(viewed4, rendered4), 0u);
  EXPECT_EQ(differing_pixels(viewed1, rendered1), 0u);
  const size_t softened = differing_pixels(viewed4, viewed1);
  RecordProperty("pixels_changed_by_4_samples", std::to_string(softened));
  std::cout << "4 samples change " << softened << " of " << 96 * 54 << " pixels\n";
  EXPECT_GT(softened, 96u * 54 / 10);
}

TEST_F(SpaceviewXvfb, LiveRemeshChangesThePicture) {
  const std::string a = file("remesh_a.png"), b = file("remesh_b.png"), c = file("remesh_c.png");
  const std::string s =
      script("remesh.txt", "wait-refined\nscreenshot " + a +
                               "\nset-param r_out 5\nwait-refined\nscreenshot " + b +
                               "\nset-param rs -1\nwait-refined\n"
                               "screenshot " +
                               c + "\nquit\n");
  const CommandResult r = spaceview(quoted(mesh()) +
                                    " --eye 0,-4,0.3 --look 0,-1,0 --size 64x36 --device cpu "
                                    "--script " +
                                    quoted(s));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const RgbImage before = read_image(a), after = read_image(b), failed = read_image(c);
  EXPECT_GT(differing_pixels(before, after), 64u * 36 / 10) << "the mouth came nearer";
  EXPECT_EQ(differing_pixels(after, failed), 0u) << "a failing re-mesh keeps the mesh";
  EXPECT_NE(r.err.find("re-mesh failed"), std::string::npos) << r.err;
}

TEST_F(SpaceviewXvfb, RunTimeScriptErrorsNameTheLine) {
  const std::string s = script("runtime.txt", "wait-refined\nset fov 500\nquit\n");
  const CommandResult r = spaceview(quoted(mesh()) +
                                    " --eye 0,-4,0.3 --look 0,1,0 --size 32x18 "
                                    "--device cpu --script " +
                                    quoted(s));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("runtime.txt:2: fov must be between 0 and 180"), std::string::npos) << r.err;
}

TEST_F(SpaceviewXvfb, WindowScreenshotShowsViewAndPanel) {
  const std::string shot = file("window.png");
  const std::string s =
      script("window.txt", "wait-refined\nscreenshot-window " + shot + "\nquit\n");
  const CommandResult r = spaceview(quoted(mesh()) +
                                    " --eye 0,-4,0.3 --look 0,1,0 --size 320x180 "
                                    "--device cpu --script " +
                                    quoted(s));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const RgbImage window = read_image(shot);
  EXPECT_EQ(window.width, 320 + 340);
  EXPECT_EQ(window.height, 560);
}

bool red(const RgbImage& image, int x, int y) {
  const uint8_t* p = image.at(x, y);
  return p[0] >= 250 && p[1] <= 5 && p[2] <= 5;
}
// Pixels of the ball, lit at any angle (red, no green or blue).
size_t red_count(const RgbImage& image) {
  size_t n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const uint8_t* p = image.at(x, y);
      n += p[0] >= 60 && p[1] <= 5 && p[2] <= 5 ? 1 : 0;
    }
  return n;
}

// A scene (docs/scenes.md) with a red ball in flat space, its space a spec the viewer meshes and
// its camera looking at the ball: the centre pixel is the ball's colour (the headlight's cos is
// 1 there), and after flying forward the ball covers more pixels. The same view without the
// scene shows no red. The file's size and camera are used; the command line overrides them.
TEST_F(SpaceviewXvfb, SceneObjectsAreDrawnWhileFlying) {
  std::ofstream(file("flat.toml")) << "space = \"flat\"\n[resolution]\nmax_volume = 0.05\n";
  std::ofstream(file("ball_scene.toml")) << R"([space]
spec = "flat.toml"

[camera]
eye = [-0.8, 0.0, 0.0]
look = [1.0, 0.0, 0.0]
fov = 60
size = [48, 32]

[sky]
shade = "boundary"

[[objects]]
name = "ball"
shape = "sphere"
center = [0.5, 0.0, 0.0]
radius = 0.2
color = [1.0, 0.0, 0.0]
)";
  const std::string far = file("scene_far.png"), near = file("scene_near.png");
  const std::string s =
      script("scene.txt", "wait-refined\nscreenshot " + far +
                              "\nkey w 0.4\nwait-refined\nscreenshot " + near + "\nquit\n");
  CommandResult r = spaceview("--scene " + quoted(file("ball_scene.toml")) +
                              " --device cpu --speed 1 --script " + quoted(s));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("1 objects"), std::string::npos) << r.err;
  const RgbImage a = read_image(far), b = read_image(near);
  ASSERT_EQ(a.width, 48);
  ASSERT_EQ(a.height, 32);
  EXPECT_TRUE(red(a, 24, 16));
  EXPECT_FALSE(red(a, 0, 0));
  EXPECT_TRUE(red(b, 24, 16));
  EXPECT_GT(red_count(b), red_count(a) * 3 / 2) << red_count(a) << " then " << red_count(b);

  // Without the scene: the same space and camera, no ball.
  const std::string plain = file("scene_plain.png");
  r = spaceview(quoted(file("flat.toml")) +
                " --eye -0.8,0,0 --look 1,0,0 --fov 60 --size 48x32 --shade boundary "
                "--device cpu --script " +
                quoted(script("plain.txt", "wait-refined\nscreenshot " + plain + "\nquit\n")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(red_count(read_image(plain)), 0u);
}

}  // namespace
}  // namespace spacemesh::test
