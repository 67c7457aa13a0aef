// Continuous-control learning benchmarks (DMC-like shapes: obs 17, act 6), one thread unless
// --threads=N:
//   - one SAC update at 256×2 / batch 256 (the cpu preset) and 1024×2 / batch 1024 (paper);
//   - SAC act, batch 1, explore mode (what every environment step pays);
//   - one Q_ξ/V_ξ update (SEER's conservative critic) at the same two sizes;
//   - one Adam step over the twin critic's parameters, libtorch's against FusedAdam.
// As in training, every update gets a fresh batch sampled from a replay buffer (100k random
// transitions; the sampling and gather are part of the timed update). Each update figure is
// printed with its multiply-adds counted (×2 = FLOP), the achieved GFLOP/s and the ratio to a
// same-run matrix product [batch, hidden] × [hidden, hidden] — the arithmetic floor (bench/floor.h:
// the median of 10 timed blocks, 5 before the loop and 5 after, with their spread). Figures
// measured with this setup are in bench/README.md.
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <chrono>
#include <cstdio>

#include "bench_common.h"
#include "floor.h"
#include "seer/core/process.h"
#include "seer/nn/adam.h"
#include "seer/nn/runtime.h"
#include "seer/qhat/conservative_critic.h"
#include "seer/replay/replay_buffer.h"
#include "seer/rl/sac.h"

namespace {

using namespace seer;
using bench::RunAndReport;

using bench::CriticUpdateMacsPerRow;
using bench::kAct;
using bench::kObs;
using bench::SacUpdateMacsPerRow;
const StepLayout kLayout{.obs_size = kObs, .act_size = kAct};

// A replay buffer of `n` random transitions, from which each timed update samples its batch.
ReplayBuffer RandomReplay(int64_t n, uint64_t seed) {
  ReplayBuffer replay(kLayout, n);
  Rng rng(seed);
  std::vector<float> obs(kObs), next(kObs), act(kAct);
  for (int64_t i = 0; i < n; ++i) {
    for (auto& x : obs) x = static_cast<float>(rng.Normal());
    for (auto& x : next) x = static_cast<float>(rng.Normal());
    for (auto& x : act) x = static_cast<float>(2 * rng.Uniform() - 1);
    replay.Add(reinterpret_cast<const uint8_t*>(obs.data()), Action::Continuous(act),
               static_cast<float>(rng.Uniform()), 0.0f, reinterpret_cast<const uint8_t*>(next.data()),
               false);
  }
  return replay;
}

void BM_SacUpdate(benchmark::State& state) {
  SetThreads(bench::Threads());
  const int64_t h = state.range(0);
  const SacConfig c = h >= 1024 ? SacPaperPreset("walker_walk") : SacCpuPreset("walker_walk");
  Rng rng(1);
  SacAgent agent(kLayout, c, rng);
  const ReplayBuffer replay = RandomReplay(100000, 2);
  Rng sample_rng(7);
  for (int i = 0; i < 3; ++i) agent.Update(replay.Sample(c.batch, sample_rng), nullptr, i);  // warm-up
  int64_t step = 3;
  RunAndReport(state, 2.0 * SacUpdateMacsPerRow(h) * c.batch, c.batch, h, [&] {
    benchmark::DoNotOptimize(agent.Update(replay.Sample(c.batch, sample_rng), nullptr, step++));
  });
}
BENCHMARK(BM_SacUpdate)->Arg(256)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_SacAct(benchmark::State& state) {
  SetThreads(bench::Threads());
  const int64_t h = state.range(0);
  SacConfig c = SacCpuPreset("walker_walk");
  c.hidden = h;
  Rng rng(3);
  SacAgent agent(kLayout, c, rng);
  std::vector<float> obs(kObs, 0.25f);
  const ObsView o{DType::kFloat32, obs.data(), nullptr, kObs};
  for (auto _ : state) benchmark::DoNotOptimize(agent.Act(o, ActMode::kExplore, rng).values[0]);
}
BENCHMARK(BM_SacAct)->Arg(256)->Arg(1024)->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_ConservativeCriticUpdate(benchmark::State& state) {
  SetThreads(bench::Threads());
  const int64_t h = state.range(0);
  ConservativeCriticConfig c;
  c.hidden = h;
  Rng rng(4);
  ConservativeCritic critic(kObs, kAct, c, rng, InitOrthogonal);
  const ReplayBuffer replay = RandomReplay(100000, 5);
  Rng sample_rng(8);
  for (int i = 0; i < 3; ++i) critic.Update(replay.Sample(h, sample_rng));  // batch = width
  RunAndReport(state, 2.0 * CriticUpdateMacsPerRow(h) * h, h, h,
               [&] { benchmark::DoNotOptimize(critic.Update(replay.Sample(h, sample_rng))); });
}
BENCHMARK(BM_ConservativeCriticUpdate)->Arg(256)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

// One Adam step over the twin critic's parameters at 256 wide (144k floats in 12 tensors):
// libtorch's torch::optim::Adam (arg 0) against FusedAdam (arg 1), bit-identical.
void BM_AdamStep(benchmark::State& state) {
  SetThreads(bench::Threads());
  Rng rng(6);
  auto critic = DoubleQCritic(kObs, kAct, 256, 2);
  auto params = critic->parameters();
  for (auto& p : params) p.mutable_grad() = torch::randn_like(p);
  std::unique_ptr<torch::optim::Optimizer> opt;
  if (state.range(0) == 0) {
    opt = std::make_unique<torch::optim::Adam>(params, torch::optim::AdamOptions(5e-4));
  } else {
    opt = std::make_unique<FusedAdam>(params, torch::optim::AdamOptions(5e-4));
  }
  for (auto _ : state) opt->step();
  state.SetLabel(state.range(0) == 0 ? "torch::optim::Adam" : "FusedAdam");
}
BENCHMARK(BM_AdamStep)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  seer::bench::StartBench(&argc, argv);
  std::printf("SAC update multiply-adds ×2: 256×2/batch 256 %.3f GFLOP, 1024×2/batch 1024 %.2f GFLOP\n",
              2.0 * SacUpdateMacsPerRow(256) * 256 / 1e9, 2.0 * SacUpdateMacsPerRow(1024) * 1024 / 1e9);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
