#include "seer/core/image.h"

#include <png.h>

#include "seer/core/error.h"
#include "seer/core/fs.h"

namespace seer {

std::vector<uint8_t> EncodePng(const Image& image) {
  SEER_CHECK(image.width > 0 && image.height > 0 &&
             image.rgb.size() == static_cast<size_t>(image.width) * image.height * 3)
      << "EncodePng: malformed image";
  // libpng writes into `out` through a callback; its errors come back by longjmp.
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

void WritePng(const Image& image, const std::string& path) {
  std::vector<uint8_t> png;
  try {
    png = EncodePng(image);
  } catch (const Error& e) {
    throw Error(std::string(e.what()) + " (writing '" + path + "')");
  }
  WriteFileAtomic(path, png);
}

}  // namespace seer
