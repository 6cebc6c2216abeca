// Internal: the lane-group flat walk (walk_lanes.h) in double, compiled for one SIMD target per
// translation unit (simd_walk.cpp, built once per target with that target's flags and
// -ffp-contract=off, tracer/CMakeLists.txt), so that no other code of the library takes the
// target's instructions, and the scalar walk of the same object for comparison. The records are
// walk.h's double instance (kernel_double's layout); the pointers are untyped because each
// target's instance of the kernel has a namespace of its own.
#pragma once

#include <cstdint>

namespace spacemesh::simd_walk {
// Walks starts[0..count) (sm_ray_start<double>) into hits[0..count) (sm_ray_hit<double>) on the
// double records (sm_base<double>) with `lanes` rays per group (2, 4 or 8: sm_walk_rays_lanes;
// anything else: the scalar walk, sm_walk_ray, one ray after the other). The hits are
// sm_walk_ray's bit for bit either way.
using WalkFunction = void (*)(const void* bases, const int32_t* face_boundary, int32_t base_count,
                              const void* starts, void* hits, int32_t count, int32_t max_steps,
                              int lanes);
// Defined only on x86-64 builds with GCC or Clang (SPACEMESH_SIMD_WALK); call each only on a CPU
// that has its target (target_function below checks).
void walk_avx2(const void* bases, const int32_t* face_boundary, int32_t base_count,
               const void* starts, void* hits, int32_t count, int32_t max_steps, int lanes);
void walk_avx512(const void* bases, const int32_t* face_boundary, int32_t base_count,
                 const void* starts, void* hits, int32_t count, int32_t max_steps, int lanes);

// The widest target this CPU has, with its lane count (the register width in doubles: 4 for
// AVX2 and FMA, 8 for AVX-512 F/VL/DQ), or a null function where it has none or the build has
// no target objects. The name is "avx2", "avx512" or "".
struct TargetWalk {
  WalkFunction walk = nullptr;
  int lanes = 1;
  const char* name = "";
};
TargetWalk target_walk();
// The entry of target "avx2" or "avx512" where the build has it and this CPU runs it, else null.
WalkFunction target_function(const char* name);
}  // namespace spacemesh::simd_walk
