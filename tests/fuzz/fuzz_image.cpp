// Fuzzes image reading (textures for spacetrace render --shade texture:FILE): PNG through
// libpng, JPEG through libjpeg, chosen by the file's first bytes. Any input must either read or
// throw Error; a PNG cut short once crashed VTK's reader.
#include "fuzz_input_file.h"
#include "spacemesh/io/image_io.h"
#include "spacemesh/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = spacemesh::fuzz::write_input("input.image", data, size);
  try {
    const spacemesh::RgbImage image = spacemesh::read_image(path);
    // What the shader relies on: the pixel buffer matches the size.
    if (image.pixels.size() != 3 * static_cast<size_t>(image.width) * image.height)
      __builtin_trap();
  } catch (const spacemesh::Error&) {
  }
  return 0;
}
