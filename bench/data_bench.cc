// Reading a D4RL-layout dataset of hopper's shape, 1M rows (observations 11, actions 3, qpos 6,
// qvel 6, action log-probs; float32), uncompressed and gzip-4: ReadD4rl (libhdf5 in a child
// process, the result sent through a pipe and checked again) against the same read in this
// process, and against a plain read of the same bytes (issue 19: MB/s of loading against the
// file system's). Prints the child's overhead and each read's MB/s of file as ratios.
// Torch-free.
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
  // v2: written with seer_content_xxh64, which every read checks (a file cached by an older
  // build, without it, would leave the check out of the figures).
  const std::string path =
      dir + (gzip ? "/seer_data_bench_gzip_v2.hdf5" : "/seer_data_bench_v2.hdf5");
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

void SetFileBytes(benchmark::State& state, const std::string& path) {
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) *
                          static_cast<int64_t>(std::filesystem::file_size(path)));
}

void BM_ReadD4rl(benchmark::State& state) {
  const std::string path = DatasetPath(state.range(0) == 1);
  for (auto _ : state) benchmark::DoNotOptimize(seer::data::ReadD4rl(path).rows);
  SetFileBytes(state, path);
}
BENCHMARK(BM_ReadD4rl)->ArgName("gzip")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)
    ->UseRealTime()->MinTime(2.0);

void BM_ReadD4rlInProcess(benchmark::State& state) {
  const std::string path = DatasetPath(state.range(0) == 1);
  for (auto _ : state) benchmark::DoNotOptimize(seer::data::ReadD4rlInProcess(path).rows);
  SetFileBytes(state, path);
}
BENCHMARK(BM_ReadD4rlInProcess)->ArgName("gzip")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)
    ->UseRealTime()->MinTime(2.0);

// The floor: the file's bytes read into memory (from the page cache, as the reads above).
void BM_PlainRead(benchmark::State& state) {
  const std::string path = DatasetPath(state.range(0) == 1);
  std::vector<char> buf(std::filesystem::file_size(path));
  for (auto _ : state) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    const size_t n = f != nullptr ? std::fread(buf.data(), 1, buf.size(), f) : 0;
    if (f != nullptr) std::fclose(f);
    benchmark::DoNotOptimize(n);
    benchmark::DoNotOptimize(buf.data());
  }
  SetFileBytes(state, path);
}
BENCHMARK(BM_PlainRead)->ArgName("gzip")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)
    ->UseRealTime()->MinTime(2.0);

// The ratio of the isolated read to the in-process one, per file.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      times_[r.benchmark_name()] = r.GetAdjustedRealTime();
      const auto it = r.counters.find("bytes_per_second");
      if (it != r.counters.end()) rates_[r.benchmark_name()] = it->second;
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    for (const char* arg : {"gzip:0", "gzip:1"}) {
      const std::string a = std::string("BM_ReadD4rl/") + arg + "/min_time:2.000/real_time";
      const std::string b =
          std::string("BM_ReadD4rlInProcess/") + arg + "/min_time:2.000/real_time";
      const std::string c = std::string("BM_PlainRead/") + arg + "/min_time:2.000/real_time";
      if (times_.count(a) && times_.count(b)) {
        std::printf("ReadD4rl in a child / in process (%s, 1M rows): %.2f\n", arg,
                    times_[a] / times_[b]);
      }
      if (times_.count(a) && times_.count(c)) {
        std::printf("ReadD4rl / plain read of the same bytes (%s): %.1f (MB/s of file: %.0f "
                    "against %.0f)\n",
                    arg, times_[a] / times_[c], rates_[a] / 1e6, rates_[c] / 1e6);
      }
    }
  }

 private:
  std::map<std::string, double> times_, rates_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  return 0;
}
