/* The macro layer that lets walk.h compile unchanged as OpenCL C (device) and as C++ (host).
 * Everything that differs between the two languages lives here; walk.h itself uses only the
 * shared C subset: structs, fixed-size arrays, scalar arithmetic, and these macros. */
#ifndef SPACEMESH_WALK_COMMON_H
#define SPACEMESH_WALK_COMMON_H

#ifdef __OPENCL_VERSION__
/* ---- OpenCL C ---- */
#if defined(SM_USE_DOUBLE)
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
#endif
/* No fused multiply-adds: the host build does not contract either, so float results on a CPU
 * OpenCL device match the host's float build bit for bit, not merely to rounding. */
#pragma OPENCL FP_CONTRACT OFF
#define SM_GLOBAL __global
#define SM_CONSTANT __constant
#define SM_FUNC static inline
#define SM_INT int
#define SM_SQRT(x) sqrt(x)
#define SM_ISFINITE(x) isfinite(x)
#define SM_INFINITY INFINITY
/* The device relies on the loader: every index in a validated mesh is in range. */
#define SM_CHECK_INDEX(index, count, what)
#else
/* ---- C++ host: the includer provides <cmath>, <cstdint> and `using std::...` ---- */
#define SM_GLOBAL
#define SM_CONSTANT static const
#define SM_FUNC inline
#define SM_INT int32_t
#define SM_SQRT(x) std::sqrt(x)
#define SM_ISFINITE(x) std::isfinite(x)
#define SM_INFINITY INFINITY
/* Debug builds of the CPU reference (cmake -DSPACEMESH_KERNEL_BOUNDS_CHECKS=ON, on in the
 * sanitizer build) assert every index the walk reads through, so a loader that let a bad index
 * through fails loudly at the read instead of reading another tet's data. */
#ifdef SM_BOUNDS_CHECKS
#include <cstdio>
#include <cstdlib>
#define SM_CHECK_INDEX(index, count, what)                                                       \
  do {                                                                                           \
    if ((index) < 0 || (index) >= (count)) {                                                     \
      std::fprintf(stderr, "walk kernel bounds check: %s %ld outside [0, %ld) at %s:%d\n", what, \
                   static_cast<long>(index), static_cast<long>(count), __FILE__, __LINE__);      \
      std::abort();                                                                              \
    }                                                                                            \
  } while (0)
#else
#define SM_CHECK_INDEX(index, count, what)
#endif
#endif

/* Per-ray status codes; 0 means the ray is still walking. The host's RayStatus (walker.h) takes
 * these values; kernel_buffers.h static_asserts that the two agree. */
#define SM_STATUS_RUNNING 0
#define SM_STATUS_BOUNDARY 1
#define SM_STATUS_MAX_STEPS 2
#define SM_STATUS_DEGENERATE 3
/* The ray met an object (walk_objects.h); 4 is the host's own "outside". */
#define SM_STATUS_OBJECT 5
/* The ray reached its length bound (sm_ray_start.max_length) inside a tet. */
#define SM_STATUS_LENGTH 6

/* Exit faces, in the fixed order that also breaks ties (first wins): the base face (w = 0), the
 * pair's face (v = 0), the prev-pair's face (u = 0) and the next-pair's face (1-u-v-w = 0). */
#define SM_EXIT_BASE 0
#define SM_EXIT_PAIR 1
#define SM_EXIT_PREV_PAIR 2
#define SM_EXIT_NEXT_PAIR 3

#endif /* SPACEMESH_WALK_COMMON_H */
