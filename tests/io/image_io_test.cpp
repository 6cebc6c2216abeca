// Image files: damaged inputs are refused with a message naming the file (a PNG cut short once
// crashed VTK's reader), and outputs are written in the format their name says.
#include "spacemesh/io/image_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "spacemesh/io/atomic_file.h"
#include "spacemesh/util/error.h"

namespace spacemesh {
namespace {

namespace fs = std::filesystem;

class ImageIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("spacemesh_image_io_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

// Noise does not compress, so the files are long enough to cut in the middle of the pixels.
RgbImage noise(int width, int height) {
  RgbImage image;
  image.width = width;
  image.height = height;
  uint32_t state = 7;
  for (int n = 0; n < 3 * width * height; ++n) {
    state = state * 1664525u + 1013904223u;
    image.pixels.push_back(static_cast<uint8_t>(state >> 24));
  }
  return image;
}

std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void spit(const std::string& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

// The message of the Error that `read` throws, or "" if it throws none.
template <typename Read>
std::string error_of(const Read& read) {
  try {
    read();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST_F(ImageIo, PngCutShortIsRefusedNamingTheFile) {
  write_png(noise(64, 64), path("good.png"));
  const std::string bytes = slurp(path("good.png"));
  ASSERT_GT(bytes.size(), 4000u);
  for (size_t cut : {size_t{2000}, size_t{40}, bytes.size() - 13}) {
    spit(path("cut.png"), bytes.substr(0, cut));
    const std::string message = error_of([&] { read_image(path("cut.png")); });
    EXPECT_NE(message.find(path("cut.png") + ": cannot read PNG"), std::string::npos)
        << cut << ": " << message;
  }
}

TEST_F(ImageIo, JpegCutShortIsRefusedNamingTheFile) {
  write_image(noise(64, 64), path("good.jpg"));
  const std::string bytes = slurp(path("good.jpg"));
  spit(path("cut.jpg"), bytes.substr(0, bytes.size() / 2));
  const std::string message = error_of([&] { read_image(path("cut.jpg")); });
  EXPECT_NE(message.find(path("cut.jpg") + ": cannot read JPEG"), std::string::npos) << message;
}

TEST_F(ImageIo, PngClaimingAHugeSizeIsRefusedBeforeItsPixelsAreAllocated) {
  // A valid signature and IHDR chunk (with its CRC) for 100000 x 100000 RGB, then the start of an
  // IDAT chunk: libpng has read the header once it meets the pixels.
  auto crc32 = [](const std::string& data) {
    uint32_t crc = 0xffffffffu;
    for (unsigned char c : data) {
      crc ^= c;
      for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    return crc ^ 0xffffffffu;
  };
  auto be32 = [](uint32_t x) {
    return std::string{static_cast<char>(x >> 24), static_cast<char>(x >> 16),
                       static_cast<char>(x >> 8), static_cast<char>(x)};
  };
  const std::string ihdr = "IHDR" + be32(100000) + be32(100000) + std::string("\x08\x02\0\0\0", 5);
  spit(path("huge.png"), std::string("\x89PNG\r\n\x1a\n", 8) + be32(13) + ihdr + be32(crc32(ihdr)) +
                             be32(64) + "IDAT" + std::string(64, '\0'));
  const std::string message = error_of([&] { read_image(path("huge.png")); });
  EXPECT_NE(message.find("huge.png: the image is 100000x100000 pixels"), std::string::npos)
      << message;
}

TEST_F(ImageIo, OutputFormatFollowsTheExtension) {
  const RgbImage image = noise(32, 16);
  for (const char* name : {"a.jpg", "b.JPEG"}) {
    write_image(image, path(name));
    const std::string bytes = slurp(path(name));
    ASSERT_GE(bytes.size(), 3u);
    EXPECT_EQ(bytes.substr(0, 3), "\xff\xd8\xff") << name << " is not a JPEG";
    const RgbImage back = read_image(path(name));
    EXPECT_EQ(back.width, 32);
    EXPECT_EQ(back.height, 16);
  }
  write_image(image, path("c.png"));
  EXPECT_EQ(slurp(path("c.png")).substr(0, 4), "\x89PNG");
  EXPECT_EQ(read_image(path("c.png")).pixels, image.pixels);  // PNG is lossless
}

TEST_F(ImageIo, UnknownOutputExtensionIsRefusedNamingTheSupportedOnes) {
  EXPECT_EQ(image_format_for_path("x.JPG"), ImageFormat::kJpeg);
  EXPECT_EQ(image_format_for_path("dir.d/x.png"), ImageFormat::kPng);
  for (const char* name : {"x.bmp", "x", "x.png.gz"}) {
    const std::string message = error_of([&] { write_image(noise(4, 4), path(name)); });
    EXPECT_NE(message.find("images are written as .png, .jpg or .jpeg"), std::string::npos)
        << name << ": " << message;
    EXPECT_FALSE(fs::exists(path(name)));
  }
}

TEST_F(ImageIo, OutputsCommittedTogetherAppearTogetherOrNotAtAll) {
  {
    AtomicOutput picture(path("p.png")), layers(path("h.exr"));
    write_image(noise(4, 4), picture);
    // The second writer failed (wrote nothing): neither output may appear.
    EXPECT_THROW(commit_all({&picture, &layers}), Error);
  }
  EXPECT_FALSE(fs::exists(path("p.png")));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 0);
  {
    AtomicOutput picture(path("p.png")), layers(path("h.exr"));
    write_image(noise(4, 4), picture);
    FloatImage hits;
    hits.width = hits.height = 4;
    hits.channels.push_back({"length", std::vector<float>(16, 1.0f)});
    write_exr(hits, layers);
    commit_all({&picture, &layers});
  }
  EXPECT_TRUE(fs::exists(path("p.png")));
  EXPECT_TRUE(fs::exists(path("h.exr")));
}

}  // namespace
}  // namespace spacemesh
