// Host (C++) instantiations of the 2D walk (walk2d.h): in double (the CPU walker) and in float
// (the arithmetic of walk2d.cl), each in its own namespace, as walk_host.h does for 3D.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "walk_common.h"

namespace spacemesh::kernel2d_double {
#define SM_REAL double
#include "walk2d.h"
#undef SM_REAL
}  // namespace spacemesh::kernel2d_double

namespace spacemesh::kernel2d_float {
#define SM_REAL float
#include "walk2d.h"
#undef SM_REAL
}  // namespace spacemesh::kernel2d_float

namespace spacemesh {
// The layouts the OpenCL 2D buffers and walk2d.cl's sm2_layout rely on (float is what is
// uploaded; double is the CPU walker's own and is pinned so that a change to the struct is seen).
static_assert(sizeof(kernel2d_float::Sm2Triangle) == 48, "Sm2Triangle<float> layout");
static_assert(offsetof(kernel2d_float::Sm2Triangle, neighbour) == 12, "Sm2Triangle<float> layout");
static_assert(offsetof(kernel2d_float::Sm2Triangle, boundary) == 36, "Sm2Triangle<float> layout");
static_assert(sizeof(kernel2d_float::Sm2Ray) == 44, "Sm2Ray<float> layout");
static_assert(offsetof(kernel2d_float::Sm2Ray, dx) == 16, "Sm2Ray<float> layout");
static_assert(offsetof(kernel2d_float::Sm2Ray, crossings) == 28, "Sm2Ray<float> layout");
static_assert(offsetof(kernel2d_float::Sm2Ray, max_length) == 40, "Sm2Ray<float> layout");
static_assert(sizeof(kernel2d_float::Sm2Smooth) == 64, "Sm2Smooth<float> layout");
static_assert(offsetof(kernel2d_float::Sm2Smooth, hinge_cos) == 36, "Sm2Smooth<float> layout");
static_assert(offsetof(kernel2d_float::Sm2Smooth, hinge_sin) == 48, "Sm2Smooth<float> layout");
static_assert(offsetof(kernel2d_float::Sm2Smooth, smooth) == 60, "Sm2Smooth<float> layout");
static_assert(sizeof(kernel2d_float::Sm2PathPoint) == 20, "Sm2PathPoint<float> layout");
static_assert(offsetof(kernel2d_float::Sm2PathPoint, length) == 16, "Sm2PathPoint<float> layout");
static_assert(sizeof(kernel2d_double::Sm2Smooth) == 128, "Sm2Smooth<double> layout");
static_assert(offsetof(kernel2d_double::Sm2Smooth, smooth) == 120, "Sm2Smooth<double> layout");
static_assert(sizeof(kernel2d_double::Sm2Triangle) == 64, "Sm2Triangle<double> layout");
static_assert(sizeof(kernel2d_double::Sm2Ray) == 80, "Sm2Ray<double> layout");
static_assert(offsetof(kernel2d_double::Sm2Ray, max_length) == 72, "Sm2Ray<double> layout");
}  // namespace spacemesh
