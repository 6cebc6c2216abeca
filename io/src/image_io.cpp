#include "spacemesh/io/image_io.h"

#include <jpeglib.h>
#include <png.h>
#include <vtkImageData.h>
#include <vtkImageWriter.h>
#include <vtkJPEGWriter.h>
#include <vtkPNGWriter.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <cctype>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include "spacemesh/util/error.h"
#include "vtk_errors.h"

namespace spacemesh {

namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

void require_rgb_size(const RgbImage& image, const std::string& path) {
  if (image.width < 1 || image.height < 1 ||
      image.pixels.size() != 3 * static_cast<size_t>(image.width) * image.height)
    throw Error(path + ": image of " + std::to_string(image.width) + "x" +
                std::to_string(image.height) + " has " + std::to_string(image.pixels.size()) +
                " bytes, not 3 per pixel");
}

// Encodes with VTK's writers into `file`; `path` names the target in messages.
void write_vtk_image(const RgbImage& image, ImageFormat format, const std::string& file,
                     const std::string& path) {
  require_rgb_size(image, path);
  auto data = vtkSmartPointer<vtkImageData>::New();
  data->SetDimensions(image.width, image.height, 1);
  data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* out = static_cast<unsigned char*>(data->GetScalarPointer());
  // VTK images start at the bottom row; ours start at the top.
  for (int y = 0; y < image.height; ++y)
    std::copy(image.at(0, y), image.at(0, y) + 3 * image.width,
              out + 3 * static_cast<size_t>(image.height - 1 - y) * image.width);
  vtkSmartPointer<vtkImageWriter> writer;
  if (format == ImageFormat::kJpeg)
    writer = vtkSmartPointer<vtkJPEGWriter>::New();
  else
    writer = vtkSmartPointer<vtkPNGWriter>::New();
  const char* name = format == ImageFormat::kJpeg ? "JPEG" : "PNG";
  auto errors = vtkSmartPointer<VtkErrorCollector>::New();
  errors->watch(writer);
  writer->SetFileName(file.c_str());
  writer->SetInputData(data);
  writer->Write();
  if (writer->GetErrorCode() != 0 || !errors->messages.empty())
    throw Error(path + ": cannot write " + name + ": " +
                (errors->messages.empty()
                     ? std::string("VTK error code ") + std::to_string(writer->GetErrorCode())
                     : errors->messages));
}

void require_pixel_count(uint64_t width, uint64_t height, const std::string& path) {
  if (width < 1 || height < 1 || width * height > kMaxImagePixels)
    throw Error(path + ": the image is " + std::to_string(width) + "x" + std::to_string(height) +
                " pixels; at most " + std::to_string(kMaxImagePixels) +
                " pixels and at least 1x1 are read");
}

// libpng's simplified API keeps its errors in the png_image (no longjmp reaches this code, and
// nothing is printed), so a truncated or corrupt file becomes a message, not a crash.
RgbImage read_png(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  // Frees libpng's state on every path out, including the throws below.
  const auto release = [](png_image* p) { png_image_free(p); };
  const std::unique_ptr<png_image, decltype(release)> guard(&png, release);
  if (!png_image_begin_read_from_file(&png, path.c_str()))
    throw Error(path + ": cannot read PNG: " + png.message);
  require_pixel_count(png.width, png.height, path);
  // RGBA keeps 8-bit colour values unpremultiplied; alpha is dropped below, as it always was.
  png.format = PNG_FORMAT_RGBA;
  std::vector<uint8_t> rgba(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, rgba.data(), 0, nullptr))
    throw Error(path + ": cannot read PNG (truncated or corrupt?): " + png.message);
  RgbImage image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.pixels.resize(3 * static_cast<size_t>(image.width) * image.height);
  for (size_t n = 0; n < static_cast<size_t>(image.width) * image.height; ++n)
    std::copy(&rgba[4 * n], &rgba[4 * n] + 3, &image.pixels[3 * n]);
  return image;
}

// libjpeg reports errors through callbacks that must not return; this one jumps back to
// decode_jpeg with the message. Warnings (a premature end of file, corrupt data that libjpeg
// would paper over with grey) are errors here too: a texture is either read whole or refused.
struct JpegErrors {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

[[noreturn]] void jpeg_fail(j_common_ptr cinfo) {
  auto* errors = reinterpret_cast<JpegErrors*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, errors->message);
  std::longjmp(errors->jump, 1);
}

void jpeg_message(j_common_ptr cinfo, int level) {
  if (level < 0) jpeg_fail(cinfo);  // a warning; trace messages (level >= 0) are ignored
}

// Kept free of objects with destructors, since a longjmp out of libjpeg skips them. Returns an
// empty string on success, else libjpeg's message; `image` is sized once the header is read.
std::string decode_jpeg(std::FILE* file, RgbImage& image) {
  jpeg_decompress_struct cinfo;
  JpegErrors errors;
  cinfo.err = jpeg_std_error(&errors.manager);
  errors.manager.error_exit = jpeg_fail;
  errors.manager.emit_message = jpeg_message;
  errors.message[0] = '\0';
  if (setjmp(errors.jump)) {
    jpeg_destroy_decompress(&cinfo);
    return errors.message[0] ? errors.message : "unknown libjpeg error";
  }
  jpeg_create_decompress(&cinfo);
  jpeg_stdio_src(&cinfo, file);
  jpeg_read_header(&cinfo, TRUE);
  if (static_cast<uint64_t>(cinfo.image_width) * cinfo.image_height > kMaxImagePixels) {
    jpeg_destroy_decompress(&cinfo);
    return "the image is " + std::to_string(cinfo.image_width) + "x" +
           std::to_string(cinfo.image_height) + " pixels, more than " +
           std::to_string(kMaxImagePixels);
  }
  cinfo.out_color_space = JCS_RGB;  // grey is expanded to RGB
  jpeg_start_decompress(&cinfo);
  image.width = static_cast<int>(cinfo.output_width);
  image.height = static_cast<int>(cinfo.output_height);
  image.pixels.resize(3 * static_cast<size_t>(image.width) * image.height);
  while (cinfo.output_scanline < cinfo.output_height) {
    JSAMPROW row = image.at(0, static_cast<int>(cinfo.output_scanline));
    jpeg_read_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_decompress(&cinfo);
  jpeg_destroy_decompress(&cinfo);
  return {};
}

RgbImage read_jpeg(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) throw Error(path + ": cannot open the image file");
  RgbImage image;
  const std::string message = decode_jpeg(file, image);
  std::fclose(file);
  if (!message.empty())
    throw Error(path + ": cannot read JPEG (truncated or corrupt?): " + message);
  return image;
}

}  // namespace

ImageFormat image_format_for_path(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".png") return ImageFormat::kPng;
  if (ext == ".jpg" || ext == ".jpeg") return ImageFormat::kJpeg;
  throw Error(path + ": unsupported image extension '" +
              std::filesystem::path(path).extension().string() +
              "'; images are written as .png, .jpg or .jpeg");
}

void write_image(const RgbImage& image, AtomicOutput& output) {
  write_vtk_image(image, image_format_for_path(output.target_path()), output.temp_path(),
                  output.target_path());
}

void write_image(const RgbImage& image, const std::string& path) {
  const ImageFormat format = image_format_for_path(path);
  require_rgb_size(image, path);
  AtomicOutput output(path);
  write_vtk_image(image, format, output.temp_path(), path);
  output.commit();
}

void write_png(const RgbImage& image, const std::string& path) {
  require_rgb_size(image, path);
  AtomicOutput output(path);
  write_vtk_image(image, ImageFormat::kPng, output.temp_path(), path);
  output.commit();
}

RgbImage read_image(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": no such image file");
  unsigned char magic[8] = {};
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open the image file");
    in.read(reinterpret_cast<char*>(magic), sizeof magic);
  }
  static const unsigned char kPngMagic[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (std::memcmp(magic, kPngMagic, sizeof kPngMagic) == 0) return read_png(path);
  if (magic[0] == 0xff && magic[1] == 0xd8 && magic[2] == 0xff) return read_jpeg(path);
  throw Error(path + ": not a PNG or JPEG image");
}

}  // namespace spacemesh
