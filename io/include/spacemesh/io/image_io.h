// 8-bit RGB images: PNG output for spacetrace renders, and PNG/JPEG input for textures. VTK does
// the encoding; no VTK type appears here.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace spacemesh {

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;  // RGB triples, row-major, top row first

  uint8_t* at(int x, int y) { return &pixels[3 * (static_cast<size_t>(y) * width + x)]; }
  const uint8_t* at(int x, int y) const {
    return &pixels[3 * (static_cast<size_t>(y) * width + x)];
  }
};

// Writes a PNG atomically. Throws Error naming the file on failure.
void write_png(const RgbImage& image, const std::string& path);

// Reads a PNG or JPEG (by content) into RGB; grey and alpha channels are converted. Throws Error
// naming the file if it is missing or not a readable image.
RgbImage read_image(const std::string& path);

}  // namespace spacemesh
