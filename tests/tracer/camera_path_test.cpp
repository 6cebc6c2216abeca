// Camera paths: keyframe interpolation (through every keyframe, straight and uniform on evenly
// spaced collinear keyframes, slerped directions) and the TOML file (round trip, errors that name
// the line and key).
#include "spacemesh/tracer/camera_path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "spacemesh/app/camera_path_file.h"
#include "spacemesh/util/error.h"

namespace spacemesh::test {
namespace {

CameraKeyframe key(double time, Vec3 eye, Vec3 look, Vec3 up = {0, 0, 1}, double fov = 60) {
  CameraKeyframe k;
  k.time = time;
  k.view = {eye, look, up};
  k.fov_degrees = fov;
  return k;
}

double distance(const Vec3& a, const Vec3& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

std::string error_of(const std::string& text) {
  try {
    (void)app::parse_camera_path(text, "p.toml");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(KeyframeCamera, PassesThroughEveryKeyframe) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3, 3);
  std::vector<CameraKeyframe> keys;
  for (int i = 0; i < 6; ++i)
    keys.push_back(key(0.5 * i + (i % 2) * 0.1, {u(rng), u(rng), u(rng)},
                       {1 + 0.1 * u(rng), 0.2 * u(rng), 0.2 * u(rng)}, {0, 0, 1}, 40 + 10 * i));
  for (const CameraKeyframe& k : keys) {
    const CameraKeyframe at = keyframe_camera_at(keys, k.time);
    EXPECT_EQ(at.view.eye, k.view.eye) << "t = " << k.time;
    EXPECT_EQ(at.view.look, k.view.look);
    EXPECT_EQ(at.fov_degrees, k.fov_degrees);
    // And continuously so: just before and after, within the spline's slope.
    for (double dt : {-1e-9, 1e-9}) {
      if (k.time + dt < keys.front().time || k.time + dt > keys.back().time) continue;
      EXPECT_LT(distance(keyframe_camera_at(keys, k.time + dt).view.eye, k.view.eye), 1e-6);
    }
  }
  // Outside the span the ends hold.
  EXPECT_LT(distance(keyframe_camera_at(keys, -5).view.eye, keys.front().view.eye), 1e-12);
  EXPECT_LT(distance(keyframe_camera_at(keys, 99).view.eye, keys.back().view.eye), 1e-12);
}

TEST(KeyframeCamera, EvenlySpacedCollinearKeyframesGiveUniformStraightMotion) {
  std::vector<CameraKeyframe> keys;
  for (int i = 0; i < 4; ++i) keys.push_back(key(i, {1.0 + 2 * i, -1.0 * i, 0.5}, {1, 0, 0}));
  for (double t = 0; t <= 3; t += 0.125) {
    const CameraKeyframe at = keyframe_camera_at(keys, t);
    EXPECT_LT(distance(at.view.eye, {1 + 2 * t, -t, 0.5}), 1e-12) << "t = " << t;
  }
}

TEST(KeyframeCamera, DirectionsTurnAtConstantAngularRate) {
  const std::vector<CameraKeyframe> keys = {key(0, {0, 0, 0}, {2, 0, 0}),
                                            key(1, {1, 0, 0}, {0, 3, 0})};
  for (double s : {0.25, 0.5, 0.9}) {  // (at s = 0 and 1 the keyframes as given)
    const Vec3 look = keyframe_camera_at(keys, s).view.look;
    EXPECT_NEAR(look[0], std::cos(s * M_PI / 2), 1e-12);
    EXPECT_NEAR(look[1], std::sin(s * M_PI / 2), 1e-12);
    EXPECT_NEAR(look[2], 0, 1e-12);
  }
}

TEST(KeyframeCamera, RefusesOppositeLooksAndUnorderedTimes) {
  EXPECT_THROW(
      keyframe_camera_at({key(0, {0, 0, 0}, {1, 0, 0}), key(1, {1, 0, 0}, {-1, 0, 0})}, 0.5),
      Error);
  EXPECT_THROW(keyframe_camera_at({key(1, {0, 0, 0}, {1, 0, 0}), key(1, {1, 0, 0}, {1, 0, 0})}, 1),
               Error);
  EXPECT_THROW(keyframe_camera_at({key(0, {0, 0, 0}, {1, 0, 0})}, 0), Error);
}

TEST(CameraPathFile, RoundTripsKeyframesAndFlightsExactly) {
  CameraPath keys;
  keys.mesh = "dir/a \"quoted\" mesh.vtu";
  keys.keyframes = {key(0, {0.1, -7, 1.0 / 3}, {0, 1, 0}, {0, 0, 1}, 75.5),
                    key(2.5, {M_PI, -5, 0}, {-0.5, 1, 1e-17}, {0, 0.1, 1}, 90)};
  const CameraPath k2 = app::parse_camera_path(app::camera_path_toml(keys), "k.toml");
  ASSERT_EQ(k2.keyframes.size(), 2u);
  EXPECT_EQ(k2.mesh, keys.mesh);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(k2.keyframes[i].time, keys.keyframes[i].time);
    EXPECT_EQ(k2.keyframes[i].view.eye, keys.keyframes[i].view.eye);
    EXPECT_EQ(k2.keyframes[i].view.look, keys.keyframes[i].view.look);
    EXPECT_EQ(k2.keyframes[i].view.up, keys.keyframes[i].view.up);
    EXPECT_EQ(k2.keyframes[i].fov_degrees, keys.keyframes[i].fov_degrees);
  }
  CameraPath flight;
  flight.flight = GeodesicFlight{};
  flight.flight->start = {{0, -7, 0.25}, {0, 1, 0}, {0, 0, 1}};
  flight.flight->speed = 1.75;
  flight.flight->duration = 3;
  flight.flight->rates.yaw_degrees = 12.5;
  const CameraPath f2 = app::parse_camera_path(app::camera_path_toml(flight), "f.toml");
  ASSERT_TRUE(f2.flight);
  EXPECT_EQ(f2.flight->start.eye, flight.flight->start.eye);
  EXPECT_EQ(f2.flight->speed, 1.75);
  EXPECT_EQ(f2.flight->duration, 3);
  EXPECT_EQ(f2.flight->rates.yaw_degrees, 12.5);
  EXPECT_DOUBLE_EQ(f2.duration(), 3);
}

// The text written is a fixed point: writing what was read gives the same text (-0, integers).
TEST(CameraPathFile, WrittenTextIsStableUnderRereading) {
  const std::string text =
      "[[keyframe]]\ntime = -0.0\neye = [-0.0, 3, 1e-300]\nlook = [1, 0, 0]\n"
      "[[keyframe]]\ntime = 9007199254740993\neye = [0, 0, 0]\nlook = [1, 2, 3]\n";
  const std::string once = app::camera_path_toml(app::parse_camera_path(text, "t.toml"));
  EXPECT_EQ(app::camera_path_toml(app::parse_camera_path(once, "once.toml")), once);
}

TEST(CameraPathFile, ErrorsNameTheLineAndTheKey) {
  const std::string two = "[[keyframe]]\ntime = 0\neye = [0,0,0]\nlook = [1,0,0]\n";
  EXPECT_NE(error_of(two).find("at least two keyframes"), std::string::npos) << error_of(two);
  const std::string bad_eye = two + "\n[[keyframe]]\ntime = 1\neye = [0,0]\nlook = [1,0,0]\n";
  EXPECT_NE(error_of(bad_eye).find("p.toml:8: key 'keyframe[2].eye'"), std::string::npos)
      << error_of(bad_eye);
  const std::string early = two + "[[keyframe]]\ntime = -1\neye = [0,0,0]\nlook = [1,0,0]\n";
  EXPECT_NE(error_of(early).find("key 'keyframe[2].time': must be later"), std::string::npos)
      << error_of(early);
  const std::string typo =
      "[flight]\neye = [0,0,0]\nlook = [1,0,0]\nspeed = 1\nduration = 1\n"
      "yaw = 3\n";
  EXPECT_NE(error_of(typo).find("p.toml:6: key 'flight.yaw': unknown key"), std::string::npos)
      << error_of(typo);
  EXPECT_NE(error_of("[flight]\neye = [0,0,0]\nlook = [1,0,0]\nspeed = 1\nduration = 0\n")
                .find("flight.duration"),
            std::string::npos);
  EXPECT_NE(error_of("fov = 90\n").find("nothing to animate"), std::string::npos);
  EXPECT_NE(error_of("[flight\n").find("p.toml:1:"), std::string::npos) << error_of("[flight\n");
  EXPECT_NE(error_of(two + "[[keyframe]]\ntime = 1\neye = [0,0,0]\nlook = [1,0,0]\nfov = 200\n")
                .find("fov"),
            std::string::npos);
}

// The shipped examples parse (and stay meaningful: each is a flight or has several keyframes).
TEST(CameraPathFile, ShippedExamplesParse) {
  int count = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(SPACEMESH_DATA_DIR) + "/paths")) {
    const CameraPath path = app::read_camera_path(entry.path().string());
    EXPECT_GT(path.duration(), 0) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 2);
}

}  // namespace
}  // namespace spacemesh::test
