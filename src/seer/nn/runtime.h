// Process-wide compute settings: the BLAS in use and the thread count (torch-free header).
//
// One setting, `threads`, controls torch's intra-op pool and OpenBLAS. seer's setup installs the
// OpenMP build of OpenBLAS, so torch and OpenBLAS share one OpenMP pool and never spin against
// each other (performance.md: the pthread build with torch's spinning OpenMP workers made two
// threads 3x slower than one).
#pragma once

#include <string>

namespace seer {

struct BlasInfo {
  std::string library;  // resolved path of the shared object providing sgemm_
  std::string name;     // "OpenBLAS 0.3.21 ..." or "reference BLAS" or "unknown"
  std::string parallel; // "OpenMP", "pthreads", "sequential" or "n/a"
  bool is_openblas = false;
};

BlasInfo QueryBlas();

// Sets torch intra-op threads, OpenMP's and OpenBLAS's thread counts to n (n >= 1).
void SetThreads(int n);

// One line for the start of every command: version, BLAS, thread settings.
std::string RuntimeBanner();

}  // namespace seer
