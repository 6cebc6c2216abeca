// Fuzzes the camera path parser (parse_camera_path). A path that parses must survive the round
// trip the viewer's recorder relies on: camera_path_toml, parsed again, gives the same text; and
// interpolating a keyframed path anywhere in its span must not fail.
#include <cstdio>
#include <cstdlib>

#include "spacemesh/app/camera_path_file.h"
#include "spacemesh/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  spacemesh::CameraPath path;
  try {
    path = spacemesh::app::parse_camera_path(text, "fuzz.toml");
  } catch (const spacemesh::Error&) {
    return 0;
  }
  const std::string written = spacemesh::app::camera_path_toml(path);
  try {
    const std::string again =
        spacemesh::app::camera_path_toml(spacemesh::app::parse_camera_path(written, "again"));
    if (again != written) {
      std::fprintf(stderr, "camera path round trip changed the text:\n%s\n---\n%s\n",
                   written.c_str(), again.c_str());
      std::abort();
    }
  } catch (const spacemesh::Error& e) {
    std::fprintf(stderr, "camera_path_toml wrote a path that does not parse: %s\n%s\n", e.what(),
                 written.c_str());
    std::abort();
  }
  if (!path.keyframes.empty()) {
    const double t0 = path.keyframes.front().time, t1 = path.keyframes.back().time;
    for (int i = 0; i <= 8; ++i) {
      try {
        (void)spacemesh::keyframe_camera_at(path.keyframes, t0 + (t1 - t0) * i / 8);
      } catch (const spacemesh::Error&) {
        // Opposite consecutive directions are refused at interpolation; that is an Error.
      }
    }
  }
  return 0;
}
