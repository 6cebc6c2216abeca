// Fuzzes the scene file parser (parse_scene_text). A scene that parses must hold only objects
// the tracer can bin: finite bounds with a positive radius (a failure is a crash on purpose, so
// the fuzzer keeps the input).
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "spacemesh/io/scene_file.h"
#include "spacemesh/tracer/scene.h"
#include "spacemesh/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  spacemesh::Scene scene;
  try {
    scene = spacemesh::parse_scene_text(text, "fuzz.toml", "");
  } catch (const spacemesh::Error&) {
    return 0;
  }
  for (const spacemesh::SceneObject& o : scene.objects) {
    const spacemesh::BoundingSphere b = spacemesh::object_bounds(o);
    if (!(b.radius > 0) || !std::isfinite(b.radius) || !std::isfinite(b.center[0]) ||
        !std::isfinite(b.center[1]) || !std::isfinite(b.center[2])) {
      std::fprintf(stderr, "object '%s' parsed with unusable bounds (radius %g)\n", o.name.c_str(),
                   b.radius);
      std::abort();
    }
  }
  return 0;
}
