// Offline learning benchmarks (D4RL hopper shapes: obs 11, act 3), one thread unless --threads=N:
//   - one IQL update at 256×2 / batch 256 (IQL's MuJoCo settings) on a fresh batch sampled from a
//     1M-transition prepared view, with its multiply-adds counted (×2 = FLOP), the achieved
//     GFLOP/s and the ratio to a same-run matrix product [256, 256] × [256, 256];
//   - one TD3+BC update at the same size, for comparison;
//   - one IPL update (IQL's networks; 8 labelled pairs, windows of 64 of their 100 steps, drawn by
//     train/preference_pairs.h from the same view, beside the batch of 256) and one offline
//     SEER update (IQL plus Q_ξ, V_ξ and the AWR regularizer), in time per update only: the
//     per-update costs of the offline experiment's plan (results/offline/PLAN.md);
//   - sampling a batch of 256 from that view (indices from the Rng, one index_select, the
//     columns made contiguous), in batches/s and the bytes gathered per second.
// Figures measured with this setup are in bench/README.md.
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <chrono>
#include <cstdio>

#include "bench_common.h"
#include "floor.h"
#include "seer/core/process.h"
#include "seer/nn/runtime.h"
#include "seer/rl/iql.h"
#include "seer/rl/ipl.h"
#include "seer/rl/offline_seer.h"
#include "seer/rl/td3bc.h"
#include "seer/train/offline_data.h"
#include "seer/train/preference_pairs.h"

namespace {

using namespace seer;
using bench::RunAndReport;
using bench::MlpMacs;

constexpr int64_t kS = 11, kA = 3;  // hopper
const StepLayout kLayout{.obs_size = kS, .act_size = kA};

// Multiply-adds of one IQL update per batch row. A Linear layer's backward costs its forward
// twice (input and weight gradients), less the input gradient of a first layer.
//   Q̄ (2 critics) fwd; V fwd + bwd; V fwd (advantage); π fwd + bwd; V fwd on s′;
//   Q_1, Q_2 fwd + bwd.
double IqlUpdateMacsPerRow(int64_t h) {
  const double fc = MlpMacs(kS + kA, h, 1), fv = MlpMacs(kS, h, 1), fa = MlpMacs(kS, h, kA);
  return 2 * fc + (3 * fv - kS * h) + fv + (3 * fa - kS * h) + fv + 2 * (3 * fc - (kS + kA) * h);
}

// One TD3+BC update per row, averaged over the actor's delay of 2: critic step (π̄ fwd, 2 Q̄
// fwd, 2 Q fwd + bwd) every update; actor step (π fwd, Q_1 fwd and input gradient, π bwd) every
// second.
double Td3BcUpdateMacsPerRow(int64_t h) {
  const double fc = MlpMacs(kS + kA, h, 1), fa = MlpMacs(kS, h, kA);
  const double critic = fa + 2 * fc + 2 * (3 * fc - (kS + kA) * h);
  const double actor = fa + fc + fc + (2 * fa - kS * h);
  return critic + 0.5 * actor;
}

// A prepared view of `n` random transitions (trajectories of 1000, the last done).
const OfflineTransitions& View() {
  static const OfflineTransitions view = [] {
    constexpr int64_t n = 1000000;
    data::TransitionStore s;
    s.size = n;
    s.obs_dim = kS;
    s.act_dim = kA;
    s.values.resize(n * s.stride());
    s.source_row.resize(n);
    Rng rng(11);
    for (int64_t i = 0; i < n; ++i) {
      float* r = s.values.data() + i * s.stride();
      for (int j = 0; j < s.stride(); ++j) r[j] = static_cast<float>(rng.Uniform(-1.0, 1.0));
      r[s.done_offset()] = (i % 1000 == 999) ? 1.0f : 0.0f;
      s.source_row[i] = i;
    }
    OfflinePreprocessing p;
    p.normalize_reward = true;
    p.action_clip = 1e-5;
    return OfflineTransitions(std::move(s), p);
  }();
  return view;
}

void BM_IqlUpdate(benchmark::State& state) {
  SetThreads(bench::Threads());
  const int64_t h = state.range(0), batch = 256;
  IqlConfig c;
  c.hidden = h;
  c.schedule_steps = 1000000;
  Rng rng(1);
  IqlAgent agent(kLayout, c, rng);
  const OfflineTransitions& view = View();
  Rng sample_rng(7);
  for (int i = 0; i < 3; ++i) agent.Update(view.Sample(batch, sample_rng));  // warm-up
  RunAndReport(state, 2.0 * IqlUpdateMacsPerRow(h) * batch, batch, h,
               [&] { benchmark::DoNotOptimize(agent.Update(view.Sample(batch, sample_rng))); });
}
BENCHMARK(BM_IqlUpdate)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_Td3BcUpdate(benchmark::State& state) {
  SetThreads(bench::Threads());
  const int64_t h = state.range(0), batch = 256;
  Td3BcConfig c;
  c.hidden = h;
  Rng rng(2);
  Td3BcAgent agent(kLayout, c, rng);
  const OfflineTransitions& view = View();
  Rng sample_rng(8);
  for (int i = 0; i < 4; ++i) agent.Update(view.Sample(batch, sample_rng));
  RunAndReport(state, 2.0 * Td3BcUpdateMacsPerRow(h) * batch, batch, h,
               [&] { benchmark::DoNotOptimize(agent.Update(view.Sample(batch, sample_rng))); });
}
BENCHMARK(BM_Td3BcUpdate)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_IplUpdate(benchmark::State& state) {
  SetThreads(bench::Threads());
  const int64_t h = state.range(0), batch = 256;
  IqlConfig c;
  c.hidden = h;
  c.schedule_steps = 1000000;
  IplConfig ipl;  // 8 pairs, windows of 64
  Rng rng(3);
  IplAgent agent(kLayout, c, ipl, rng);
  const OfflineTransitions& view = View();
  // 500 pairs of 100-step segments, each inside one of the view's 1000-step trajectories.
  std::vector<data::OfflinePair> pairs;
  Rng pick(12);
  for (int i = 0; i < 500; ++i) {
    const auto start = [&] {
      return static_cast<int64_t>(pick.Below(1000)) * 1000 + static_cast<int64_t>(pick.Below(901));
    };
    pairs.push_back({start(), start(), i % 2 ? Label::kFirst : Label::kSecond});
  }
  const OfflinePairSampler sampler(pairs, 100, ipl.feedback_steps);
  Rng sample_rng(10), pair_rng(13);
  const auto update = [&] {
    return agent.Update(sampler.Sample(view, ipl.feedback_pairs, pair_rng),
                        view.Sample(batch, sample_rng));
  };
  for (int i = 0; i < 3; ++i) update();
  for (auto _ : state) benchmark::DoNotOptimize(update());
  state.counters["feedback_rows"] = 2.0 * ipl.feedback_pairs * ipl.feedback_steps;
}
BENCHMARK(BM_IplUpdate)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_OfflineSeerUpdate(benchmark::State& state) {
  SetThreads(bench::Threads());
  const int64_t h = state.range(0), batch = 256;
  IqlConfig c;
  c.hidden = h;
  c.schedule_steps = 1000000;
  OfflineSeerConfig seer;
  seer.hidden = h;
  Rng rng(4), q_xi(5);
  OfflineSeerAgent agent(kLayout, c, seer, rng, q_xi);
  const OfflineTransitions& view = View();
  Rng sample_rng(11);
  for (int i = 0; i < 3; ++i) agent.Update(view.Sample(batch, sample_rng));
  for (auto _ : state) benchmark::DoNotOptimize(agent.Update(view.Sample(batch, sample_rng)));
}
BENCHMARK(BM_OfflineSeerUpdate)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_SampleBatch(benchmark::State& state) {
  SetThreads(bench::Threads());
  const int64_t batch = state.range(0);
  const OfflineTransitions& view = View();
  Rng rng(9);
  for (auto _ : state) benchmark::DoNotOptimize(view.Sample(batch, rng).obs.data_ptr<float>());
  const double row_bytes = static_cast<double>(view.store().stride()) * sizeof(float);
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * batch * row_bytes));
}
BENCHMARK(BM_SampleBatch)->Arg(256)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  seer::bench::StartBench(&argc, argv);
  std::printf("IQL update multiply-adds x2 (hopper, 256x2, batch 256): %.3f GFLOP; TD3+BC %.3f\n",
              2.0 * IqlUpdateMacsPerRow(256) * 256 / 1e9,
              2.0 * Td3BcUpdateMacsPerRow(256) * 256 / 1e9);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
