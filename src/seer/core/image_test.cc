#include "seer/core/image.h"

#include <gtest/gtest.h>
#include <png.h>

#include <cstring>
#include <filesystem>

#include "seer/core/error.h"

namespace seer {
namespace {

// Decodes an RGB PNG with libpng's simplified reader (independent of the writer's code path).
Image Decode(const std::vector<uint8_t>& bytes) {
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  EXPECT_TRUE(png_image_begin_read_from_memory(&img, bytes.data(), bytes.size()));
  img.format = PNG_FORMAT_RGB;
  Image out(static_cast<int>(img.width), static_cast<int>(img.height));
  EXPECT_TRUE(png_image_finish_read(&img, nullptr, out.rgb.data(), 0, nullptr));
  return out;
}

TEST(Image, EncodePngRoundTripsEveryPixel) {
  Image im(5, 3);
  for (size_t i = 0; i < im.rgb.size(); ++i) im.rgb[i] = static_cast<uint8_t>(i * 37 + 11);
  const std::vector<uint8_t> png = EncodePng(im);
  ASSERT_GE(png.size(), 8u);
  EXPECT_EQ(std::memcmp(png.data(), "\x89PNG\r\n\x1a\n", 8), 0);
  const Image back = Decode(png);
  EXPECT_EQ(back.width, 5);
  EXPECT_EQ(back.height, 3);
  EXPECT_EQ(back.rgb, im.rgb);
}

TEST(Image, WritePngOfAMalformedImageNamesTheFileAndWritesNothing) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "seer_image_test_malformed.png").string();
  std::filesystem::remove(path);
  Image bad(4, 4);
  bad.rgb.resize(7);
  try {
    WritePng(bad, path);
    FAIL() << "WritePng accepted a malformed image";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace seer
