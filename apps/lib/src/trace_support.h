// What the spacetrace commands that trace rays share (render, ray, path in trace_commands.cpp;
// fly and animate in fly_command.cpp): flag-named errors, the choice of geodesic and launch
// models, and the checked mesh load. Private to the app library.
#pragma once

#include <array>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "spacemesh/app/options.h"
#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/tracer/backends.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/render.h"
#include "spacemesh/tracer/smooth.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/error.h"

namespace CLI {
class App;
}

namespace spacemesh::app {

// The --shade help of render and animate.
inline constexpr const char* kShadeHelp =
    "checker | position | boundary | depth | steps | texture:FILE | texture:KEY=FILE,... (bilinear "
    "equirectangular sky images; KEY a boundary id or name, a FILE without a key for the rest)";

// --camera, --samples and --sky-rotate, shared by render and animate.
void add_view_options(CLI::App* command, std::string& camera, int& samples,
                      std::string& sky_rotate);

// Library errors name the parameter ("device must be ..."); the command line names the flag.
template <typename Parse>
auto parse_flag(const std::string& parameter, const std::string& flag, const Parse& parse) {
  try {
    return parse();
  } catch (const Error& e) {
    const std::string message = e.what();
    if (message.rfind(parameter, 0) != 0) throw;
    throw Error(flag + message.substr(parameter.size()), e.kind());
  }
}

// The geodesic and launch models as asked on the command line (nullopt: the mesh decides).
// Parsed before the mesh is loaded, so that a bad name fails fast.
struct ModelRequest {
  std::optional<GeodesicModel> geodesics;
  std::optional<LaunchModel> launch;
  WalkLayout layout = WalkLayout::kBases;  // --layout (parse_layout); compact means flat
  // What this command does that the connection model cannot, as a clause after "the connection
  // model" (default_geodesic_model's connection_refused); empty: nothing. Where the default
  // would be the connection (no --geodesics), choose_models takes the next model instead
  // (smooth-quadratic on the hypercone, the wormhole and blackhole-isotropic, flat on a metric
  // mesh), with a notice naming it. --launch smooth without --geodesics refuses it too
  // (kSmoothLaunchRefused).
  std::string connection_refused;
};
// ModelRequest::connection_refused for a command whose scene has objects, and for one that flies
// the camera (NavigationMesh).
inline constexpr const char* kObjectsRefused = kConnectionRefusesObjects;
inline constexpr const char* kNavigationRefused = kConnectionRefusesNavigation;
// What choose_models refuses the default connection for where --launch smooth is given.
inline constexpr const char* kSmoothLaunchRefused =
    "does not start from --launch smooth (it launches along the chart direction)";
ModelRequest parse_models(const std::string& geodesics, const std::string& launch);

// --layout (bases | compact; empty: bases) into request.layout, checked against the flags it
// cannot go with before the mesh is read: the compact layout is a flat walk (on the CPU
// reference or OpenCL), so --geodesics smooth(-unlifted) and a scene with objects are usage
// errors naming both flags.
void parse_layout(const std::string& layout, ModelRequest& request, bool objects);

// The geodesic and launch models a command runs with: as asked, else the library's
// default_geodesic_model (the connection on the hypercone, the wormhole and blackhole-isotropic and
// on a metric mesh whose metric is known, smooth-quadratic on another built-in space, else smooth
// where the mesh has vertex normals, else flat, with a one-line notice on `log` saying why when it
// falls back; the next of those with a notice where the default is the connection and this command
// cannot walk it: request.connection_refused, or --launch smooth) and the smooth launch where the
// mesh has Jacobians (the affine launch for the connection model, which reads the direction as a
// chart velocity; --launch smooth with --geodesics connection is a usage error,
// require_launch_fits's rule, naming the mesh and --launch). Asking for a smooth model on a mesh
// without normals is an error (and smooth-quadratic without a built-in space, when the walker is
// made). With the compact layout and no --geodesics, flat (with a notice).
struct Models {
  GeodesicModel geodesics = GeodesicModel::kFlat;
  LaunchModel launch = LaunchModel::kAffine;
};
Models choose_models(const PackedMesh& mesh, const std::string& source, const ModelRequest& request,
                     std::ostream& log);

// --camera, with the --fov that camera allows (nullopt: no fov to check here, as for a camera
// path's); checked before the mesh is read.
Projection parse_camera(const std::string& camera, std::optional<double> fov_degrees);

// --samples: 1..kMaxSamples (the memory bound then refuses what would not fit).
int checked_samples(int samples);

// A shade with its images read, before the mesh is loaded so that a bad file fails fast; the
// per-boundary images wait for the mesh (attach_textures) to match their keys to boundary ids.
struct ReadShade {
  ShadeSpec spec;
  std::vector<std::pair<std::string, RgbImage>> keyed;  // KEY (id or name), image
};
// The --sky-rotate text (empty: none) as yaw, pitch, roll; it needs a texture shade.
std::array<double, 3> parse_sky_rotate(const std::string& sky_rotate, const ShadeChoice& choice);
ReadShade read_shade(const ShadeChoice& choice, const std::array<double, 3>& sky_rotation);
// The shade with every keyed image given to its boundary id; an unknown key is a usage error
// naming --shade and the mesh's boundaries.
ShadeSpec attach_textures(ReadShade shade, const PackedMesh& mesh, const std::string& source);

// must pass spacemesh's checks, and the refusal says how to trace it anyway.
PackedMesh load_checked_mesh(const std::string& path, bool check, std::ostream& log);

}  // namespace spacemesh::app
