// The spacetrace subcommands as calls, so apps/spacetrace_main.cpp only declares its options.
// Each command holds the option text as given; the calls convert it to the libraries' typed
// options, naming the flag on bad text. Every failure is a spacemesh::Error (usage errors:
// ErrorKind::kUsage) whose message speaks in flags.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "spacemesh/app/options.h"
#include "spacemesh/app/stage_reporter.h"
#include "spacemesh/io/bases_file.h"
#include "spacemesh/tracer/backends.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/smooth.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/scene.h"

namespace spacemesh::app {

inline constexpr int kDefaultMaxSteps = 100000;

// Prints how a mesh load for the tracer is going (StageReporter's lines, as "spacetrace:
// loading PATH: ..."), once it has taken longer than `quiet_seconds`.
class LoadReporter : public StageReporter {
 public:
  LoadReporter(std::ostream& log, std::string path, bool terminal, double quiet_seconds = 1.0)
      : StageReporter(log, {"spacetrace", "loading", "loaded"}, std::move(path), terminal,
                      quiet_seconds) {}
  // For TracerMeshOptions::progress; valid while this reporter lives.
  LoadProgress callback() { return StageReporter::callback(); }
};

struct RenderCommand {
  std::string mesh;
  std::string eye, look, up = "0,0,1";
  double fov_degrees = 60;
  std::string size = "640x480";
  std::string output;
  std::string shade = "checker";
  std::string camera = "pinhole";  // pinhole | panorama | fisheye
  int samples = 1;                 // rays per pixel
  std::string sky_rotate;          // "DEG" or "YAW,PITCH,ROLL"; empty: none
  std::string hits;                // optional .exr
  int max_steps = kDefaultMaxSteps;
  double max_length = 0;  // geodesic length at which every ray ends; 0: none
  std::string device = "auto";
  std::string precision;   // empty: float on OpenCL, double on the CPU
  std::string max_memory;  // "4G"; empty: $SPACEMESH_MAX_MEMORY, else half the RAM
  std::string geodesics;   // flat | smooth | smooth-unlifted; empty: smooth where the mesh can
  std::string launch;      // affine | smooth; empty: smooth where the mesh has Jacobians
  std::string layout;      // bases | compact (walker.h's WalkLayout); empty: bases
  bool no_check = false;   // skip spacemesh's checks of the mesh on load
  // A scene file (docs/scenes.md): its space, camera, size and shade apply where the command
  // line does not give them (`given` holds the flags it gave, e.g. "--fov"; "MESH" for the
  // mesh), and its objects are traced.
  std::string scene;
  std::set<std::string> given;
};

// What render does, in the libraries' types: the camera, the shade and the bounds, with the
// files it reads and writes.
struct RenderOptions {
  std::string mesh;
  CameraSpec camera;
  ShadeChoice shade;
  std::array<double, 3> sky_rotation{0, 0, 0};  // yaw, pitch, roll of the sky images, degrees
  int samples = 1;                              // rays per pixel (stratified, trace_frame)
  std::string output;
  std::string hits;  // optional .exr
  int max_steps = kDefaultMaxSteps;
  double max_length = 0;  // geodesic length at which every ray ends; 0: none
  DeviceSpec device;
  std::optional<Precision> precision;  // nullopt: float on OpenCL, double on the CPU
  uint64_t memory_limit = 0;           // bytes
  // nullopt: smooth where the mesh has vertex normals, else flat.
  std::optional<GeodesicModel> geodesics;
  // nullopt: smooth where the mesh has vertex Jacobians, else affine. run_render sets
  // camera.launch from it once the mesh is loaded.
  std::optional<LaunchModel> launch;
  WalkLayout layout = WalkLayout::kBases;  // either walker's (compact: flat geodesics only)
  bool check = true;                       // refuse a mesh that spacemesh's checks reject
  std::string space_spec;            // with an empty mesh: the scene's spec, generated on load
  std::vector<SceneObject> objects;  // the scene's objects, if any
};
// The option text converted, naming the flag of any bad value; reads no file.
RenderOptions render_options(const RenderCommand& command);
// Checks every output path (and the picture's extension), refuses a frame over the memory bound,
// reads the texture, then the mesh, and traces; writes all of its outputs or none.
void run_render(const RenderOptions& options, std::ostream& log);

struct RayCommand {
  std::string mesh;
  std::string from, dir;  // one ray
  std::string rays_file;  // or many: "x y z dx dy dz" per line
  bool json = false;
  int max_steps = kDefaultMaxSteps;
  double max_length = 0;  // geodesic length at which every ray ends; 0: none
  std::string device = "cpu";
  std::string precision;
  std::string geodesics, launch;  // as in RenderCommand
  std::string layout;             // as in RenderCommand
  bool no_check = false;
  std::string scene;  // its objects are traced; its space is used when MESH is not given
};
void run_ray(const RayCommand& command, std::ostream& out, std::ostream& log);

struct PathCommand {
  std::string mesh;
  std::string from, dir;
  std::string output;
  int max_steps = kDefaultMaxSteps;
  double max_length = 0;          // geodesic length at which the path ends; 0: none
  std::string geodesics, launch;  // as in RenderCommand
  bool no_check = false;
  std::string scene;   // the path ends on its objects; its space is used when MESH is not given
  std::string device;  // 2D space-meshes only: as RayCommand's; empty: cpu
};
void run_path(const PathCommand& command, std::ostream& log);

}  // namespace spacemesh::app
