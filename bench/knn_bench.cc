// kNN state entropy benchmark: a batch of 1024 states against 10k and 100k stored states
// (d = 17: DMC cheetah/walker observations; d = 24: quadruped-like), k = 5, one thread.
//
// Each figure is printed as ms per call and the achieved GFLOP/s of the distance products
// (2·B·N·d flops), next to a same-run plain matrix product of the same shapes ([B, d] × [d, N]
// into a preallocated output): the product alone is the floor; what the kNN adds over it is the
// per-block top-(k+1) selection. Peer (B_Pref, performance.md): 134–169 ms vs 10k, 1.3–1.9 s vs
// 100k.
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <chrono>
#include <cstdio>
#include <vector>

#include "bench_common.h"
#include "seer/core/process.h"
#include "seer/core/rng.h"
#include "seer/nn/runtime.h"
#include "seer/train/state_entropy.h"

namespace {

using namespace seer;

constexpr int64_t kBatch = 1024;

std::vector<float> RandomRows(int64_t rows, int64_t d, uint64_t seed) {
  Rng rng(seed);
  std::vector<float> v(rows * d);
  for (auto& x : v) x = static_cast<float>(rng.Normal());
  return v;
}

double DistanceFlops(int64_t n, int64_t d) { return 2.0 * kBatch * n * d; }

// GFLOP/s of the plain product [B, d] × [d, N] (output buffer reused), mean over reps.
double MatmulGflops(int64_t n, int64_t d) {
  const auto q = torch::randn({kBatch, d}), x = torch::randn({n, d});
  auto out = torch::empty({kBatch, n});
  for (int i = 0; i < 2; ++i) torch::mm_out(out, q, x.t());
  const int reps = n > 50000 ? 5 : 20;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < reps; ++i) torch::mm_out(out, q, x.t());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return DistanceFlops(n, d) * reps / s / 1e9;
}

void BM_KnnEntropy(benchmark::State& state) {
  const int64_t n = state.range(0), d = state.range(1);
  const auto x = RandomRows(n, d, 1), q = RandomRows(kBatch, d, 2);
  KnnOptions o;
  if (state.range(2) > 0) o.query_block = state.range(2);
  if (state.range(3) > 0) o.stored_block = state.range(3);
  StateEntropyReward reward(o);
  std::vector<float> out(kBatch);
  const MatrixView qv{q.data(), kBatch, d}, xv{x.data(), n, d};
  reward.Compute(qv, xv, out.data());  // warm-up: buffers, allocator
  for (auto _ : state) {
    reward.Compute(qv, xv, out.data());
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["GFLOP/s"] = benchmark::Counter(DistanceFlops(n, d) / 1e9 * state.iterations(),
                                                 benchmark::Counter::kIsRate);
  state.counters["matmul_GFLOP/s"] = MatmulGflops(n, d);
}
// Args: stored rows, dimension, query block, stored block (0: the defaults).
BENCHMARK(BM_KnnEntropy)
    ->ArgNames({"N", "d", "qb", "sb"})
    ->Args({10000, 17, 0, 0})
    ->Args({10000, 24, 0, 0})
    ->Args({100000, 17, 0, 0})
    ->Args({100000, 24, 0, 0})
    // Block sizes other than the defaults (256 × 8192), 10k, d = 17.
    ->Args({10000, 17, 1024, 512})
    ->Args({10000, 17, 64, 2048})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);

}  // namespace

int main(int argc, char** argv) {
  seer::bench::StartBench(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
