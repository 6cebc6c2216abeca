// Geodesics on 2D space-meshes: the CPU host of the 2D walk kernel (tracer/kernels/walk2d.h),
// run in double, and the batch walkers that run the same kernel on the CPU or on OpenCL (float,
// tracer/kernels/walk2d.cl).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "spacemesh/meshing/space_mesh_2d.h"

namespace spacemesh {

// kLength: the geodesic reached the walker's max_length (set_max_length) inside a triangle.
enum class Ray2DStatus { kBoundary, kMaxSteps, kDegenerate, kOutside, kLength };
const char* ray_2d_status_name(Ray2DStatus status);  // "boundary", "max_steps", "length", ...

// A point of a geodesic on the surface: its triangle and barycentric weights.
struct SurfacePoint {
  int32_t triangle = -1;
  std::array<double, 3> weights{};
};

struct Ray2DHit {
  Ray2DStatus status = Ray2DStatus::kOutside;
  SurfacePoint at;             // where the walk ended
  Vec2 chart{};                // that point in the chart
  Vec3 embedding{};            // and in R^3
  Vec2 chart_direction{};      // unit (Euclidean, in the chart) exit direction
  Vec3 embedding_direction{};  // unit exit tangent in R^3
  int32_t boundary = -1;       // boundary id reached
  double length = 0;           // metric length of the geodesic
  int32_t crossings = 0;
};

// A geodesic ready to walk: its start point and unit direction in the start triangle's frame (the
// kernel's frame, walk2d.h). A zero direction walks to kDegenerate at the start.
struct SurfaceRay {
  SurfacePoint at;
  double dx = 0, dy = 0;
};

// The geodesic model of the 2D walk (docs/spaces_2d.md, "Smooth geodesics"). kFlat: the
// piecewise-flat surface's geodesics, straight in each triangle and unfolded across each edge,
// launched by the start triangle's affine chart map. kSmooth: the direction turned at every
// crossing as the interpolated vertex normals turn (walk2d.h, sm2_step_smooth), launched along the
// exact tangent J(p) v of the space where the mesh carries vertex Jacobians (projected onto the
// start triangle), else affinely.
enum class Geodesics2D { kFlat, kSmooth };
const char* geodesics_2d_name(Geodesics2D model);  // "flat", "smooth"

// A 2D space-mesh prepared for walking: each triangle's frame from its R^3 edge lengths, the
// adjacency, and a chart grid for locating start points.
class SurfaceWalker {
 public:
  // Throws Error when the mesh is not a manifold, consistently oriented triangulation.
  explicit SurfaceWalker(const SpaceMesh2D& mesh);
  ~SurfaceWalker();
  SurfaceWalker(const SurfaceWalker&) = delete;
  SurfaceWalker& operator=(const SurfaceWalker&) = delete;

  const SpaceMesh2D& mesh() const { return mesh_; }

  // Every later trace ends where its metric length reaches `max_length` (status kLength);
  // 0 (the default): no bound. Throws Error for a negative or non-finite length.
  void set_max_length(double max_length);
  double max_length() const { return max_length_; }

  // The geodesic model of every later launch and walk; kFlat by default.
  void set_geodesics(Geodesics2D model) { geodesics_ = model; }
  Geodesics2D geodesics() const { return geodesics_; }
  // Whether the mesh carries the smooth surface's normals (SpaceMesh2D::normals; without them the
  // smooth model walks with normals estimated from the mesh: the area-weighted mean of the
  // incident triangles' normals, none at a crease) and its Jacobians (for the smooth launch).
  bool has_exact_normals() const { return mesh_.normals.size() == mesh_.chart.size(); }
  bool has_jacobians() const { return mesh_.jacobians.size() == mesh_.chart.size(); }
  // How many triangles walk smooth (the rest, round a vertex without a normal, walk flat).
  size_t smooth_triangle_count() const;

  // The triangle holding chart point p (and its weights), or none off the chart domain (and
  // always none on a mesh without a chart, an imported surface: see locate_embedding).
  std::optional<SurfacePoint> locate(const Vec2& p) const;

  // The geodesic from chart point `from` along chart vector `direction` (pushed forward by the
  // piecewise-linear map of the start triangle; with kSmooth geodesics and vertex Jacobians, by
  // the exact tangent map, projected onto the start triangle), in the walker's geodesic model.
  // status kOutside when `from` is off the surface; kDegenerate for a zero direction. `visit`
  // (optional) sees every point where the ray crosses an edge, the start and the end included, with
  // the length so far.
  Ray2DHit trace(const Vec2& from, const Vec2& direction, int max_steps,
                 const std::function<void(const SurfacePoint&, double)>& visit = {}) const {
    return trace_turned(from, direction, 0, max_steps, visit);
  }
  // The same, with the start direction turned by `turn` radians (counter-clockwise, measured on
  // the surface, not in the chart): the rays of a fan.
  Ray2DHit trace_turned(const Vec2& from, const Vec2& direction, double turn, int max_steps,
                        const std::function<void(const SurfacePoint&, double)>& visit = {}) const;

  // The point of the surface nearest to R^3 point p, over every triangle (a linear search, for
  // starts; meant for an imported surface, which has no chart). None only for a non-finite p.
  std::optional<SurfacePoint> locate_embedding(const Vec3& p) const;

  // The geodesic from surface point `start` along R^3 vector `direction`, projected onto the
  // start triangle's plane (its component along the normal is dropped), turned by `turn` radians
  // about the normal (counter-clockwise seen against the triangles' winding). status kDegenerate
  // for a direction along the normal or zero; kOutside for a start that names no triangle.
  Ray2DHit trace_embedded(const SurfacePoint& start, const Vec3& direction, double turn,
                          int max_steps,
                          const std::function<void(const SurfacePoint&, double)>& visit = {}) const;

  // The ray trace_turned walks, before it is walked: none when `from` is off the surface.
  std::optional<SurfaceRay> launch(const Vec2& from, const Vec2& direction, double turn) const;
  // The ray trace_embedded walks: none for a start that names no triangle.
  std::optional<SurfaceRay> launch_embedded(const SurfacePoint& start, const Vec3& direction,
                                            double turn) const;
  // Walks a launched ray here, in double (trace_turned and trace_embedded are launch + walk).
  Ray2DHit walk(const SurfaceRay& ray, int max_steps,
                const std::function<void(const SurfacePoint&, double)>& visit = {}) const;

  Vec2 chart_point(const SurfacePoint& p) const;
  Vec3 embedding_point(const SurfacePoint& p) const;

  // The kernel records (walker2d_impl.h), for the other hosts of the walk (OpenCL).
  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  // The launched ray of the start triangle's frame direction (dx, dy), turned.
  SurfaceRay frame_ray(const SurfacePoint& start, double dx, double dy, double turn) const;

  SpaceMesh2D mesh_;
  std::unique_ptr<Impl> impl_;
  double max_length_ = 0;
  Geodesics2D geodesics_ = Geodesics2D::kFlat;
};

// A walked geodesic with every point where it crossed an edge: the start, each crossing and the
// end (what SurfaceWalker::walk's `visit` sees), with the length so far at each, and its end.
struct SurfacePath {
  std::vector<SurfacePoint> points;
  std::vector<double> lengths;
  Ray2DHit hit;
};

// How the last trace() of an OpenCL walker used its per-ray path buffers (docs/spaces_2d.md,
// "Paths and fans on OpenCL"): each ray first records into room for `capacity` points; a ray
// whose path has more (it still walks to its end, counting them) is `overflowed`, and all such
// rays are walked again with room for the longest of them, `rerun_capacity` points. The CPU
// walker records into growing vectors and reports zeros.
struct SurfacePathBuffers {
  int capacity = 0;
  size_t overflowed = 0;
  int rerun_capacity = 0;
};

// Walks batches of launched rays on one SurfaceWalker's mesh (with its max_length), each with the
// kernel of walk2d.h: on the CPU in double (SurfaceWalker::walk, ray for ray) or on an OpenCL
// device in float (walk2d.cl). The SurfaceWalker must outlive it.
class SurfaceRayWalker {
 public:
  virtual ~SurfaceRayWalker() = default;
  virtual std::vector<Ray2DHit> walk(const std::vector<SurfaceRay>& rays, int max_steps) = 0;
  // The same walks, recording every crossing (paths and fans): on OpenCL with sm2_trace_rays
  // (walk2d.cl), whose step is walk's. Each path ends as walk's hit does.
  virtual std::vector<SurfacePath> trace(const std::vector<SurfaceRay>& rays, int max_steps) = 0;
  // The first pass's room per ray, in points (at least 1; at most max_steps + 1 is used); 0 (the
  // default): 2048, or less where the batch's buffer would pass 256 MiB. The CPU ignores it.
  virtual void set_path_capacity(int /*points*/) {}
  virtual SurfacePathBuffers last_path_buffers() const { return {}; }
  // "CPU (double)", "OpenCL <device name> (float)".
  virtual std::string description() const = 0;
};

std::unique_ptr<SurfaceRayWalker> make_cpu_surface_ray_walker(const SurfaceWalker& walker);
// Throws Error "opencl: not built ..." in a build without SPACEMESH_OPENCL, Error (usage) for a
// platform or device that is not there, Error when the kernel does not build or the device lays
// the records out differently from the host.
std::unique_ptr<SurfaceRayWalker> make_opencl_surface_ray_walker(const SurfaceWalker& walker,
                                                                 int platform, int device);

}  // namespace spacemesh
