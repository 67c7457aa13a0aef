#include "seer/human/clip.h"

#include <png.h>

#include <cstring>

#include "seer/core/error.h"

namespace seer {

std::vector<uint8_t> EncodePng(const Image& image) {
  SEER_CHECK(image.width > 0 && image.height > 0 &&
             image.rgb.size() == static_cast<size_t>(image.width) * image.height * 3)
      << "EncodePng: malformed image";
  std::vector<uint8_t> out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) throw Error("EncodePng: libpng initialisation failed");
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw Error("EncodePng: libpng failed to encode");
  }
  png_set_write_fn(
      png, &out,
      [](png_structp p, png_bytep data, png_size_t n) {
        auto* v = static_cast<std::vector<uint8_t>*>(png_get_io_ptr(p));
        v->insert(v->end(), data, data + n);
      },
      nullptr);
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, const_cast<png_bytep>(image.pixel(0, y)));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

Clip MakeClip(const std::vector<Image>& frames) {
  SEER_CHECK(!frames.empty()) << "MakeClip: a clip needs at least one frame";
  const int w = frames[0].width, h = frames[0].height;
  // Browsers refuse images much taller than this; callers render segments small enough.
  SEER_CHECK(static_cast<int64_t>(h) * static_cast<int64_t>(frames.size()) <= 32000)
      << "MakeClip: " << frames.size() << " frames of height " << h << " exceed 32000 rows";
  Image sheet(w, h * static_cast<int>(frames.size()));
  for (size_t k = 0; k < frames.size(); ++k) {
    SEER_CHECK(frames[k].width == w && frames[k].height == h)
        << "MakeClip: frame " << k << " is " << frames[k].width << "x" << frames[k].height
        << ", frame 0 is " << w << "x" << h;
    std::memcpy(sheet.pixel(0, static_cast<int>(k) * h), frames[k].rgb.data(),
                frames[k].rgb.size());
  }
  Clip c;
  c.width = w;
  c.height = h;
  c.frames = static_cast<int>(frames.size());
  c.png = EncodePng(sheet);
  return c;
}

}  // namespace seer
