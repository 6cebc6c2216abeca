/* OpenCL entry point of the 2D walk (walk2d.h, shared with the C++ CPU walker). The host builds
 * it with -DSM_REAL=float. At build time CMake inlines the includes below into the embedded
 * source; with SPACEMESH_KERNEL_DIR set, the host passes -I <dir> instead. */
/* The macro layer must come first, so include sorting stays off here. */
/* clang-format off */
#include "walk_common.h"
#include "walk2d.h"
/* clang-format on */

/* One work-item per ray: each ray is walked in place, from its start state to its end state. */
/* model: SM2_GEODESIC_FLAT or SM2_GEODESIC_SMOOTH (smooth: one Sm2Smooth per triangle). */
__kernel void sm2_walk_rays(__global const Sm2Triangle* triangles, __global const Sm2Smooth* smooth,
                            const int triangle_count, __global Sm2Ray* rays, const int ray_count,
                            const int max_steps, const int model) {
  const int id = (int)get_global_id(0);
  if (id >= ray_count) return;
  Sm2Ray ray = rays[id];
  sm2_walk_model(triangles, smooth, triangle_count, &ray, max_steps, model);
  rays[id] = ray;
}

/* One work-item per ray, recording its path: ray id's points go to points[id * capacity ...],
 * and counts[id] says how many the path has (more than capacity: it overflowed, and only the
 * first capacity were kept; the host reruns it with room for counts[id], opencl_walker2d.cpp).
 * The step is sm2_step_model, the same as sm2_walk_rays'. */
__kernel void sm2_trace_rays(__global const Sm2Triangle* triangles,
                             __global const Sm2Smooth* smooth, const int triangle_count,
                             __global Sm2Ray* rays, const int ray_count, const int max_steps,
                             const int model, __global Sm2PathPoint* points, const int capacity,
                             __global int* counts) {
  const int id = (int)get_global_id(0);
  if (id >= ray_count) return;
  Sm2Ray ray = rays[id];
  counts[id] = sm2_walk_recorded(triangles, smooth, triangle_count, &ray, max_steps, model,
                                 points + (size_t)id * (size_t)capacity, capacity);
  rays[id] = ray;
}

/* Reports the device's layout of the shared structs, so that the host can refuse a device that
 * lays them out differently from its own (static_asserted in walk2d_host.h). */
__kernel void sm2_layout(__global int* out) {
  Sm2Triangle t;
  Sm2Ray r;
  out[0] = (int)sizeof(Sm2Triangle);
  out[1] = (int)((__private char*)&t.boundary[0] - (__private char*)&t);
  out[2] = (int)sizeof(Sm2Ray);
  out[3] = (int)((__private char*)&r.crossings - (__private char*)&r);
  out[4] = (int)((__private char*)&r.max_length - (__private char*)&r);
  Sm2Smooth s;
  out[5] = (int)sizeof(Sm2Smooth);
  out[6] = (int)((__private char*)&s.hinge_sin[0] - (__private char*)&s);
  out[7] = (int)((__private char*)&s.smooth - (__private char*)&s);
  Sm2PathPoint p;
  out[8] = (int)sizeof(Sm2PathPoint);
  out[9] = (int)((__private char*)&p.length - (__private char*)&p);
}
