// DMC tasks: env steps per second against raw MuJoCo stepping of the same model (same substeps
// and trailing mj_step1, same initial states, same random controls), and rendering frame rates.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <vector>

#include "seer/core/rng.h"
#include "seer/envs/mujoco/dmc.h"

namespace {

constexpr int kEpisodeSteps = 1000;

const seer::DmcTask& Task(int64_t i) { return seer::DmcTasks()[i]; }

// The env: random actions in [-1, 1]; resets between episodes are left out of the timing.
void BM_DmcEnvStep(benchmark::State& state) {
  auto env = seer::DmcEnv::Make(Task(state.range(0)));
  seer::Rng rng(1);
  std::vector<float> action(env->model()->nu);
  env->Reset(1);
  for (auto _ : state) {
    for (float& a : action) a = static_cast<float>(rng.Uniform(-1.0, 1.0));
    const seer::TimeStep ts = env->Step(seer::Action::Continuous(action));
    benchmark::DoNotOptimize(ts.reward);
    if (ts.done()) {
      state.PauseTiming();
      env->Reset();
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(Task(state.range(0)).name);
}
BENCHMARK(BM_DmcEnvStep)->DenseRange(0, 2);

// Raw MuJoCo on the env's model: write the rescaled controls, n_sub_steps mj_step, mj_step1.
// Episodes start from the env's initial states and last as long.
void BM_RawMjStep(benchmark::State& state) {
  const seer::DmcTask& task = Task(state.range(0));
  auto env = seer::DmcEnv::Make(task);
  const mjModel* m = env->model();
  seer::MjDataPtr d = seer::MakeData(m);
  seer::Rng rng(1);
  env->Reset(1);
  mj_copyData(d.get(), m, env->data());
  int steps = 0;
  for (auto _ : state) {
    for (int i = 0; i < m->nu; ++i) {
      const double lo = m->actuator_ctrlrange[2 * i], hi = m->actuator_ctrlrange[2 * i + 1];
      d->ctrl[i] = lo + (rng.Uniform(-1.0, 1.0) + 1.0) * 0.5 * (hi - lo);
    }
    for (int k = 0; k < task.n_sub_steps; ++k) mj_step(m, d.get());
    mj_step1(m, d.get());
    benchmark::DoNotOptimize(d->qpos[0]);
    if (++steps == kEpisodeSteps) {
      state.PauseTiming();
      env->Reset();
      mj_copyData(d.get(), m, env->data());
      steps = 0;
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(task.name);
}
BENCHMARK(BM_RawMjStep)->DenseRange(0, 2);

// Offscreen rendering (OSMesa) from the default camera, mid-episode.
void BM_DmcRender(benchmark::State& state) {
  auto env = seer::DmcEnv::Make(Task(state.range(0)));
  const int size = static_cast<int>(state.range(1));
  env->Reset(1);
  std::vector<float> zero(env->model()->nu, 0.0f);
  for (int i = 0; i < 50; ++i) env->Step(seer::Action::Continuous(zero));
  env->Render(size, size);  // makes the context
  for (auto _ : state) {
    const seer::Image image = env->Render(size, size);
    benchmark::DoNotOptimize(image.rgb.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(Task(state.range(0)).name + " " + std::to_string(size) + "x" +
                 std::to_string(size));
}
BENCHMARK(BM_DmcRender)
    ->ArgsProduct({{0, 1, 2}, {84, 480}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
