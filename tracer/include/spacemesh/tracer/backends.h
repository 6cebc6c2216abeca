// The walker backends: the CPU reference and, where the build has it, OpenCL. One table says
// which exist, whether each is built in and how to make one; make_walker picks from it by a
// DeviceSpec. Errors name the parameter (`device`, `precision`), never a command-line flag.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/tracer/walker2d.h"

namespace spacemesh {

// Which walker to run: "auto" (the first OpenCL device, else the CPU reference), "cpu",
// "opencl" (platform 0, device 0) or "opencl:P:D".
struct DeviceSpec {
  enum class Kind { kAuto, kCpu, kOpenCl };
  Kind kind = Kind::kAuto;
  int platform = 0;  // kOpenCl only
  int device = 0;    // kOpenCl only
};
// Error (usage) naming `device` for anything but the forms above.
DeviceSpec parse_device_spec(const std::string& text);
// "float" | "double"; Error (usage) naming `precision` else.
Precision parse_precision(const std::string& text);

struct WalkerBackend {
  const char* name;          // "cpu", "opencl"
  bool built;                // compiled into this build
  const char* build_option;  // the CMake option that builds it, or nullptr if always built
  // The precision a backend runs in when none is asked for.
  Precision default_precision;
  // The last argument is the layout (walker.h's WalkLayout); both backends have both.
  std::function<std::unique_ptr<Walker>(const PackedMesh&, const DeviceSpec&, Precision,
                                        GeodesicModel, WalkLayout)>
      make;
};
// Every backend this code base knows, built in or not: cpu, then opencl.
const std::vector<WalkerBackend>& walker_backends();
const WalkerBackend& walker_backend(const std::string& name);  // Error if unknown

// The walker for `spec`. `auto` takes the first OpenCL device if OpenCL is built and has one,
// else the CPU reference, and calls `notice` to say so. A backend that is not built throws Error
// (usage) "<name>: not built". Without a precision each backend runs its default. Every backend
// walks in the geodesic model `geodesics` (smooth.h) and either layout (kCompact: flat only).
std::unique_ptr<Walker> make_walker(const PackedMesh& mesh, const DeviceSpec& spec,
                                    std::optional<Precision> precision,
                                    const std::function<void(const std::string&)>& notice,
                                    GeodesicModel geodesics = GeodesicModel::kFlat,
                                    WalkLayout layout = WalkLayout::kBases);

// The batch walker of a 2D space-mesh for `spec`: cpu runs the kernel in double, opencl in float
// (walk2d.cl). `auto` takes the first OpenCL device if OpenCL is built and has one, else the CPU,
// and calls `notice` to say so. opencl in a build without it throws Error "opencl: not
// built ...".
std::unique_ptr<SurfaceRayWalker> make_surface_ray_walker(
    const SurfaceWalker& walker, const DeviceSpec& spec,
    const std::function<void(const std::string&)>& notice);

}  // namespace spacemesh
