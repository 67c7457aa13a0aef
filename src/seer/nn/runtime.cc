#include "seer/nn/runtime.h"

#include <dlfcn.h>
#include <omp.h>
#include <torch/torch.h>

#include <climits>
#include <cstdlib>

#include "seer/core/error.h"
#include "seer/version.h"

namespace seer {

namespace {
template <typename F>
F Lookup(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_DEFAULT, name));
}
}  // namespace

BlasInfo QueryBlas() {
  BlasInfo info;
  void* sgemm = dlsym(RTLD_DEFAULT, "sgemm_");
  Dl_info dl{};
  if (sgemm && dladdr(sgemm, &dl) && dl.dli_fname) {
    char resolved[PATH_MAX];
    info.library = realpath(dl.dli_fname, resolved) ? resolved : dl.dli_fname;
  } else {
    info.library = "not loaded";
  }
  if (auto get_config = Lookup<char* (*)()>("openblas_get_config")) {
    info.is_openblas = true;
    info.name = get_config();  // "OpenBLAS 0.3.21 ... USE_OPENMP ..."
    auto get_parallel = Lookup<int (*)()>("openblas_get_parallel");
    const int p = get_parallel ? get_parallel() : -1;
    info.parallel = p == 0 ? "sequential" : p == 1 ? "pthreads" : p == 2 ? "OpenMP" : "unknown";
  } else if (info.library.find("/blas/") != std::string::npos) {
    info.name = "reference BLAS (slow: run scripts/setup.sh to install OpenBLAS)";
    info.parallel = "n/a";
  } else {
    info.name = "unknown";
    info.parallel = "unknown";
  }
  return info;
}

namespace {
int g_run_threads = 1;

// OpenMP's per-thread count, which torch's get_num_threads and OpenBLAS (OpenMP build: it
// follows omp_get_max_threads at every call) both read.
void SetPoolThreads(int n) {
  omp_set_num_threads(n);
  torch::set_num_threads(n);
  static const auto set = Lookup<void (*)(int)>("openblas_set_num_threads");
  if (set) set(n);
}
}  // namespace

void SetThreads(int n) {
  SEER_CHECK(n >= 1) << "threads must be >= 1";
  g_run_threads = n;
  SetPoolThreads(1);
}

void SetThreadsForAll(int n) {
  SEER_CHECK(n >= 1) << "threads must be >= 1";
  g_run_threads = n;
  SetPoolThreads(n);
}

int RunThreads() { return g_run_threads; }

bool ProductGainsFromThreads(int64_t m, int64_t k, int64_t n) {
  return k >= 64 && n >= 64 &&
         static_cast<double>(m) * static_cast<double>(k) * static_cast<double>(n) >= 1e6;
}

ProductThreads::ProductThreads(int64_t m, int64_t k, int64_t n) {
  if (g_run_threads > 1 && ProductGainsFromThreads(m, k, n)) {
    previous_ = omp_get_max_threads();
    omp_set_num_threads(g_run_threads);
  }
}

ProductThreads::~ProductThreads() {
  if (previous_ > 0) omp_set_num_threads(previous_);
}

std::string RuntimeBanner() {
  const BlasInfo b = QueryBlas();
  auto get_threads = Lookup<int (*)()>("openblas_get_num_threads");
  std::string s = std::string("seer ") + kSeerVersion + " | BLAS: " + b.name + " [" +
                  b.parallel + "] " + b.library + " | threads: " + std::to_string(g_run_threads) +
                  (g_run_threads > 1 ? " for the layers' large matrix products, 1 otherwise" : "") +
                  " (torch " + std::to_string(torch::get_num_threads()) + ", OpenMP " +
                  std::to_string(omp_get_max_threads());
  if (get_threads) s += ", OpenBLAS " + std::to_string(get_threads());
  s += ")";
  // oneDNN (libtorch's convolutions) picks its kernels by CPU: AVX-512 machines get other last
  // bits than AVX2 ones unless ONEDNN_MAX_CPU_ISA caps it (the experiment drivers set AVX2).
  const char* isa = std::getenv("ONEDNN_MAX_CPU_ISA");
  s += std::string(" | oneDNN ISA: ") + (isa && *isa ? isa : "the CPU's best");
  if (b.is_openblas && b.parallel == "pthreads") {
    s += " | warning: pthread OpenBLAS spins against torch's OpenMP pool with threads > 1; "
         "scripts/setup.sh selects the OpenMP build";
  }
  return s;
}

}  // namespace seer
