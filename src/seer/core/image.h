// RGB images (8 bits per channel, row-major, no padding) and PNG output.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace seer {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // height * width * 3 bytes

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(static_cast<size_t>(w) * h * 3, 0) {}
  uint8_t* pixel(int x, int y) { return rgb.data() + (static_cast<size_t>(y) * width + x) * 3; }
  const uint8_t* pixel(int x, int y) const {
    return rgb.data() + (static_cast<size_t>(y) * width + x) * 3;
  }
};

// The 8-bit RGB PNG encoding of `image`, in memory. Throws seer::Error on a malformed image or a
// libpng failure.
std::vector<uint8_t> EncodePng(const Image& image);

// Writes `image` as an 8-bit RGB PNG, atomically (temp file, fsync, rename). Throws seer::Error
// naming the file on failure.
void WritePng(const Image& image, const std::string& path);

}  // namespace seer
