// The online trainer (the paper's Algorithm 1 schedule). It owns the schedule — steps,
// evaluation, checkpoints, metrics — and nothing else; every part it calls is testable alone.
//
// At this stage the learning parts (reward model, queries, Q̂) are not wired in yet: the trainer
// runs an Agent (random by default), evaluates it on held-out episodes, and writes a complete run
// directory that `--resume` continues bit-identically.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "seer/core/csv.h"
#include "seer/core/env.h"
#include "seer/core/rng.h"
#include "seer/core/run_dir.h"
#include "seer/rl/agent.h"
#include "seer/train/run_config.h"

namespace seer {

// Set by SIGINT/SIGTERM handlers; the trainer checkpoints and stops at the next step.
std::atomic<int>& StopSignal();

struct EvalResult {
  double mean_return = 0;
  double success_rate = 0;
};

// Runs `episodes` held-out episodes (episode seeds EvalEpisodeSeed(0..episodes-1)) with
// ActMode::kEvaluate; draws come from `rng`.
EvalResult Evaluate(Env& env, Agent& agent, int episodes, Rng& rng);

class Trainer {
 public:
  enum class Outcome { kFinished, kInterrupted };

  // A new run writing to `run_dir`.
  Trainer(RunConfig config, RunDir run_dir, std::string resolved_yaml);
  // Resumes the run in `run_dir` from its latest checkpoint.
  static std::unique_ptr<Trainer> Resume(RunDir run_dir, std::optional<int64_t> new_steps);

  Outcome Run();
  const RunConfig& config() const { return config_; }
  const RunDir& run_dir() const { return run_dir_; }
  int64_t step() const { return step_; }
  std::optional<double> last_eval_return() const { return last_eval_return_; }

 private:
  void OpenMetrics(std::optional<int64_t> keep_through_step);
  void StartEpisode();
  void EvaluateNow();
  void SaveCheckpoint();
  void LoadCheckpoint(const std::string& path);
  void Say(const std::string& line);

  RunConfig config_;
  RunDir run_dir_;
  std::unique_ptr<Env> env_, eval_env_;
  std::unique_ptr<Agent> agent_;
  Rng act_rng_;  // exploration draws of the agent
  CsvWriter train_csv_, eval_csv_;

  // Counters and the current episode (all checkpointed).
  int64_t step_ = 0;
  int64_t episode_ = 0;
  double episode_reward_ = 0, true_episode_reward_ = 0;
  int64_t episode_length_ = 0;
  bool need_reset_ = true;
  TimeStep ts_;
  std::optional<double> last_eval_return_;
  int64_t total_feedback_ = 0, labeled_feedback_ = 0, feedback_budget_ = 0;
};

}  // namespace seer
