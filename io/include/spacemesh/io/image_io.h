// Image files: PNG output and PNG/JPEG input of 8-bit RGB images (VTK does the encoding; no VTK
// type appears here), and OpenEXR output of named float channels.
#pragma once

#include <string>

#include "spacemesh/util/image.h"

namespace spacemesh {

// Writes a PNG atomically. Throws Error naming the file on failure.
void write_png(const RgbImage& image, const std::string& path);

// Reads a PNG or JPEG (by content) into RGB; grey and alpha channels are converted. Throws Error
// naming the file if it is missing or not a readable image.
RgbImage read_image(const std::string& path);

// Writes every channel as a FLOAT channel of an OpenEXR file, atomically. Throws Error naming the
// file for channels of the wrong size or a failed write.
void write_exr(const FloatImage& image, const std::string& path);

}  // namespace spacemesh
