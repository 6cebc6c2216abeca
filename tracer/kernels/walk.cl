/* OpenCL entry point of the geodesic walk. The walk itself is in walk.h, shared with the C++ CPU
 * reference. The host builds this with -DSM_REAL=float (or double plus -DSM_USE_DOUBLE where the
 * device has cl_khr_fp64). At build time CMake inlines the includes below into the embedded
 * source; with SPACEMESH_KERNEL_DIR set, the host passes -I <dir> instead. */
/* The macro layer must come first, so include sorting stays off here. */
/* clang-format off */
#include "walk_common.h"
#include "walk.h"
#include "walk_smooth.h"
#include "walk_smooth_quadratic.h"
#include "walk_connection.h"
#include "walk_objects.h"
#include "walk_compact.h"
/* clang-format on */

/* One work-item per ray. */
__kernel void sm_walk_rays(__global const sm_base* bases, __global const int* face_boundary,
                           const int base_count, __global const sm_ray_start* starts,
                           __global sm_ray_hit* hits, const int ray_count, const int max_steps) {
  const int id = (int)get_global_id(0);
  if (id >= ray_count) return;
  hits[id] = sm_walk_ray(bases, face_boundary, base_count, starts[id], max_steps);
}

/* Reports the device's struct layout so the host can refuse a device whose compiler lays the
 * shared structs out differently from the host (the host static_asserts its own). */
__kernel void sm_layout(__global int* out) {
  sm_base b;
  sm_ray_hit hit;
  out[0] = (int)sizeof(sm_base);
  out[1] = (int)sizeof(sm_ray_start);
  out[2] = (int)sizeof(sm_ray_hit);
  out[3] = (int)((__private char*)&b.cpair - (__private char*)&b);
  out[4] = (int)((__private char*)&hit.steps - (__private char*)&hit);
  out[5] = (int)((__private char*)&hit.du - (__private char*)&hit);
}

/* One work-item per ray on the compact records (walk_compact.h: one record per tet, the frames
 * derived at each passage), flat geodesics only; base_count is 12 per tet as for the bases. */
__kernel void sm_walk_rays_compact(__global const sm_tet_compact* tets,
                                   __global const int* face_boundary, const int base_count,
                                   __global const sm_ray_start* starts, __global sm_ray_hit* hits,
                                   const int ray_count, const int max_steps) {
  const int id = (int)get_global_id(0);
  if (id >= ray_count) return;
  hits[id] = sm_walk_ray_compact(tets, face_boundary, base_count, starts[id], max_steps);
}

/* The compact records' layout, checked by the host like sm_layout's. */
__kernel void sm_layout_compact(__global int* out) {
  sm_tet_compact t;
  out[0] = (int)sizeof(sm_tet_compact);
  out[1] = (int)((__private char*)&t.inv_two_area[0] - (__private char*)&t);
  out[2] = (int)((__private char*)&t.cpair0[0] - (__private char*)&t);
}

/* One work-item per ray in a geodesic model (SM_GEODESIC_*, walk_smooth.h). */
__kernel void sm_walk_rays_model(__global const sm_base* bases,
                                 __global const sm_tet_smooth* smooth,
                                 __global const int* face_boundary, const int base_count,
                                 __global const sm_ray_start* starts, __global sm_ray_hit* hits,
                                 const int ray_count, const int max_steps, const int model) {
  const int id = (int)get_global_id(0);
  if (id >= ray_count) return;
  hits[id] =
      sm_walk_ray_model(bases, smooth, face_boundary, base_count, starts[id], max_steps, model);
}

/* The smooth records' layout, checked by the host like sm_layout's. */
__kernel void sm_layout_smooth(__global int* out) {
  sm_tet_smooth s;
  out[0] = (int)sizeof(sm_tet_smooth);
  out[1] = (int)((__private char*)&s.hinge_sin[0] - (__private char*)&s);
  out[2] = (int)((__private char*)&s.carry - (__private char*)&s);
}

/* One work-item per ray in the quadratic-normal model (walk_smooth_quadratic.h). */
__kernel void sm_walk_rays_quadratic(__global const sm_base* bases,
                                     __global const sm_tet_smooth_quadratic* quadratic,
                                     __global const int* face_boundary, const int base_count,
                                     __global const sm_ray_start* starts, __global sm_ray_hit* hits,
                                     const int ray_count, const int max_steps) {
  const int id = (int)get_global_id(0);
  if (id >= ray_count) return;
  sm_ray ray;
  sm_ray_init(&ray, starts[id], base_count);
  while (sm_walk_continues(&ray, max_steps))
    sm_walk_step_smooth_quadratic(bases, quadratic, face_boundary, &ray);
  hits[id] = sm_ray_result(&ray);
}

/* The quadratic records' layout, checked by the host like sm_layout's. */
__kernel void sm_layout_smooth_quadratic(__global int* out) {
  sm_tet_smooth_quadratic s;
  out[0] = (int)sizeof(sm_tet_smooth_quadratic);
  out[1] = (int)((__private char*)&s.tangent[0] - (__private char*)&s);
  out[2] = (int)((__private char*)&s.hinge_cos[0] - (__private char*)&s);
  out[3] = (int)((__private char*)&s.hinge_sin[0] - (__private char*)&s);
  out[4] = (int)((__private char*)&s.carry - (__private char*)&s);
}

/* One work-item per ray in the interpolated-connection model (walk_connection.h). */
__kernel void sm_walk_rays_connection(__global const sm_base* bases,
                                      __global const sm_tet_connection* connection,
                                      __global const int* face_boundary, const int base_count,
                                      __global const sm_ray_start* starts,
                                      __global sm_ray_hit* hits, const int ray_count,
                                      const int max_steps) {
  const int id = (int)get_global_id(0);
  if (id >= ray_count) return;
  sm_ray ray;
  sm_ray_init(&ray, starts[id], base_count);
  while (sm_walk_continues(&ray, max_steps))
    sm_walk_step_connection(bases, connection, face_boundary, &ray);
  hits[id] = sm_ray_result(&ray);
}

/* The connection records' size, checked by the host like sm_layout's. */
__kernel void sm_layout_connection(__global int* out) {
  out[0] = (int)sizeof(sm_tet_connection);
}

/* One work-item per ray among objects (walk_objects.h), in any geodesic model; `smooth` holds the
 * linear smooth models' records and `quadratic` the quadratic one's (the other, both for the flat
 * model, may be null). */
__kernel void sm_walk_rays_objects(__global const sm_base* bases,
                                   __global const sm_tet_smooth* smooth,
                                   __global const sm_tet_smooth_quadratic* quadratic,
                                   __global const int* face_boundary, const int base_count,
                                   __global const sm_object* objects, __global const int* tet_start,
                                   __global const int* tet_objects,
                                   __global const sm_tet_chart* tet_chart,
                                   __global const sm_ray_start* starts, __global sm_ray_hit* hits,
                                   const int ray_count, const int max_steps, const int model) {
  const int id = (int)get_global_id(0);
  if (id >= ray_count) return;
  hits[id] = sm_walk_ray_objects(bases, smooth, quadratic, face_boundary, base_count, objects,
                                 tet_start, tet_objects, tet_chart, starts[id], max_steps, model);
}

/* The object records' layout, checked by the host like sm_layout's. */
__kernel void sm_layout_objects(__global int* out) {
  sm_object o;
  out[0] = (int)sizeof(sm_object);
  out[1] = (int)((__private char*)&o.shape - (__private char*)&o);
  out[2] = (int)sizeof(sm_tet_chart);
}

/* Several rays in flight per work-item (issue 17): work-item g walks rays
 * [g * rays_per_item, (g + 1) * rays_per_item), up to `lanes` (<= SM_MAX_LANES) at a time, one
 * step of each in turn; a lane whose ray has ended takes the next ray of the work-item's range.
 * Each ray's arithmetic is sm_walk_ray's (or sm_walk_ray_model's), in the same order, so the hits
 * are the one-ray-per-work-item hits bit for bit. The gain sought is that one ray's load of its
 * next record overlaps another ray's arithmetic: on a CPU device (PoCL) a work-item is scalar
 * code walking one dependent chain, as on the host. `smooth` holds the records of the linear
 * smooth models and `quadratic` those of the quadratic one; the other (both for the flat model)
 * may be null. */
#define SM_MAX_LANES 8

/* Starts rays of [*next, last) in `ray` until one is still running; returns its index, or -1
 * when the range is used up. A ray that ends where it starts gets its hit at once. */
static inline int sm_lane_refill(sm_ray* ray, __global const sm_ray_start* starts,
                                 __global sm_ray_hit* hits, int* next, const int last,
                                 const int base_count, const int max_steps) {
  while (*next < last) {
    const int n = (*next)++;
    sm_ray_init(ray, starts[n], base_count);
    if (sm_walk_continues(ray, max_steps)) return n;
    hits[n] = sm_ray_result(ray);
  }
  return -1;
}

__kernel void sm_walk_rays_lanes(__global const sm_base* bases,
                                 __global const sm_tet_smooth* smooth,
                                 __global const sm_tet_smooth_quadratic* quadratic,
                                 __global const int* face_boundary, const int base_count,
                                 __global const sm_ray_start* starts, __global sm_ray_hit* hits,
                                 const int ray_count, const int max_steps, const int model,
                                 const int lanes, const int rays_per_item) {
  const int first = (int)get_global_id(0) * rays_per_item;
  if (first >= ray_count) return;
  const int last = min(first + rays_per_item, ray_count);
  const int lane_count = clamp(lanes, 1, SM_MAX_LANES);
  sm_ray ray[SM_MAX_LANES];
  int index[SM_MAX_LANES];
  int next = first;
  int busy = 0;
  for (int l = 0; l < lane_count; ++l) {
    index[l] = sm_lane_refill(&ray[l], starts, hits, &next, last, base_count, max_steps);
    busy += index[l] >= 0;
  }
  while (busy > 0) {
    for (int l = 0; l < lane_count; ++l) {
      if (index[l] < 0) continue;
      if (model == SM_GEODESIC_FLAT)
        sm_walk_step(bases, face_boundary, &ray[l]);
      else if (model == SM_GEODESIC_SMOOTH_QUADRATIC)
        sm_walk_step_smooth_quadratic(bases, quadratic, face_boundary, &ray[l]);
      else
        sm_walk_step_smooth(bases, smooth, face_boundary, &ray[l], model);
      if (!sm_walk_continues(&ray[l], max_steps)) {
        hits[index[l]] = sm_ray_result(&ray[l]);
        index[l] = sm_lane_refill(&ray[l], starts, hits, &next, last, base_count, max_steps);
        busy -= index[l] < 0;
      }
    }
  }
}
