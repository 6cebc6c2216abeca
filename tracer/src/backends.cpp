// The walker backend table and device-spec parsing. OpenCL is optional at configure time
// (SPACEMESH_OPENCL): without it the table still lists the backend, marked as not built, and
// the OpenCL entry points below answer "none" instead of linking an OpenCL library.
#include "spacemesh/tracer/backends.h"

#include <cstdio>

#include "spacemesh/util/error.h"

namespace spacemesh {

namespace {

#ifdef SPACEMESH_WITH_OPENCL
constexpr bool kOpenClBuilt = true;
#else
constexpr bool kOpenClBuilt = false;
#endif

std::string not_built(const char* name, const char* option) {
  return std::string(name) + ": not built (this build was configured with " + option + "=OFF)";
}

}  // namespace

#ifndef SPACEMESH_WITH_OPENCL
std::vector<OpenClDeviceInfo> list_opencl_devices() {
  return {};
}

std::unique_ptr<Walker> make_opencl_walker(const PackedMesh&, int, int, Precision,
                                           std::optional<size_t>, GeodesicModel, int, WalkLayout) {
  throw Error(not_built("opencl", "SPACEMESH_OPENCL"));
}

std::unique_ptr<SurfaceRayWalker> make_opencl_surface_ray_walker(const SurfaceWalker&, int, int) {
  throw Error(not_built("opencl", "SPACEMESH_OPENCL"));
}
#endif

DeviceSpec parse_device_spec(const std::string& text) {
  DeviceSpec spec;
  if (text == "auto") return spec;
  if (text == "cpu") {
    spec.kind = DeviceSpec::Kind::kCpu;
    return spec;
  }
  spec.kind = DeviceSpec::Kind::kOpenCl;
  if (text == "opencl") return spec;
  if (text.rfind("opencl:", 0) == 0) {
    char trailing = 0;
    if (std::sscanf(text.c_str() + 7, "%d:%d%c", &spec.platform, &spec.device, &trailing) == 2)
      return spec;
  }
  throw Error("device must be auto, cpu, opencl or opencl:P:D, not '" + text + "'",
              ErrorKind::kUsage);
}

Precision parse_precision(const std::string& text) {
  if (text == "float") return Precision::kFloat;
  if (text == "double") return Precision::kDouble;
  throw Error("precision must be float or double, not '" + text + "'", ErrorKind::kUsage);
}

const std::vector<WalkerBackend>& walker_backends() {
  static const std::vector<WalkerBackend> backends = {
      {"cpu", true, nullptr, Precision::kDouble,
       [](const PackedMesh& mesh, const DeviceSpec&, Precision precision, GeodesicModel geodesics,
          WalkLayout layout) { return make_cpu_walker(mesh, precision, 0, geodesics, 0, layout); }},
      {"opencl", kOpenClBuilt, "SPACEMESH_OPENCL", Precision::kFloat,
       [](const PackedMesh& mesh, const DeviceSpec& spec, Precision precision,
          GeodesicModel geodesics, WalkLayout layout) {
         return make_opencl_walker(mesh, spec.platform, spec.device, precision, std::nullopt,
                                   geodesics, 0, layout);
       }},
  };
  return backends;
}

const WalkerBackend& walker_backend(const std::string& name) {
  for (const WalkerBackend& backend : walker_backends())
    if (name == backend.name) return backend;
  throw Error("no walker backend named '" + name + "'");
}

std::unique_ptr<Walker> make_walker(const PackedMesh& mesh, const DeviceSpec& spec,
                                    std::optional<Precision> precision,
                                    const std::function<void(const std::string&)>& notice,
                                    GeodesicModel geodesics, WalkLayout layout) {
  const WalkerBackend& cpu = walker_backend("cpu");
  const WalkerBackend& opencl = walker_backend("opencl");
  auto make = [&](const WalkerBackend& backend, const DeviceSpec& on) {
    if (!backend.built) throw Error(not_built(backend.name, backend.build_option));
    return backend.make(mesh, on, precision.value_or(backend.default_precision), geodesics, layout);
  };
  switch (spec.kind) {
    case DeviceSpec::Kind::kCpu:
      return make(cpu, spec);
    case DeviceSpec::Kind::kOpenCl:
      return make(opencl, spec);
    case DeviceSpec::Kind::kAuto:
      break;
  }
  if (!opencl.built) {
    if (notice) notice(not_built(opencl.name, opencl.build_option) + "; using the CPU reference");
    return make(cpu, spec);
  }
  if (list_opencl_devices().empty()) {
    if (notice) notice("no OpenCL device found; using the CPU reference");
    return make(cpu, spec);
  }
  DeviceSpec first;
  first.kind = DeviceSpec::Kind::kOpenCl;
  return make(opencl, first);
}

std::unique_ptr<SurfaceRayWalker> make_surface_ray_walker(
    const SurfaceWalker& walker, const DeviceSpec& spec,
    const std::function<void(const std::string&)>& notice) {
  switch (spec.kind) {
    case DeviceSpec::Kind::kCpu:
      return make_cpu_surface_ray_walker(walker);
    case DeviceSpec::Kind::kOpenCl:
      return make_opencl_surface_ray_walker(walker, spec.platform, spec.device);
    case DeviceSpec::Kind::kAuto:
      break;
  }
  if (!kOpenClBuilt) {
    if (notice) notice(not_built("opencl", "SPACEMESH_OPENCL") + "; using the CPU walker");
    return make_cpu_surface_ray_walker(walker);
  }
  if (list_opencl_devices().empty()) {
    if (notice) notice("no OpenCL device found; using the CPU walker");
    return make_cpu_surface_ray_walker(walker);
  }
  return make_opencl_surface_ray_walker(walker, 0, 0);
}

}  // namespace spacemesh
