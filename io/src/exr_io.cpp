// OpenEXR output of named float channels (declared in image_io.h with the other image files).
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>

#include <exception>

#include "spacemesh/io/atomic_file.h"
#include "spacemesh/io/image_io.h"
#include "spacemesh/util/error.h"

namespace spacemesh {

namespace {

// Writes into `file`; `path` names the target in messages.
void write_exr_file(const FloatImage& image, const std::string& file, const std::string& path) {
  const size_t pixels = static_cast<size_t>(image.width) * image.height;
  if (image.width < 1 || image.height < 1)
    throw Error(path + ": cannot write a " + std::to_string(image.width) + "x" +
                std::to_string(image.height) + " OpenEXR image");
  for (const FloatChannel& channel : image.channels)
    if (channel.values.size() != pixels)
      throw Error(path + ": channel '" + channel.name + "' has " +
                  std::to_string(channel.values.size()) + " values for a " +
                  std::to_string(image.width) + "x" + std::to_string(image.height) + " image");
  try {
    Imf::Header header(image.width, image.height);
    for (const FloatChannel& channel : image.channels)
      header.channels().insert(channel.name, Imf::Channel(Imf::FLOAT));
    Imf::OutputFile out(file.c_str(), header);
    Imf::FrameBuffer frame;
    for (const FloatChannel& channel : image.channels)
      frame.insert(
          channel.name,
          Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(channel.values.data())),
                     sizeof(float), sizeof(float) * image.width));
    out.setFrameBuffer(frame);
    out.writePixels(image.height);
  } catch (const std::exception& e) {
    throw Error(path + ": cannot write OpenEXR: " + e.what());
  }
}

}  // namespace

void write_exr(const FloatImage& image, AtomicOutput& output) {
  write_exr_file(image, output.temp_path(), output.target_path());
}

void write_exr(const FloatImage& image, const std::string& path) {
  AtomicOutput output(path);
  write_exr_file(image, output.temp_path(), path);
  output.commit();
}

}  // namespace spacemesh
