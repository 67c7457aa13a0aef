// The page's files (src/seer/human/web/), embedded in the program at build time
// (embed_web.cmake writes web_assets.cc), so the server needs no installed files.
#pragma once

#include <cstddef>

namespace seer {

struct WebAsset {
  const char* name;
  const unsigned char* data;
  size_t size;
};

// The asset named `name` (e.g. "app.js"), or nullptr.
const WebAsset* FindWebAsset(const char* name);

}  // namespace seer
