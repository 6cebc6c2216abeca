// Regression images: for every built-in space, a coarse mesh made in-process from its shipped spec
// file, seen from a fixed camera at 64x48 with the checker shade, in the geodesic models (flat
// with the affine launch, smooth with the smooth launch; smooth-quadratic with the smooth launch
// where the space's exact normals run, and the connection with the affine launch where it is the
// default, kQuadraticSpaces and kConnectionSpaces below) on the CPU double walker. Each render is
// compared with a reference PNG under tests/regression/references/ (NAME_flat.png,
// NAME_smooth.png, NAME_smooth-quadratic.png, NAME_connection.png). A kernel change that moves
// pixels moves checker edges and fails here.
//
// Tolerance: at most kMaxDifferingFraction (0.5%) of the pixels may differ in any channel. The
// checker colours are discrete, so an unchanged walk gives the same image; the allowance is for
// rays that land within rounding of a checker edge and may flip with another compiler or libm.
// SPACEMESH_UPDATE_REFERENCES=1 rewrites the references instead of comparing (README.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <ostream>
#include <string>
#include <vector>

#include "spacemesh/io/image_io.h"           // RgbImage, read_image, write_png
#include "spacemesh/io/surface_io.h"         // read_surface (the surfaces space)
#include "spacemesh/meshing/packed_bases.h"  // PackedMesh, pack_bases
#include "spacemesh/meshing/spaces.h"        // list_spaces, parse_spec_file, generate_space
#include "spacemesh/tracer/camera.h"         // PointLocator, CameraSpec, Camera, trace_frame
#include "spacemesh/tracer/connection.h"     // connection_metric
#include "spacemesh/tracer/render.h"         // shade_hits, ShadeSpec
#include "spacemesh/tracer/smooth.h"         // GeodesicModel, LaunchModel, has_vertex_normals
#include "spacemesh/tracer/walker.h"         // make_cpu_walker, Precision
#include "spacemesh/util/error.h"            // Error

namespace spacemesh {
namespace {

inline constexpr int kWidth = 64;
inline constexpr int kHeight = 48;
inline constexpr double kMaxDifferingFraction = 0.005;
inline constexpr int kMaxDifferingPixels =
    static_cast<int>(kMaxDifferingFraction * kWidth * kHeight);  // 15 of 3072
inline constexpr int32_t kMaxSteps = 20000;

struct RegressionCase {
  std::string space;  // a list_spaces() name, with data/spaces/<space>.toml
  // Coarsens the shipped spec where its resolution would take more than about a second to mesh.
  void (*coarsen)(SpaceSpec&);
  Vec3 eye, look, up;
  double fov_degrees;
};

// gtest names a failing case by its space instead of dumping its bytes.
void PrintTo(const RegressionCase& c, std::ostream* out) {
  *out << c.space;
}

void tetgen_max_edge(SpaceSpec& spec, double max_edge) {
  spec.resolution.max_volume = 0;
  spec.resolution.tolerance = 0;
  spec.resolution.max_edge = max_edge;
}

// The cameras look at what makes each space itself: the horizon, the throat, the tunnel, the
// apex's hole, the bump (README.md describes each picture).
const std::vector<RegressionCase>& regression_cases() {
  static const std::vector<RegressionCase> cases = {
      // Inside the box, looking at a corner region of the walls: straight geodesics.
      {"flat",
       [](SpaceSpec& s) { tetgen_max_edge(s, 0.5); },
       {0.3, -0.5, 0.1},
       {0.4, 1, -0.2},
       {0, 0, 1},
       90},
      // From areal radius 7 at the horizon, as scripts/demo.sh.
      {"blackhole",
       [](SpaceSpec& s) { tetgen_max_edge(s, 3); },
       {0, -7, 0},
       {0, 1, 0},
       {0, 0, 1},
       90},
      // From sheet A at chart radius 4 through the throat toward sheet B's mouth, as demo.sh.
      {"wormhole",
       [](SpaceSpec& s) { tetgen_max_edge(s, 3); },
       {0, -4, 0},
       {0, 1, 0},
       {0, 0, 1},
       90},
      // The black hole in its isotropic chart, from areal radius 7 (chart radius 6.49037) at the
      // horizon: blackhole's picture.
      {"blackhole-isotropic",
       [](SpaceSpec& s) { tetgen_max_edge(s, 3); },
       {0, -6.49037, 0},
       {0, 1, 0},
       {0, 0, 1},
       90},
      // From |p| = 0.7 at the inner sphere around the apex.
      {"hypercone",
       [](SpaceSpec& s) { tetgen_max_edge(s, 0.4); },
       {0, -0.7, 0},
       {0, 1, 0},
       {0, 0, 1},
       90},
      // From near the box wall through the Gaussian bump at the centre (the spec's own resolution).
      {"expr", [](SpaceSpec&) {}, {0, -0.9, 0.1}, {0, 1, 0}, {0, 0, 1}, 90},
      // Inside the cube, at the spherical hole (radius 0.8) in the gently curved w = 0.2 x^2.
      {"surfaces",
       [](SpaceSpec& s) { tetgen_max_edge(s, 1.0); },
       {0.2, -1.8, 0.2},
       {0, 1, 0},
       {0, 0, 1},
       90},
      // Metric spaces (edge lengths, no embedding; both models walk flat geodesics there): the
      // Poincare ball off its centre, looking across it, a cap of the 3-sphere, and the isotropic
      // Schwarzschild shell from r = 3 at its inner sphere.
      {"hyperbolic",
       [](SpaceSpec& s) { tetgen_max_edge(s, 1.0); },
       {0.2, -0.3, 0.1},
       {0.3, 1, 0.2},
       {0, 0, 1},
       90},
      // The cap of S^3 (geodesic radius 2, chart radius tan 1) from near its pole, so that every
      // ray leaves before the eye's antipode (length pi), where all geodesics refocus and the
      // image turns to noise.
      {"spherical",
       [](SpaceSpec& s) { tetgen_max_edge(s, 0.6); },
       {0.1, -0.1, 0.05},
       {0.3, 1, 0.2},
       {0, 0, 1},
       90},
      {"metric",
       [](SpaceSpec& s) { tetgen_max_edge(s, 1.5); },
       {0.2, -3, 0.3},
       {0, 1, 0},
       {0, 0, 1},
       90},
      // The Ellis drainhole from l = l_max / 2 on sheet A (chart radius 3 + sqrt 10) toward the
      // throat: mouth B (orange) through it, ringed by sheet A's mouth (blue).
      {"ellis",
       [](SpaceSpec& s) { tetgen_max_edge(s, 3); },
       {0.1, -6.1623, 0.2},
       {0, 1, 0},
       {0, 0, 1},
       90},
      // The Kerr slice (a = 0.9 M) from r = 4.2, a little above the equator, at its inner sphere
      // r_in = 1.1 r_+ (orange) in the outer sphere's lensed checker (blue).
      {"kerr-slice",
       [](SpaceSpec& s) { tetgen_max_edge(s, 2.5); },
       {0, -4, 1.2},
       {0, 1, -0.3},
       {0, 0, 1},
       90},
      {"blackhole-extruded", [](SpaceSpec&) {}, {0, -7, 0}, {0, 1, 0}, {0, 0, 1}, 90},
      // Sheet B is the xyz of R^4 (|c| > rs): from r = 4 through the throat to mouth_a.
      {"wormhole-extruded", [](SpaceSpec&) {}, {0, -4, 0}, {0, 1, 0}, {0, 0, 1}, 90},
      // Inside the tunnel, as scripts/render_cubic_wormhole.sh: chart x = mouth + w, so the eye is
      // at w = 0.75 between layers on the edge through the face centre, looking across the cell
      // tilted down the tunnel; the bands toward the horizon are copies of the tunnel.
      {"cubic-wormhole", [](SpaceSpec&) {}, {3.75, 0, 0}, {0.06, 1, 0}, {1, 0, 0}, 100},
      {"hypercone-extruded", [](SpaceSpec&) {}, {0, -0.7, 0}, {0, 1, 0}, {0, 0, 1}, 90},
  };
  return cases;
}

struct ModelChoice {
  const char* name;
  GeodesicModel geodesics;
  LaunchModel launch;
};
const ModelChoice kModels[] = {
    {"flat", GeodesicModel::kFlat, LaunchModel::kAffine},
    {"smooth", GeodesicModel::kSmooth, LaunchModel::kSmooth},
    {"smooth-quadratic", GeodesicModel::kSmoothQuadratic, LaunchModel::kSmooth},
    {"connection", GeodesicModel::kConnection, LaunchModel::kAffine}};

// The spaces whose own definition gives smooth-quadratic its edge-midpoint normals on their
// regression mesh (exact_chart_normal): the default model there, so each has a third reference.
// The others (the expression and surface spaces, the extrusion recipes, the metric spaces) have
// none; the test checks this list against exact_chart_normal both ways.
const char* const kQuadraticSpaces[] = {"flat", "blackhole", "wormhole", "blackhole-isotropic",
                                        "hypercone"};

// The embedded spaces where the connection is the default on their regression mesh
// (default_geodesic_model, SpaceInfo::connection_default): a fourth reference each, rendered as
// the commands render the default there (the affine launch, the camera's frame in the metric).
// The test checks this list against default_geodesic_model both ways. (The metric spaces, where
// the connection is the default too, keep their flat references only.)
const char* const kConnectionSpaces[] = {"wormhole", "blackhole-isotropic", "hypercone"};

bool has_quadratic_reference(const std::string& space) {
  return std::any_of(std::begin(kQuadraticSpaces), std::end(kQuadraticSpaces),
                     [&](const char* name) { return space == name; });
}
bool has_connection_reference(const std::string& space) {
  return std::any_of(std::begin(kConnectionSpaces), std::end(kConnectionSpaces),
                     [&](const char* name) { return space == name; });
}

bool model_applies(const ModelChoice& model, const std::string& space, bool metric_space) {
  if (metric_space) return model.geodesics == GeodesicModel::kFlat;
  if (model.geodesics == GeodesicModel::kConnection) return has_connection_reference(space);
  return model.geodesics != GeodesicModel::kSmoothQuadratic || has_quadratic_reference(space);
}

PackedMesh coarse_mesh(const RegressionCase& c) {
  SpaceSpec spec =
      parse_spec_file(std::string(SPACEMESH_DATA_DIR) + "/spaces/" + c.space + ".toml");
  c.coarsen(spec);
  GenerateOptions options;
  options.quiet = true;
  options.run_checks = false;
  return pack_bases(generate_space(spec, options, read_surface).mesh);
}

CameraSpec camera_spec(const RegressionCase& c, LaunchModel launch, GeodesicModel geodesics) {
  CameraSpec spec;
  spec.eye = c.eye;
  spec.look = c.look;
  spec.up = c.up;
  spec.fov_degrees = c.fov_degrees;
  spec.width = kWidth;
  spec.height = kHeight;
  spec.launch = launch;
  spec.geodesics = geodesics;
  return spec;
}

RgbImage render(const PackedMesh& mesh, const PointLocator& locator, const CameraSpec& spec,
                GeodesicModel geodesics) {
  const Camera camera(mesh, locator, spec);
  // One thread: the suite runs in parallel under ctest, and each ray's walk is independent of
  // the thread count.
  const auto walker = make_cpu_walker(mesh, Precision::kDouble, 1, geodesics);
  FrameOptions frame;
  frame.max_steps = kMaxSteps;
  return shade_hits(mesh, trace_frame(camera, *walker, frame), spec.width, spec.height,
                    ShadeSpec{});
}

// Pixels whose colour differs in any channel; -1 when the sizes differ.
int differing_pixels(const RgbImage& a, const RgbImage& b) {
  if (a.width != b.width || a.height != b.height || a.pixels.size() != b.pixels.size()) return -1;
  int count = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) count += !std::equal(a.at(x, y), a.at(x, y) + 3, b.at(x, y));
  return count;
}

// White where the images differ, the reference dimmed elsewhere.
RgbImage difference_image(const RgbImage& reference, const RgbImage& image) {
  RgbImage diff = reference;
  for (int y = 0; y < diff.height; ++y)
    for (int x = 0; x < diff.width; ++x) {
      const bool same = std::equal(reference.at(x, y), reference.at(x, y) + 3, image.at(x, y));
      for (int c = 0; c < 3; ++c) diff.at(x, y)[c] = same ? reference.at(x, y)[c] / 4 : 255;
    }
  return diff;
}

// The look vector turned by `degrees` to the right about the camera's up.
Vec3 turned_right(const Vec3& look, const Vec3& up, double degrees) {
  auto dot = [](const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  const double lf = std::sqrt(dot(look, look));
  const Vec3 f{look[0] / lf, look[1] / lf, look[2] / lf};
  const double uf = dot(up, f);
  Vec3 u{up[0] - uf * f[0], up[1] - uf * f[1], up[2] - uf * f[2]};
  const double lu = std::sqrt(dot(u, u));
  u = {u[0] / lu, u[1] / lu, u[2] / lu};
  const Vec3 r{f[1] * u[2] - f[2] * u[1], f[2] * u[0] - f[0] * u[2], f[0] * u[1] - f[1] * u[0]};
  const double a = degrees * M_PI / 180;
  return {std::cos(a) * f[0] + std::sin(a) * r[0], std::cos(a) * f[1] + std::sin(a) * r[1],
          std::cos(a) * f[2] + std::sin(a) * r[2]};
}

bool updating_references() {
  const char* value = std::getenv("SPACEMESH_UPDATE_REFERENCES");
  return value != nullptr && std::string(value) == "1";
}

std::string reference_path(const std::string& space, const std::string& model) {
  return std::string(SPACEMESH_REFERENCE_DIR) + "/" + space + "_" + model + ".png";
}

std::filesystem::path inspection_dir() {
  const auto dir = std::filesystem::temp_directory_path() / "spacemesh_regression";
  std::filesystem::create_directories(dir);
  return dir;
}

class RenderRegression : public ::testing::TestWithParam<RegressionCase> {};

// One test per space, so that its mesh is made once: each model against its reference, then
// the tolerance's teeth for this camera: turned by one degree, the flat render moves more pixels
// than the allowance (compared with the fresh render, so that it holds while updating too).
TEST_P(RenderRegression, EveryModelMatchesItsReferenceAndAOneDegreeTurnDoesNot) {
  const RegressionCase& c = GetParam();
  const PackedMesh mesh = coarse_mesh(c);
  // A metric space has no embedding, hence no normals: only the flat model applies to it.
  if (mesh.has_embedding()) {
    ASSERT_TRUE(has_vertex_normals(mesh)) << c.space << ": the smooth model needs vertex normals";
  }
  bool quadratic_runs = mesh.has_embedding();
  try {
    bool thread_safe = true;
    if (quadratic_runs) (void)exact_chart_normal(mesh, &thread_safe);
  } catch (const Error&) {
    quadratic_runs = false;
  }
  EXPECT_EQ(quadratic_runs, has_quadratic_reference(c.space))
      << c.space << ": kQuadraticSpaces disagrees with whether smooth-quadratic runs on its mesh";
  const bool connection_default =
      mesh.has_embedding() && default_geodesic_model(mesh).model == GeodesicModel::kConnection;
  EXPECT_EQ(connection_default, has_connection_reference(c.space))
      << c.space << ": kConnectionSpaces disagrees with whether the connection is its default";
  // The connection walks in the space's metric, which the camera's frame is made orthonormal in
  // (as spacetrace render attaches it).
  PackedMesh with_metric;
  if (has_connection_reference(c.space)) {
    with_metric = mesh;
    with_metric.metric = connection_metric(mesh);
  }
  const PointLocator locator(mesh);
  RgbImage flat_image;
  for (const ModelChoice& model : kModels) {
    if (!model_applies(model, c.space, !mesh.has_embedding())) continue;
    SCOPED_TRACE(c.space + " " + model.name);
    const bool connection = model.geodesics == GeodesicModel::kConnection;
    const RgbImage image = render(connection ? with_metric : mesh, locator,
                                  camera_spec(c, model.launch, model.geodesics), model.geodesics);
    if (model.geodesics == GeodesicModel::kFlat) flat_image = image;
    const std::string reference = reference_path(c.space, model.name);
    if (updating_references()) {
      write_png(image, reference);
      std::cout << "wrote " << reference << "\n";
      continue;
    }
    ASSERT_TRUE(std::filesystem::exists(reference))
        << "no reference image " << reference
        << "; make one with SPACEMESH_UPDATE_REFERENCES=1 (tests/regression/README.md)";
    const RgbImage expected = read_image(reference);
    const int differing = differing_pixels(expected, image);
    if (differing >= 0 && differing <= kMaxDifferingPixels) continue;
    const std::string stem = c.space + "_" + model.name;
    const auto rendered = inspection_dir() / (stem + ".png");
    write_png(image, rendered.string());
    std::string diff_note;
    if (differing >= 0) {
      const auto diff = inspection_dir() / (stem + "_diff.png");
      write_png(difference_image(expected, image), diff.string());
      diff_note = " (differing pixels in white: " + diff.string() + ")";
    }
    ADD_FAILURE() << c.space << ", " << model.name << " geodesics with the "
                  << launch_model_name(model.launch) << " launch: "
                  << (differing < 0
                          ? std::string("the image size differs from the reference")
                          : std::to_string(differing) + " of " + std::to_string(kWidth * kHeight) +
                                " pixels differ from " + reference + ", more than the " +
                                std::to_string(kMaxDifferingPixels) + " (0.5%) allowed")
                  << "; the new render is " << rendered.string() << diff_note
                  << ". If the change is intended, rerun with SPACEMESH_UPDATE_REFERENCES=1.";
  }

  CameraSpec turned = camera_spec(c, LaunchModel::kAffine, GeodesicModel::kFlat);
  turned.look = turned_right(turned.look, turned.up, 1.0);
  const int moved =
      differing_pixels(flat_image, render(mesh, locator, turned, GeodesicModel::kFlat));
  EXPECT_GT(moved, kMaxDifferingPixels)
      << c.space << ": turning the camera by 1 degree moves only " << moved
      << " pixels, within the tolerance; the view shows too little to catch moved pixels";
}

std::string case_name(const ::testing::TestParamInfo<RegressionCase>& info) {
  std::string name = info.param.space;
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(Spaces, RenderRegression, ::testing::ValuesIn(regression_cases()),
                         case_name);

TEST(RegressionImages, EveryBuiltInSpaceHasACameraAndReferences) {
  for (const SpaceInfo& info : list_spaces()) {
    const auto& cases = regression_cases();
    const bool covered = std::any_of(cases.begin(), cases.end(),
                                     [&](const RegressionCase& c) { return c.space == info.name; });
    EXPECT_TRUE(covered) << info.name << " has no regression camera in render_regression_test.cpp";
    if (updating_references()) continue;
    // Metric spaces (their chart says "no embedding") have only the flat model's reference.
    const bool metric_space = info.chart.find("no embedding") != std::string::npos;
    for (const ModelChoice& model : kModels)
      if (model_applies(model, info.name, metric_space)) {
        EXPECT_TRUE(std::filesystem::exists(reference_path(info.name, model.name)))
            << reference_path(info.name, model.name);
      }
  }
}

// The comparison itself: an image matches itself, a few flipped pixels stay inside the tolerance,
// and the same picture shifted by one pixel does not.
TEST(RegressionImages, AOnePixelShiftOfAReferenceIsDetected) {
  const std::string path = reference_path("blackhole", "smooth");
  if (updating_references() && !std::filesystem::exists(path))
    GTEST_SKIP() << path << " is being written";
  const RgbImage reference = read_image(path);
  ASSERT_EQ(reference.width, kWidth);
  ASSERT_EQ(reference.height, kHeight);
  EXPECT_EQ(differing_pixels(reference, reference), 0);

  RgbImage flipped = reference;
  for (int n = 0; n < kMaxDifferingPixels; ++n) {
    uint8_t* px = flipped.at((7 * n) % kWidth, (5 * n) % kHeight);
    px[0] = static_cast<uint8_t>(255 - px[0]);
  }
  EXPECT_EQ(differing_pixels(reference, flipped), kMaxDifferingPixels);

  RgbImage shifted = reference;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 1; x < kWidth; ++x) std::copy_n(reference.at(x - 1, y), 3, shifted.at(x, y));
  EXPECT_GT(differing_pixels(reference, shifted), kMaxDifferingPixels);

  RgbImage smaller = reference;
  smaller.width -= 1;
  smaller.pixels.resize(3 * static_cast<size_t>(smaller.width) * smaller.height);
  EXPECT_EQ(differing_pixels(reference, smaller), -1);
}

}  // namespace
}  // namespace spacemesh
