#include <fstream>
#include <stdexcept>
#include <thread>

#include "bench_internal.h"
#include "spacemesh/meshing/domain.h"
#include "spacemesh/meshing/spaces.h"

namespace spacemesh::bench {

std::string machine_description() {
  std::string model = "unknown CPU";
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) model = line.substr(colon + 2);
      break;
    }
  }
  return model + ", " + std::to_string(std::thread::hardware_concurrency()) + " hardware threads";
}

reference::RadialSpace radial_reference(const std::string& space) {
  const SpaceInfo& info = space_info(space);
  if (info.fidelity.radial_reference.empty())
    throw std::invalid_argument("bench: space '" + space + "' has no exact radial reference");
  std::map<std::string, double> parameters = parameter_values(space);
  // A space meshed over a default shell or ball passes its radii; the others (blackhole) fix
  // their shell by their parameters.
  if (!info.default_domain.empty()) {
    const Domain domain = parse_domain(info.default_domain, "domain");
    if (domain.kind != Domain::Kind::kShell && domain.kind != Domain::Kind::kBall)
      throw std::invalid_argument("bench: space '" + space + "' has no radial default domain");
    parameters["r_in"] = domain.kind == Domain::Kind::kShell ? domain.inner_radius : 0.0;
    parameters["r_out"] = domain.outer_radius;
  }
  return reference::radial_space(info.fidelity.radial_reference, parameters);
}

}  // namespace spacemesh::bench
