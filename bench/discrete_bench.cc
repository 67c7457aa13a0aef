// Discrete learning benchmarks, one thread unless --threads=N:
//   - SEER's discrete regularizer (η·KL toward π̂ on ∂A(s)) forward + backward at batch 256, on
//     Sokoban's action count and CraftEnv's joint actions (225): the fused node `DiscreteKl`
//     against the same function composed of torch ops (`DiscreteKlReference`);
//   - one DQN update on the paper's Sokoban network (Push-7x7-2, batch 256), without and with the
//     regularizer (random ∂A(s) masks on 80% of the batch states, as the graph finds them),
//     so that SEER's per-update overhead over pebble-dqn reads directly.
// The updates' inputs are fresh random batches; only the update is timed.
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <cstdio>

#include "bench_common.h"
#include "seer/core/process.h"
#include "seer/envs/registry.h"
#include "seer/nn/runtime.h"
#include "seer/rl/discrete_kl.h"
#include "seer/rl/dqn.h"

namespace {

using namespace seer;

struct KlInputs {
  torch::Tensor logits, q_hat, mask, valid;
};

KlInputs RandomKlInputs(int64_t B, int64_t A) {
  auto mask = torch::rand({B, A}) < 0.5;
  mask.index_put_({torch::indexing::Slice(), 0}, true);
  return {torch::randn({B, A}), torch::randn({B, A}), mask, torch::rand({B}) < 0.8};
}

// range(0): 1 fused, 0 torch-op reference; range(1): |A|.
void BM_DiscreteKl(benchmark::State& state) {
  SetThreads(bench::Threads());
  torch::manual_seed(1);
  const bool fused = state.range(0) == 1;
  const auto in = RandomKlInputs(256, state.range(1));
  for (auto _ : state) {
    const auto x = in.logits.detach().requires_grad_(true);
    const auto kl = fused ? DiscreteKl(x, in.q_hat, in.mask, in.valid, false)
                          : DiscreteKlReference(x, in.q_hat, in.mask, in.valid, false);
    kl.backward();
    benchmark::DoNotOptimize(x.grad().data_ptr<float>());
  }
}
BENCHMARK(BM_DiscreteKl)
    ->ArgNames({"fused", "A"})
    ->Args({0, 8})->Args({1, 8})->Args({0, 225})->Args({1, 225})
    ->Unit(benchmark::kMicrosecond)->UseRealTime();

// range(0): 1 with the regularizer (seer), 0 without (pebble-dqn).
void BM_DqnUpdateSokoban(benchmark::State& state) {
  SetThreads(bench::Threads());
  torch::manual_seed(2);
  const auto env = MakeEnv("sokoban-push-7x7-2");
  const auto& spec = env->spec();
  const StepLayout layout = StepLayout::FromSpec(spec);
  const int64_t B = 256, A = layout.num_actions, S = layout.obs_size;
  Rng rng(3);
  DqnAgent agent(layout, spec.observation.shape(), DqnConfig{}, rng);
  const bool with_reg = state.range(0) == 1;
  auto make_batch = [&] {
    ReplayBatch b;
    b.obs = (torch::rand({B, S}) < 0.3).to(torch::kFloat32);
    b.next_obs = (torch::rand({B, S}) < 0.3).to(torch::kFloat32);
    b.action = torch::randint(A, {B}, torch::kInt64);
    b.reward = torch::rand({B});
    b.not_done = torch::ones({B});
    b.index = torch::arange(B);
    return b;
  };
  const auto kl = RandomKlInputs(B, A);
  DiscreteRegularizer reg;
  reg.mask = kl.mask;
  reg.q_hat = kl.q_hat;
  reg.valid = kl.valid;
  int64_t step = 0;
  for (int i = 0; i < 3; ++i) agent.Update(make_batch(), with_reg ? &reg : nullptr, step++);
  for (auto _ : state) {
    state.PauseTiming();
    const ReplayBatch b = make_batch();
    state.ResumeTiming();
    benchmark::DoNotOptimize(agent.Update(b, with_reg ? &reg : nullptr, step++));
  }
}
BENCHMARK(BM_DqnUpdateSokoban)
    ->ArgNames({"seer_reg"})->Arg(0)->Arg(1)
    ->Unit(benchmark::kMicrosecond)->UseRealTime()->MinTime(2.0);

}  // namespace

int main(int argc, char** argv) {
  seer::bench::StartBench(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
