#include "seer/core/process.h"

#include <malloc.h>

#include <cstdlib>

namespace seer {

void ConfigureProcess() {
  static bool done = false;
  if (done) return;
  done = true;
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  setenv("ONEDNN_MAX_CPU_ISA", "AVX2", /*overwrite=*/0);
}

}  // namespace seer
