// Camera path files (TOML): keyframes or a geodesic flight, as `spacetrace animate --path` reads
// them and the viewer's recorder writes them. The format is documented in docs/camera_paths.md.
#pragma once

#include <string>

#include "spacemesh/tracer/camera_path.h"

namespace spacemesh::app {

// Parses and validates a camera path; every problem is an Error naming the file, the line and
// the key (e.g. "path.toml:7: key 'keyframe[2].eye': ...").
CameraPath parse_camera_path(const std::string& text, const std::string& source);
CameraPath read_camera_path(const std::string& path);

// The TOML text of a path; parse_camera_path(camera_path_toml(p)) gives p back exactly (numbers
// are written with 17 significant digits).
std::string camera_path_toml(const CameraPath& path);
// Written atomically: a failure leaves no half file.
void write_camera_path(const CameraPath& path, const std::string& file);

}  // namespace spacemesh::app
