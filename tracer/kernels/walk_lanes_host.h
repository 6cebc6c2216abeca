// Host instances of the lane-group flat walk (walk_lanes.h) beside walk_host.h's, in the same
// namespaces, at the project's flags. The CPU walker runs its own instances, built for AVX2 and
// AVX-512 (tracer/src/simd_walk.cpp); these are for tests/tracer/lanes_walk_test.cpp, which checks
// the hits, and the micro-benchmark's project-flags rows (lanes_benchmark/*Lanes*).
#pragma once

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "walk_host.h"

#define SM_INSTANCE_HEADER "walk_lanes.h"
#include "walk_instances.h"
#undef SM_INSTANCE_HEADER
