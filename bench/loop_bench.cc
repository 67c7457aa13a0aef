// Whole-loop throughput: environment steps per second of `seer train` for seer (DQN + graph +
// KL), pebble-dqn (the same backbone without SEER's parts) and pebble (SAC-discrete), on
// sokoban-push-5x5-1 at the paper's discrete settings (batch 256, an update every 4 steps, a
// session every 2000 steps), 1 thread. Prints each method's steps/s and seer's overhead over
// pebble-dqn (the paper: SEER +2.2% over PEBBLE on Push-7x7-2).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "seer/core/process.h"
#include "seer/nn/runtime.h"
#include "seer/train/trainer.h"

namespace {

std::map<std::string, double> g_steps_per_second;

void BM_Loop(benchmark::State& state, const std::string& method) {
  seer::SetThreads(1);
  const auto root = std::filesystem::temp_directory_path() / "seer_loop_bench";
  const int64_t steps = 8000;
  int run = 0;
  for (auto _ : state) {
    std::filesystem::remove_all(root);
    std::string yaml;
    seer::RunConfig c = seer::ComposeRunConfig(
        std::string(SEER_CONFIG_DIR),
        {"method=" + method, "train.steps=" + std::to_string(steps), "train.eval_every=100000",
         "train.replay_capacity=100000", "runs_dir=" + root.string(),
         "name=r" + std::to_string(run++), "train.progress_seconds=1000"},
        &yaml);
    seer::RunDir dir = seer::RunDir::Create(c.runs_dir, c.task, c.method, c.name);
    seer::Trainer t(c, std::move(dir), yaml);
    const auto t0 = std::chrono::steady_clock::now();
    t.Run();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(s);
    g_steps_per_second[method] = steps / s;
  }
  state.counters["steps/s"] = g_steps_per_second[method];
}
BENCHMARK_CAPTURE(BM_Loop, seer, std::string("seer"))->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_Loop, pebble_dqn, std::string("pebble-dqn"))->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_Loop, pebble, std::string("pebble"))->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

int main(int argc, char** argv) {
  seer::ConfigureProcess();
  seer::SetThreads(1);
  std::printf("%s\n", seer::RuntimeBanner().c_str());
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  if (g_steps_per_second.count("seer") && g_steps_per_second.count("pebble-dqn")) {
    std::printf("seer %.0f steps/s, pebble-dqn %.0f, pebble %.0f: seer takes %.1f%% more time "
                "per step than pebble-dqn\n",
                g_steps_per_second["seer"], g_steps_per_second["pebble-dqn"],
                g_steps_per_second["pebble"],
                100.0 * (g_steps_per_second["pebble-dqn"] / g_steps_per_second["seer"] - 1.0));
  }
  return 0;
}
