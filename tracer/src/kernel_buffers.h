// Internal: conversions between the C++ API types and the shared kernel's structs, for either
// host instantiation of walk.h (double or float).
#pragma once

#include <string>
#include <vector>

#include "spacemesh/tracer/bases.h"
#include "spacemesh/tracer/smooth.h"
#include "spacemesh/tracer/walker.h"
#include "walk_host.h"

namespace spacemesh {

// Namespaces cannot be template arguments, so each instantiation is wrapped in a traits struct.
#define SPACEMESH_KERNEL_TRAITS(TRAITS, NS, REAL)                                               \
  struct TRAITS {                                                                               \
    using real = REAL;                                                                          \
    using sm_base = NS::sm_base;                                                                \
    using sm_ray_start = NS::sm_ray_start;                                                      \
    using sm_ray_hit = NS::sm_ray_hit;                                                          \
    using sm_ray = NS::sm_ray;                                                                  \
    static sm_ray_hit sm_walk_ray(const sm_base* bases, const int32_t* face_boundary,           \
                                  int32_t base_count, sm_ray_start start, int32_t max_steps) {  \
      return NS::sm_walk_ray(bases, face_boundary, base_count, start, max_steps);               \
    }                                                                                           \
    static void sm_ray_init(sm_ray* ray, sm_ray_start start, int32_t base_count) {              \
      NS::sm_ray_init(ray, start, base_count);                                                  \
    }                                                                                           \
    static void sm_walk_step(const sm_base* bases, const int32_t* face_boundary, sm_ray* ray) { \
      NS::sm_walk_step(bases, face_boundary, ray);                                              \
    }                                                                                           \
    static sm_ray_hit sm_ray_result(const sm_ray* ray) { return NS::sm_ray_result(ray); }       \
    using sm_tet_smooth = NS::sm_tet_smooth;                                                    \
    static sm_ray_hit sm_walk_ray_model(const sm_base* bases, const sm_tet_smooth* smooth,      \
                                        const int32_t* face_boundary, int32_t base_count,       \
                                        sm_ray_start start, int32_t max_steps, int32_t model) { \
      return NS::sm_walk_ray_model(bases, smooth, face_boundary, base_count, start, max_steps,  \
                                   model);                                                      \
    }                                                                                           \
    static void sm_walk_step_smooth(const sm_base* bases, const sm_tet_smooth* smooth,          \
                                    const int32_t* face_boundary, sm_ray* ray, int32_t model) { \
      NS::sm_walk_step_smooth(bases, smooth, face_boundary, ray, model);                        \
    }                                                                                           \
  };
SPACEMESH_KERNEL_TRAITS(KernelDouble, kernel_double, double)
SPACEMESH_KERNEL_TRAITS(KernelFloat, kernel_float, float)
#undef SPACEMESH_KERNEL_TRAITS

template <typename K>
std::vector<typename K::sm_base> kernel_bases(const PackedMesh& mesh) {
  return make_kernel_bases<typename K::sm_base>(mesh.bases);
}

template <typename K>
std::vector<typename K::sm_tet_smooth> kernel_smooth(const PackedMesh& mesh) {
  return make_kernel_smooth<typename K::sm_tet_smooth>(smooth_tets(mesh));
}

// The kernel's model code (walk_smooth.h's SM_GEODESIC_*).
inline int32_t kernel_model(GeodesicModel model) {
  switch (model) {
    case GeodesicModel::kFlat:
      return SM_GEODESIC_FLAT;
    case GeodesicModel::kSmooth:
      return SM_GEODESIC_SMOOTH;
    case GeodesicModel::kSmoothUnlifted:
      return SM_GEODESIC_SMOOTH_UNLIFTED;
  }
  return SM_GEODESIC_FLAT;
}

// A walker description's note of its model: nothing for the flat walk, ", smooth geodesics" etc.
inline std::string model_suffix(GeodesicModel model) {
  if (model == GeodesicModel::kFlat) return "";
  return std::string(", ") + geodesic_model_name(model) + " geodesics";
}

template <typename K>
typename K::sm_ray_start to_kernel_start(const RayStart& ray) {
  using R = typename K::real;
  typename K::sm_ray_start s;
  s.u = static_cast<R>(ray.position[0]);
  s.v = static_cast<R>(ray.position[1]);
  s.w = static_cast<R>(ray.position[2]);
  s.du = static_cast<R>(ray.direction[0]);
  s.dv = static_cast<R>(ray.direction[1]);
  s.dw = static_cast<R>(ray.direction[2]);
  s.base = ray.base;
  s.padding = 0;
  return s;
}

template <typename Hit>
RayHit from_kernel_hit(const Hit& hit) {
  RayHit out;
  switch (hit.status) {
    case SM_STATUS_BOUNDARY:
      out.status = RayStatus::kBoundary;
      break;
    case SM_STATUS_MAX_STEPS:
      out.status = RayStatus::kMaxSteps;
      break;
    default:
      out.status = RayStatus::kDegenerate;
      break;
  }
  out.base = hit.base;
  out.position = {static_cast<double>(hit.u), static_cast<double>(hit.v),
                  static_cast<double>(hit.w)};
  out.length = static_cast<double>(hit.length);
  out.crossings = hit.crossings;
  out.steps = hit.steps;
  out.boundary_id = hit.boundary;
  return out;
}

// The embedded OpenCL source (generated at build time from tracer/kernels/walk.cl).
const std::string& embedded_walk_kernel_source();

}  // namespace spacemesh
