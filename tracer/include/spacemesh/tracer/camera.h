// From chart coordinates to rays in bases: locating points, converting chart vectors to
// barycentric directions through each tet's affine chart map, and a pinhole camera whose frame is
// orthonormal in the tet's R^4 metric (the metric the walk measures lengths in).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/tracer/smooth.h"
#include "spacemesh/tracer/walker.h"

namespace spacemesh {

struct PointLocation {
  int32_t tet = -1;
  std::array<double, 4> weights{};  // barycentric weights of the tet's local vertices 0..3
};

// Finds the tet that contains a chart point, through a uniform grid of tet bounding boxes.
// Points on faces, edges and vertices are found too: among the candidate tets the one whose
// smallest barycentric weight is largest wins, and weights down to -1e-9 count as inside.
class PointLocator {
 public:
  explicit PointLocator(const PackedMesh& mesh);
  std::optional<PointLocation> locate(const Vec3& point) const;

 private:
  const PackedMesh& mesh_;
  Vec3 lower_{}, cell_size_{};
  std::array<int, 3> cells_{};
  std::vector<int32_t> cell_start_;  // CSR: tets of cell c are cell_tets_[start[c]..start[c+1])
  std::vector<int32_t> cell_tets_;
  int cell_index(const Vec3& p, int axis) const;
};

// The base every chart ray starts in: slot 0 of the containing tet.
inline constexpr int kStartSlot = 0;

// A ray from a chart point along a chart vector, normalised to unit R^4 length so that the walk
// parameter is arc length. Returns nullopt if the point is outside the mesh; throws Error
// (naming `what`) for a zero or non-finite vector.
// Without a launch model the direction is the start tet's affine image of v. With one, the caller
// names the geodesic model that will walk the ray too, since the launch must fit it
// (require_launch_fits: the smooth launch cannot start the connection model, a usage Error
// naming "launch"). With LaunchModel::kSmooth and Jacobians at the start tet's vertices, the
// direction is the exact tangent J(p) v projected orthogonally onto the start tet (smooth.h);
// otherwise the tet's affine image of v.
std::optional<RayStart> chart_ray(const PackedMesh& mesh, const PointLocator& locator,
                                  const Vec3& from, const Vec3& direction,
                                  const char* what = "dir");
std::optional<RayStart> chart_ray(const PackedMesh& mesh, const PointLocator& locator,
                                  const Vec3& from, const Vec3& direction, const char* what,
                                  LaunchModel launch, GeodesicModel geodesics);

// Whether a smooth launch is possible from tet `tet`: the mesh has Jacobians and all four of the
// tet's are finite.
bool smooth_launch_available(const PackedMesh& mesh, int32_t tet);

// How a camera maps image points to directions in its orthonormal frame (look F, right R, up U).
// kPinhole: a plane at distance 1 (fov, horizontal, under 180 degrees). kPanorama: equirectangular,
// 360 degrees of longitude across the width and 180 of latitude down the height, the image centre
// on look and the top row straight up (fov unused). kFisheye: equidistant and circular; the
// angle from look grows linearly with the distance from the image centre, and the circle of
// diameter min(width, height) spans fov degrees (up to 360: its rim then looks straight back);
// image points outside the circle have no ray.
enum class Projection { kPinhole, kPanorama, kFisheye };
// "pinhole" | "panorama" | "fisheye"; a bad name is a usage Error naming `parameter`.
Projection parse_projection(const std::string& text, const std::string& parameter);
const char* projection_name(Projection projection);

struct CameraSpec {
  Vec3 eye{0, 0, 0};
  Vec3 look{1, 0, 0};
  Vec3 up{0, 0, 1};
  double fov_degrees = 60;  // pinhole: horizontal, (0, 180); fisheye: the circle's, (0, 360]
  Projection projection = Projection::kPinhole;
  int width = 640;
  int height = 480;
  // kSmooth: the frame is made orthonormal in the smooth metric J^T J at the eye and each pixel's
  // chart direction launched along its exact tangent (chart_ray); kAffine, or an eye tet without
  // Jacobians: the eye tet's affine map and R^4 metric.
  LaunchModel launch = LaunchModel::kAffine;
  // The model the rays will be walked with: the launch must fit it (require_launch_fits, a usage
  // Error naming "launch" when the camera is made: the smooth launch cannot start the
  // connection model).
  GeodesicModel geodesics = GeodesicModel::kFlat;
};

// A camera: pixel (x, y) (x right, y down) covers the image points [x, x+1) x [y, y+1) and its
// centre is (x+0.5, y+0.5). The pinhole's image point (px, py) looks along F + sx R + sy U with
// sx = (2 px/W - 1) tan(fov/2) and sy = (1 - 2 py/H) tan(fov/2) H/W; the panorama's along
// cos(lat) (cos(lon) F + sin(lon) R) + sin(lat) U with lon = 2 pi (px/W - 1/2) and
// lat = pi (1/2 - py/H); the fisheye's at angle rho fov/2 from F towards the image direction of
// the point, rho its distance from the centre over min(W, H)/2. F, U, R are the look, up and
// right (= look x up) vectors made orthonormal in the eye tet's R^4 metric.
class Camera {
 public:
  // Throws Error for an eye outside the mesh, zero or parallel look/up, a bad FOV or size.
  Camera(const PackedMesh& mesh, const PointLocator& locator, const CameraSpec& spec);
  RayStart pixel_ray(int x, int y) const;  // image_ray at the pixel's centre
  // The ray through image point (px, py). For a fisheye point outside the circle (sees() false)
  // it is the ray of the circle's rim in the point's image direction.
  RayStart image_ray(double px, double py) const;
  // Whether the image point has a ray of its own (false only outside a fisheye's circle).
  bool sees(double px, double py) const;
  Projection projection() const { return spec_.projection; }
  std::vector<RayStart> all_rays() const;  // row-major, top row first
  int width() const { return spec_.width; }
  int height() const { return spec_.height; }
  int32_t eye_tet() const { return start_.base / kBasesPerTet; }
  LaunchModel launch() const { return launch_; }  // the launch in effect (see CameraSpec)

 private:
  CameraSpec spec_;
  RayStart start_;                                    // eye position in its base
  std::array<double, 3> forward_{}, right_{}, up_{};  // barycentric, unit in the R^4 metric
  std::array<double, 9> metric_{};  // R^4 Gram matrix of the eye base's edges, row-major
  double tan_half_fov_ = 0;
  double half_fov_radians_ = 0;
  LaunchModel launch_ = LaunchModel::kAffine;
};

// The pixel order a frame is walked in: kFrameTile x kFrameTile tiles, row-major inside a tile
// and tile by tile. Rays of one tile walk nearly the same tets one after another, so the tile
// order keeps the walk's neighbour reads in cache where scanlines would evict them
// (docs/performance.md gives the gain). Entry n is the row-major pixel index walked n-th.
inline constexpr int kFrameTile = 8;
std::vector<uint32_t> frame_walk_order(int width, int height);

// Walks a whole frame and returns its hits row-major. Rays are made and walked in tile order, in
// chunks of at most `chunk_rays` (whole tiles), so the rays in flight stay bounded for any size;
// on OpenCL each chunk is one launch (tiling a large frame).
// With samples > 1 each pixel is traced by that many rays on a stratified grid of its area:
// rows x columns with rows the largest divisor of samples not above its square root (4 -> 2x2,
// 6 -> 2x3, 7 -> 1x7), one ray at the centre of each stratum (no jitter, so a frame is
// reproducible). The hits are then pixel-major: hit p * samples + s is sample s (row-major in the
// pixel's grid) of row-major pixel p. Pixels outside a fisheye's circle are not walked: their
// hits have status kOutside and base -1.
inline constexpr int kMaxSamples = 1024;
// `samples` if it is 1..kMaxSamples, else a usage Error naming `name` (spacetrace's --samples,
// spaceview's --samples and its `set samples`).
int checked_samples(int samples, const std::string& name);
// The image offset in [0, 1)^2 of sample s of `samples` inside its pixel.
std::array<double, 2> sample_offset(int samples, int s);
struct FrameOptions {
  int32_t max_steps = 100000;
  double max_length = 0;  // every ray ends at this geodesic length (RayStart::max_length); 0: none
  int samples = 1;        // rays per pixel, 1..kMaxSamples
  size_t chunk_rays = size_t{1} << 16;
  ProgressCallback progress;
};
std::vector<RayHit> trace_frame(const Camera& camera, Walker& walker, const FrameOptions& options);

// Bytes a frame of width x height needs in memory while it is traced and shaded (the hits of
// `samples` rays per pixel, the image and a chunk of rays), plus `bytes_per_pixel_extra` per pixel
// for other layers (the hit layers). Used to refuse absurd sizes before anything is allocated.
double frame_memory_bytes(int width, int height, double bytes_per_pixel_extra = 0, int samples = 1);

}  // namespace spacemesh
