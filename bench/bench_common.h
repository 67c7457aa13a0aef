// Shared by the benchmark programs: their common start (StartBench: the process's kernels, the
// `--threads=N` flag, default 1, torch and OpenBLAS together as `threads=` does for `seer train`,
// and the BLAS/threads banner), medians of repeated measurements, and the
// multiply-add counts of the continuous learners' updates (DMC-like shapes), so that every
// program reports against the same arithmetic.
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "seer/core/process.h"
#include "seer/nn/runtime.h"

namespace seer::bench {

inline int& ThreadsSetting() {
  static int threads = 1;
  return threads;
}
inline int Threads() { return ThreadsSetting(); }

// Takes `--threads=N` off the command line (before benchmark::Initialize sees it).
inline void ParseThreads(int* argc, char** argv) {
  int out = 1;
  for (int i = 1; i < *argc; ++i) {
    if (std::strncmp(argv[i], "--threads=", 10) == 0) {
      ThreadsSetting() = std::max(1, std::atoi(argv[i] + 10));
    } else {
      argv[out++] = argv[i];
    }
  }
  *argc = out;
}

// The start of a benchmark program's main(): the process's kernels (ConfigureProcess), then
// `--threads=N` taken off the command line and set for torch and OpenBLAS, the runtime banner
// (BLAS, threads) printed, and Google Benchmark's own flags read.
inline void StartBench(int* argc, char** argv) {
  ConfigureProcess();
  ParseThreads(argc, argv);
  SetThreads(Threads());
  std::printf("%s\n", RuntimeBanner().c_str());
  benchmark::Initialize(argc, argv);
}

// The median (the mean of the middle two for an even count); 0 for none.
inline double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Repetitions of whole-loop measurements: $SEER_BENCH_REPS, default 3.
inline int Reps() {
  const char* r = std::getenv("SEER_BENCH_REPS");
  return r ? std::max(1, std::atoi(r)) : 3;
}

// DMC-like shapes (cheetah: obs 17, act 6).
inline constexpr int64_t kObs = 17, kAct = 6;

// Multiply-adds of one forward pass of a depth-2 Mlp in → H → H → out, per row.
inline double MlpMacs(int64_t in, int64_t h, int64_t out) { return in * h + h * h + h * out; }

// Multiply-adds of one lean SAC update, per batch row. A Linear layer's backward costs its
// forward twice (input and weight gradients), less the input gradient of a first layer whose
// input needs none.
//   critic: actor fwd (next action) + 2 target Q fwd + 2 Q fwd + 2 Q bwd (no input gradient)
//   actor:  actor fwd + 2 Q fwd + 2 Q bwd input gradients only (critic frozen) + actor bwd
inline double SacUpdateMacsPerRow(int64_t h) {
  const double fa = MlpMacs(kObs, h, 2 * kAct), fc = MlpMacs(kObs + kAct, h, 1);
  const double critic = fa + 2 * fc + 2 * fc + 2 * (2 * fc - (kObs + kAct) * h);
  const double actor = fa + 2 * fc + 2 * fc + (2 * fa - kObs * h);
  return critic + actor;
}

// One Q_ξ/V_ξ update: Q fwd (read detached by the V step, differentiated by the Q step), V step
// (V fwd + bwd), Q step (V̄ fwd, Q bwd). Until session 17 the V step took Q_ξ(s, a) from a
// forward pass of its own, and this count had that second Q fwd too.
inline double CriticUpdateMacsPerRow(int64_t h) {
  const double fq = MlpMacs(kObs + kAct, h, 1), fv = MlpMacs(kObs, h, 1);
  return fq + fv + (2 * fv - kObs * h) + fv + (2 * fq - (kObs + kAct) * h);
}

// SEER's KL term in the actor step: Q_ξ forward on the actor's sample and its input gradients
// back to the action (a forward's worth; Q_ξ's weights take no gradient).
inline double KlTermMacsPerRow(int64_t h) { return 2 * MlpMacs(kObs + kAct, h, 1); }

}  // namespace seer::bench
