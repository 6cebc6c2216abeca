// One SIMD target's instance of the flat walk, scalar and in lane groups (simd_walk.h). Built
// once per target (tracer/CMakeLists.txt), with SPACEMESH_LANES_ENTRY naming the entry point and
// SPACEMESH_LANES_NAMESPACE the instance's namespace. It includes nothing but the kernel and the
// C++ headers the kernel needs, so the target's code stays in this namespace (an inline function
// or template of a shared header compiled here could be the one the linker keeps for the whole
// program, with instructions that not every CPU has).
#include "simd_walk.h"

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "walk_common.h"

// std::isfinite and std::sqrt are inline functions of <cmath>; an unoptimised build emits them
// here, as weak symbols with this target's instructions, which the linker may keep for every
// caller in the program. The builtins expand in place instead.
#undef SM_ISFINITE
#define SM_ISFINITE(x) __builtin_isfinite(x)
#undef SM_SQRT
#define SM_SQRT(x) __builtin_sqrt(x)

namespace SPACEMESH_LANES_NAMESPACE {
#define SM_REAL double
// walk_lanes.h builds on walk.h's instance
// clang-format off
#include "walk.h"
#include "walk_lanes.h"
// clang-format on
#undef SM_REAL
}  // namespace SPACEMESH_LANES_NAMESPACE

namespace spacemesh::simd_walk {
void SPACEMESH_LANES_ENTRY(const void* bases, const int32_t* face_boundary, int32_t base_count,
                           const void* starts, void* hits, int32_t count, int32_t max_steps,
                           int lanes) {
  namespace k = SPACEMESH_LANES_NAMESPACE;
  const auto* b = static_cast<const k::sm_base*>(bases);
  const auto* s = static_cast<const k::sm_ray_start*>(starts);
  auto* h = static_cast<k::sm_ray_hit*>(hits);
  if (lanes == 2) {
    k::sm_walk_rays_lanes<2>(b, face_boundary, base_count, s, h, count, max_steps);
  } else if (lanes == 4) {
    k::sm_walk_rays_lanes<4>(b, face_boundary, base_count, s, h, count, max_steps);
  } else if (lanes == 8) {
    k::sm_walk_rays_lanes<8>(b, face_boundary, base_count, s, h, count, max_steps);
  } else {
    for (int32_t n = 0; n < count; ++n)
      h[n] = k::sm_walk_ray(b, face_boundary, base_count, s[n], max_steps);
  }
}
}  // namespace spacemesh::simd_walk
