// Internal to the app library: how `spacemesh check` reads the mesh it checks, in 3D and 2D.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "spacemesh/util/error.h"

namespace spacemesh::app {

// The mesh at `path`, read by `read`. A file that cannot be read is an Error as ever (its message
// goes to stderr), and a --json reader gets JSON for that outcome too: {"file", "passed": false,
// "error"} on `out`.
template <typename Read>
auto read_mesh_to_check(const std::string& path, bool json, std::ostream& out, Read read)
    -> decltype(read(path)) {
  try {
    return read(path);
  } catch (const Error& e) {
    if (json) {
      nlohmann::json j;
      j["file"] = path;
      j["passed"] = false;
      j["error"] = e.what();
      out << j.dump(2) << "\n" << std::flush;
    }
    throw;
  }
}

}  // namespace spacemesh::app
