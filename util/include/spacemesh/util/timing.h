// Wall-clock timing for progress lines, reports and benchmarks.
#pragma once

#include <chrono>

namespace spacemesh {

using SteadyClock = std::chrono::steady_clock;

inline double seconds_since(SteadyClock::time_point start) {
  return std::chrono::duration<double>(SteadyClock::now() - start).count();
}

}  // namespace spacemesh
