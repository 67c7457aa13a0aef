#include "seer/core/process.h"

#include <malloc.h>

namespace seer {

void ConfigureProcess() {
  static bool done = false;
  if (done) return;
  done = true;
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

}  // namespace seer
