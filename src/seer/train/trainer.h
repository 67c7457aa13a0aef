// The online trainer (the paper's Algorithm 1), shared by every online method. It owns the
// schedule — seed steps, updates, feedback sessions, evaluation, checkpoints, metrics — and
// nothing else; every part it calls is testable alone.
//
// Per environment step: act (random during seed steps), store the transition in the replay
// buffer (reward: r̂ for preference methods, else the true one), the episode store (queries) and
// the graph memory (SEER, discrete); update the agent every `update_every` steps with SEER's
// regularizer on batch states found in the graph. Every `feedback_every` steps until the budget is
// spent: a feedback session (thresholds, query selection — uniform first, then disagreement —,
// teacher labels, reward training, relabeling of replay, episode store and graph, and after the
// first session PEBBLE's critic reset with `reset_updates` updates).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "seer/core/csv.h"
#include "seer/core/env.h"
#include "seer/core/rng.h"
#include "seer/core/run_dir.h"
#include "seer/rl/agent.h"
#include "seer/train/run_config.h"

namespace seer {

class ArchiveReader;
class PreferenceDataset;
struct FeedbackAnswers;
struct ReplayBatch;

// Set by SIGINT/SIGTERM handlers; the trainer checkpoints and stops at the next step.
std::atomic<int>& StopSignal();

struct EvalResult {
  double mean_return = 0;
  double success_rate = 0;
  // Share of all evaluation steps whose state met the task's behaviour predicate
  // (EnvSpec::predicate; dmc-cheetah-hind-legs: on its hind legs); 0 for tasks without one.
  double predicate_fraction = 0;
};

// What an evaluation saw, step by step (for the value-accuracy diagnostics).
struct EvalTrace {
  std::vector<uint8_t> obs;        // observation bytes of s_t
  std::vector<int64_t> actions;    // a_t (discrete; −1 on continuous tasks)
  std::vector<float> action_values;  // a_t (continuous: act_size floats per step; else empty)
  std::vector<float> reward;       // true r_t
  std::vector<uint8_t> episode_end;  // 1 where the episode ended after step t
  std::vector<uint8_t> terminated;   // 1 where it ended by termination (not by a time limit)
  std::vector<uint8_t> final_obs;    // observation bytes after each episode's last step
};

// The acting agent of a run config (agent.kind with its preset and keys), its weights drawn
// from `init` as the trainer draws them; a learning agent comes without its learner's
// companions (replay, reward model, Q̂, Q_ξ). Throws seer::Error naming agent.kind when the kind
// does not fit the task's action space.
std::unique_ptr<Agent> MakeRunAgent(const RunConfig& config, const EnvSpec& spec, Rng& init);

// Runs `episodes` held-out episodes (episode seeds EvalEpisodeSeed(0..episodes-1)) with
// ActMode::kEvaluate; draws come from `rng`; `trace` (optional) records every step.
// With `seeds`, runs exactly those episode seeds instead.
EvalResult Evaluate(Env& env, Agent& agent, int episodes, Rng& rng, EvalTrace* trace = nullptr,
                    const std::vector<uint64_t>* seeds = nullptr);

// The run file with the uniform random policy's score on the held-out episodes (docs/formats.md).
inline constexpr const char* kRandomBaselineFile = "random_baseline.csv";

class Trainer {
 public:
  enum class Outcome { kFinished, kInterrupted };

  // A new run writing to `run_dir`.
  Trainer(RunConfig config, RunDir run_dir, std::string resolved_yaml);
  ~Trainer();
  // Resumes the run in `run_dir` from its newest intact checkpoint. A damaged newest one
  // (truncated, failing its checksum, or named by LATEST but missing) is reported, renamed to
  // <name>.damaged so that the rotation never keeps it, and the next older one is tried; the
  // CSVs roll back to the step resumed from. Throws, listing every file tried, if none is intact.
  // `log_first` (the program's banner) goes to log.txt once an intact checkpoint is found, so
  // that a resume refused for want of one writes nothing to the run.
  static std::unique_ptr<Trainer> Resume(RunDir run_dir, std::optional<int64_t> new_steps,
                                         const std::string& log_first = "");

  Outcome Run();
  const RunConfig& config() const { return config_; }
  const RunDir& run_dir() const { return run_dir_; }
  int64_t step() const { return step_; }
  std::optional<double> last_eval_return() const { return last_eval_return_; }
  // Testing seam: stop (checkpoint and return kInterrupted) as a signal would, at this step.
  void set_stop_at_step(int64_t step) { stop_at_step_ = step; }
  // The labelled pairs learnt from (null without preference learning); for tests.
  const PreferenceDataset* preference_dataset() const;
  // Queries answered (labels and skips) and labels, as counted toward the budget.
  int64_t total_feedback() const;
  int64_t labeled_feedback() const;

 private:
  struct Parts;  // learning parts (torch), see trainer.cc

  void OpenMetrics(std::optional<int64_t> keep_through_step);
  void StartEpisode();
  void EnvStep();
  void UpdateAgent();
  // MRN's bi-level reward step before the ordinary update of `batch` (its rewards renewed).
  void MetaStep(ReplayBatch& batch);
  void AddUpdateStat(const std::string& key, double value);
  // Asks a session's queries (and applies the answers when they come at once or blocking).
  void FeedbackSession();
  // Computes r̂ of the replay's pending rows (new transitions), in blocks; adds them to the
  // episode's r̂ sum and gives them to the graph.
  void ResolvePendingRewards();
  // Takes the answers of the pending session (`wait`: blocks until it closes or a stop);
  // true when they were applied.
  bool CollectFeedback(bool wait);
  // A session's answers into the preference dataset, then reward learning and relabeling.
  void ApplyFeedback(const FeedbackAnswers& answers);
  void EvaluateNow();
  void ValueAccuracy(const EvalTrace& trace);
  // SAC's critic against the soft Monte-Carlo return its target estimates (continuous tasks).
  void ContinuousValueAccuracy();
  bool WritesValues() const;
  void WriteUpdateStats();
  // Evaluates the uniform random policy on the held-out episodes, writes random_baseline.csv.
  void RandomBaseline();
  void SaveCheckpoint();
  void LoadCheckpoint(const ArchiveReader& a);
  void Say(const std::string& line);
  bool FeedbackDue() const;

  RunConfig config_;
  RunDir run_dir_;
  std::unique_ptr<Env> env_, eval_env_;
  std::unique_ptr<Parts> parts_;
  CsvWriter train_csv_, eval_csv_, feedback_csv_, values_csv_, updates_csv_;
  // Update statistics accumulated between evaluations (checkpointed).
  std::map<std::string, double> update_sums_;
  // Updates that reported each stat this period (Q_ξ's and the KL skip the unsupervised phase,
  // TD3's actor loss its delayed steps): the logged mean is sum / count.
  std::map<std::string, int64_t> update_stat_counts_;
  std::optional<double> random_return_;  // the random policy's held-out return (random_baseline.csv)
  int64_t update_count_ = 0;
  std::vector<std::string> update_columns_;
  std::optional<int64_t> resumed_at_;

  // Counters and the current episode (all checkpointed).
  int64_t step_ = 0;
  int64_t episode_ = 0;
  double episode_reward_ = 0, true_episode_reward_ = 0;
  int64_t episode_length_ = 0;
  bool need_reset_ = true;
  TimeStep ts_;
  std::optional<double> last_eval_return_;
  int64_t sessions_done_ = 0;
  // The session asked last, for its log line.
  std::string session_sampling_;
  std::chrono::steady_clock::time_point session_start_;
  std::optional<int64_t> stop_at_step_;
  std::vector<uint64_t> recent_seeds_;  // episode seeds of the last 10 training episodes
};

}  // namespace seer
