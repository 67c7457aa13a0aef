#include "seer/train/trainer.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "seer/core/archive.h"
#include "seer/core/bytes.h"
#include "seer/core/error.h"
#include "seer/core/fs.h"
#include "seer/core/progress.h"
#include "seer/envs/registry.h"

namespace seer {

std::atomic<int>& StopSignal() {
  static std::atomic<int> signal{0};
  return signal;
}

namespace {

const std::vector<std::string> kTrainColumns = {
    "step",   "episode",        "episode_reward", "true_episode_reward", "episode_length",
    "success", "total_feedback", "labeled_feedback"};
const std::vector<std::string> kEvalColumns = {
    "step", "episode", "episode_reward", "true_episode_reward", "success_rate",
    "total_feedback", "labeled_feedback"};

// The evaluation RNG depends only on the run seed and the step, so evaluations do not shift the
// training stream and a resumed run evaluates exactly like an uninterrupted one.
Rng EvalRng(int64_t seed, int64_t step) {
  return Rng(static_cast<uint64_t>(seed)).Derive("eval@" + std::to_string(step));
}

}  // namespace

EvalResult Evaluate(Env& env, Agent& agent, int episodes, Rng& rng) {
  EvalResult r;
  for (int i = 0; i < episodes; ++i) {
    TimeStep ts = env.ResetToEpisode(EvalEpisodeSeed(static_cast<uint64_t>(i)));
    double ret = 0;
    while (!ts.done()) {
      ts = env.Step(agent.Act(ts.observation, ActMode::kEvaluate, rng));
      ret += ts.reward;
    }
    r.mean_return += ret;
    r.success_rate += ts.info.success ? 1.0 : 0.0;
  }
  r.mean_return /= episodes;
  r.success_rate /= episodes;
  return r;
}

Trainer::Trainer(RunConfig config, RunDir run_dir, std::string resolved_yaml)
    : config_(std::move(config)), run_dir_(std::move(run_dir)) {
  env_ = MakeEnv(config_.task);
  eval_env_ = MakeEnv(config_.task);
  agent_ = MakeAgent(config_.agent.kind, env_->spec());
  // Each component gets its own stream derived from the run seed.
  const Rng root(static_cast<uint64_t>(config_.seed));
  env_->Seed(root.Derive("env").Next());
  act_rng_ = root.Derive("act");
  if (!resolved_yaml.empty()) {
    WriteFileAtomic(run_dir_.File("config.yaml"), resolved_yaml);
    OpenMetrics(std::nullopt);
  }
}

std::unique_ptr<Trainer> Trainer::Resume(RunDir run_dir, std::optional<int64_t> new_steps) {
  RunConfig config = LoadResolvedConfig(run_dir.File("config.yaml"));
  const auto ckpt = run_dir.LatestCheckpoint();
  if (!ckpt) {
    throw Error("--resume: '" + run_dir.path() + "' has no checkpoint yet; start it again instead");
  }
  if (new_steps) config.train.steps = *new_steps;
  auto t = std::unique_ptr<Trainer>(new Trainer(config, std::move(run_dir), ""));
  t->LoadCheckpoint(*ckpt);
  t->OpenMetrics(t->step_);
  t->Say("resumed from " + *ckpt + " at step " + std::to_string(t->step_) +
         "; steps after it are run again");
  return t;
}

void Trainer::OpenMetrics(std::optional<int64_t> keep_through_step) {
  train_csv_.Open(run_dir_.File("train.csv"), kTrainColumns, keep_through_step);
  eval_csv_.Open(run_dir_.File("eval.csv"), kEvalColumns, keep_through_step);
}

void Trainer::Say(const std::string& line) {
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
  run_dir_.Log(line);
}

void Trainer::StartEpisode() {
  ts_ = env_->Reset();
  episode_reward_ = true_episode_reward_ = 0;
  episode_length_ = 0;
  need_reset_ = false;
}

void Trainer::EvaluateNow() {
  Rng rng = EvalRng(config_.seed, step_);
  const EvalResult r = Evaluate(*eval_env_, *agent_, config_.train.eval_episodes, rng);
  last_eval_return_ = r.mean_return;
  // Without a learned reward the agent's reward is the true one.
  eval_csv_.Write({static_cast<double>(step_), static_cast<double>(episode_), r.mean_return,
                   r.mean_return, r.success_rate, static_cast<double>(total_feedback_),
                   static_cast<double>(labeled_feedback_)});
  char buf[160];
  std::snprintf(buf, sizeof(buf), "eval step %ld: return %.3f, success %.2f (%d held-out episodes)",
                step_, r.mean_return, r.success_rate, config_.train.eval_episodes);
  run_dir_.Log(buf);
}

void Trainer::SaveCheckpoint() {
  ArchiveWriter a;
  a.PutText("config.yaml", ReadTextFile(run_dir_.File("config.yaml")));
  ByteWriter w;
  w.Put(step_);
  w.Put(episode_);
  w.Put(episode_reward_);
  w.Put(true_episode_reward_);
  w.Put(episode_length_);
  w.Put<uint8_t>(need_reset_);
  w.Put<uint8_t>(last_eval_return_.has_value());
  w.Put(last_eval_return_.value_or(0.0));
  w.Put(total_feedback_);
  w.Put(labeled_feedback_);
  w.Put(act_rng_.state());
  a.Put("trainer", w.Take());
  a.Put("env", env_->State());
  agent_->Save(a, "agent/");
  const std::string file =
      run_dir_.checkpoint_dir() + "/step_" + std::to_string(step_) + ".ckpt";
  a.Save(file);
  run_dir_.CommitCheckpoint(file, config_.train.checkpoint_keep);
}

void Trainer::LoadCheckpoint(const std::string& path) {
  const ArchiveReader a = ArchiveReader::Load(path);
  ByteReader r(a.Get("trainer"), "checkpoint '" + path + "' entry 'trainer'");
  step_ = r.Get<int64_t>();
  episode_ = r.Get<int64_t>();
  episode_reward_ = r.Get<double>();
  true_episode_reward_ = r.Get<double>();
  episode_length_ = r.Get<int64_t>();
  need_reset_ = r.Get<uint8_t>() != 0;
  const bool has_eval = r.Get<uint8_t>() != 0;
  const double eval = r.Get<double>();
  last_eval_return_ = has_eval ? std::optional<double>(eval) : std::nullopt;
  total_feedback_ = r.Get<int64_t>();
  labeled_feedback_ = r.Get<int64_t>();
  act_rng_.set_state(r.Get<Rng::State>());
  r.ExpectEnd();
  ts_ = env_->Restore(a.Get("env"));
  agent_->Load(a, "agent/");
}

Trainer::Outcome Trainer::Run() {
  const int64_t total = config_.train.steps;
  Progress progress(total, step_, stdout, Progress::IsTerminal(stdout),
                    config_.train.progress_seconds);
  const auto start = std::chrono::steady_clock::now();
  const int64_t start_step = step_;
  char buf[256];
  std::snprintf(buf, sizeof(buf), "train %s with %s: steps %ld..%ld, seed %ld, feedback budget %ld",
                config_.task.c_str(), config_.method.c_str(), step_, total, config_.seed,
                feedback_budget_);
  Say(buf);
  while (step_ < total) {
    if (StopSignal().load() != 0) {
      progress.Finish();
      SaveCheckpoint();
      Say("stopped by signal at step " + std::to_string(step_) +
          "; checkpoint written; continue with: seer train --resume " + run_dir_.path());
      return Outcome::kInterrupted;
    }
    if (need_reset_) StartEpisode();
    ts_ = env_->Step(agent_->Act(ts_.observation, ActMode::kExplore, act_rng_));
    ++step_;
    ++episode_length_;
    episode_reward_ += ts_.reward;
    true_episode_reward_ += ts_.reward;
    if (ts_.done()) {
      ++episode_;
      train_csv_.Write({static_cast<double>(step_), static_cast<double>(episode_),
                        episode_reward_, true_episode_reward_,
                        static_cast<double>(episode_length_), ts_.info.success ? 1.0 : 0.0,
                        static_cast<double>(total_feedback_),
                        static_cast<double>(labeled_feedback_)});
      need_reset_ = true;
    }
    if (step_ % config_.train.eval_every == 0 || step_ == total) {
      EvaluateNow();
      SaveCheckpoint();
    }
    progress.Update(step_, last_eval_return_, total_feedback_, feedback_budget_);
  }
  progress.Finish();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::snprintf(buf, sizeof(buf),
                "finished %ld steps (%ld this session) in %s (%.0f steps/s); final evaluation "
                "return %.3f over %d held-out episodes; run directory %s",
                step_, step_ - start_step, FormatDuration(wall).c_str(),
                wall > 0 ? (step_ - start_step) / wall : 0.0, last_eval_return_.value_or(NAN),
                config_.train.eval_episodes, run_dir_.path().c_str());
  Say(buf);
  return Outcome::kFinished;
}

}  // namespace seer
