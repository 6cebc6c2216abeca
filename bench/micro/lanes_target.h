// The lane-group walk (walk_lanes.h) and the scalar walk it is measured against, compiled for one
// SIMD target in a translation unit of their own (lanes_target.cpp, built once per target with
// that target's flags and -ffp-contract=off), so that no other code of the benchmark takes the
// target's instructions. The records are walk.h's double instance (kernel_double's layout); the
// pointers are passed untyped because each target's instance has its own namespace.
#pragma once

#include <cstdint>

namespace spacemesh_lanes_target {
// Walks starts[0..count) (sm_ray_start<double>) into hits (sm_ray_hit<double>) on the double
// records (sm_base<double>) with `lanes` rays per group (1: the scalar walk, sm_walk_ray; 2, 4
// or 8: sm_walk_rays_lanes).
using WalkFunction = void (*)(const void* bases, const int32_t* face_boundary, int32_t base_count,
                              const void* starts, void* hits, int32_t count, int32_t max_steps,
                              int lanes);
void walk_avx2(const void* bases, const int32_t* face_boundary, int32_t base_count,
               const void* starts, void* hits, int32_t count, int32_t max_steps, int lanes);
void walk_avx512(const void* bases, const int32_t* face_boundary, int32_t base_count,
                 const void* starts, void* hits, int32_t count, int32_t max_steps, int lanes);
}  // namespace spacemesh_lanes_target
