// Rendering without golden images: from inside the flat box, every pixel's hit and checker
// colour must be where an analytic pinhole projection puts them.
#include "spacemesh/tracer/render.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "spacemesh/io/image_io.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/tracer/camera.h"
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

// Where the straight ray from `eye` along `d` leaves the box [-1, 1]^3.
Vec3 box_exit(const Vec3& eye, const Vec3& d) {
  double t = INFINITY;
  for (int c = 0; c < 3; ++c) {
    if (d[c] > 0) t = std::min(t, (1 - eye[c]) / d[c]);
    if (d[c] < 0) t = std::min(t, (-1 - eye[c]) / d[c]);
  }
  return {eye[0] + t * d[0], eye[1] + t * d[1], eye[2] + t * d[2]};
}

// Angular distance (radians) from a point's spherical angles to the nearest checker edge.
double distance_to_checker_edge(const Vec3& p, const Vec3& centre) {
  const Vec3 v{p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]};
  const double r = std::sqrt(dot3(v, v));
  const double theta = std::acos(v[2] / r), phi = std::atan2(v[1], v[0]) + M_PI;
  const double cell = kCheckerCellDegrees * M_PI / 180.0;
  auto to_edge = [&](double a) {
    const double f = std::fmod(a, cell);
    return std::min(f, cell - f);
  };
  return std::min(to_edge(theta), to_edge(phi) * std::sin(theta));
}

class FlatBoxRender : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    SpaceSpec spec;
    spec.space = "flat";
    spec.resolution.max_volume = 0.002;
    GenerateOptions options;
    options.quiet = true;
    options.run_checks = false;
    mesh_ = new PackedMesh(pack_bases(generate_space(spec, options).mesh));
  }
  static void TearDownTestSuite() { delete mesh_; }
  static inline PackedMesh* mesh_ = nullptr;
};

TEST_F(FlatBoxRender, PixelsHitWhereTheAnalyticPinholeProjectionPutsThem) {
  CameraSpec spec;
  spec.eye = {0.3, -0.2, 0.1};
  spec.look = {1, 0.2, -0.1};
  spec.up = {0, 0, 1};
  spec.fov_degrees = 100;
  spec.width = 160;
  spec.height = 120;
  const PointLocator locator(*mesh_);
  const Camera camera(*mesh_, locator, spec);
  const auto hits = make_cpu_walker(*mesh_)->walk(camera.all_rays(), 100000);
  const RgbImage image = shade_hits(*mesh_, hits, spec.width, spec.height, ShadeSpec{});
  const Vec3 centre = boundary_centres(*mesh_).at(0);

  // The analytic camera: Gram-Schmidt in the chart (flat, so the R^4 metric is the chart's).
  const Vec3 f = normalized(spec.look);
  const double uf = dot3(spec.up, f);
  const Vec3 u =
      normalized({spec.up[0] - uf * f[0], spec.up[1] - uf * f[1], spec.up[2] - uf * f[2]});
  const Vec3 r = cross(f, u);
  const double tan_half = std::tan(spec.fov_degrees * M_PI / 360);
  int checked = 0, transitions = 0, previous_parity = -1;
  for (int y = 0; y < spec.height; ++y)
    for (int x = 0; x < spec.width; ++x) {
      const double sx = (2.0 * (x + 0.5) / spec.width - 1) * tan_half;
      const double sy = (1 - 2.0 * (y + 0.5) / spec.height) * tan_half * spec.height / spec.width;
      const Vec3 d{f[0] + sx * r[0] + sy * u[0], f[1] + sx * r[1] + sy * u[1],
                   f[2] + sx * r[2] + sy * u[2]};
      const Vec3 expected = box_exit(spec.eye, d);
      const RayHit& hit = hits[static_cast<size_t>(y) * spec.width + x];
      ASSERT_EQ(hit.status, RayStatus::kBoundary);
      const Vec3 got = chart_point(*mesh_, hit.base, hit.position);
      ASSERT_LT(distance(got, expected), 1e-9) << "pixel " << x << "," << y;
      EXPECT_NEAR(hit.length, distance(spec.eye, expected), 1e-9);
      // The checker colour must follow the analytic hit, except within rounding of an edge.
      const int parity = checker_parity(expected, centre);
      if (x > 0 && parity != previous_parity) ++transitions;
      previous_parity = parity;
      if (distance_to_checker_edge(expected, centre) < 1e-7) continue;
      const uint8_t* px = image.at(x, y);
      const bool bright = px[0] + px[1] + px[2] > 3 * 110;
      EXPECT_EQ(bright, parity == 1) << "pixel " << x << "," << y;
      ++checked;
    }
  EXPECT_GT(checked, spec.width * spec.height * 9 / 10);
  EXPECT_GT(transitions, 200) << "the view must show many checker edges for the test to mean much";
}

TEST_F(FlatBoxRender, CameraErrorsAreClear) {
  const PointLocator locator(*mesh_);
  auto expect_error = [&](const CameraSpec& spec, int exit_code, const std::string& text) {
    try {
      Camera camera(*mesh_, locator, spec);
      FAIL() << "accepted a bad camera; expected '" << text << "'";
    } catch (const Error& e) {
      EXPECT_EQ(e.exit_code(), exit_code) << e.what();
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  CameraSpec outside;
  outside.eye = {2, 0, 0};
  expect_error(outside, 1, "outside the mesh");
  CameraSpec zero;
  zero.look = {0, 0, 0};
  expect_error(zero, 2, "zero");
  CameraSpec parallel;
  parallel.look = {0, 0, 2};
  expect_error(parallel, 2, "parallel");
  CameraSpec fov;
  fov.fov_degrees = 180;
  expect_error(fov, 2, "fov must be between 0 and 180");
  // On a face of the mesh is inside.
  CameraSpec on_boundary;
  on_boundary.eye = {1, 0.1, 0.2};
  on_boundary.look = {-1, 0, 0};
  EXPECT_NO_THROW(Camera(*mesh_, locator, on_boundary));
}

TEST(Render, PngRoundTripsThroughTheWriterAndReader) {
  RgbImage image;
  image.width = 7;
  image.height = 5;
  for (int n = 0; n < 7 * 5 * 3; ++n) image.pixels.push_back(static_cast<uint8_t>(n * 37 % 256));
  const auto path =
      (std::filesystem::temp_directory_path() / "spacemesh_render_roundtrip.png").string();
  write_png(image, path);
  const RgbImage back = read_image(path);
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.height, 5);
  EXPECT_EQ(back.pixels, image.pixels);
  std::filesystem::remove(path);
  EXPECT_THROW(read_image(path), Error);
}

TEST(Render, ShadesColourMaxStepsRaysApartAndTheTextureShadeNeedsATexture) {
  const PackedMesh mesh = pack_bases(grid_mesh({-1, -1, -1}, {1, 1, 1}, {2, 2, 2}));
  RayHit capped;
  capped.status = RayStatus::kMaxSteps;
  capped.base = 0;
  for (ShadeKind kind : {ShadeKind::kChecker, ShadeKind::kPosition, ShadeKind::kBoundary,
                         ShadeKind::kDepth, ShadeKind::kSteps}) {
    ShadeSpec shade;
    shade.kind = kind;
    const RgbImage image = shade_hits(mesh, {capped}, 1, 1, shade);
    EXPECT_EQ(image.pixels, std::vector<uint8_t>(kMaxStepsColor, kMaxStepsColor + 3))
        << static_cast<int>(kind);
  }
  ShadeSpec no_texture;
  no_texture.kind = ShadeKind::kTexture;
  try {
    shade_hits(mesh, {capped}, 1, 1, no_texture);
    FAIL() << "the texture shade accepted an empty texture";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("texture", 0), 0u) << e.what();
  }
}

TEST(Render, HitLayersAreNamedFloatChannelsNaNOffTheBoundary) {
  const PackedMesh mesh = pack_bases(grid_mesh({-1, -1, -1}, {1, 1, 1}, {2, 2, 2}));
  RayHit boundary;
  boundary.status = RayStatus::kBoundary;
  boundary.base = 0;
  boundary.position = {0.25, 0.25, 0.25};
  boundary.boundary_id = 0;
  boundary.length = 1.5;
  boundary.crossings = 3;
  RayHit capped;
  capped.status = RayStatus::kMaxSteps;
  capped.base = 0;
  capped.length = 2.5;
  const FloatImage layers = hit_layers(mesh, {boundary, capped}, 2, 1);
  ASSERT_EQ(layers.channels.size(), static_cast<size_t>(kHitLayerCount));
  EXPECT_EQ(layers.width, 2);
  EXPECT_EQ(layers.height, 1);
  const Vec3 chart = chart_point(mesh, 0, boundary.position);
  EXPECT_EQ(layers.channels[4].name, "chart.x");
  EXPECT_FLOAT_EQ(layers.channels[4].values[0], static_cast<float>(chart[0]));
  EXPECT_TRUE(std::isnan(layers.channels[4].values[1]));
  EXPECT_EQ(layers.channels[8].name, "length");
  EXPECT_FLOAT_EQ(layers.channels[8].values[1], 2.5f);
  EXPECT_EQ(layers.channels[10].name, "status");
  EXPECT_FLOAT_EQ(layers.channels[10].values[0], 1.0f);
  EXPECT_FLOAT_EQ(layers.channels[10].values[1], 2.0f);
  EXPECT_THROW(hit_layers(mesh, {boundary}, 2, 1), Error);
}

// trace_frame walks in 8x8 tiles and in chunks; the hits must land on the same pixels as a plain
// row-major walk, for every chunk size and for sizes that are not multiples of the tile.
TEST_F(FlatBoxRender, TiledChunkedFrameEqualsRowMajorWalk) {
  CameraSpec spec;
  spec.eye = {0.3, -0.2, 0.1};
  spec.look = {1, 0.2, -0.1};
  spec.fov_degrees = 100;
  spec.width = 37;
  spec.height = 21;
  const PointLocator locator(*mesh_);
  const Camera camera(*mesh_, locator, spec);
  auto walker = make_cpu_walker(*mesh_, Precision::kDouble, 2);
  const std::vector<RayHit> reference = walker->walk(camera.all_rays(), 10000);
  for (size_t chunk : {size_t{64}, size_t{200}, size_t{1} << 16}) {
    FrameOptions options;
    options.max_steps = 10000;
    options.chunk_rays = chunk;
    size_t reported = 0;
    options.progress = [&](size_t done, size_t total) {
      EXPECT_EQ(total, reference.size());
      EXPECT_GT(done, reported);
      reported = done;
    };
    const std::vector<RayHit> hits = trace_frame(camera, *walker, options);
    ASSERT_EQ(hits.size(), reference.size());
    EXPECT_EQ(reported, reference.size());
    for (size_t n = 0; n < hits.size(); ++n) {
      EXPECT_EQ(hits[n].base, reference[n].base) << "pixel " << n << ", chunk " << chunk;
      EXPECT_EQ(hits[n].position, reference[n].position) << "pixel " << n;
      EXPECT_EQ(hits[n].crossings, reference[n].crossings) << "pixel " << n;
    }
  }
}

TEST(Render, FrameWalkOrderIsAPermutationInTiles) {
  const std::vector<uint32_t> order = frame_walk_order(19, 10);
  ASSERT_EQ(order.size(), 190u);
  std::vector<int> seen(190, 0);
  for (uint32_t p : order) ++seen.at(p);
  for (int s : seen) EXPECT_EQ(s, 1);
  // The first tile is the top-left 8x8 block, row by row.
  for (int n = 0; n < 64; ++n) EXPECT_EQ(order[n], static_cast<uint32_t>((n / 8) * 19 + n % 8));
}

TEST(Render, FrameMemoryGrowsWithPixelsAndLayers) {
  const double small = frame_memory_bytes(100, 100);
  const double large = frame_memory_bytes(1000, 1000);
  EXPECT_GT(large - small, 99.0 * (small - frame_memory_bytes(0, 0)) * 0.99);
  EXPECT_GT(frame_memory_bytes(1000, 1000, 88), large + 88e6 * 0.99);
  EXPECT_GT(frame_memory_bytes(16384, 16384), 12e9);  // over the default bound on 24 GB
}

}  // namespace
}  // namespace spacemesh::test
