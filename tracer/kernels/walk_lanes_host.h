// Host instances of the lane-group flat walk (walk_lanes.h) beside walk_host.h's, in the same
// namespaces. The CPU walker does not use it: docs/performance.md measures it against the scalar
// walk (micro-benchmark rows BM_Lanes*), and tests/tracer/lanes_walk_test.cpp checks its hits.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "walk_host.h"

#define SM_INSTANCE_HEADER "walk_lanes.h"
#include "walk_instances.h"
#undef SM_INSTANCE_HEADER
