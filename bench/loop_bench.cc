// Whole-loop throughput: environment steps per second of `seer train` for seer (DQN + graph +
// KL), pebble-dqn (the same backbone without SEER's parts) and pebble (SAC-discrete), on
// sokoban-push-5x5-1 at the paper's discrete settings (batch 256, an update every 4 steps, a
// session every 2000 steps), 1 thread. Prints each method's steps/s and seer's overhead over
// pebble-dqn (the paper: SEER +2.2% over PEBBLE on Push-7x7-2). Then the continuous loops' seconds
// per 1000 steps by phase (BM_ContinuousPhases below).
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

// Continuous loops on dmc-cheetah-run (cpu preset: SAC 256×2, batch 256, an update per step):
// seconds per 1000 environment steps in the unsupervised phase (kNN state-entropy reward) and in
// the later phase (r̂, and for seer Q_ξ + KL), the later window including the first feedback
// session (reward training, relabeling, critic reset + 100 updates). Phases are shortened
// (1000 seed steps, 4000 unsupervised steps, 2000 later steps) to fit a benchmark run.
std::map<std::string, std::pair<double, double>> g_phase_seconds;

void BM_ContinuousPhases(benchmark::State& state, const std::string& method) {
  seer::SetThreads(1);
  const auto root = std::filesystem::temp_directory_path() / "seer_loop_bench_cont";
  for (auto _ : state) {
    std::filesystem::remove_all(root);
    std::string yaml;
    seer::RunConfig c = seer::ComposeRunConfig(
        std::string(SEER_CONFIG_DIR),
        {"task=dmc-cheetah-run", "method=" + method, "train.steps=7000", "train.unsup_steps=4000",
         "train.eval_every=100000", "runs_dir=" + root.string(), "name=r",
         "train.progress_seconds=1000", "pref.feedback_every=100000"},
        &yaml);
    seer::RunDir dir = seer::RunDir::Create(c.runs_dir, c.task, c.method, c.name);
    const std::string path = dir.path();
    double t[2];
    {
      seer::Trainer a(c, std::move(dir), yaml);
      a.set_stop_at_step(1000);  // seed steps
      a.Run();
    }
    int i = 0;
    for (int64_t stop : {5000, 7000}) {
      auto r = seer::Trainer::Resume(seer::RunDir::Open(path), std::nullopt);
      r->set_stop_at_step(stop);
      const auto t0 = std::chrono::steady_clock::now();
      r->Run();
      t[i++] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    g_phase_seconds[method] = {t[0] / 4.0, t[1] / 2.0};
    state.SetIterationTime(t[0] + t[1]);
  }
  state.counters["s/1k_unsup"] = g_phase_seconds[method].first;
  state.counters["s/1k_later"] = g_phase_seconds[method].second;
}
BENCHMARK_CAPTURE(BM_ContinuousPhases, pebble, std::string("pebble"))->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_ContinuousPhases, seer, std::string("seer"))->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);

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
  for (const auto& [m, s] : g_phase_seconds) {
    std::printf("dmc-cheetah-run %s: %.2f s per 1000 steps unsupervised, %.2f s per 1000 steps "
                "later (incl. the first session)\n", m.c_str(), s.first, s.second);
  }
  return 0;
}
