// The panorama and fisheye cameras, stratified supersampling and the bilinear, rotatable sky maps:
// directions against the analytic projections in flat space, the projections against each other
// in curved space (both launch models), straight exits in flat space, convergence of the
// supersampled picture, texel blends against the analytic bilinear formula, and OpenCL against
// the CPU on a panorama frame.
#include <gtest/gtest.h>

#include <cmath>

#include "space_fixtures.h"
#include "spacemesh/tracer/backends.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/render.h"
#include "spacemesh/util/error.h"
#include "test_meshes.h"
#include "tracer_test_util.h"

namespace spacemesh::test {
namespace {

Vec3 normalized(const Vec3& v) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return {v[0] / n, v[1] / n, v[2] / n};
}
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot3(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec3 combine(double f, const Vec3& F, double r, const Vec3& R, double u, const Vec3& U) {
  return {f * F[0] + r * R[0] + u * U[0], f * F[1] + r * R[1] + u * U[1],
          f * F[2] + r * R[2] + u * U[2]};
}

// The unit chart direction of a ray in a flat (affine, isometric) mesh.
Vec3 chart_direction(const PackedMesh& mesh, const RayStart& ray) {
  const Vec3 a = chart_point(mesh, ray.base, ray.position);
  const Bary moved{ray.position[0] + ray.direction[0], ray.position[1] + ray.direction[1],
                   ray.position[2] + ray.direction[2]};
  const Vec3 b = chart_point(mesh, ray.base, moved);
  return normalized({b[0] - a[0], b[1] - a[1], b[2] - a[2]});
}

// Where the straight ray from `eye` along `d` leaves the box [-1, 1]^3.
Vec3 box_exit(const Vec3& eye, const Vec3& d) {
  double t = INFINITY;
  for (int c = 0; c < 3; ++c) {
    if (d[c] > 0) t = std::min(t, (1 - eye[c]) / d[c]);
    if (d[c] < 0) t = std::min(t, (-1 - eye[c]) / d[c]);
  }
  return {eye[0] + t * d[0], eye[1] + t * d[1], eye[2] + t * d[2]};
}

// The analytic camera frame in a flat chart: Gram-Schmidt of look and up, right = look x up.
struct Frame {
  Vec3 f, r, u;
};
Frame analytic_frame(const CameraSpec& spec) {
  Frame fr;
  fr.f = normalized(spec.look);
  const double uf = dot3(spec.up, fr.f);
  fr.u =
      normalized({spec.up[0] - uf * fr.f[0], spec.up[1] - uf * fr.f[1], spec.up[2] - uf * fr.f[2]});
  fr.r = cross(fr.f, fr.u);
  return fr;
}

class FlatGrid : public ::testing::Test {
 protected:
  FlatGrid() : mesh_(pack_bases(grid_mesh({-1, -1, -1}, {1, 1, 1}, {3, 3, 3}))), locator_(mesh_) {}
  CameraSpec spec(Projection projection, int width, int height, double fov = 90) const {
    CameraSpec s;
    s.eye = {0.3, -0.2, 0.1};
    s.look = {1, 0.2, -0.1};
    s.up = {0, 0.1, 1};
    s.projection = projection;
    s.fov_degrees = fov;
    s.width = width;
    s.height = height;
    return s;
  }
  PackedMesh mesh_;
  PointLocator locator_;
};

TEST_F(FlatGrid, PanoramaPixelsLookAlongTheirLongitudeAndLatitude) {
  const CameraSpec s = spec(Projection::kPanorama, 36, 18);
  const Camera camera(mesh_, locator_, s);
  const Frame fr = analytic_frame(s);
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const double lon = 2 * M_PI * ((x + 0.5) / s.width - 0.5);
      const double lat = M_PI * (0.5 - (y + 0.5) / s.height);
      const Vec3 expected = combine(std::cos(lat) * std::cos(lon), fr.f,
                                    std::cos(lat) * std::sin(lon), fr.r, std::sin(lat), fr.u);
      const Vec3 got = chart_direction(mesh_, camera.pixel_ray(x, y));
      ASSERT_LT(distance(got, expected), 1e-12) << "pixel " << x << "," << y;
    }
  // The image centre looks along look, the top edge straight up, the left and right edges back.
  EXPECT_LT(distance(chart_direction(mesh_, camera.image_ray(18, 9)), fr.f), 1e-12);
  EXPECT_LT(distance(chart_direction(mesh_, camera.image_ray(5, 0)), fr.u), 1e-12);
  const Vec3 back{-fr.f[0], -fr.f[1], -fr.f[2]};
  EXPECT_LT(distance(chart_direction(mesh_, camera.image_ray(0, 9)), back), 1e-12);
  EXPECT_LT(distance(chart_direction(mesh_, camera.image_ray(36, 9)), back), 1e-12);
}

TEST_F(FlatGrid, PanoramaCentrePixelIsThePinholeCentreRay) {
  const Camera panorama(mesh_, locator_, spec(Projection::kPanorama, 61, 31));
  const Camera pinhole(mesh_, locator_, spec(Projection::kPinhole, 61, 31, 70));
  const RayStart a = panorama.pixel_ray(30, 15), b = pinhole.pixel_ray(30, 15);
  EXPECT_EQ(a.base, b.base);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a.direction[c], b.direction[c], 1e-12);
}

TEST_F(FlatGrid, FisheyePixelAtRadiusRhoIsRhoTimesHalfTheFovFromLook) {
  for (double fov : {90.0, 200.0, 360.0}) {
    const CameraSpec s = spec(Projection::kFisheye, 50, 40, fov);
    const Camera camera(mesh_, locator_, s);
    const Frame fr = analytic_frame(s);
    int inside = 0;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) {
        const double dx = (x + 0.5 - 25) / 20, dy = (20 - (y + 0.5)) / 20;
        const double rho = std::sqrt(dx * dx + dy * dy);
        EXPECT_EQ(camera.sees(x + 0.5, y + 0.5), rho <= 1) << x << "," << y;
        if (rho > 1) continue;
        ++inside;
        const Vec3 d = chart_direction(mesh_, camera.pixel_ray(x, y));
        const double angle = std::acos(std::clamp(dot3(d, fr.f), -1.0, 1.0));
        ASSERT_NEAR(angle, rho * fov / 2 * M_PI / 180, 1e-7)
            << "fov " << fov << " " << x << "," << y;
        // And towards the pixel's own direction in the image (right = +x, up = -y).
        const double a = std::atan2(dot3(d, fr.u), dot3(d, fr.r));
        if (std::sin(angle) > 1e-6) {
          ASSERT_NEAR(std::remainder(a - std::atan2(dy, dx), 2 * M_PI), 0, 1e-9);
        }
      }
    EXPECT_GT(inside, 1200);  // pi/4 of a 40x40 square
  }
  // At 360 degrees the rim looks straight back.
  const CameraSpec s = spec(Projection::kFisheye, 40, 40, 360);
  const Camera camera(mesh_, locator_, s);
  const Frame fr = analytic_frame(s);
  const Vec3 back{-fr.f[0], -fr.f[1], -fr.f[2]};
  EXPECT_LT(distance(chart_direction(mesh_, camera.image_ray(40, 20)), back), 1e-12);
}

TEST_F(FlatGrid, PanoramaAndFisheyeExitsAreStraightLinesAndOutsideTheCircleIsBackground) {
  auto walker = make_cpu_walker(mesh_, Precision::kDouble, 2);
  for (const CameraSpec& s :
       {spec(Projection::kPanorama, 40, 20), spec(Projection::kFisheye, 30, 24, 300)}) {
    const Camera camera(mesh_, locator_, s);
    FrameOptions options;
    options.max_steps = 10000;
    const std::vector<RayHit> hits = trace_frame(camera, *walker, options);
    ASSERT_EQ(hits.size(), static_cast<size_t>(s.width) * s.height);
    size_t outside = 0;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) {
        const RayHit& hit = hits[static_cast<size_t>(y) * s.width + x];
        if (!camera.sees(x + 0.5, y + 0.5)) {
          EXPECT_EQ(hit.status, RayStatus::kOutside);
          ++outside;
          continue;
        }
        ASSERT_EQ(hit.status, RayStatus::kBoundary) << x << "," << y;
        const Vec3 expected = box_exit(s.eye, chart_direction(mesh_, camera.pixel_ray(x, y)));
        const Vec3 got = chart_point(mesh_, hit.base, hit.position);
        ASSERT_LT(distance(got, expected), 1e-9)
            << projection_name(s.projection) << " " << x << "," << y;
        EXPECT_NEAR(hit.length, distance(s.eye, expected), 1e-9);
      }
    if (s.projection == Projection::kFisheye) {
      EXPECT_GT(outside, 100u);
      const RgbImage image = shade_hits(mesh_, hits, s.width, s.height, ShadeSpec{});
      EXPECT_EQ(std::vector<uint8_t>(image.at(0, 0), image.at(0, 0) + 3),
                std::vector<uint8_t>(kBackgroundColor, kBackgroundColor + 3));
    } else {
      EXPECT_EQ(outside, 0u);
    }
  }
}

TEST_F(FlatGrid, WideFovIsAFisheyeMatterAndBadNamesAreUsageErrors) {
  EXPECT_THROW(Camera(mesh_, locator_, spec(Projection::kPinhole, 8, 8, 180)), Error);
  EXPECT_NO_THROW(Camera(mesh_, locator_, spec(Projection::kFisheye, 8, 8, 360)));
  EXPECT_NO_THROW(Camera(mesh_, locator_, spec(Projection::kPanorama, 8, 8, 500)));  // unused
  for (double fov : {0.0, -5.0, 360.5, std::nan("")}) {
    try {
      Camera(mesh_, locator_, spec(Projection::kFisheye, 8, 8, fov));
      FAIL() << "fisheye accepted fov " << fov;
    } catch (const Error& e) {
      EXPECT_EQ(e.exit_code(), 2);
      EXPECT_EQ(std::string(e.what()).rfind("fov must be", 0), 0u) << e.what();
    }
  }
  EXPECT_EQ(parse_projection("panorama", "camera"), Projection::kPanorama);
  EXPECT_EQ(parse_projection("fisheye", "camera"), Projection::kFisheye);
  EXPECT_EQ(parse_projection("pinhole", "camera"), Projection::kPinhole);
  try {
    parse_projection("orthographic", "camera");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
    EXPECT_STREQ(e.what(), "camera must be pinhole, panorama or fisheye, not 'orthographic'");
  }
}

// In curved space there is no analytic direction, but the projections must agree with one
// another: each is a unit vector in the eye tet's metric along a F + b R + c U, so a panorama or
// fisheye image point equals the pinhole image point that looks the same way (up to rounding),
// for both launch models.
TEST(CameraProjections, AgreeWithThePinholeInCurvedSpaceForBothLaunchModels) {
  const PackedMesh& mesh = blackhole_mesh();
  const PointLocator locator(mesh);
  ASSERT_TRUE(has_vertex_jacobians(mesh));
  for (LaunchModel launch : {LaunchModel::kAffine, LaunchModel::kSmooth}) {
    CameraSpec s;
    s.eye = {0.4, -6.1, 0.7};
    s.look = {0.1, 1, 0.05};
    s.up = {0, 0.1, 1};
    s.launch = launch;
    s.width = 80;
    s.height = 40;
    s.fov_degrees = 90;  // tan(fov/2) = 1 for the pinhole
    const Camera pinhole(mesh, locator, s);
    ASSERT_EQ(pinhole.launch(), launch);
    auto pinhole_ray = [&](double sx, double sy) {  // the pinhole looking along F + sx R + sy U
      return pinhole.image_ray((sx + 1) * s.width / 2,
                               (1 - sy * s.width / s.height) * s.height / 2);
    };
    auto expect_same = [&](const RayStart& a, const RayStart& b, const std::string& what) {
      ASSERT_EQ(a.base, b.base);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(a.direction[c], b.direction[c], 1e-12) << what;
    };
    s.projection = Projection::kPanorama;
    const Camera panorama(mesh, locator, s);
    for (double lon : {-40.0, -10.0, 0.0, 25.0, 44.0})
      for (double lat : {-30.0, 0.0, 12.0, 40.0}) {
        const double lo = lon * M_PI / 180, la = lat * M_PI / 180;
        expect_same(
            panorama.image_ray((lo / (2 * M_PI) + 0.5) * s.width, (0.5 - la / M_PI) * s.height),
            pinhole_ray(std::tan(lo), std::tan(la) / std::cos(lo)),
            "panorama " + std::to_string(lon) + "," + std::to_string(lat));
      }
    s.projection = Projection::kFisheye;
    s.fov_degrees = 160;
    const Camera fisheye(mesh, locator, s);
    for (double rho : {0.0, 0.2, 0.5})
      for (double a : {0.0, 1.0, 2.5, -2.0}) {
        const double angle = rho * 80 * M_PI / 180;
        const double half = 0.5 * std::min(s.width, s.height);
        expect_same(fisheye.image_ray(s.width / 2.0 + rho * half * std::cos(a),
                                      s.height / 2.0 - rho * half * std::sin(a)),
                    pinhole_ray(std::tan(angle) * std::cos(a), std::tan(angle) * std::sin(a)),
                    "fisheye " + std::to_string(rho) + "," + std::to_string(a));
      }
  }
}

TEST(Supersampling, SampleOffsetsAreStratifiedGrids) {
  EXPECT_EQ(sample_offset(1, 0), (std::array<double, 2>{0.5, 0.5}));
  std::vector<std::array<double, 2>> four;
  for (int s = 0; s < 4; ++s) four.push_back(sample_offset(4, s));
  EXPECT_EQ(four, (std::vector<std::array<double, 2>>{
                      {0.25, 0.25}, {0.75, 0.25}, {0.25, 0.75}, {0.75, 0.75}}));
  // 6 = 2 rows x 3 columns; 7 (prime) = 1 x 7.
  EXPECT_EQ(sample_offset(6, 4), (std::array<double, 2>{0.5, 0.75}));
  EXPECT_EQ(sample_offset(7, 3), (std::array<double, 2>{0.5, 0.5}));
  EXPECT_DOUBLE_EQ(sample_offset(16, 15)[0], 0.875);
}

TEST_F(FlatGrid, SupersamplingConvergesAndOneSampleIsTheUnsampledRender) {
  const CameraSpec s = spec(Projection::kPinhole, 48, 32, 100);
  const Camera camera(mesh_, locator_, s);
  auto walker = make_cpu_walker(mesh_, Precision::kDouble, 2);
  auto render = [&](int samples) {
    FrameOptions options;
    options.max_steps = 10000;
    options.samples = samples;
    const std::vector<RayHit> hits = trace_frame(camera, *walker, options);
    EXPECT_EQ(hits.size(), static_cast<size_t>(s.width) * s.height * samples);
    return shade_samples(mesh_, hits, s.width, s.height, samples, ShadeSpec{});
  };
  // One sample: the picture of one centre ray per pixel, byte for byte.
  const RgbImage plain =
      shade_hits(mesh_, walker->walk(camera.all_rays(), 10000), s.width, s.height, ShadeSpec{});
  EXPECT_EQ(render(1).pixels, plain.pixels);

  const RgbImage reference = render(64);
  auto mean_difference = [&](const RgbImage& image) {
    double sum = 0;
    for (size_t n = 0; n < image.pixels.size(); ++n)
      sum += std::abs(static_cast<int>(image.pixels[n]) - static_cast<int>(reference.pixels[n]));
    return sum / image.pixels.size();
  };
  const double e1 = mean_difference(plain), e4 = mean_difference(render(4)),
               e16 = mean_difference(render(16));
  std::printf("mean |difference| from 64 samples: 1 -> %.3f, 4 -> %.3f, 16 -> %.3f\n", e1, e4, e16);
  EXPECT_GT(e1, 1.0) << "the view must have edges for the test to mean much";
  EXPECT_LT(e4, 0.7 * e1);
  EXPECT_LT(e16, 0.6 * e4);
}

TEST_F(FlatGrid, SamplesArePixelMajorAndWalkTheirStrata) {
  const CameraSpec s = spec(Projection::kFisheye, 19, 11, 250);
  const Camera camera(mesh_, locator_, s);
  auto walker = make_cpu_walker(mesh_, Precision::kDouble, 2);
  FrameOptions options;
  options.max_steps = 10000;
  options.samples = 6;
  options.chunk_rays = 64 * 6;  // several chunks
  const std::vector<RayHit> hits = trace_frame(camera, *walker, options);
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x)
      for (int k = 0; k < 6; ++k) {
        const std::array<double, 2> o = sample_offset(6, k);
        const RayHit& hit = hits[(static_cast<size_t>(y) * s.width + x) * 6 + k];
        if (!camera.sees(x + o[0], y + o[1])) {
          EXPECT_EQ(hit.status, RayStatus::kOutside);
          continue;
        }
        const RayHit expected = walker->walk({camera.image_ray(x + o[0], y + o[1])}, 10000)[0];
        ASSERT_EQ(hit.base, expected.base) << x << "," << y << " sample " << k;
        ASSERT_EQ(hit.position, expected.position);
      }
  options.samples = 0;
  EXPECT_THROW(trace_frame(camera, *walker, options), Error);
  options.samples = kMaxSamples + 1;
  EXPECT_THROW(trace_frame(camera, *walker, options), Error);
}

TEST(Supersampling, AveragesInLinearLightAndTheMemoryBoundCountsSamples) {
  const PackedMesh mesh = pack_bases(grid_mesh({-1, -1, -1}, {1, 1, 1}, {1, 1, 1}));
  RayHit black, white;
  black.status = RayStatus::kOutside;  // kBackgroundColor, black
  white.status = RayStatus::kMaxSteps;
  white.base = 0;  // kMaxStepsColor: 255, 0, 255
  const RgbImage image = shade_samples(mesh, {black, white}, 1, 1, 2, ShadeSpec{});
  const auto half = static_cast<uint8_t>(std::lround(255 * linear_to_srgb(0.5)));  // 188
  EXPECT_EQ(image.pixels, (std::vector<uint8_t>{half, 0, half}));
  EXPECT_NEAR(srgb_to_linear(0.5), 0.214041, 1e-6);
  for (double v : {0.0, 0.01, 0.3, 0.77, 1.0})
    EXPECT_NEAR(linear_to_srgb(srgb_to_linear(v)), v, 1e-12);
  EXPECT_THROW(shade_samples(mesh, {black, white}, 1, 1, 3, ShadeSpec{}), Error);

  const double one = frame_memory_bytes(1000, 1000),
               sixteen = frame_memory_bytes(1000, 1000, 0, 16);
  EXPECT_GT(sixteen - one, 15e6 * sizeof(RayHit));
}

// A 2x2 sky: texel centres at phi = -pi/2, +pi/2 (columns) and theta = pi/4, 3pi/4 (rows).
TEST(SkyMap, BilinearSamplingIsTheAnalyticBlendInLinearLight) {
  RgbImage sky;
  sky.width = 2;
  sky.height = 2;
  sky.pixels = {0,   0, 0, 255, 255, 255,   // top: black, white
                200, 0, 0, 0,   0,   120};  // bottom: red, dark blue
  auto lin = [](int code) { return srgb_to_linear(code / 255.0); };
  auto expect_blend = [&](double theta, double phi, double wu, double wv, const std::string& what) {
    // wu: weight of the right column (wrapping), wv: weight of the bottom row.
    const std::array<double, 3> got = sample_equirectangular(sky, theta, phi);
    for (int c = 0; c < 3; ++c) {
      const double top = (1 - wu) * lin(sky.pixels[c]) + wu * lin(sky.pixels[3 + c]);
      const double bottom = (1 - wu) * lin(sky.pixels[6 + c]) + wu * lin(sky.pixels[9 + c]);
      EXPECT_NEAR(got[c], linear_to_srgb((1 - wv) * top + wv * bottom), 1e-12) << what << " " << c;
    }
  };
  expect_blend(M_PI / 4, -M_PI / 2, 0, 0, "a texel centre");
  expect_blend(3 * M_PI / 4, M_PI / 2, 1, 1, "the other texel centre");
  expect_blend(M_PI / 2, 0, 0.5, 0.5, "the middle");
  expect_blend(M_PI / 4, -M_PI / 4, 0.25, 0, "a quarter along the top row");
  expect_blend(M_PI / 2, -M_PI / 2, 0, 0.5, "half way down the left column");
  expect_blend(M_PI * 0.625, -M_PI / 2, 0, 0.75, "three quarters down the left column");
  // Past the right column's centre the blend wraps to the left column (its centre again at
  // 3 pi / 2): half way at phi = pi, a quarter of the way on either side.
  expect_blend(M_PI / 4, M_PI, 0.5, 0, "on the seam");
  expect_blend(M_PI / 4, M_PI * 0.75, 0.75, 0, "before the seam");
  expect_blend(M_PI / 4, -M_PI * 0.75, 0.25, 0, "after the seam");
  // Clamped at the poles: only the first or last row.
  expect_blend(0, -M_PI / 2, 0, 0, "the north pole");
  expect_blend(M_PI, M_PI / 2, 1, 1, "the south pole");
}

// A marker texel on a black 8x4 sky, seen on the boundary of the box around its centre.
class SkyRotation : public ::testing::Test {
 protected:
  SkyRotation()
      : mesh_(pack_bases(grid_mesh({-1, -1, -1}, {1, 1, 1}, {2, 2, 2}))), locator_(mesh_) {
    sky_.width = 8;
    sky_.height = 4;
    sky_.pixels.assign(8 * 4 * 3, 0);
    for (int c = 0; c < 3; ++c) sky_.at(1, 1)[c] = 255;
  }
  // The shade of the boundary point in the direction of texel (i, j)'s centre.
  int brightness(int i, int j, const std::array<double, 3>& yaw_pitch_roll) const {
    const double phi = (i + 0.5) / 8 * 2 * M_PI - M_PI, theta = (j + 0.5) / 4 * M_PI;
    const Vec3 centre = boundary_centres(mesh_).at(0);
    const Vec3 d{std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
    const Vec3 p = box_exit(centre, d);
    const auto where = locator_.locate(p);
    EXPECT_TRUE(where);
    RayHit hit;
    hit.status = RayStatus::kBoundary;
    hit.base = where->tet * kBasesPerTet + kStartSlot;
    hit.position = weights_to_slot(where->weights, kStartSlot);
    hit.boundary_id = 0;
    ShadeSpec shade;
    shade.kind = ShadeKind::kTexture;
    shade.texture = sky_;
    shade.sky_yaw_pitch_roll_degrees = yaw_pitch_roll;
    return shade_hits(mesh_, {hit}, 1, 1, shade).pixels[0];
  }
  PackedMesh mesh_;
  PointLocator locator_;
  RgbImage sky_;
};

TEST_F(SkyRotation, TurnsAboutUpAndAFullTurnIsTheIdentity) {
  EXPECT_EQ(brightness(1, 1, {0, 0, 0}), 255);
  EXPECT_EQ(brightness(5, 1, {0, 0, 0}), 0);
  EXPECT_GE(brightness(1, 1, {360, 0, 0}), 254);
  EXPECT_GE(brightness(1, 1, {0, 360, 360}), 254);
  // Half a turn moves the marker by half the width; a quarter (what was along +x goes to +y,
  // phi grows) by a quarter.
  EXPECT_GE(brightness(5, 1, {180, 0, 0}), 254);
  EXPECT_LE(brightness(1, 1, {180, 0, 0}), 1);
  EXPECT_GE(brightness(3, 1, {90, 0, 0}), 254);
  // A pitch of 180 about +y takes (theta, phi) to (pi - theta, pi - phi): texel (1, 1) to (2, 2).
  EXPECT_GE(brightness(2, 2, {0, 180, 0}), 254);
}

TEST_F(SkyRotation, EachBoundaryHasItsOwnImageAndTheRestTheCheckerOrTheDefault) {
  const Vec3 centre = boundary_centres(mesh_).at(0);
  const auto where = locator_.locate(box_exit(centre, normalized({0.3, 0.2, 0.1})));
  ASSERT_TRUE(where);
  RayHit hit;
  hit.status = RayStatus::kBoundary;
  hit.base = where->tet * kBasesPerTet + kStartSlot;
  hit.position = weights_to_slot(where->weights, kStartSlot);
  hit.boundary_id = 0;
  RgbImage red;
  red.width = red.height = 1;
  red.pixels = {255, 0, 0};
  ShadeSpec shade;
  shade.kind = ShadeKind::kTexture;
  shade.boundary_textures[0] = red;
  EXPECT_EQ(shade_hits(mesh_, {hit}, 1, 1, shade).pixels, (std::vector<uint8_t>{255, 0, 0}));
  // Only boundary 1 has an image and there is no default: boundary 0 gets the checker.
  shade.boundary_textures.clear();
  shade.boundary_textures[1] = red;
  const std::vector<uint8_t> fallback = shade_hits(mesh_, {hit}, 1, 1, shade).pixels;
  uint8_t own[3];
  checker_colour(0, chart_point(mesh_, hit.base, hit.position), centre, own);
  EXPECT_EQ(fallback, std::vector<uint8_t>(own, own + 3));
  shade.texture = sky_;  // the default for boundary 0
  EXPECT_EQ(shade_hits(mesh_, {hit}, 1, 1, shade).pixels, std::vector<uint8_t>(3, 0));
}

#if SPACEMESH_TEST_OPENCL_BUILT
TEST(CameraProjections, OpenClPanoramaFrameMatchesTheCpu) {
  if (list_opencl_devices().empty()) GTEST_SKIP() << "no OpenCL platform on this machine";
  const PackedMesh& mesh = blackhole_mesh();
  const PointLocator locator(mesh);
  CameraSpec s;
  s.eye = {0, -7, 0};
  s.look = {0, 1, 0};
  s.projection = Projection::kPanorama;
  s.width = 96;
  s.height = 48;
  const Camera camera(mesh, locator, s);
  FrameOptions options;
  options.max_steps = 20000;
  options.samples = 2;
  const auto device = make_opencl_walker(mesh, 0, 0, Precision::kFloat);
  const auto host = make_cpu_walker(mesh, Precision::kFloat);
  const std::vector<RayHit> a = trace_frame(camera, *device, options);
  const std::vector<RayHit> b = trace_frame(camera, *host, options);
  ASSERT_EQ(a.size(), b.size());
  size_t far = 0, mismatched = 0;
  for (size_t n = 0; n < a.size(); ++n) {
    if (a[n].status != b[n].status) {
      ++mismatched;
      continue;
    }
    if (a[n].status != RayStatus::kBoundary) continue;
    EXPECT_EQ(a[n].boundary_id, b[n].boundary_id);
    if (distance(embedding_point(mesh, a[n].base, a[n].position),
                 embedding_point(mesh, b[n].base, b[n].position)) > 1e-4)
      ++far;
  }
  EXPECT_EQ(mismatched, 0u);
  EXPECT_EQ(far, 0u);
}

// A wide fisheye frame in chunks of one tile on the device: the chunks left and right of the
// circle have no ray to walk, and every pixel still gets its hit.
TEST(CameraProjections, OpenClFisheyeChunksWithoutRaysAreSkipped) {
  if (list_opencl_devices().empty()) GTEST_SKIP() << "no OpenCL platform on this machine";
  const PackedMesh mesh = pack_bases(grid_mesh({-1, -1, -1}, {1, 1, 1}, {2, 2, 2}));
  const PointLocator locator(mesh);
  CameraSpec s;
  s.projection = Projection::kFisheye;
  s.fov_degrees = 180;
  s.width = 64;
  s.height = 8;
  const Camera camera(mesh, locator, s);
  FrameOptions options;
  options.max_steps = 1000;
  options.chunk_rays = 64;
  const auto device = make_opencl_walker(mesh, 0, 0, Precision::kFloat);
  const std::vector<RayHit> hits = trace_frame(camera, *device, options);
  EXPECT_EQ(hits.front().status, RayStatus::kOutside);
  EXPECT_EQ(hits[4 * 64 + 32].status, RayStatus::kBoundary);
}
#endif

}  // namespace
}  // namespace spacemesh::test
