// Continuous-control learning benchmarks (DMC-like shapes: obs 17, act 6):
//   - one SAC update at 256×2 / batch 256 (the cpu preset) and 1024×2 / batch 1024 (paper);
//   - SAC act, batch 1, explore mode (what every environment step pays);
//   - one Q_ξ/V_ξ update (SEER's conservative critic) at the same two sizes.
// Each update figure is printed with its multiply-adds counted (×2 = FLOP), the achieved GFLOP/s
// and the ratio to a same-run matrix product [batch, hidden] × [hidden, hidden] — the arithmetic
// floor. Peer figures: shared/reference/performance.md (lean C++ SAC update 7.5 / 344 ms at T1).
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <chrono>
#include <cstdio>

#include "seer/core/process.h"
#include "seer/nn/runtime.h"
#include "seer/qhat/conservative_critic.h"
#include "seer/rl/sac.h"

namespace {

using namespace seer;

constexpr int64_t kObs = 17, kAct = 6;
const StepLayout kLayout{.obs_size = kObs, .act_size = kAct};

// Multiply-adds of one forward pass of a depth-2 Mlp in → H → H → out, per row.
double MlpMacs(int64_t in, int64_t h, int64_t out) { return in * h + h * h + h * out; }

// Multiply-adds of one lean SAC update, per batch row. A Linear layer's backward costs its
// forward twice (input and weight gradients), less the input gradient of a first layer whose
// input needs none.
//   critic: actor fwd (next action) + 2 target Q fwd + 2 Q fwd + 2 Q bwd (no input gradient)
//   actor:  actor fwd + 2 Q fwd + 2 Q bwd input gradients only (critic frozen) + actor bwd
double SacUpdateMacsPerRow(int64_t h) {
  const double fa = MlpMacs(kObs, h, 2 * kAct), fc = MlpMacs(kObs + kAct, h, 1);
  const double critic = fa + 2 * fc + 2 * fc + 2 * (2 * fc - (kObs + kAct) * h);
  const double actor = fa + 2 * fc + 2 * fc + (2 * fa - kObs * h);
  return critic + actor;
}

// One Q_ξ/V_ξ update: V step (Q fwd, V fwd + bwd), Q step (V̄ fwd, Q fwd + bwd).
double CriticUpdateMacsPerRow(int64_t h) {
  const double fq = MlpMacs(kObs + kAct, h, 1), fv = MlpMacs(kObs, h, 1);
  return fq + fv + (2 * fv - kObs * h) + fv + fq + (2 * fq - (kObs + kAct) * h);
}

// GFLOP/s of a same-shape matrix product: [rows, h] × [h, h].
double MatmulGflops(int64_t rows, int64_t h) {
  const auto x = torch::randn({rows, h}), w = torch::randn({h, h});
  for (int i = 0; i < 3; ++i) benchmark::DoNotOptimize(x.mm(w));
  const int reps = h >= 1024 ? 10 : 50;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < reps; ++i) benchmark::DoNotOptimize(x.mm(w));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return 2.0 * rows * h * h * reps / s / 1e9;
}

ReplayBatch RandomBatch(int64_t n, uint64_t seed) {
  auto gen = at::detail::createCPUGenerator(seed);
  ReplayBatch b;
  b.obs = torch::empty({n, kObs}).normal_(0, 1, gen);
  b.next_obs = torch::empty({n, kObs}).normal_(0, 1, gen);
  b.action = torch::empty({n, kAct}).uniform_(-1, 1, gen);
  b.reward = torch::empty({n}).uniform_(-1, 1, gen);
  b.not_done = torch::ones({n});
  b.index = torch::arange(n);
  return b;
}

// Runs `body` under the benchmark loop and reports GFLOP per iteration, achieved GFLOP/s, the
// same-run matrix product's GFLOP/s and their ratio.
template <class Body>
void RunAndReport(benchmark::State& state, double flops_per_iter, int64_t rows, int64_t h, Body body) {
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) body();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double achieved = flops_per_iter * state.iterations() / s / 1e9;
  const double floor = MatmulGflops(rows, h);
  state.counters["GFLOP"] = flops_per_iter / 1e9;
  state.counters["GFLOP/s"] = achieved;
  state.counters["matmul_GFLOP/s"] = floor;
  state.counters["ratio"] = achieved / floor;
}

void BM_SacUpdate(benchmark::State& state) {
  SetThreads(1);
  const int64_t h = state.range(0);
  const SacConfig c = h >= 1024 ? SacPaperPreset("walker_walk") : SacCpuPreset("walker_walk");
  Rng rng(1);
  SacAgent agent(kLayout, c, rng);
  const ReplayBatch b = RandomBatch(c.batch, 2);
  for (int i = 0; i < 3; ++i) agent.Update(b, nullptr, i);  // warm-up: Adam state, allocator
  int64_t step = 3;
  RunAndReport(state, 2.0 * SacUpdateMacsPerRow(h) * c.batch, c.batch, h,
               [&] { benchmark::DoNotOptimize(agent.Update(b, nullptr, step++)); });
}
BENCHMARK(BM_SacUpdate)->Arg(256)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_SacAct(benchmark::State& state) {
  SetThreads(1);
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
  SetThreads(1);
  const int64_t h = state.range(0);
  ConservativeCriticConfig c;
  c.hidden = h;
  Rng rng(4);
  ConservativeCritic critic(kObs, kAct, c, rng, InitOrthogonal);
  const ReplayBatch b = RandomBatch(h, 5);  // batch = width, as the SAC presets
  for (int i = 0; i < 3; ++i) critic.Update(b);
  RunAndReport(state, 2.0 * CriticUpdateMacsPerRow(h) * h, h, h,
               [&] { benchmark::DoNotOptimize(critic.Update(b)); });
}
BENCHMARK(BM_ConservativeCriticUpdate)->Arg(256)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace

int main(int argc, char** argv) {
  seer::ConfigureProcess();
  seer::SetThreads(1);
  std::printf("%s\n", seer::RuntimeBanner().c_str());
  std::printf("SAC update multiply-adds ×2: 256×2/batch 256 %.3f GFLOP, 1024×2/batch 1024 %.2f GFLOP\n",
              2.0 * SacUpdateMacsPerRow(256) * 256 / 1e9, 2.0 * SacUpdateMacsPerRow(1024) * 1024 / 1e9);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
