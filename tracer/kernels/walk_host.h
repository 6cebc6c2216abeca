// Host (C++) instantiations of the shared walk kernel: once in double (the CPU reference) and
// once in float (the same arithmetic as the default OpenCL build), each in its own namespace.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "kernel_records.h"
#include "walk_common.h"

namespace spacemesh::kernel_double {
#define SM_REAL double
// Each header builds on the ones before it (walk_objects.h on all three walks), so include
// sorting stays off here.
// clang-format off
#include "walk.h"
#include "walk_smooth.h"
#include "walk_smooth_quadratic.h"
#include "walk_connection.h"
#include "walk_objects.h"
// clang-format on
#undef SM_REAL
}  // namespace spacemesh::kernel_double

namespace spacemesh::kernel_float {
#define SM_REAL float
// Each header builds on the ones before it (walk_objects.h on all three walks), so include
// sorting stays off here.
// clang-format off
#include "walk.h"
#include "walk_smooth.h"
#include "walk_smooth_quadratic.h"
#include "walk_connection.h"
#include "walk_objects.h"
// clang-format on
#undef SM_REAL
}  // namespace spacemesh::kernel_float

namespace spacemesh {
// The layouts the .bases loader, the OpenCL buffers and walk.cl's sm_layout all rely on.
static_assert(sizeof(kernel_double::sm_base) == 80, "sm_base<double> layout");
static_assert(offsetof(kernel_double::sm_base, inv_d) == 48, "sm_base<double> layout");
static_assert(offsetof(kernel_double::sm_base, cpair) == 72, "sm_base<double> layout");
static_assert(offsetof(kernel_float::sm_base, inv_d) == 24, "sm_base<float> layout");
static_assert(sizeof(kernel_float::sm_base) == 40, "sm_base<float> layout");
static_assert(offsetof(kernel_float::sm_base, cpair) == 36, "sm_base<float> layout");
static_assert(sizeof(kernel_float::sm_ray_start) == 36, "sm_ray_start<float> layout");
static_assert(offsetof(kernel_float::sm_ray_start, base) == 24, "sm_ray_start<float> layout");
static_assert(sizeof(kernel_double::sm_ray_start) == 64, "sm_ray_start<double> layout");
static_assert(sizeof(kernel_float::sm_ray_hit) == 52, "sm_ray_hit<float> layout");
static_assert(offsetof(kernel_float::sm_ray_hit, du) == 12, "sm_ray_hit<float> layout");
static_assert(offsetof(kernel_float::sm_ray_hit, steps) == 44, "sm_ray_hit<float> layout");
static_assert(sizeof(kernel_double::sm_ray_hit) == 80, "sm_ray_hit<double> layout");
static_assert(offsetof(kernel_double::sm_ray_hit, du) == 24, "sm_ray_hit<double> layout");
static_assert(offsetof(kernel_double::sm_ray_hit, steps) == 72, "sm_ray_hit<double> layout");
static_assert(sizeof(kernel_double::sm_tet_smooth) == 232, "sm_tet_smooth<double> layout");
static_assert(offsetof(kernel_double::sm_tet_smooth, hinge_sin) == 192,
              "sm_tet_smooth<double> layout");
static_assert(offsetof(kernel_double::sm_tet_smooth, carry) == 224, "sm_tet_smooth<double> layout");
static_assert(sizeof(kernel_float::sm_tet_smooth) == 116, "sm_tet_smooth<float> layout");
static_assert(offsetof(kernel_float::sm_tet_smooth, hinge_sin) == 96,
              "sm_tet_smooth<float> layout");
static_assert(offsetof(kernel_float::sm_tet_smooth, carry) == 112, "sm_tet_smooth<float> layout");
static_assert(sizeof(kernel_double::sm_tet_smooth_quadratic) == 472,
              "sm_tet_smooth_quadratic<double> layout");
static_assert(offsetof(kernel_double::sm_tet_smooth_quadratic, tangent) == 80,
              "sm_tet_smooth_quadratic<double> layout");
static_assert(offsetof(kernel_double::sm_tet_smooth_quadratic, hinge_cos) == 400,
              "sm_tet_smooth_quadratic<double> layout");
static_assert(offsetof(kernel_double::sm_tet_smooth_quadratic, hinge_sin) == 432,
              "sm_tet_smooth_quadratic<double> layout");
static_assert(offsetof(kernel_double::sm_tet_smooth_quadratic, carry) == 464,
              "sm_tet_smooth_quadratic<double> layout");
static_assert(sizeof(kernel_float::sm_tet_smooth_quadratic) == 236,
              "sm_tet_smooth_quadratic<float> layout");
static_assert(offsetof(kernel_float::sm_tet_smooth_quadratic, tangent) == 40,
              "sm_tet_smooth_quadratic<float> layout");
static_assert(offsetof(kernel_float::sm_tet_smooth_quadratic, hinge_cos) == 200,
              "sm_tet_smooth_quadratic<float> layout");
static_assert(offsetof(kernel_float::sm_tet_smooth_quadratic, hinge_sin) == 216,
              "sm_tet_smooth_quadratic<float> layout");
static_assert(offsetof(kernel_float::sm_tet_smooth_quadratic, carry) == 232,
              "sm_tet_smooth_quadratic<float> layout");
static_assert(sizeof(kernel_double::sm_tet_connection) == 405 * 8, "sm_tet_connection layout");
static_assert(offsetof(kernel_double::sm_tet_connection, metric) == 21 * 8,
              "sm_tet_connection layout");
static_assert(offsetof(kernel_double::sm_tet_connection, christoffel) == 45 * 8,
              "sm_tet_connection layout");
static_assert(sizeof(kernel_float::sm_tet_connection) == 405 * 4, "sm_tet_connection layout");
static_assert(offsetof(kernel_float::sm_tet_connection, christoffel) == 45 * 4,
              "sm_tet_connection layout");
static_assert(sizeof(kernel_double::sm_object) == 136, "sm_object<double> layout");
static_assert(offsetof(kernel_double::sm_object, shape) == 128, "sm_object<double> layout");
static_assert(sizeof(kernel_float::sm_object) == 72, "sm_object<float> layout");
static_assert(offsetof(kernel_float::sm_object, shape) == 64, "sm_object<float> layout");
static_assert(sizeof(kernel_double::sm_tet_chart) == 96, "sm_tet_chart<double> layout");
static_assert(sizeof(kernel_float::sm_tet_chart) == 48, "sm_tet_chart<float> layout");
}  // namespace spacemesh
