// The arithmetic floor the update benchmarks are measured against (sac_bench, offline_bench,
// pref_bench): the GFLOP/s of a matrix product [rows, h] × [h, h] in the same run.
//
// One timed block of products is noisy on a shared machine: a single block of 50 taken after the
// loop (the benchmarks' old floor) gave ratios from 0.78 to 0.86 for the same 6.86 ms SAC update
// (session 16). So the floor is the median of several blocks, half of them taken before the
// measured loop and half after it, and the spread of the blocks is printed beside it.
#pragma once

#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <vector>

#include "bench_common.h"

namespace seer::bench {

class MatmulFloor {
 public:
  MatmulFloor(int64_t rows, int64_t h)
      : x_(torch::randn({rows, h})), w_(torch::randn({h, h})), flops_(2.0 * rows * h * h),
        reps_(h >= 1024 ? 10 : 50) {
    for (int i = 0; i < 3; ++i) benchmark::DoNotOptimize(x_.mm(w_));  // warm-up
  }
  // Times `blocks` blocks of products.
  void Sample(int blocks) {
    for (int b = 0; b < blocks; ++b) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int i = 0; i < reps_; ++i) benchmark::DoNotOptimize(x_.mm(w_));
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      gflops_.push_back(flops_ * reps_ / s / 1e9);
    }
  }
  double Median() const { return bench::Median(gflops_); }
  // (max − min) / median of the blocks.
  double Spread() const {
    const auto [lo, hi] = std::minmax_element(gflops_.begin(), gflops_.end());
    return gflops_.empty() ? 0 : (*hi - *lo) / Median();
  }

 private:
  torch::Tensor x_, w_;
  double flops_;
  int reps_;
  std::vector<double> gflops_;
};

// Runs `body` under the benchmark loop and reports GFLOP per iteration, the achieved GFLOP/s,
// the floor's (median of 10 blocks, 5 before the loop and 5 after), its spread, and the ratio.
template <class Body>
void RunAndReport(benchmark::State& state, double flops_per_iter, int64_t rows, int64_t h,
                  Body body) {
  MatmulFloor floor(rows, h);
  floor.Sample(5);
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) body();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  floor.Sample(5);
  const double achieved = flops_per_iter * state.iterations() / s / 1e9;
  state.counters["GFLOP"] = flops_per_iter / 1e9;
  state.counters["GFLOP/s"] = achieved;
  state.counters["matmul_GFLOP/s"] = floor.Median();
  state.counters["matmul_spread"] = floor.Spread();
  state.counters["ratio"] = achieved / floor.Median();
}

}  // namespace seer::bench
