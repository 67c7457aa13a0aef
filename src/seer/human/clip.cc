#include "seer/human/clip.h"

#include <cstring>

#include "seer/core/error.h"

namespace seer {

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
