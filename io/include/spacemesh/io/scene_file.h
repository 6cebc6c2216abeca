// Scene files (TOML): the space, the camera, the sky and the objects in it (docs/scenes.md).
#pragma once

#include <string>

#include "spacemesh/util/scene.h"

namespace spacemesh {

// Reads and validates a scene file. Every problem (a parse error, an unknown key or shape, a
// wrong type, a negative radius, a degenerate box...) is an Error naming the file, the object
// (objects[N] 'NAME') and the key. Paths in the file are resolved against its folder.
Scene read_scene_file(const std::string& path);
// The same from text; `source` names it in messages and `base_dir` resolves its paths.
Scene parse_scene_text(const std::string& text, const std::string& source,
                       const std::string& base_dir);

}  // namespace spacemesh
