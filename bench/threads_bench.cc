// Threads benchmark: a 256-wide MLP forward + backward at batch 256 with 1 and 2 threads.
//
// The `threads` setting must never make this slower (performance.md: the pthread OpenBLAS
// against torch's spinning OpenMP pool made 2 threads ~3x slower than 1). The benchmark prints
// the ratio time(2 threads) / time(1 thread) and the achieved GFLOP/s against a same-run matrix
// product of 1024x1024.
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "seer/nn/mlp.h"
#include "seer/core/process.h"
#include "seer/nn/runtime.h"

namespace {

constexpr int64_t kBatch = 256, kIn = 17, kHidden = 256, kOut = 6;

// Multiply-adds ×2 of forward (3 layers) and backward (grad input + grad weight: 2× forward).
double MlpFlops() {
  const double fwd = 2.0 * kBatch * (kIn * kHidden + kHidden * kHidden + kHidden * kOut);
  return 3.0 * fwd;
}

double TimeMlp(int threads, int iters) {
  seer::SetThreads(threads);
  torch::manual_seed(0);
  seer::Mlp net(seer::MlpOptions{.input = kIn, .output = kOut, .hidden = kHidden, .depth = 2});
  torch::optim::Adam opt(net->parameters(), 1e-3);
  const auto x = torch::randn({kBatch, kIn});
  const auto y = torch::randn({kBatch, kOut});
  auto step = [&] {
    opt.zero_grad();
    const auto loss = (net->forward(x) - y).pow(2).mean();
    loss.backward();
    opt.step();
  };
  for (int i = 0; i < 20; ++i) step();
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < iters; ++i) step();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / iters;
}

void BM_MlpUpdate(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  seer::SetThreads(threads);
  torch::manual_seed(0);
  seer::Mlp net(seer::MlpOptions{.input = kIn, .output = kOut, .hidden = kHidden, .depth = 2});
  torch::optim::Adam opt(net->parameters(), 1e-3);
  const auto x = torch::randn({kBatch, kIn});
  const auto y = torch::randn({kBatch, kOut});
  auto step = [&] {
    opt.zero_grad();
    const auto loss = (net->forward(x) - y).pow(2).mean();
    loss.backward();
    opt.step();
  };
  for (int i = 0; i < 20; ++i) step();  // warm-up: thread pool start, allocator
  for (auto _ : state) step();
  state.counters["GFLOP/s"] = benchmark::Counter(MlpFlops() / 1e9 * state.iterations(),
                                                 benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MlpUpdate)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_MatMul1024(benchmark::State& state) {
  seer::SetThreads(static_cast<int>(state.range(0)));
  const auto a = torch::randn({1024, 1024});
  const auto b = torch::randn({1024, 1024});
  seer::SetThreadsForAll(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(a.mm(b));
  state.counters["GFLOP/s"] = benchmark::Counter(2.0 * 1024 * 1024 * 1024 / 1e9 * state.iterations(),
                                                 benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MatMul1024)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

// Seconds per matrix product [m, k] × [k, n] on `threads`, over `iters` products.
double TimeProduct(int threads, int64_t m, int64_t k, int64_t n, int iters) {
  seer::SetThreads(threads);
  seer::SetThreadsForAll(threads);  // every product on `threads`, whatever its shape
  const auto x = torch::randn({m, k}), w = torch::randn({k, n});
  for (int i = 0; i < 5; ++i) benchmark::DoNotOptimize(x.mm(w));
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < iters; ++i) benchmark::DoNotOptimize(x.mm(w));
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / iters;
}

// From which size a product gains from a second thread (seer::ProductGainsFromThreads): 2/1 time
// ratios of single products at the networks' shapes (act at batch 1, first and last layers,
// hidden layers), interleaved medians of 5.
void ProductSweep() {
  const int64_t shapes[][3] = {{1, 17, 256},    {1, 256, 256},   {1, 1024, 1024}, {256, 256, 1},
                               {256, 256, 12},  {256, 23, 256},  {64, 256, 256},  {128, 256, 256},
                               {256, 256, 256}, {256, 512, 512}, {512, 512, 512}, {1024, 23, 1024},
                               {1024, 1024, 1024}};
  std::printf("matrix product [m, k] x [k, n], 2 threads / 1 thread (medians of 5 interleaved):\n");
  for (const auto& s : shapes) {
    const double macs = static_cast<double>(s[0]) * s[1] * s[2];
    const int iters = static_cast<int>(std::clamp(2e9 / macs, 20.0, 20000.0));
    std::vector<double> t1, t2;
    for (int rep = 0; rep < 5; ++rep) {
      t1.push_back(TimeProduct(1, s[0], s[1], s[2], iters));
      t2.push_back(TimeProduct(2, s[0], s[1], s[2], iters));
    }
    std::sort(t1.begin(), t1.end());
    std::sort(t2.begin(), t2.end());
    std::printf("  %5lld x %5lld x %5lld (%8.3f M multiply-adds): 1 thread %9.2f us, 2 threads "
                "%9.2f us, ratio %.2f\n",
                static_cast<long long>(s[0]), static_cast<long long>(s[1]),
                static_cast<long long>(s[2]), macs / 1e6, t1[2] * 1e6, t2[2] * 1e6, t2[2] / t1[2]);
  }
}

int main(int argc, char** argv) {
  seer::ConfigureProcess();
  std::printf("%s\n", seer::RuntimeBanner().c_str());
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  // Interleaved medians for the ratio, so drift in machine load affects both settings alike.
  std::vector<double> r1, r2;
  for (int rep = 0; rep < 5; ++rep) {
    r1.push_back(TimeMlp(1, 200));
    r2.push_back(TimeMlp(2, 200));
  }
  std::sort(r1.begin(), r1.end());
  std::sort(r2.begin(), r2.end());
  const double t1 = r1[2], t2 = r2[2];
  std::printf("MLP 256x2 batch 256 update: 1 thread %.3f ms, 2 threads %.3f ms, ratio 2/1 = %.2f "
              "(must be <= 1.0: 2 threads not slower)\n",
              t1 * 1e3, t2 * 1e3, t2 / t1);
  ProductSweep();
  return 0;
}
