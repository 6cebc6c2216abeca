// The viewer's logic without a window: the motion model (§4.7 acceleration and damping), script
// parsing and playing, the progressive-refinement state machine, and the viewer core on a small
// wormhole: a scripted forward move renders the view that navigation predicts for the distance
// moved, a re-mesh changes the picture and keeps the camera's chart position, a failing re-mesh
// keeps the old mesh, and the recorder writes the camera path; a scene's objects show in the view,
// while flying and after a re-mesh; the refined frame is supersampled (--samples), the preview
// not.
#include "spacemesh/viewer/viewer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "spacemesh/app/camera_path_file.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/tracer/render.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/error.h"
#include "spacemesh/viewer/motion.h"
#include "spacemesh/viewer/refinement.h"
#include "spacemesh/viewer/script.h"

namespace spacemesh::test {
namespace {

namespace fs = std::filesystem;
using namespace spacemesh::viewer;

constexpr double kDt = 1.0 / 30;

TEST(Motion, HeldKeyReachesTheTopSpeedAndReleasedCoastsToAStop) {
  MotionParams params;
  params.max_speed = 2;
  params.damping = 6;
  MotionModel motion(params);
  double covered = 0;
  for (int k = 0; k < 30; ++k) covered += motion.step({1, 0, 0}, kDt)[0];
  // v(t) = V (1 - e^{-kt}), x(t) = V t - V (1 - e^{-kt}) / k after t = 1 s.
  const double V = params.max_speed, k = params.damping;
  EXPECT_NEAR(motion.velocity()[0], V * (1 - std::exp(-k)), 1e-12);
  EXPECT_NEAR(covered, V - V * (1 - std::exp(-k)) / k, 1e-12);
  EXPECT_EQ(motion.velocity()[1], 0);
  EXPECT_EQ(motion.velocity()[2], 0);
  // Released: coasts v / k, then stops in finitely many steps.
  const double v = motion.velocity()[0];
  double coasted = 0;
  int steps = 0;
  while (motion.moving() && steps < 1000) {
    coasted += motion.step({}, kDt)[0];
    ++steps;
  }
  EXPECT_FALSE(motion.moving());
  EXPECT_LT(steps, 60);
  EXPECT_NEAR(coasted, v / k, params.stop_fraction * V / k + 1e-12);
  EXPECT_EQ(motion.step({}, kDt)[0], 0);
}

TEST(Motion, TheFrameRateDoesNotChangeTheFlight) {
  MotionModel coarse, fine;
  double a = 0, b = 0;
  for (int k = 0; k < 15; ++k) a += coarse.step({1, 0, 0}, 1.0 / 30)[0];
  for (int k = 0; k < 60; ++k) b += fine.step({1, 0, 0}, 1.0 / 120)[0];
  EXPECT_NEAR(a, b, 1e-12);
  EXPECT_NEAR(coarse.velocity()[0], fine.velocity()[0], 1e-12);
}

TEST(Motion, AxesAreIndependentAndInputIsClamped) {
  MotionModel a, b;
  const auto da = a.step({0, -5, 1}, kDt);
  const auto db = b.step({0, -1, 1}, kDt);
  EXPECT_EQ(da, db);
  EXPECT_LT(da[1], 0);
  EXPECT_GT(da[2], 0);
  EXPECT_EQ(da[0], 0);
}

TEST(Script, ParsesEveryCommand) {
  const auto commands = parse_script(
      "# a flight\nkey w 0.5\nturn yaw 30\nmouse 10 -4\nset fov 70\nset shade steps\n"
      "set-param r_out 8\nwait 0.1\nwait-refined\nscreenshot a.png\nscreenshot-window b.png\n"
      "record path.toml\nrecord stop\nquit\n",
      "s.txt", kDt);
  ASSERT_EQ(commands.size(), 13u);
  EXPECT_EQ(commands[0].op, ScriptOp::kKey);
  EXPECT_EQ(commands[0].ticks, 15);
  EXPECT_EQ(commands[0].line, 2);
  EXPECT_EQ(commands[1].op, ScriptOp::kTurn);
  EXPECT_EQ(commands[1].number, 30);
  EXPECT_EQ(commands[2].dy, -4);
  EXPECT_EQ(commands[4].value, "steps");
  EXPECT_EQ(commands[5].op, ScriptOp::kSetParam);
  EXPECT_EQ(commands[5].number, 8);
  EXPECT_EQ(commands[6].ticks, 3);
  EXPECT_EQ(commands[7].op, ScriptOp::kWaitRefined);
  EXPECT_EQ(commands[9].op, ScriptOp::kScreenshotWindow);
  EXPECT_EQ(commands[12].op, ScriptOp::kQuit);
}

void expect_script_error(const std::string& text, const std::string& expected) {
  try {
    parse_script(text, "s.txt", kDt);
    ADD_FAILURE() << "no error for " << text;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
}

TEST(Script, ErrorsNameTheLine) {
  expect_script_error("key w 1\n\njump 3\n", "s.txt:3: unknown command 'jump'");
  expect_script_error("key x 1\n", "s.txt:1: unknown key 'x'");
  expect_script_error("wait-refined\nkey w soon\n", "s.txt:2: seconds must be a finite number");
  expect_script_error("turn yaw\n", "s.txt:1: 'turn' takes yaw|pitch|roll DEGREES");
  expect_script_error("set colour red\n", "s.txt:1: unknown setting 'colour'");
  expect_script_error("wait -1\n", "s.txt:1: seconds must be >= 0");
  expect_script_error("set-param rs big\n", "s.txt:1: the value of rs must be a finite number");
}

TEST(Script, KeysHoldForTheirStepsAndWaitRefinedWaits) {
  ScriptPlayer player(parse_script("key w 0.1\nturn yaw 5\nwait-refined\nquit\n", "s", kDt));
  for (int k = 0; k < 3; ++k) {
    const auto tick = player.tick(kDt, true);
    EXPECT_EQ(tick.motion.forward, 1) << k;
    EXPECT_TRUE(tick.actions.empty());
    EXPECT_FALSE(tick.finished);
  }
  // The turn runs, and the wait-refined in the same step does not take the stale `settled`.
  auto tick = player.tick(kDt, true);
  EXPECT_EQ(tick.motion.forward, 0);
  ASSERT_EQ(tick.actions.size(), 1u);
  EXPECT_EQ(tick.actions[0].op, ScriptOp::kTurn);
  EXPECT_FALSE(player.tick(kDt, false).finished);
  EXPECT_FALSE(player.tick(kDt, false).finished);
  ASSERT_NE(player.current(), nullptr);
  EXPECT_EQ(player.current()->op, ScriptOp::kWaitRefined);
  EXPECT_TRUE(player.tick(kDt, true).finished);
}

TEST(Script, ArrowKeysTurnAtTheirRate) {
  ScriptPlayer player(parse_script("key left 0.1\nkey up 0.1\n", "s", kDt));
  double yaw = 0, pitch = 0;
  for (int k = 0; k < 6; ++k) {
    const auto tick = player.tick(kDt, true);
    EXPECT_EQ(tick.motion.forward, 0);
    yaw += tick.yaw;
    pitch += tick.pitch;
  }
  EXPECT_NEAR(yaw, -0.1 * kArrowTurnDegreesPerSecond, 1e-9);
  EXPECT_NEAR(pitch, 0.1 * kArrowTurnDegreesPerSecond, 1e-9);
  EXPECT_TRUE(player.tick(kDt, true).finished);
}

TEST(Refinement, PreviewWhileMovingFullOnceStill) {
  Refinement r;
  auto a = r.next(true);
  ASSERT_TRUE(a);
  EXPECT_FALSE(a->full);
  EXPECT_FALSE(r.next(true)) << "one frame in flight at a time";
  r.view_changed();  // moved while the preview rendered
  r.delivered(*a);
  EXPECT_FALSE(r.refined());
  auto b = r.next(true);
  ASSERT_TRUE(b);
  EXPECT_FALSE(b->full);
  EXPECT_EQ(b->version, r.version());
  r.delivered(*b);
  EXPECT_FALSE(r.next(true)) << "moving: the preview of the newest view is enough";
  auto c = r.next(false);
  ASSERT_TRUE(c);
  EXPECT_TRUE(c->full);
  EXPECT_FALSE(r.refined());
  r.delivered(*c);
  EXPECT_TRUE(r.refined());
  EXPECT_FALSE(r.next(false)) << "nothing left to do";
  r.view_changed();
  EXPECT_FALSE(r.refined());
  auto d = r.next(false);
  ASSERT_TRUE(d);
  EXPECT_FALSE(d->full) << "a new view shows its preview first";
  r.delivered(*d, false);  // a failed frame is not shown
  EXPECT_FALSE(r.refined());
}

// A coarse wormhole (12k tets), generated once per test process.
const SpaceSpec& small_wormhole_spec() {
  static const SpaceSpec spec = [] {
    SpaceSpec s = parse_spec_file(std::string(SPACEMESH_DATA_DIR) + "/spaces/wormhole.toml");
    s.parameters["r_out"] = 6;
    s.resolution.tolerance = 0.3;
    return s;
  }();
  return spec;
}
std::shared_ptr<const Space> small_wormhole() {
  static const std::shared_ptr<const Space> space =
      generate_space_for_viewer(small_wormhole_spec(), "small wormhole");
  return space;
}

ViewSettings small_settings() {
  ViewSettings s;
  s.width = 64;
  s.height = 40;
  s.fov_degrees = 70;
  s.geodesics = GeodesicModel::kFlat;
  s.device.kind = DeviceSpec::Kind::kCpu;
  return s;
}

// Sheet A, outside the throat, looking in towards it.
const ChartView kStart{{0, -4, 0.3}, {0, 1, 0}, {0, 0, 1}};

size_t differing_pixels(const RgbImage& a, const RgbImage& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  size_t n = 0;
  for (size_t i = 0; i + 2 < a.pixels.size() && i + 2 < b.pixels.size(); i += 3)
    if (a.pixels[i] != b.pixels[i] || a.pixels[i + 1] != b.pixels[i + 1] ||
        a.pixels[i + 2] != b.pixels[i + 2])
      ++n;
  return n;
}

size_t length_coloured_pixels(const RgbImage& image) {
  size_t n = 0;
  for (size_t i = 0; i + 2 < image.pixels.size(); i += 3)
    n += image.pixels[i] == kLengthColor[0] && image.pixels[i + 1] == kLengthColor[1] &&
         image.pixels[i + 2] == kLengthColor[2];
  return n;
}

// ViewSettings::max_length (spaceview --max-length) reaches every ray of the frame: from the
// start eye, 2.5 from the throat and about 2 inside the outer sphere r_out = 6, rays of length 0.5
// all end by length (the length colour everywhere); unbounded, none does.
TEST(Viewer, MaxLengthEndsEveryRayOfTheFrame) {
  ViewSettings bounded = small_settings();
  bounded.max_length = 0.5;
  Viewer view(small_wormhole(), bounded, kStart, {});
  ASSERT_TRUE(view.wait_settled(60));
  const RgbImage& image = *view.image();
  EXPECT_EQ(length_coloured_pixels(image), image.pixels.size() / 3);
  Viewer unbounded(small_wormhole(), small_settings(), kStart, {});
  ASSERT_TRUE(unbounded.wait_settled(60));
  EXPECT_EQ(length_coloured_pixels(*unbounded.image()), 0u);
}

TEST(Viewer, ScriptedForwardMoveShowsThePredictedView) {
  const auto space = small_wormhole();
  MotionParams motion;
  motion.max_speed = 1;
  Viewer view(space, small_settings(), kStart, motion);
  for (int k = 0; k < 15; ++k) view.step({1, 0, 0}, 0, 0, kDt);
  while (view.moving()) view.step({}, 0, 0, kDt);
  ASSERT_TRUE(view.wait_settled(60)) << view.render_error();
  ASSERT_TRUE(view.image_full());
  const double travelled = view.travelled();
  EXPECT_GT(travelled, 0.3);
  EXPECT_EQ(view.move_status(), "ok");
  // Sheet A at chart radius rho = 4 - travelled (on the y axis): areal r = rho (1 + 1/(4 rho))^2.
  ASSERT_TRUE(view.areal_radius());
  const double rho = std::sqrt(view.camera().eye[0] * view.camera().eye[0] +
                               view.camera().eye[1] * view.camera().eye[1] +
                               view.camera().eye[2] * view.camera().eye[2]);
  EXPECT_NEAR(*view.areal_radius(), rho * std::pow(1 + 1 / (4 * rho), 2), 0.05);

  // The prediction: one move of the whole distance from the start, as `spacetrace fly` does.
  const ViewSettings s = small_settings();
  const NavigationState start = navigation_state(space->mesh(), space->locator(), kStart, s.launch);
  MoveOptions options;
  options.distance = travelled;
  const MoveResult predicted = move(space->navigation(s.geodesics), start, options);
  ASSERT_EQ(predicted.status, MoveStatus::kOk);
  CameraSpec base;
  base.fov_degrees = s.fov_degrees;
  base.width = s.width;
  base.height = s.height;
  const CameraSpec camera =
      camera_spec(chart_view(space->mesh(), predicted.state, s.launch), s.launch, base);
  auto walker = make_cpu_walker(space->mesh(), Precision::kDouble, 1, s.geodesics);
  const RgbImage expected = render_view(*space, camera, *walker, s.shade, s.max_steps);
  EXPECT_EQ(differing_pixels(*view.image(), expected), 0u)
      << "piecewise flat moves end where one move does";
  // And the view has changed from the start's.
  Viewer still(space, small_settings(), kStart, motion);
  ASSERT_TRUE(still.wait_settled(60));
  EXPECT_GT(differing_pixels(*still.image(), expected), expected.pixels.size() / 3 / 20);
}

TEST(Viewer, SettingsChangeThePictureAndBadValuesAreRefused) {
  Viewer view(small_wormhole(), small_settings(), kStart, {});
  ASSERT_TRUE(view.wait_settled(60));
  const RgbImage checker = *view.image();
  view.set("shade", "steps");
  EXPECT_FALSE(view.settled());
  ASSERT_TRUE(view.wait_settled(60));
  EXPECT_GT(differing_pixels(checker, *view.image()), 0u);
  view.set("scale", "0.5");
  ASSERT_TRUE(view.wait_settled(60));
  EXPECT_EQ(view.image()->width, 32);
  EXPECT_THROW(view.set("fov", "190"), Error);
  EXPECT_THROW(view.set("shade", "plaid"), Error);
  EXPECT_THROW(view.set("scale", "0"), Error);
  EXPECT_EQ(view.settings().fov_degrees, 70);
}

// ViewSettings::samples (spaceview --samples): the refined frame is spacetrace render's
// supersampled frame (the tracer's trace_frame and shade_samples), pixel for pixel, and differs
// from the one-ray frame along the checker's edges; the preview before it is traced at one ray a
// pixel. Bad counts are refused and keep the old one.
TEST(Viewer, RefinedFrameIsSupersampledAndThePreviewIsNot) {
  const auto space = small_wormhole();
  ViewSettings settings = small_settings();
  settings.samples = 4;
  Viewer view(space, settings, kStart, {});
  auto walker = make_cpu_walker(space->mesh(), Precision::kDouble, 1, settings.geodesics);
  // The first frame of a new view is always its preview.
  const auto start = std::chrono::steady_clock::now();
  while (!view.image() && std::chrono::steady_clock::now() - start < std::chrono::seconds(60)) {
    view.pump();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(view.image()) << view.render_error();
  ASSERT_FALSE(view.image_full());
  EXPECT_EQ(view.image_samples(), 1);
  const CameraSpec preview = view.camera_spec_at(settings.scale * settings.preview_scale);
  EXPECT_EQ(differing_pixels(*view.image(), render_view(*space, preview, *walker, settings.shade,
                                                        settings.max_steps, 0, 1)),
            0u)
      << "the preview takes one ray a pixel";

  ASSERT_TRUE(view.wait_settled(60)) << view.render_error();
  const CameraSpec full = view.camera_spec_at(settings.scale);
  const RgbImage four =
      render_view(*space, full, *walker, settings.shade, settings.max_steps, 0, 4);
  const RgbImage one = render_view(*space, full, *walker, settings.shade, settings.max_steps, 0, 1);
  EXPECT_EQ(view.image_samples(), 4);
  EXPECT_EQ(differing_pixels(*view.image(), four), 0u);
  EXPECT_GT(differing_pixels(*view.image(), one), one.pixels.size() / 3 / 10)
      << "four rays a pixel soften the checker's edges";

  view.set("samples", "1");
  ASSERT_TRUE(view.wait_settled(60));
  EXPECT_EQ(differing_pixels(*view.image(), one), 0u);
  for (const char* bad : {"0", "1025", "2.5", "four", ""})
    EXPECT_THROW(view.set("samples", bad), Error) << bad;
  EXPECT_EQ(view.settings().samples, 1);
  try {
    view.set_samples(0);
    ADD_FAILURE() << "0 samples accepted";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "samples must be 1..1024 rays per pixel, got 0");
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
  }
}

// A sample count whose hits would not fit in memory at the full view size is refused before any
// frame is traced (4000x4000 at 1024 rays a pixel is about a terabyte), and the old count kept.
TEST(Viewer, SamplesBeyondTheMemoryBoundAreRefused) {
  ViewSettings settings = small_settings();
  settings.width = settings.height = 4000;
  settings.scale = 0.01;
  Viewer view(small_wormhole(), settings, kStart, {});
  try {
    view.set_samples(1024);
    ADD_FAILURE() << "a terabyte frame accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("4000x4000 frame of 1024 samples a pixel"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(view.settings().samples, 1);
}

TEST(Viewer, FlyingIntoTheMouthStopsAtTheBoundary) {
  MotionParams motion;
  motion.max_speed = 20;
  // Looking out, away from the throat: the mouth at r_out is the boundary.
  Viewer view(small_wormhole(), small_settings(), {{0, -4, 0.3}, {0, -1, 0}, {0, 0, 1}}, motion);
  for (int k = 0; k < 60 && view.move_status() == "ok"; ++k) view.step({1, 0, 0}, 0, 0, kDt);
  EXPECT_EQ(view.move_status(), "boundary");
  EXPECT_FALSE(view.moving()) << "the camera stops on the boundary";
}

TEST(Viewer, RemeshChangesThePictureAndKeepsTheChartPosition) {
  Viewer view(small_wormhole(), small_settings(), kStart, {});
  ASSERT_TRUE(view.wait_settled(60));
  const RgbImage before = *view.image();
  const Space* old_space = &view.space();
  const Vec3 eye = view.camera().eye;
  ASSERT_EQ(view.parameters().at("r_out"), 6);
  view.set_parameter("r_out", 5);
  EXPECT_TRUE(view.remeshing());
  EXPECT_EQ(view.parameters().at("r_out"), 5) << "the panel shows the value asked for";
  ASSERT_TRUE(view.wait_settled(120)) << view.remesh_error() << view.render_error();
  EXPECT_TRUE(view.remesh_error().empty()) << view.remesh_error();
  EXPECT_NE(&view.space(), old_space);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(view.camera().eye[k], eye[k], 1e-9);
  EXPECT_GT(differing_pixels(before, *view.image()), 0u) << "the nearer mouth shows";

  // A parameter the generator rejects keeps the current mesh and says why.
  const Space* current = &view.space();
  view.set_parameter("rs", -1);
  view.wait_settled(120);
  EXPECT_FALSE(view.remeshing());
  EXPECT_EQ(&view.space(), current);
  EXPECT_NE(view.remesh_error().find("re-mesh failed"), std::string::npos) << view.remesh_error();
  // A name the space does not take is refused at once.
  EXPECT_THROW(view.set_parameter("banana", 1), Error);
}

TEST(Viewer, MeshWithoutSpecHasNoParameters) {
  auto space = std::make_shared<const Space>(PackedMesh(small_wormhole()->mesh()), std::nullopt,
                                             "plain.bases");
  Viewer view(space, small_settings(), kStart, {});
  EXPECT_TRUE(view.parameters().empty());
  EXPECT_THROW(view.set_parameter("rs", 2), Error);
}

TEST(Viewer, RecordsTheCameraPath) {
  const fs::path path =
      fs::temp_directory_path() / ("viewer_path_" + std::to_string(getpid()) + ".toml");
  Viewer view(small_wormhole(), small_settings(), kStart, {});
  view.start_recording(path.string());
  for (int k = 0; k < 5; ++k) view.step({1, 0, 0}, 2, 0, kDt);
  EXPECT_EQ(view.recorded_keyframes(), 6u);
  view.stop_recording();
  // The file is a camera path `spacetrace animate --path` reads.
  const CameraPath recorded = app::read_camera_path(path.string());
  ASSERT_EQ(recorded.keyframes.size(), 6u);
  EXPECT_DOUBLE_EQ(recorded.keyframes[5].time - recorded.keyframes[0].time, 5 * kDt);
  EXPECT_EQ(recorded.mesh, "small wormhole");
  EXPECT_EQ(recorded.keyframes.back().view.eye, view.camera().eye);
  // A recording in which the camera stood still is still a path: the start camera at both ends.
  view.start_recording(path.string());
  view.stop_recording();
  const CameraPath still = app::read_camera_path(path.string());
  ASSERT_EQ(still.keyframes.size(), 2u);
  EXPECT_EQ(still.keyframes[0].view.eye, still.keyframes[1].view.eye);
  fs::remove(path);
}

// A red ball of chart radius `radius` at `center` (a scene's object, chart coordinates).
SceneObject red_ball(const Vec3& center, double radius) {
  SceneObject ball;
  ball.name = "ball";
  ball.shape = ObjectShape::kSphere;
  ball.center = center;
  ball.radius = radius;
  ball.color = {1, 0, 0};
  return ball;
}

bool is_red(const RgbImage& image, int x, int y) {
  const uint8_t* p = image.at(x, y);
  return p[0] >= 250 && p[1] <= 5 && p[2] <= 5;
}

// Pixels of the ball, lit at any angle (red, no green or blue).
size_t red_pixels(const RgbImage& image) {
  size_t n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const uint8_t* p = image.at(x, y);
      n += p[0] >= 60 && p[1] <= 5 && p[2] <= 5 ? 1 : 0;
    }
  return n;
}

// Flat space, the eye at x = -0.8 looking along +x at a red ball of radius 0.2 centred at
// x = 0.5: the centre pixel looks straight at the ball (the headlight's cos is 1 there, so the
// colour is the ball's own, sRGB 255, 0, 0). Without the object the same pixel sees the box's
// far wall. Moving forward, the ball fills more of the view (its angular radius grows from
// asin(0.2 / 1.3) towards asin(0.2 / d)).
TEST(Viewer, SceneObjectsShowInTheViewAndGrowAsTheCameraApproaches) {
  SpaceSpec spec = parse_spec_file(std::string(SPACEMESH_DATA_DIR) + "/spaces/flat.toml");
  spec.resolution.max_volume = 0.05;
  const auto with_ball =
      generate_space_for_viewer(spec, "flat with a ball", {red_ball({0.5, 0, 0}, 0.2)});
  const auto without = generate_space_for_viewer(spec, "flat");
  ASSERT_TRUE(with_ball->objects());
  EXPECT_FALSE(without->objects());
  ViewSettings s = small_settings();
  s.fov_degrees = 60;
  s.shade.kind = ShadeKind::kBoundary;
  const ChartView eye{{-0.8, 0, 0}, {1, 0, 0}, {0, 0, 1}};
  MotionParams motion;
  motion.max_speed = 1;
  Viewer plain(without, s, eye, motion);
  ASSERT_TRUE(plain.wait_settled(60)) << plain.render_error();
  EXPECT_FALSE(is_red(*plain.image(), 32, 20));
  EXPECT_EQ(red_pixels(*plain.image()), 0u);

  Viewer view(with_ball, s, eye, motion);
  ASSERT_TRUE(view.wait_settled(60)) << view.render_error();
  const RgbImage far = *view.image();
  EXPECT_TRUE(is_red(far, 32, 20));
  EXPECT_TRUE(is_red(far, 31, 19));
  EXPECT_FALSE(is_red(far, 0, 0)) << "the corners see the walls";
  // Flying towards the ball: the previews on the way show it too, and the settled view shows
  // more of it.
  bool preview_shows_ball = false;
  for (int k = 0; k < 10 || view.moving(); ++k) {
    view.step({k < 10 ? 1.0 : 0.0, 0, 0}, 0, 0, kDt);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (view.image() && !view.image_full())
      preview_shows_ball = preview_shows_ball || red_pixels(*view.image()) > 0;
  }
  ASSERT_TRUE(view.wait_settled(60)) << view.render_error();
  EXPECT_GT(view.travelled(), 0.1);
  EXPECT_EQ(view.move_status(), "ok");
  EXPECT_TRUE(preview_shows_ball);
  const RgbImage near = *view.image();
  EXPECT_TRUE(is_red(near, 32, 20));
  EXPECT_GT(red_pixels(near), red_pixels(far) * 3 / 2)
      << "far " << red_pixels(far) << ", near " << red_pixels(near);
}

// A re-mesh bins the scene's objects into the new mesh: the ball in front of the eye stays.
TEST(Viewer, RemeshKeepsTheScenesObjects) {
  const auto space = generate_space_for_viewer(small_wormhole_spec(), "wormhole with a ball",
                                               {red_ball({0, -3, 0.3}, 0.3)});
  Viewer view(space, small_settings(), kStart, {});
  ASSERT_TRUE(view.wait_settled(60)) << view.render_error();
  EXPECT_TRUE(is_red(*view.image(), 32, 20));
  view.set_parameter("r_out", 5);
  ASSERT_TRUE(view.wait_settled(120)) << view.remesh_error() << view.render_error();
  ASSERT_TRUE(view.remesh_error().empty()) << view.remesh_error();
  ASSERT_NE(&view.space(), space.get());
  ASSERT_TRUE(view.space().objects());
  EXPECT_EQ(view.space().objects()->objects.size(), 1u);
  EXPECT_TRUE(is_red(*view.image(), 32, 20));
}

}  // namespace
}  // namespace spacemesh::test
