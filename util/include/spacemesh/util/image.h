// In-memory images that one layer makes and another writes: 8-bit RGB pictures and named float
// channels. No file format here; io reads and writes them.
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

// One float per pixel, row-major, top row first.
struct FloatChannel {
  std::string name;
  std::vector<float> values;
};

// Any number of same-sized float channels, in the order they are written.
struct FloatImage {
  int width = 0;
  int height = 0;
  std::vector<FloatChannel> channels;
};

}  // namespace spacemesh
