// Helpers shared by the fidelity study and the speed benchmark.
#pragma once

#include <string>

#include "spacemesh/reference/radial_geodesic.h"

namespace spacemesh::bench {

// "CPU model, N hardware threads", from /proc/cpuinfo where it exists.
std::string machine_description();

// The exact reference of a space the registry gives one (FidelityDefaults::radial_reference), at
// the space's default parameters and domain.
reference::RadialSpace radial_reference(const std::string& space);

}  // namespace spacemesh::bench
