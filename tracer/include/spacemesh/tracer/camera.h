// From chart coordinates to rays in bases: locating points, converting chart vectors to
// barycentric directions through each tet's affine chart map, and a pinhole camera whose frame is
// orthonormal in the tet's R^4 metric (the metric the walk measures lengths in).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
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
// With LaunchModel::kSmooth and Jacobians at the start tet's vertices, the direction is the exact
// tangent J(p) v projected orthogonally onto the start tet (smooth.h); otherwise the tet's affine
// image of v.
std::optional<RayStart> chart_ray(const PackedMesh& mesh, const PointLocator& locator,
                                  const Vec3& from, const Vec3& direction, const char* what = "dir",
                                  LaunchModel launch = LaunchModel::kAffine);

// Whether a smooth launch is possible from tet `tet`: the mesh has Jacobians and all four of the
// tet's are finite.
bool smooth_launch_available(const PackedMesh& mesh, int32_t tet);

struct CameraSpec {
  Vec3 eye{0, 0, 0};
  Vec3 look{1, 0, 0};
  Vec3 up{0, 0, 1};
  double fov_degrees = 60;  // horizontal
  int width = 640;
  int height = 480;
  // kSmooth: the frame is made orthonormal in the smooth metric J^T J at the eye and each pixel's
  // chart direction launched along its exact tangent (chart_ray); kAffine, or an eye tet without
  // Jacobians: the eye tet's affine map and R^4 metric.
  LaunchModel launch = LaunchModel::kAffine;
};

// A pinhole camera: pixel (x, y) (x right, y down, centres at +0.5) looks along
// F + sx R + sy U with sx = (2(x+0.5)/W - 1) tan(fov/2) and sy = (1 - 2(y+0.5)/H) tan(fov/2) H/W,
// where F, U, R are the look, up and right (= look x up) vectors made orthonormal in the eye
// tet's R^4 metric.
class Camera {
 public:
  // Throws Error for an eye outside the mesh, zero or parallel look/up, a bad FOV or size.
  Camera(const PackedMesh& mesh, const PointLocator& locator, const CameraSpec& spec);
  RayStart pixel_ray(int x, int y) const;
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
struct FrameOptions {
  int32_t max_steps = 100000;
  size_t chunk_rays = size_t{1} << 16;
  ProgressCallback progress;
};
std::vector<RayHit> trace_frame(const Camera& camera, Walker& walker, const FrameOptions& options);

// Bytes a frame of width x height needs in memory while it is traced and shaded (the hits, the
// image and a chunk of rays), plus `bytes_per_pixel_extra` per pixel for other layers (the hit
// layers). Used to refuse absurd sizes before anything is allocated.
double frame_memory_bytes(int width, int height, double bytes_per_pixel_extra = 0);

}  // namespace spacemesh
