// Internal: the kernel records a SurfaceWalker holds, shared by its CPU walk (walker2d.cpp) and
// the OpenCL 2D host (opencl_walker2d.cpp), and the conversions between them and the API types.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "spacemesh/tracer/walker2d.h"
#include "walk2d_host.h"

namespace spacemesh {

struct SurfaceWalker::Impl {
  std::vector<kernel2d_double::Sm2Triangle> triangles;
  // The smooth model's records (walk2d.h's Sm2Smooth), one per triangle.
  std::vector<kernel2d_double::Sm2Smooth> smooth;
  // Each triangle's frame in R^3: x (vertex 0 to 1), y (towards vertex 2), its normal x cross y.
  std::vector<std::array<Vec3, 3>> axes;
  // Each triangle's chart corners, unwrapped across a periodic chart's seam so that they lie
  // together (the first corner at its stored position in the fundamental domain).
  std::vector<std::array<Vec2, 3>> corners;
  // A uniform grid over the chart's bounding box; each cell lists the triangles whose chart
  // bounding boxes meet it.
  double x0 = 0, y0 = 0, cell = 1;
  int32_t nx = 1, ny = 1;
  std::vector<std::vector<int32_t>> cells;
};

// The kernel's model constant of a Geodesics2D.
inline int32_t kernel_geodesics_2d(Geodesics2D model) {
  return model == Geodesics2D::kSmooth ? SM2_GEODESIC_SMOOTH : SM2_GEODESIC_FLAT;
}

// The kernel's start state of a launched ray, with the walker's length bound.
kernel2d_double::Sm2Ray surface_kernel_ray(const SurfaceRay& ray, double max_length);

// The hit of a walk whose kernel state ended as `ray` (on any host of the kernel).
Ray2DHit surface_hit(const SurfaceWalker& walker, const kernel2d_double::Sm2Ray& ray);

}  // namespace spacemesh
