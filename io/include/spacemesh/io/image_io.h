// Image files: PNG and JPEG output and input of 8-bit RGB images, and OpenEXR output of named
// float channels. No codec type appears here.
#pragma once

#include <string>

#include "spacemesh/io/atomic_file.h"
#include "spacemesh/util/image.h"

namespace spacemesh {

enum class ImageFormat { kPng, kJpeg };

// The picture format an output path's extension names: .png, or .jpg / .jpeg (any case). Throws
// Error naming the path and the supported extensions otherwise, so a caller can refuse a path
// before any work, instead of writing a format the name does not promise.
ImageFormat image_format_for_path(const std::string& path);

// Writes in the format the path's extension names (image_format_for_path), atomically. Throws
// Error naming the file on failure.
void write_image(const RgbImage& image, const std::string& path);
// Writes into `output`'s temporary file, in the format its target path names; the caller commits
// it (with others: commit_all), so several outputs of one run appear together or not at all.
void write_image(const RgbImage& image, AtomicOutput& output);

// Writes a PNG atomically, whatever the extension. Throws Error naming the file on failure.
void write_png(const RgbImage& image, const std::string& path);

// Reads a PNG or JPEG (by content) into RGB; grey and alpha channels are converted (alpha is
// dropped). Throws Error naming the file if it is missing, not a PNG or JPEG, truncated or
// corrupt, or larger than kMaxImagePixels.
RgbImage read_image(const std::string& path);
// Images of more pixels are refused before their pixels are allocated (a corrupt header can
// claim 2^31 x 2^31).
inline constexpr uint64_t kMaxImagePixels = uint64_t{1} << 28;

// Writes every channel as a FLOAT channel of an OpenEXR file, atomically. Throws Error naming the
// file for channels of the wrong size or a failed write.
void write_exr(const FloatImage& image, const std::string& path);
// As above, into `output`'s temporary file; the caller commits.
void write_exr(const FloatImage& image, AtomicOutput& output);

}  // namespace spacemesh
