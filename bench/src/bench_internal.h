// Helpers shared by the fidelity study and the speed benchmark.
#pragma once

#include <string>

namespace spacemesh::bench {

// "CPU model, N hardware threads", from /proc/cpuinfo where it exists.
std::string machine_description();

}  // namespace spacemesh::bench
