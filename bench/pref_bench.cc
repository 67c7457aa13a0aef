// Preference-learning benchmarks (DMC-like shapes: obs 17, act 6, segments of 50):
//   - reward ensemble training, one epoch over 100 and 1000 labels;
//   - disagreement query selection (128 of 1280 candidates) over 100k stored transitions, with
//     the members' predictions cached by relabeling (what the trainer does) and recomputed;
//   - relabeling 1M transitions with the 3-member ensemble (per member, and the mean through
//     Predict's fixed blocks of 64 rows);
//   - r̂ of new transitions: one step per call (k = 1, every step) and late, k steps per call
//     (µs per step).
// Each figure is printed with its achieved GFLOP/s and the ratio to a same-run matrix product of
// the network's shapes (the arithmetic floor). Peer figures: shared/reference/performance.md.
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <chrono>
#include <cstdio>

#include "bench_common.h"
#include "floor.h"
#include "seer/core/process.h"
#include "seer/nn/runtime.h"
#include "seer/pref/reward_model.h"
#include "seer/pref/teacher.h"

namespace {

using namespace seer;

constexpr int64_t kObs = 17, kAct = 6, kH = 50, kHidden = 256;
const StepLayout kLayout{.obs_size = kObs, .act_size = kAct};

// Multiply-adds × 2 of one member's forward pass for one (s, a) row.
double ForwardFlopsPerRow() {
  return 2.0 * ((kObs + kAct) * kHidden + 2 * kHidden * kHidden + kHidden);
}

EpisodeStore MakeStore(int episodes, int length, uint64_t seed) {
  EpisodeStore store(kLayout, episodes);
  Rng rng(seed);
  std::vector<float> s(kObs), a(kAct);
  for (int e = 0; e < episodes; ++e) {
    store.BeginEpisode(e, {});
    for (int t = 0; t < length; ++t) {
      for (auto& x : s) x = static_cast<float>(rng.Normal());
      for (auto& x : a) x = static_cast<float>(rng.Uniform(-1, 1));
      store.AddStep(ObsView{DType::kFloat32, s.data(), nullptr, kObs}, Action::Continuous(a),
                    s[0] + a[0]);
    }
    store.EndEpisode();
  }
  return store;
}

// GFLOP/s of a same-shape matrix product [rows, 256] × [256, 256]: the median of 10 blocks
// (bench/floor.h).
double MatmulGflops(int64_t rows) {
  bench::MatmulFloor floor(rows, kHidden);
  floor.Sample(10);
  return floor.Median();
}

void Report(benchmark::State& state, double flops_per_iter, int64_t matmul_rows) {
  state.counters["GFLOP/s"] =
      benchmark::Counter(flops_per_iter / 1e9 * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["matmul_GFLOP/s"] = MatmulGflops(matmul_rows);
}

void BM_RewardTrainEpoch(benchmark::State& state) {
  SetThreads(bench::Threads());
  const int labels = static_cast<int>(state.range(0));
  const EpisodeStore store = MakeStore(100, 200, 1);
  Rng rng(2);
  const auto pairs = DrawCandidates(store, labels, kH, rng);
  const auto y = ScriptedTeacher(TeacherConfig{}).LabelPairs(pairs, rng);
  PreferenceDataset data(kLayout, kH);
  for (int i = 0; i < labels; ++i) data.Add(pairs[i], y[i]);
  RewardModelConfig c;
  c.max_epochs = 1;
  c.stop_accuracy = 2.0;  // never stop early: time exactly one epoch
  Rng init(3);
  RewardEnsemble model(kLayout, {kObs}, c, init);
  model.Train(data, rng);  // warm-up: Adam state, allocator
  for (auto _ : state) model.Train(data, rng);
  // Forward + backward ≈ 3 forward passes, for every (s, a) row of every pair, every member.
  Report(state, 3.0 * ForwardFlopsPerRow() * labels * 2 * kH * c.members, 128 * 2 * kH);
}
BENCHMARK(BM_RewardTrainEpoch)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_DisagreementCached(benchmark::State& state) {
  SetThreads(bench::Threads());
  EpisodeStore store = MakeStore(100, 1000, 4);  // 100k transitions
  Rng init(5), rng(6);
  RewardEnsemble model(kLayout, {kObs}, RewardModelConfig{}, init);
  model.Relabel(store);  // done after every reward update anyway
  const QueryConfig q{QuerySampling::kDisagreement, 128, 10, kH};
  const PairScorer scorer = CachedScorer(store, model.members());
  for (auto _ : state) benchmark::DoNotOptimize(SelectQueries(store, q, rng, scorer));
}
BENCHMARK(BM_DisagreementCached)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_DisagreementRecomputed(benchmark::State& state) {
  SetThreads(bench::Threads());
  const EpisodeStore store = MakeStore(100, 1000, 4);
  Rng init(5), rng(6);
  RewardEnsemble model(kLayout, {kObs}, RewardModelConfig{}, init);
  const QueryConfig q{QuerySampling::kDisagreement, 128, 10, kH};
  const PairScorer scorer = [&](const std::vector<SegmentPair>& p) {
    return model.Probabilities(p);
  };
  for (auto _ : state) benchmark::DoNotOptimize(SelectQueries(store, q, rng, scorer));
  Report(state, ForwardFlopsPerRow() * 1280 * 2 * kH * 3, 16384);
}
BENCHMARK(BM_DisagreementRecomputed)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Relabel1M(benchmark::State& state) {
  SetThreads(bench::Threads());
  const int64_t n = 1000000;
  std::vector<uint8_t> obs(n * kObs * 4);
  std::vector<float> act(n * kAct), out(n * 3);
  {
    Rng rng(7);
    auto* o = reinterpret_cast<float*>(obs.data());
    for (int64_t i = 0; i < n * kObs; ++i) o[i] = static_cast<float>(rng.Normal());
    for (auto& x : act) x = static_cast<float>(rng.Uniform(-1, 1));
  }
  Rng init(8);
  RewardEnsemble model(kLayout, {kObs}, RewardModelConfig{}, init);
  for (auto _ : state) model.PredictMembers(obs.data(), act.data(), n, out.data());
  Report(state, ForwardFlopsPerRow() * n * 3, 16384);
}
BENCHMARK(BM_Relabel1M)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

// r̂ of new transitions computed late (the trainer's default, train.late_rewards): k steps at a
// time, each at its own replay row's place (Predict's fixed blocks of 64 rows). range(0) = k:
// 1 is train.late_rewards=false (every step); 50 a CraftEnv episode end; 1000 the cap and a DMC
// episode end. Reports the amortised µs per step.
void BM_RewardLateSteps(benchmark::State& state) {
  SetThreads(bench::Threads());
  const int64_t k = state.range(0);
  Rng init(9);
  RewardEnsemble model(kLayout, {kObs}, RewardModelConfig{}, init);
  std::vector<float> obs(k * kObs, 0.5f), act(k * kAct, 0.1f), out(k);
  int64_t row = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    model.Predict(reinterpret_cast<const uint8_t*>(obs.data()), act.data(), k, out.data(), row);
    row += k + 7;  // the next flush starts elsewhere in its block
    benchmark::DoNotOptimize(out.data());
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  state.counters["us_per_step"] = 1e6 * s / (static_cast<double>(k) * state.iterations());
}
BENCHMARK(BM_RewardLateSteps)->Arg(1)->Arg(50)->Arg(1000)->Unit(benchmark::kMicrosecond)->UseRealTime();

// The replay's relabel after a session: the ensemble mean of 1M transitions through Predict's
// fixed blocks.
void BM_RelabelMean1M(benchmark::State& state) {
  SetThreads(bench::Threads());
  const int64_t n = 1000000;
  std::vector<uint8_t> obs(n * kObs * 4);
  std::vector<float> act(n * kAct), out(n);
  {
    Rng rng(7);
    auto* o = reinterpret_cast<float*>(obs.data());
    for (int64_t i = 0; i < n * kObs; ++i) o[i] = static_cast<float>(rng.Normal());
    for (auto& x : act) x = static_cast<float>(rng.Uniform(-1, 1));
  }
  Rng init(8);
  RewardEnsemble model(kLayout, {kObs}, RewardModelConfig{}, init);
  for (auto _ : state) model.Predict(obs.data(), act.data(), n, out.data());
  Report(state, ForwardFlopsPerRow() * n * 3, 64);
}
BENCHMARK(BM_RelabelMean1M)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace

int main(int argc, char** argv) {
  seer::bench::StartBench(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
