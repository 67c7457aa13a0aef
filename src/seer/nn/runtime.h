// Process-wide compute settings: the BLAS in use and the thread count (torch-free header).
//
// One setting, `threads`, controls torch's intra-op pool and OpenBLAS. seer's setup installs the
// OpenMP build of OpenBLAS, so torch and OpenBLAS share one OpenMP pool and never spin against
// each other (performance.md: the pthread build with torch's spinning OpenMP workers made two
// threads 3x slower than one).
//
// A second thread gains only on matrix products without a thin side: on torch's element-wise
// ops at the cpu preset's sizes (tensors of ≤ 65k floats) and on thin products (a first layer's
// 23 inputs, an output layer) its fork and join cost more than it saves (bench/README.md,
// "Threads"). So `threads=N` gives N threads to the
// matrix products of the networks' layers that gain from them (ProductGainsFromThreads;
// ProductThreads, used by Mlp) and runs everything else on one thread. The thread count changes
// a product's last bits (OpenBLAS splits the work), so the same seed gives the same bits only at
// the same `threads`, as before.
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

// Sets the run's thread count to n (n >= 1): torch's intra-op pool, OpenMP and OpenBLAS run on
// one thread, and ProductThreads scopes raise them to n.
void SetThreads(int n);

// For benchmarks: torch, OpenMP and OpenBLAS on n threads for all work, products and element-wise
// ops alike, as SetThreads did before ProductThreads (RunThreads becomes n).
void SetThreadsForAll(int n);

// The run's thread count, as last set by SetThreads (1 before).
int RunThreads();

// Whether a product [m, k] × [k, n] gains from more threads: measured on this project's 2-core
// machine with the other core idle (bench/threads_bench, bench/README.md "Threads"), products
// with k and n of at least 64 run 0.55–0.74 of their one-thread time on two from about 1M
// multiply-adds up (256×256×256: 0.69), while a thin side (the first layer's k = 23, an output
// layer's n of 1–12) makes them slower (1.3–1.7×), at any size.
bool ProductGainsFromThreads(int64_t m, int64_t k, int64_t n);

// For its scope: OpenMP, torch and OpenBLAS on the run's threads if the run has more than one
// and the product [m, k] × [k, n] gains from them; otherwise nothing changes.
class ProductThreads {
 public:
  ProductThreads(int64_t m, int64_t k, int64_t n);
  ~ProductThreads();
  ProductThreads(const ProductThreads&) = delete;
  ProductThreads& operator=(const ProductThreads&) = delete;

 private:
  int previous_ = 0;  // OpenMP's thread count before the scope raised it; 0: not raised
};

// One line for the start of every command: version, BLAS, thread settings.
std::string RuntimeBanner();

}  // namespace seer
