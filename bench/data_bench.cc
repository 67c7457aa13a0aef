// Reading a D4RL-layout dataset of hopper's shape, 1M rows (observations 11, actions 3, qpos 6,
// qvel 6, action log-probs; float32), uncompressed and gzip-4: ReadD4rl (libhdf5 in a child
// process, the result sent through a pipe and checked again) against the same read in this
// process. Prints the child's overhead as a ratio. Torch-free.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "seer/data/d4rl.h"

namespace {

using seer::data::D4rlDataset;

std::string DatasetPath(bool gzip) {
  const std::string dir = std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : "/tmp";
  const std::string path = dir + (gzip ? "/seer_data_bench_gzip.hdf5" : "/seer_data_bench.hdf5");
  if (std::filesystem::exists(path)) return path;
  D4rlDataset d;
  d.rows = 1000000;
  d.obs_dim = 11;
  d.act_dim = 3;
  d.nq = 6;
  d.nv = 6;
  for (int64_t i = 0; i < d.rows; ++i) {
    for (int k = 0; k < 11; ++k) d.observations.push_back(std::sin(0.001f * i + k));
    for (int k = 0; k < 3; ++k) d.actions.push_back(std::cos(0.002f * i + k));
    for (int k = 0; k < 6; ++k) d.qpos.push_back(0.1f * k + 1e-6f * i);
    for (int k = 0; k < 6; ++k) d.qvel.push_back(-0.1f * k);
    d.rewards.push_back(std::sin(0.01f * i));
    d.action_log_probs.push_back(-1.0f);
    d.terminals.push_back(i % 997 == 996);
    d.timeouts.push_back(i % 1000 == 999 && i % 997 != 996);
  }
  seer::data::WriteD4rl(path, d, {.gzip_level = gzip ? 4 : 0, .chunk_rows = 10000});
  return path;
}

void BM_ReadD4rl(benchmark::State& state) {
  const std::string path = DatasetPath(state.range(0) == 1);
  for (auto _ : state) benchmark::DoNotOptimize(seer::data::ReadD4rl(path).rows);
}
BENCHMARK(BM_ReadD4rl)->ArgName("gzip")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)
    ->UseRealTime()->MinTime(2.0);

void BM_ReadD4rlInProcess(benchmark::State& state) {
  const std::string path = DatasetPath(state.range(0) == 1);
  for (auto _ : state) benchmark::DoNotOptimize(seer::data::ReadD4rlInProcess(path).rows);
}
BENCHMARK(BM_ReadD4rlInProcess)->ArgName("gzip")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)
    ->UseRealTime()->MinTime(2.0);

// The ratio of the isolated read to the in-process one, per file.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) times_[r.benchmark_name()] = r.GetAdjustedRealTime();
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    for (const char* arg : {"gzip:0", "gzip:1"}) {
      const std::string a = std::string("BM_ReadD4rl/") + arg + "/min_time:2.000/real_time";
      const std::string b =
          std::string("BM_ReadD4rlInProcess/") + arg + "/min_time:2.000/real_time";
      if (times_.count(a) && times_.count(b)) {
        std::printf("ReadD4rl in a child / in process (%s, 1M rows): %.2f\n", arg,
                    times_[a] / times_[b]);
      }
    }
  }

 private:
  std::map<std::string, double> times_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  return 0;
}
