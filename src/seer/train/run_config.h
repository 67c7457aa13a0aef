// The configuration of one `seer train` run, and how it is composed.
//
// Composition (Hydra's order): the defaults below → configs/task/<task>.yaml (if present) →
// configs/method/<method>.yaml → `key=value` overrides from the command line, in order.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "seer/core/config.h"

namespace seer {

struct TrainSchedule {
  int64_t steps = 20000;          // environment steps of the whole run
  int64_t eval_every = 10000;     // steps between evaluations (paper: 10k)
  int eval_episodes = 10;         // held-out episodes per evaluation (paper: 10)
  int checkpoint_keep = 2;        // newest checkpoints kept in checkpoints/
  double progress_seconds = 30;   // seconds between plain progress lines when not on a terminal
};

struct AgentConfig {
  std::string kind = "random";    // which agent acts: random (uniform actions)
};

struct RunConfig {
  std::string task = "sokoban-push-5x5-1";  // registered task (seer env list)
  std::string method = "random";            // preset in configs/method/
  int64_t seed = 1;                         // seed of every RNG of the run
  int threads = 1;                          // torch + OpenBLAS threads
  std::string name;                         // run name; empty: <date>-<time>_seed<seed>
  std::string runs_dir = "runs";            // root of run directories
  TrainSchedule train;
  AgentConfig agent;
};

// Registers every field of `c` with `b`.
void Bind(ConfigBinder& b, RunConfig& c);

// Method presets available in `config_dir`/method (file stems, sorted).
std::vector<std::string> MethodPresets(const std::string& config_dir);

// Composes a RunConfig from presets and overrides (see the file comment). Throws seer::Error
// naming the key and its source on any bad value. `binder_out`, when given, receives the binder
// (for printing the resolved config with sources).
RunConfig ComposeRunConfig(const std::string& config_dir, const std::vector<std::string>& overrides,
                           std::string* resolved_yaml = nullptr,
                           std::string* described = nullptr);

// Reads a resolved config.yaml back (resume).
RunConfig LoadResolvedConfig(const std::string& path);

}  // namespace seer
