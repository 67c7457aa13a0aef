// Sokoban throughput: random-action steps (resetting on episode end) and resets (room generation).
#include <benchmark/benchmark.h>

#include "seer/core/rng.h"
#include "seer/envs/sokoban/sokoban.h"

namespace {

void BM_SokobanStep(benchmark::State& state) {
  const seer::SokobanTask& task = seer::SokobanTasks()[state.range(0)];
  seer::SokobanEnv env(task);
  seer::Rng rng(1);
  env.Reset(1);
  for (auto _ : state) {
    const seer::TimeStep ts = env.Step(seer::Action::Discrete(static_cast<int64_t>(rng.Below(8))));
    benchmark::DoNotOptimize(ts.reward);
    if (ts.done()) env.Reset();
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(task.name);
}
BENCHMARK(BM_SokobanStep)->DenseRange(0, 5);

// Steps alone: the resets between episodes are left out of the timing.
void BM_SokobanStepOnly(benchmark::State& state) {
  const seer::SokobanTask& task = seer::SokobanTasks()[state.range(0)];
  seer::SokobanEnv env(task);
  seer::Rng rng(1);
  env.Reset(1);
  for (auto _ : state) {
    const seer::TimeStep ts = env.Step(seer::Action::Discrete(static_cast<int64_t>(rng.Below(8))));
    benchmark::DoNotOptimize(ts.reward);
    if (ts.done()) {
      state.PauseTiming();
      env.Reset();
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(task.name);
}
BENCHMARK(BM_SokobanStepOnly)->DenseRange(0, 5);

void BM_SokobanReset(benchmark::State& state) {
  const seer::SokobanTask& task = seer::SokobanTasks()[state.range(0)];
  seer::SokobanEnv env(task);
  env.Seed(1);
  for (auto _ : state) {
    const seer::TimeStep ts = env.Reset();
    benchmark::DoNotOptimize(ts.observation.u8);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(task.name);
}
BENCHMARK(BM_SokobanReset)->DenseRange(0, 5);

}  // namespace

BENCHMARK_MAIN();
