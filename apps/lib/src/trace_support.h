// What the spacetrace commands that trace rays share (render, ray, path in trace_commands.cpp;
// fly and animate in fly_command.cpp): flag-named errors, the choice of geodesic and launch
// models, and the checked mesh load. Private to the app library.
#pragma once

#include <optional>
#include <ostream>
#include <string>

#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/tracer/smooth.h"
#include "spacemesh/util/error.h"

namespace spacemesh::app {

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
};
ModelRequest parse_models(const std::string& geodesics, const std::string& launch);

// The geodesic and launch models a command runs with: as asked, else smooth where the mesh has
// what the smooth model needs (vertex normals; Jacobians for the launch), else flat/affine with
// a notice on `log`. Asking for smooth geodesics on a mesh without normals is an error.
struct Models {
  GeodesicModel geodesics = GeodesicModel::kFlat;
  LaunchModel launch = LaunchModel::kAffine;
};
Models choose_models(const PackedMesh& mesh, const std::string& source, const ModelRequest& request,
                     std::ostream& log);

// must pass spacemesh's checks, and the refusal says how to trace it anyway.
PackedMesh load_checked_mesh(const std::string& path, bool check, std::ostream& log);

}  // namespace spacemesh::app
