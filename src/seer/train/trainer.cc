#include "seer/train/trainer.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <algorithm>
#include <filesystem>
#include <set>

#include "seer/core/archive.h"
#include "seer/core/bytes.h"
#include "seer/core/error.h"
#include "seer/core/fs.h"
#include "seer/core/progress.h"
#include "seer/envs/mujoco/gym_mujoco.h"
#include "seer/envs/registry.h"
#include "seer/human/human_teacher.h"
#include "seer/pref/preference_loss.h"
#include "seer/pref/reward_model.h"
#include "seer/pref/surf.h"
#include "seer/pref/teacher.h"
#include "seer/qhat/graph_memory.h"
#include "seer/rl/dqn.h"
#include "seer/qhat/conservative_critic.h"
#include "seer/rl/sac.h"
#include "seer/rl/sac_discrete.h"
#include "seer/rl/td3.h"
#include "seer/replay/replay_buffer.h"
#include "seer/report/report.h"
#include "seer/train/state_entropy.h"

namespace seer {

std::atomic<int>& StopSignal() {
  static std::atomic<int> signal{0};
  return signal;
}

namespace {

// New transitions' r̂ wait in the replay at most this many steps (EnvStep).
constexpr int64_t kMaxPendingRewards = 1024;

// The agent at `step` as actors/step_<step>.ckpt with the run's config (train.actor_every;
// seer dataset make builds its datasets from these).
void SaveActor(const Agent& agent, const RunDir& dir, int64_t step) {
  std::filesystem::create_directories(dir.File("actors"));
  ArchiveWriter a;
  a.PutText("config.yaml", ReadTextFile(dir.File("config.yaml")));
  agent.Save(a, "agent/");
  a.Save(dir.File("actors/step_" + std::to_string(step) + ".ckpt"));
}

// Keeping on stepping while a person answers, the store is looked at every this many steps.
constexpr int64_t kPollEvery = 100;

const std::vector<std::string> kTrainColumns = {
    "step",   "episode",        "episode_reward", "true_episode_reward", "episode_length",
    "success", "total_feedback", "labeled_feedback"};
const std::vector<std::string> kEvalColumns = {
    "step", "episode", "episode_reward", "true_episode_reward", "success_rate",
    "total_feedback", "labeled_feedback"};
const std::vector<std::string> kValueColumns = {
    "step", "states", "mc_return", "q_theta", "q_theta_relative_bias", "graph_states",
    "graph_mc_return", "q_hat", "q_hat_relative_bias", "graph_q_theta"};
// Continuous SAC runs: the critic against the soft Monte-Carlo return (ContinuousValueAccuracy).
const std::vector<std::string> kContinuousValueColumns = {
    "step", "states", "alpha", "soft_mc_return", "q_min", "q_min_relative_bias", "q_mean",
    "q_mean_relative_bias", "mc_return", "q_xi"};
const std::vector<std::string> kFeedbackColumns = {
    "step",  "session", "queries", "labels", "skipped", "first", "second", "equal",
    "epochs", "loss", "train_accuracy", "heldout_accuracy", "heldout_pairs",
    "graph_sweeps", "graph_max_change"};

// The evaluation RNG depends only on the run seed and the step, so evaluations do not shift the
// training streams and a resumed run evaluates exactly like an uninterrupted one.
Rng EvalRng(int64_t seed, int64_t step) {
  return Rng(static_cast<uint64_t>(seed)).Derive("eval@" + std::to_string(step));
}

// Names of the run's RNG streams, in checkpoint order.
enum Stream { kAct, kUpdate, kQuery, kTeacher, kReward, kHeldout, kGraph, kReset, kNumStreams };
const char* kStreamNames[kNumStreams] = {"act",    "update",  "query", "teacher",
                                         "reward", "heldout", "graph", "reset"};

}  // namespace

// The learning parts of a run; absent parts stay null.
struct Trainer::Parts {
  StepLayout layout;
  std::unique_ptr<Agent> agent;
  Learner* learner = nullptr;  // agent as a Learner, when it learns
  std::unique_ptr<Agent> random_agent;  // the seed steps' uniform actions
  std::unique_ptr<ConservativeCritic> q_xi;  // SEER's continuous Q̂
  std::unique_ptr<ReplayBuffer> replay;
  std::unique_ptr<EpisodeStore> episodes;
  std::unique_ptr<PreferenceDataset> dataset;
  std::unique_ptr<RewardEnsemble> reward_model;
  std::unique_ptr<Teacher> teacher;  // a script, or a person through the label store
  std::unique_ptr<GraphMemory> graph;
  // The graph's (s, a) of the replay's pending rows, in order (ResolvePendingRewards).
  std::vector<uint32_t> pending_state_actions;
  std::unique_ptr<StateEntropyReward> entropy;  // unsupervised pre-training reward
  Rng rng[kNumStreams];
  std::vector<uint8_t> prev_obs;  // bytes of s_t while stepping to s_{t+1}
  int64_t total_feedback = 0, labeled_feedback = 0;
  int64_t next_session_step = 0;
  bool reward_trained = false;
  // SURF: the unlabelled pairs and the stream of their draws and of the crops. MRN: the stream
  // of the meta step's actor noise, and the env step of the last meta step. Streams of their own
  // (not in kStreamNames), so that PEBBLE's draws do not move; checkpointed in "method_state".
  std::unique_ptr<PreferenceDataset> unlabeled;
  Rng surf_rng, mrn_rng;
  int64_t last_meta_step = -1;
};

namespace {
// SAC's settings of a run: the preset (agent.preset), then agent.hidden, agent.sac_lr, gamma
// and batch.
SacConfig RunSacConfig(const RunConfig& config) {
  const auto& a = config.agent;
  SacConfig s = a.preset == "paper" ? SacPaperPreset(config.task) : SacCpuPreset(config.task);
  if (a.hidden > 0) s.hidden = a.hidden;
  if (a.sac_lr > 0) s.actor_lr = s.critic_lr = a.sac_lr;
  s.gamma = a.gamma;
  s.batch = a.batch;
  return s;
}
}  // namespace

std::unique_ptr<Agent> MakeRunAgent(const RunConfig& config, const EnvSpec& spec, Rng& init) {
  const auto& a = config.agent;
  const StepLayout layout = StepLayout::FromSpec(spec);
  if (a.kind == "random") return MakeAgent("random", spec);
  if (a.kind == "sac" || a.kind == "td3") {
    if (layout.num_actions > 0) {
      throw Error("config key 'agent.kind': " + a.kind + " needs a continuous action space; task '" +
                  config.task + "' is discrete");
    }
    const SacConfig s = RunSacConfig(config);
    if (a.kind == "sac") return std::make_unique<SacAgent>(layout, s, init);
    Td3Config t;
    t.hidden = s.hidden;
    t.depth = s.depth;
    t.gamma = a.gamma;
    if (a.sac_lr > 0) t.actor_lr = t.critic_lr = a.sac_lr;
    return std::make_unique<Td3Agent>(layout, t, init);
  }
  if (layout.num_actions == 0) {
    throw Error("config key 'agent.kind': " + a.kind + " needs a discrete action space; task '" +
                config.task + "' is continuous");
  }
  const auto& shape = spec.observation.shape();
  if (a.kind == "dqn") {
    DqnConfig c;
    c.lr = a.lr;
    c.gamma = a.gamma;
    c.target_update_every = a.target_update_every;
    c.eps_start = a.eps_start;
    c.eps_end = a.eps_end;
    c.eps_fraction = a.eps_fraction;
    c.total_steps = config.train.steps;
    c.loss = a.td_loss == "huber" ? TdLoss::kHuber : TdLoss::kSquared;
    return std::make_unique<DqnAgent>(layout, shape, c, init);
  }
  SacDiscreteConfig c;
  c.lr = a.lr;
  c.gamma = a.gamma;
  c.target_update_every = a.target_update_every;
  c.init_temperature = a.init_temperature;
  c.target_entropy_scale = a.target_entropy_scale;
  return std::make_unique<SacDiscreteAgent>(layout, shape, c, init);
}

EvalResult Evaluate(Env& env, Agent& agent, int episodes, Rng& rng, EvalTrace* trace,
                    const std::vector<uint64_t>* seeds) {
  EvalResult r;
  if (seeds) episodes = static_cast<int>(seeds->size());
  if (episodes == 0) return r;
  int64_t steps = 0, on_predicate = 0;
  for (int i = 0; i < episodes; ++i) {
    TimeStep ts = env.ResetToEpisode(seeds ? (*seeds)[i]
                                           : EvalEpisodeSeed(static_cast<uint64_t>(i)));
    double ret = 0;
    while (!ts.done()) {
      const Action a = agent.Act(ts.observation, ActMode::kEvaluate, rng);
      if (trace) {
        const auto bytes = ts.observation.bytes();
        trace->obs.insert(trace->obs.end(), bytes.begin(), bytes.end());
        trace->actions.push_back(a.index);
        trace->action_values.insert(trace->action_values.end(), a.values.begin(), a.values.end());
      }
      ts = env.Step(a);
      ret += ts.reward;
      ++steps;
      on_predicate += ts.info.predicate ? 1 : 0;
      if (trace) {
        trace->reward.push_back(static_cast<float>(ts.reward));
        trace->episode_end.push_back(ts.done());
        trace->terminated.push_back(ts.terminated);
      }
    }
    if (trace) {
      const auto bytes = ts.observation.bytes();
      trace->final_obs.insert(trace->final_obs.end(), bytes.begin(), bytes.end());
    }
    r.mean_return += ret;
    r.success_rate += ts.info.success ? 1.0 : 0.0;
  }
  r.mean_return /= episodes;
  r.success_rate /= episodes;
  if (steps > 0) r.predicate_fraction = static_cast<double>(on_predicate) / steps;
  return r;
}

Trainer::Trainer(RunConfig config, RunDir run_dir, std::string resolved_yaml)
    : config_(std::move(config)), run_dir_(std::move(run_dir)), parts_(std::make_unique<Parts>()) {
  env_ = MakeEnv(config_.task);
  eval_env_ = MakeEnv(config_.task);
  Parts& p = *parts_;
  const EnvSpec& spec = env_->spec();
  p.layout = StepLayout::FromSpec(spec);
  p.prev_obs.resize(p.layout.obs_bytes());
  // Each component gets its own stream derived from the run seed.
  const Rng root(static_cast<uint64_t>(config_.seed));
  env_->Seed(root.Derive("env").Next());
  for (int s = 0; s < kNumStreams; ++s) p.rng[s] = root.Derive(kStreamNames[s]);
  Rng init = root.Derive("init");

  // The agent, then what learns beside it.
  const auto& a = config_.agent;
  const auto& shape = spec.observation.shape();
  p.random_agent = MakeAgent("random", spec);
  p.agent = MakeRunAgent(config_, spec, init);
  if (a.kind != "random") {
    p.learner = dynamic_cast<Learner*>(p.agent.get());
    p.replay = std::make_unique<ReplayBuffer>(p.layout, config_.train.replay_capacity);
  }
  if (config_.seer.q_xi && (a.kind == "sac" || a.kind == "td3")) {
    // SEER's conservative critic Q_ξ, V_ξ (a critic's shape), and the KL regulariser.
    const SacConfig s = RunSacConfig(config_);
    ConservativeCriticConfig q;
    q.hidden = s.hidden;
    q.depth = s.depth;
    q.gamma = a.gamma;
    q.beta = config_.seer.beta;
    p.q_xi = std::make_unique<ConservativeCritic>(p.layout.obs_size, p.layout.act_size, q, init);
    if (config_.seer.eta > 0) {
      ConservativeCritic* q_xi = p.q_xi.get();
      const ContinuousQ fn = [q_xi](const torch::Tensor& o, const torch::Tensor& act) {
        return q_xi->Q(o, act);
      };
      if (auto* sac = dynamic_cast<SacAgent*>(p.agent.get())) {
        sac->SetRegularizer(fn, config_.seer.eta, config_.seer.tau_reg,
                            config_.seer.tau_reg_alpha);
      } else {
        if (config_.seer.tau_reg_alpha) {
          throw Error("config key 'seer.tau_reg_alpha': needs SAC's temperature α; " +
                      std::string("agent.kind '") + a.kind + "' has none");
        }
        dynamic_cast<Td3Agent*>(p.agent.get())->SetRegularizer(fn, config_.seer.eta,
                                                                config_.seer.tau_reg);
      }
    }
  }

  // Preference learning.
  if (config_.pref.enabled) {
    if (!p.learner) throw Error("config key 'pref.enabled': needs a learning agent (agent.kind)");
    p.episodes = std::make_unique<EpisodeStore>(p.layout, 100);
    // SURF stores windows of H + 2 · window steps around each queried segment.
    const int64_t stored =
        config_.pref.segment + (config_.surf.enabled ? 2 * config_.surf.window : 0);
    p.dataset = std::make_unique<PreferenceDataset>(p.layout, stored);
    if (config_.surf.enabled) {
      p.unlabeled =
          std::make_unique<PreferenceDataset>(p.layout, stored, config_.surf.unlabeled_capacity);
      p.surf_rng = root.Derive("surf");
    }
    RewardModelConfig rc;
    rc.members = config_.pref.members;
    rc.lr = config_.pref.reward_lr;
    rc.max_epochs = config_.pref.reward_epochs;
    rc.label_smoothing = config_.pref.label_smoothing;
    rc.surf = config_.surf;
    p.reward_model = std::make_unique<RewardEnsemble>(p.layout, shape, rc, init);
    if (config_.pref.teacher == "human") {
      if (config_.surf.enabled) {
        throw Error("config key 'pref.teacher': human feedback with SURF (surf.enabled) is not "
                    "supported: SURF's windows around a segment need its episode, which may have "
                    "left the episode store by the time a person answers");
      }
      HumanTeacherConfig h;
      h.store_path = run_dir_.File("labels.sqlite");
      h.task = config_.task;
      h.seed = static_cast<uint64_t>(config_.seed);
      h.timeout_s = config_.pref.human_timeout;
      h.gold_rate = config_.pref.human_gold_rate;
      h.frame_size = config_.pref.human_frame_size;
      p.teacher = std::make_unique<HumanTeacher>(h, p.episodes.get(),
                                                 [this](const std::string& l) { Say(l); });
    } else {
      TeacherConfig tc = TeacherPreset(config_.pref.teacher);
      tc.ties_equal = config_.pref.ties == "equal";
      p.teacher = std::make_unique<ScriptedSessions>(tc, &p.rng[kTeacher]);
    }
    p.next_session_step = config_.train.seed_steps + config_.train.unsup_steps;
  }
  if (config_.surf.enabled && !config_.pref.enabled) {
    throw Error("config key 'surf.enabled': SURF needs preference learning (pref.enabled=true)");
  }
  if (config_.mrn.enabled) {
    if (!config_.pref.enabled) {
      throw Error("config key 'mrn.enabled': MRN needs preference learning (pref.enabled=true)");
    }
    if (!dynamic_cast<MetaCritic*>(p.agent.get())) {
      throw Error("config key 'mrn.enabled': MRN's bi-level step needs a twin critic: "
                  "agent.kind=sac or sac_discrete, not '" + a.kind + "' (docs/algorithms/mrn.md)");
    }
    p.mrn_rng = root.Derive("mrn");
  }
  if (p.learner && config_.train.unsup_steps > 0) p.entropy = std::make_unique<StateEntropyReward>();
  // SEER's graph memory over the same transitions as the replay buffer.
  if (config_.seer.graph) {
    if (!p.learner || p.layout.num_actions == 0) {
      throw Error("config key 'seer.graph': the graph memory needs a discrete learning agent");
    }
    GraphMemoryConfig g;
    g.capacity = config_.train.replay_capacity;
    g.gamma = config_.agent.gamma;
    g.update_batch = config_.seer.update_batch;
    g.obs_bytes = p.layout.obs_bytes();
    p.graph = std::make_unique<GraphMemory>(g);
  }
  if (!resolved_yaml.empty()) {
    WriteFileAtomic(run_dir_.File("config.yaml"), resolved_yaml);
    OpenMetrics(std::nullopt);
    RandomBaseline();
  } else if (std::filesystem::exists(run_dir_.File(kRandomBaselineFile))) {
    const CsvTable t = ReadCsv(run_dir_.File(kRandomBaselineFile));
    const int col = t.Column("true_episode_reward");
    if (col >= 0 && !t.rows.empty()) random_return_ = t.rows[0][col];
  }
}

void Trainer::RandomBaseline() {
  // A uniform random policy on the held-out episodes that every evaluation uses: the floor a
  // run must clear to have learned anything. Its own stream, so the run's draws are unchanged.
  Rng rng = Rng(static_cast<uint64_t>(config_.seed)).Derive("random-baseline");
  const EvalResult r =
      Evaluate(*eval_env_, *parts_->random_agent, config_.train.eval_episodes, rng);
  const std::string& predicate = eval_env_->spec().predicate;
  WriteFileAtomic(run_dir_.File(kRandomBaselineFile),
                  "episodes,true_episode_reward,success_rate" +
                      (predicate.empty() ? "" : "," + predicate + "_fraction") + "\n" +
                      std::to_string(config_.train.eval_episodes) + "," +
                      CsvNumber(r.mean_return) + "," + CsvNumber(r.success_rate) +
                      (predicate.empty() ? "" : "," + CsvNumber(r.predicate_fraction)) + "\n");
  random_return_ = r.mean_return;
  char buf[160];
  std::snprintf(buf, sizeof(buf),
                "a uniform random policy on the %d held-out episodes: return %.3f, success %.2f",
                config_.train.eval_episodes, r.mean_return, r.success_rate);
  Say(buf);
}

Trainer::~Trainer() = default;

const PreferenceDataset* Trainer::preference_dataset() const { return parts_->dataset.get(); }
int64_t Trainer::total_feedback() const { return parts_->total_feedback; }
int64_t Trainer::labeled_feedback() const { return parts_->labeled_feedback; }

std::unique_ptr<Trainer> Trainer::Resume(RunDir run_dir, std::optional<int64_t> new_steps,
                                         const std::string& log_first) {
  RunConfig config = LoadResolvedConfig(run_dir.File("config.yaml"));
  // The newest intact checkpoint (the damaged ones before it are named and set aside).
  RunDir::IntactCheckpoint found = run_dir.OpenNewestIntactCheckpoint();
  if (!log_first.empty()) run_dir.Log(log_first);
  const ArchiveReader* archive = &found.archive;
  const auto& tried = found.skipped;
  if (new_steps) config.train.steps = *new_steps;
  auto t = std::unique_ptr<Trainer>(new Trainer(config, std::move(run_dir), ""));
  for (const auto& line : tried) t->Say("skipped checkpoint " + line);
  t->LoadCheckpoint(*archive);
  t->OpenMetrics(t->step_);
  t->resumed_at_ = t->step_;
  t->Say("resumed from " + archive->path() + " at step " + std::to_string(t->step_) +
         "; steps after it are run again");
  if (!tried.empty()) t->run_dir_.CommitCheckpoint(archive->path(), config.train.checkpoint_keep);
  return t;
}

void Trainer::OpenMetrics(std::optional<int64_t> keep_through_step) {
  train_csv_.Open(run_dir_.File("train.csv"), kTrainColumns, keep_through_step);
  // Tasks with a behaviour predicate get one more column: the share of steps it held.
  std::vector<std::string> eval_columns = kEvalColumns;
  const std::string& predicate = env_->spec().predicate;
  if (!predicate.empty()) eval_columns.push_back(predicate + "_fraction");
  // gym-MuJoCo tasks: D4RL's normalised score beside the raw return.
  if (HasD4rlScore(config_.task)) eval_columns.push_back("d4rl_score");
  eval_csv_.Open(run_dir_.File("eval.csv"), eval_columns, keep_through_step);
  if (config_.pref.enabled) {
    feedback_csv_.Open(run_dir_.File("feedback.csv"), kFeedbackColumns, keep_through_step);
  }
  if (WritesValues()) {
    // (Runs started before values.csv existed get a new one on resume.)
    const bool exists = std::filesystem::exists(run_dir_.File("values.csv"));
    values_csv_.Open(run_dir_.File("values.csv"),
                     parts_->layout.num_actions > 0 ? kValueColumns : kContinuousValueColumns,
                     exists ? keep_through_step : std::nullopt);
  }
}

bool Trainer::WritesValues() const {
  if (!parts_->learner) return false;
  if (parts_->layout.num_actions > 0) return true;
  // Continuous: SAC, and episodes long enough to leave states before the cut-off tail.
  return config_.train.value_states > 0 && dynamic_cast<SacAgent*>(parts_->agent.get()) &&
         env_->spec().max_episode_steps > config_.train.value_tail;
}

void Trainer::Say(const std::string& line) {
  // On a terminal, clear the live progress line first; it is redrawn by the next update.
  if (Progress::IsTerminal(stdout)) std::fputs("\r\033[2K", stdout);
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
  run_dir_.Log(line);
}

void Trainer::StartEpisode() {
  ts_ = env_->Reset();
  recent_seeds_.push_back(env_->episode_seed());
  if (recent_seeds_.size() > 10) recent_seeds_.erase(recent_seeds_.begin());
  episode_reward_ = true_episode_reward_ = 0;
  episode_length_ = 0;
  need_reset_ = false;
  if (parts_->episodes) parts_->episodes->BeginEpisode(env_->episode_seed(), env_->State());
}

void Trainer::EnvStep() {
  Parts& p = *parts_;
  if (need_reset_) StartEpisode();
  // Act: uniformly random during the seed steps (and for the random agent).
  if (p.learner) p.learner->OnStep(step_);
  Action action;
  if (p.learner && step_ < config_.train.seed_steps) {
    action = p.random_agent->Act(ts_.observation, ActMode::kExplore, p.rng[kAct]);
  } else {
    action = p.agent->Act(ts_.observation, ActMode::kExplore, p.rng[kAct]);
  }
  const auto bytes = ts_.observation.bytes();
  std::copy(bytes.begin(), bytes.end(), p.prev_obs.begin());
  ts_ = env_->Step(action);
  ++step_;
  ++episode_length_;

  // The reward the agent learns from: r̂(s, a) once a reward model is trained, else 0 until the
  // first session relabels everything; the true reward for the true-reward methods. r̂ of a new
  // transition is computed late, in blocks (ResolvePendingRewards): the row is stored pending
  // and gets its r̂ before anything reads it, the same bits as at once (RewardEnsemble::Predict
  // evaluates every step at its replay row's place in fixed blocks).
  float r_learn = static_cast<float>(ts_.reward);
  const bool pending = p.reward_model && p.reward_trained;
  if (p.reward_model) {
    r_learn = 0.0f;
    const ObsView prev{p.layout.obs_dtype, reinterpret_cast<const float*>(p.prev_obs.data()),
                       p.prev_obs.data(), p.layout.obs_size};
    p.episodes->AddStep(prev, action, ts_.reward);
  }
  if (!pending) episode_reward_ += r_learn;  // a pending r̂ is added when it is computed
  true_episode_reward_ += ts_.reward;
  if (p.replay) {
    if (pending) {
      p.replay->AddPending(p.prev_obs.data(), action, static_cast<float>(ts_.reward),
                           ts_.observation.bytes().data(), ts_.terminated);
    } else {
      p.replay->Add(p.prev_obs.data(), action, r_learn, static_cast<float>(ts_.reward),
                    ts_.observation.bytes().data(), ts_.terminated);
    }
  }
  if (p.graph) {
    const uint32_t sa =
        p.graph->Insert(p.prev_obs, action.index, r_learn, ts_.observation.bytes(), ts_.terminated);
    if (pending) p.pending_state_actions.push_back(sa);
  }
  if (pending && (!config_.train.late_rewards ||
                  p.replay->pending() >= std::min(kMaxPendingRewards, p.replay->capacity()))) {
    ResolvePendingRewards();
  }
  if (ts_.done()) {
    ResolvePendingRewards();  // the episode's r̂ sum, and the graph's sweep, need them all
    ++episode_;
    train_csv_.Write({static_cast<double>(step_), static_cast<double>(episode_), episode_reward_,
                      true_episode_reward_, static_cast<double>(episode_length_),
                      ts_.info.success ? 1.0 : 0.0, static_cast<double>(p.total_feedback),
                      static_cast<double>(p.labeled_feedback)});
    if (!ts_.info.reason.empty()) {  // e.g. a MuJoCo warning ended the episode
      run_dir_.Log("episode " + std::to_string(episode_) + " ended at step " +
                   std::to_string(step_) + ": " + std::string(ts_.info.reason));
    }
    if (p.episodes) p.episodes->EndEpisode();
    if (p.graph) p.graph->EndEpisode(p.rng[kGraph]);
    need_reset_ = true;
  }
}

void Trainer::ResolvePendingRewards() {
  Parts& p = *parts_;
  if (!p.replay || p.replay->pending() == 0) return;
  const auto rows = p.replay->ResolvePending(
      [&](int64_t first_row, const uint8_t* obs, const float* act, int64_t n, float* out) {
        p.reward_model->Predict(obs, act, n, out, first_row);
      });
  // In the order the steps came, as the per-step sum and the graph's r̂(s, a) = latest had them.
  const float* r = p.replay->rewards().data_ptr<float>();
  SEER_CHECK(!p.graph || p.pending_state_actions.size() == rows.size())
      << "pending rewards: " << rows.size() << " replay rows but "
      << p.pending_state_actions.size() << " graph state-actions";
  for (size_t i = 0; i < rows.size(); ++i) {
    episode_reward_ += r[rows[i]];
    if (p.graph) p.graph->SetReward(p.pending_state_actions[i], r[rows[i]]);
  }
  p.pending_state_actions.clear();
}

void Trainer::AddUpdateStat(const std::string& key, double value) {
  update_sums_[key] += value;
  ++update_stat_counts_[key];
}

void Trainer::UpdateAgent() {
  Parts& p = *parts_;
  const auto rows = p.replay->SampleRows(config_.agent.batch, p.rng[kUpdate]);
  if (p.replay->AnyPending(rows)) ResolvePendingRewards();
  ReplayBatch batch = p.replay->Gather(rows);
  const bool unsup = p.entropy && step_ < config_.train.seed_steps + config_.train.unsup_steps;
  if (unsup) {
    // PEBBLE's unsupervised phase: r_int(s) = distance to the k-th nearest stored state,
    // normalised by its running std, instead of any reward.
    const int64_t n = p.replay->size(), d = p.layout.obs_size, B = batch.obs.size(0);
    if (n < 6) return;  // the kNN needs k + 1 = 6 stored states
    const auto stored =
        DecodeObservations(p.replay->obs_rows().slice(0, 0, n), p.layout).contiguous();
    const auto queries = batch.obs.contiguous();
    auto r = torch::empty({B});
    p.entropy->Compute(MatrixView{queries.data_ptr<float>(), B, d},
                       MatrixView{stored.data_ptr<float>(), n, d}, r.data_ptr<float>());
    batch.reward = r;
  }
  std::optional<DiscreteRegularizer> reg;
  if (p.graph && config_.seer.eta > 0 && !unsup) {
    // ∂A(s) and Q̂(s, ·) of the batch states found in the graph.
    // The graph holds the replay's transitions in the replay's order, so a batch row's replay
    // index is its graph slot: no observation is gathered or hashed.
    const int64_t B = batch.index.size(0), A = p.layout.num_actions;
    SEER_CHECK(p.graph->transitions() == p.replay->size())
        << "graph memory and replay buffer hold " << p.graph->transitions() << " and "
        << p.replay->size() << " transitions";
    const auto index = batch.index.contiguous();
    reg.emplace();
    reg->valid = torch::empty({B}, torch::kBool);
    reg->mask = torch::empty({B, A}, torch::kBool);
    reg->q_hat = torch::empty({B, A}, torch::kFloat32);
    const int64_t hits = p.graph->LookupSlots(
        std::span<const int64_t>(index.data_ptr<int64_t>(), static_cast<size_t>(B)), A,
        reg->valid.data_ptr<bool>(), reg->mask.data_ptr<bool>(), reg->q_hat.data_ptr<float>());
    reg->valid_share = B > 0 ? static_cast<double>(hits) / static_cast<double>(B) : 0.0;
    reg->eta = config_.seer.eta;
    reg->temperature = config_.seer.temperature;
    reg->reverse = config_.seer.reverse_kl;
  }
  if (config_.mrn.enabled && !unsup && p.reward_trained && step_ % config_.mrn.meta_steps == 0 &&
      p.total_feedback < config_.pref.budget && p.last_meta_step != step_ &&
      p.dataset->size() > 0) {
    MetaStep(batch);
  }
  if (p.q_xi && !unsup) {  // Q_ξ, V_ξ on the same (s, a, r̂, s′)
    for (const auto& [k, v] : p.q_xi->Update(batch)) AddUpdateStat("q_xi_" + k, v);
  }
  // The continuous KL toward π̂ ∝ exp(Q_ξ) waits, like the discrete one, for the end of the
  // unsupervised phase: Q_ξ learns nothing before it.
  if (p.q_xi) {
    if (auto* sac = dynamic_cast<SacAgent*>(p.agent.get())) {
      sac->EnableRegularizer(!unsup);
    } else if (auto* td3 = dynamic_cast<Td3Agent*>(p.agent.get())) {
      td3->EnableRegularizer(!unsup);
    }
  }
  for (const auto& [k, v] : p.learner->Update(batch, reg ? &*reg : nullptr, step_)) {
    AddUpdateStat(k, v);
  }
  ++update_count_;
}

void Trainer::MetaStep(ReplayBatch& batch) {
  // MRN's bi-level step (algorithms.md §c.7, docs/algorithms/mrn.md): r̂_ψ on the batch with its
  // gradient, one differentiable SGD step of a virtual critic on it, the preference
  // cross-entropy of the virtual critic's Q_1′ and Q_2′ at the first (s, a) of the newest
  // reward_batch labelled pairs, differentiated into ψ; one reward-optimizer step; relabeling.
  // The ordinary critic, actor and α steps follow on the same batch with the new r̂.
  Parts& p = *parts_;
  p.last_meta_step = step_;
  ResolvePendingRewards();  // with the r̂ they were stored under, before ψ changes
  auto* critic = dynamic_cast<MetaCritic*>(p.agent.get());
  const auto& pc = config_.pref;
  const int64_t per_session = std::max<int64_t>(1, pc.budget / pc.sessions);
  const int64_t P = std::min(per_session, p.dataset->size());
  const int64_t ob = p.layout.obs_bytes(), as = p.layout.act_size;
  const int64_t offset = config_.surf.enabled ? config_.surf.window : 0;  // the central segment
  auto rows = torch::empty({2 * P, ob}, torch::kUInt8);
  auto acts = torch::empty({2 * P, as}, torch::kFloat32);
  std::vector<int64_t> labels(P);
  for (int64_t i = 0; i < P; ++i) {
    const int64_t row = p.dataset->NewestRow(i);
    for (int side = 0; side < 2; ++side) {
      std::memcpy(rows.data_ptr<uint8_t>() + (2 * i + side) * ob,
                  p.dataset->obs(row, side) + offset * ob, ob);
      std::memcpy(acts.data_ptr<float>() + (2 * i + side) * as,
                  p.dataset->act(row, side) + offset * as, as * sizeof(float));
    }
    labels[i] = static_cast<int64_t>(p.dataset->label(row));
  }
  const auto outer_obs = DecodeObservations(rows, p.layout);
  const auto r_hat = p.reward_model->MeanRewardWithGrad(batch.obs, batch.action);
  const auto [q1, q2] = critic->MrnVirtualQ(batch, r_hat, outer_obs, acts, p.mrn_rng);
  const auto lab = torch::tensor(labels, torch::kLong);
  const auto outer = PreferenceLoss(q1.view({P, 2}), lab, pc.label_smoothing) +
                     PreferenceLoss(q2.view({P, 2}), lab, pc.label_smoothing);
  AddUpdateStat("mrn_meta_loss", outer.item<double>());
  if (config_.mrn.outer_weight > 0) {
    p.reward_model->StepOnLoss(config_.mrn.outer_weight * outer);
    // The new r̂ everywhere it is held: the replay (this batch's rows included), the store.
    p.replay->Relabel(
        [&](int64_t first_row, const uint8_t* obs, const float* act, int64_t n, float* out) {
          p.reward_model->Predict(obs, act, n, out, first_row);
        });
    p.reward_model->Relabel(*p.episodes);
    batch.reward = p.replay->rewards().index_select(0, batch.index);
  }
}

void Trainer::WriteUpdateStats() {
  // Means of the update statistics since the last evaluation (losses, α, policy entropy, KL).
  if (update_count_ == 0) return;
  if (const Parts& p = *parts_; p.graph) {
    // The graph's size and, all time, the share of Q̂'s bootstrap targets whose successor had no
    // recorded action and so bootstrapped 0 (decisions.md item 4: count and log it).
    const GraphMemoryStats g = p.graph->Stats();
    const std::pair<const char*, double> stats[] = {
        {"graph_vertices", static_cast<double>(g.vertices)},
        {"graph_empty_bootstrap_share", g.empty_bootstrap_share}};
    for (const auto& [k, v] : stats) {
      update_sums_[k] = v;
      update_stat_counts_[k] = 1;
    }
  }
  if (update_columns_.empty()) {
    // The stats of this period and those known to come later (Q_ξ's and the KL start only after
    // the unsupervised phase), sorted.
    std::set<std::string> keys;
    for (const auto& kv : update_sums_) keys.insert(kv.first);
    const Parts& p = *parts_;
    if (config_.surf.enabled) {
      for (const char* k : {"surf_iterations", "surf_pseudo_labels", "surf_pseudo_accept",
                            "surf_crop_length", "surf_unlabeled_pairs"}) {
        keys.insert(k);
      }
    }
    if (config_.mrn.enabled) keys.insert("mrn_meta_loss");
    if (p.q_xi) {
      for (const auto& k : ConservativeCritic::StatNames()) keys.insert("q_xi_" + k);
      if (config_.seer.eta > 0) {
        if (dynamic_cast<const SacAgent*>(p.agent.get())) keys.insert(SacAgent::kRegularizerStat);
        if (dynamic_cast<const Td3Agent*>(p.agent.get())) keys.insert(Td3Agent::kRegularizerStat);
      }
    }
    update_columns_.push_back("step");
    update_columns_.push_back("updates");
    update_columns_.insert(update_columns_.end(), keys.begin(), keys.end());
    const bool exists = std::filesystem::exists(run_dir_.File("updates.csv"));
    updates_csv_.Open(run_dir_.File("updates.csv"), update_columns_,
                      exists && resumed_at_ ? resumed_at_ : std::nullopt);
  }
  std::vector<double> row = {static_cast<double>(step_), static_cast<double>(update_count_)};
  for (size_t i = 2; i < update_columns_.size(); ++i) {
    const auto it = update_sums_.find(update_columns_[i]);
    row.push_back(it == update_sums_.end() ? NAN
                                           : it->second / update_stat_counts_.at(it->first));
  }
  updates_csv_.Write(row);
  update_sums_.clear();
  update_stat_counts_.clear();
  update_count_ = 0;
}

bool Trainer::FeedbackDue() const {
  const Parts& p = *parts_;
  return p.reward_model && p.total_feedback < config_.pref.budget &&
         step_ >= p.next_session_step && p.episodes->size() > 0;
}

void Trainer::FeedbackSession() {
  Parts& p = *parts_;
  session_start_ = std::chrono::steady_clock::now();
  const auto& pc = config_.pref;
  const bool first = sessions_done_ == 0;
  const int64_t H = pc.segment;
  // Thresholds from the last 10 episodes, then the queries.
  p.teacher->BeginSession(p.episodes->MeanRecentReturn(10), H, env_->spec().max_episode_steps);
  const int64_t per_session = std::max<int64_t>(1, pc.budget / pc.sessions);
  QueryConfig q;
  q.sampling = first && pc.first_uniform ? QuerySampling::kUniform : ParseQuerySampling(pc.sampling);
  q.batch = std::min(per_session, pc.budget - p.total_feedback);
  q.segment_length = H;
  // Uncertainty sampling reads the members' r̂ cached in the episode store; fill what is missing.
  for (int i = 0; i < p.episodes->size(); ++i) {
    Episode& e = p.episodes->mutable_episode(i);
    if (static_cast<int64_t>(e.r_hat.size()) != e.length * p.reward_model->members()) {
      e.r_hat.resize(e.length * p.reward_model->members());
      p.reward_model->PredictMembers(e.obs.data(), e.act.data(), e.length, e.r_hat.data());
    }
  }
  const PairScorer scorer = CachedScorer(*p.episodes, p.reward_model->members());
  FeedbackQueries asked;
  asked.step = step_;
  asked.pairs = SelectQueries(*p.episodes, q, p.rng[kQuery], scorer);
  if (p.reward_trained) {  // the model's P(σ1 ≻ σ2): the ensemble mean (the page's agreement)
    const PairProbabilities probs = scorer(asked.pairs);
    for (int64_t i = 0; i < probs.pairs; ++i) {
      double sum = 0;
      for (int m = 0; m < probs.members; ++m) sum += probs.at(m, i);
      asked.model_p.push_back(sum / probs.members);
    }
  }
  session_sampling_ = QuerySamplingName(q.sampling);
  p.next_session_step = step_ + pc.feedback_every;
  // A script answers at once; a person's session is waited for here (blocking) or collected by
  // Run when it has closed (human_keep_stepping).
  p.teacher->Ask(asked);
  const auto answers = p.teacher->Answers(!pc.human_keep_stepping,
                                          [] { return StopSignal().load() == 0; });
  if (answers) ApplyFeedback(*answers);
}

bool Trainer::CollectFeedback(bool wait) {
  const auto answers =
      parts_->teacher->Answers(wait, [] { return StopSignal().load() == 0; });
  if (answers) ApplyFeedback(*answers);
  return answers.has_value();
}

void Trainer::ApplyFeedback(const FeedbackAnswers& answers) {
  // The answers become preference pairs exactly as a script's labels do; skips count toward
  // total feedback, not labelled feedback; withdrawn pairs count for nothing.
  Parts& p = *parts_;
  ResolvePendingRewards();  // with the r̂ they were stored under, before the model is retrained
  const auto& pc = config_.pref;
  const bool first = sessions_done_ == 0;
  const int64_t H = pc.segment;
  const auto& queries = answers.pairs;
  if (queries.empty()) {
    Say("feedback session asked at step " + std::to_string(p.next_session_step - pc.feedback_every) +
        ": no answers (" + std::to_string(answers.withdrawn) +
        " pairs withdrawn); the budget is kept for later sessions");
    return;
  }
  auto labels = answers.labels;
  if (pc.shuffle_labels) {  // negative control: the labels no longer belong to their pairs
    for (size_t i = labels.size(); i > 1; --i) {
      std::swap(labels[i - 1], labels[p.rng[kTeacher].Below(i)]);
    }
  }
  int64_t answered = 0, skipped = 0;
  for (size_t i = 0; i < queries.size(); ++i) {
    if (labels[i] == Label::kSkip) {
      ++skipped;
      continue;
    }
    if (config_.surf.enabled) {  // SURF keeps the window around the labelled segments
      SegmentPair w{ExtractWindow(*p.episodes, queries[i].first, config_.surf.window),
                    ExtractWindow(*p.episodes, queries[i].second, config_.surf.window)};
      p.dataset->Add(w, labels[i]);
    } else {
      p.dataset->Add(queries[i], labels[i]);
    }
    ++answered;
  }
  if (config_.surf.enabled) {
    // SURF's unlabelled pairs: mb_size × inv_label_ratio, uniformly, each session.
    const int64_t n = static_cast<int64_t>(queries.size()) * config_.surf.inv_label_ratio;
    const int64_t w = config_.surf.window;
    for (const auto& pair : DrawUnlabeledPairs(*p.episodes, n, H, w, p.surf_rng)) {
      p.unlabeled->Add(pair, Label::kFirst);  // (the label field is unused)
    }
  }
  p.dataset->CountQueries(static_cast<int64_t>(queries.size()), answered);
  p.total_feedback += static_cast<int64_t>(queries.size());
  p.labeled_feedback += answered;

  // Reward learning, then relabel everything that holds r̂.
  const RewardTrainStats stats =
      p.reward_model->Train(*p.dataset, p.rng[kReward], p.unlabeled.get(), &p.surf_rng);
  if (config_.surf.enabled) {
    AddUpdateStat("surf_iterations", static_cast<double>(stats.iterations));
    AddUpdateStat("surf_pseudo_labels", stats.pseudo_labels);
    AddUpdateStat("surf_pseudo_accept", stats.pseudo_accept);
    AddUpdateStat("surf_crop_length", stats.crop_length);
    AddUpdateStat("surf_unlabeled_pairs", static_cast<double>(p.unlabeled->size()));
  }
  p.reward_trained = true;
  const auto predict = [&](int64_t first_row, const uint8_t* obs, const float* act, int64_t n,
                           float* out) { p.reward_model->Predict(obs, act, n, out, first_row); };
  p.replay->Relabel(predict);
  p.reward_model->Relabel(*p.episodes);
  SweepResult sweep;
  if (p.graph) {
    std::vector<float> acts;
    sweep = p.graph->Relabel([&](std::span<const uint8_t> obs, std::span<const int64_t> a,
                                 std::span<float> r_hat) {
      acts.assign(a.begin(), a.end());
      p.reward_model->Predict(obs.data(), acts.data(), static_cast<int64_t>(a.size()),
                              r_hat.data());
    });
  }
  // Held-out accuracy on fresh oracle-labelled pairs (exact ties excluded).
  double heldout = NAN;
  if (pc.heldout_pairs > 0) {
    const auto pairs = DrawCandidates(*p.episodes, pc.heldout_pairs, H, p.rng[kHeldout]);
    TeacherConfig oracle;
    oracle.ties_equal = true;
    heldout = p.reward_model->Accuracy(pairs, ScriptedTeacher(oracle).LabelPairs(pairs, p.rng[kHeldout]));
  }
  ++sessions_done_;
  const auto counts = p.dataset->LabelCounts();
  feedback_csv_.Write({static_cast<double>(step_), static_cast<double>(sessions_done_),
                       static_cast<double>(queries.size()), static_cast<double>(answered),
                       static_cast<double>(skipped), static_cast<double>(counts[0]),
                       static_cast<double>(counts[1]), static_cast<double>(counts[2]),
                       static_cast<double>(stats.epochs), stats.loss, stats.train_accuracy,
                       heldout, static_cast<double>(pc.heldout_pairs),
                       static_cast<double>(sweep.sweeps), sweep.max_change});
  // MRN's first meta step comes after the first session's env step: MRN's code learns the reward,
  // resets the critic and trains it at the first session without one (train_MRN.py, run()).
  if (first && config_.mrn.enabled) p.last_meta_step = step_;
  // PEBBLE: after the first session a new critic, trained at once for reset_updates updates.
  if (first && pc.reset_critic) {
    p.learner->ResetCritic(p.rng[kReset]);
    for (int i = 0; i < pc.reset_updates && p.replay->size() > 0; ++i) UpdateAgent();
  }
  char buf[320];
  std::snprintf(buf, sizeof(buf),
                "feedback session %ld at step %ld: %zu queries (%s), %ld labels, %d epochs, "
                "train accuracy %.3f, held-out %.3f, %.2f s",
                sessions_done_, step_, queries.size(), session_sampling_.c_str(), answered,
                stats.epochs, stats.train_accuracy, heldout,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - session_start_)
                    .count());
  std::string line = buf;
  if (answers.withdrawn > 0 || answers.gold > 0) {
    line += "; " + std::to_string(answers.withdrawn) + " withdrawn, " +
            std::to_string(answers.gold) + " repeat answers (consistency only)";
  }
  Say(line);
}

void Trainer::ValueAccuracy(const EvalTrace& trace) {
  // Q_θ(s, a) and Q̂(s, a) against the discounted Monte-Carlo return of the reward they are
  // trained on (r̂, or the true reward) along the greedy evaluation trajectories (paper's
  // overestimation analysis). Returns are cut at the episode's end (truncation included).
  Parts& p = *parts_;
  const int64_t n = static_cast<int64_t>(trace.actions.size());
  if (n == 0) return;
  std::vector<float> r(n);
  if (p.reward_model && p.reward_trained) {
    std::vector<float> acts(trace.actions.begin(), trace.actions.end());
    p.reward_model->Predict(trace.obs.data(), acts.data(), n, r.data());
  } else if (p.reward_model) {
    return;  // before the first session the agent learns r̂ ≡ 0: nothing to compare
  } else {
    r = trace.reward;
  }
  std::vector<double> g(n);
  double acc = 0;
  for (int64_t t = n - 1; t >= 0; --t) {
    if (trace.episode_end[t]) acc = 0;
    acc = r[t] + config_.agent.gamma * acc;
    g[t] = acc;
  }
  const auto rows =
      torch::from_blob(const_cast<uint8_t*>(trace.obs.data()), {n, p.layout.obs_bytes()},
                       torch::kUInt8);
  const auto q = p.learner->QValues(DecodeObservations(rows, p.layout));
  const auto a = torch::tensor(std::vector<int64_t>(trace.actions.begin(), trace.actions.end()));
  const auto q_sa = q.gather(1, a.unsqueeze(1)).squeeze(1).contiguous();
  const float* qt = q_sa.data_ptr<float>();
  double sum_g = 0, sum_q = 0, gs = 0, g_g = 0, g_qhat = 0, g_qt = 0;
  std::vector<int64_t> actions;
  std::vector<float> q_hat;
  for (int64_t t = 0; t < n; ++t) {
    sum_g += g[t];
    sum_q += qt[t];
    if (p.graph) {
      const std::span<const uint8_t> s(trace.obs.data() + t * p.layout.obs_bytes(),
                                       p.layout.obs_bytes());
      if (p.graph->Lookup(s, &actions, &q_hat)) {
        const auto it = std::find(actions.begin(), actions.end(), trace.actions[t]);
        if (it != actions.end()) {
          ++gs;
          g_g += g[t];
          g_qhat += q_hat[it - actions.begin()];
          g_qt += qt[t];
        }
      }
    }
  }
  const auto bias = [](double q, double g) { return g != 0 ? (q - g) / std::fabs(g) : NAN; };
  const double mg = sum_g / n, mq = sum_q / n;
  const double mgg = gs > 0 ? g_g / gs : NAN, mqh = gs > 0 ? g_qhat / gs : NAN,
               mqt = gs > 0 ? g_qt / gs : NAN;
  values_csv_.Write({static_cast<double>(step_), static_cast<double>(n), mg, mq, bias(mq, mg), gs,
                     mgg, mqh, bias(mqh, mgg), mqt});
}

void Trainer::ContinuousValueAccuracy() {
  // The paper's value-estimation figure: SAC's Q_θ(s_t, a_t) against the soft Monte-Carlo return
  // that its target y = r + γ (min Q̄(s′, a′) − α log π(a′|s′)) estimates,
  //   G_t = r_t + Σ_{k≥1} γ^k (r_{t+k} − α log π(a_{t+k}|s_{t+k})),
  // on states visited by the current policy with sampled actions, α the current temperature and
  // r the reward the critic learns on (r̂; the true reward without preferences). Only the first
  // len − train.value_tail states of an episode count, so the cut-off tail weighs at most
  // γ^value_tail.
  const int64_t tail = config_.train.value_tail;
  constexpr int kMaxEpisodes = 1000;
  Parts& p = *parts_;
  auto* sac = dynamic_cast<SacAgent*>(p.agent.get());
  // Before the unsupervised phase ends the critic learns the entropy reward; before the first
  // session (with preferences) it learns r̂ ≡ 0.
  if (step_ <= config_.train.seed_steps + config_.train.unsup_steps) return;
  if (p.reward_model && !p.reward_trained) return;
  const int64_t want = config_.train.value_states;
  const int64_t obs_bytes = p.layout.obs_bytes(), act_size = p.layout.act_size;
  Rng rng = EvalRng(config_.seed, step_).Derive("values");
  std::vector<uint8_t> obs;
  std::vector<float> acts, reward;
  std::vector<double> logp;
  std::vector<int64_t> keep, episode_end;
  for (int ep = 0; static_cast<int64_t>(keep.size()) < want && ep < kMaxEpisodes; ++ep) {
    const int64_t start = static_cast<int64_t>(reward.size());
    // Training-distribution start states (the top bit marks held-out episodes).
    TimeStep ts = eval_env_->ResetToEpisode(rng.Next() >> 1);
    while (!ts.done()) {
      double lp = 0;
      const Action a = sac->ActWithLogProb(ts.observation, rng, &lp);
      const auto bytes = ts.observation.bytes();
      obs.insert(obs.end(), bytes.begin(), bytes.end());
      acts.insert(acts.end(), a.values.begin(), a.values.end());
      logp.push_back(lp);
      ts = eval_env_->Step(a);
      reward.push_back(static_cast<float>(ts.reward));
    }
    const int64_t end = static_cast<int64_t>(reward.size());
    episode_end.push_back(end);
    const size_t kept_before = keep.size();
    for (int64_t t = start; t < end - tail && static_cast<int64_t>(keep.size()) < want; ++t) {
      keep.push_back(t);
    }
    if (keep.size() == kept_before) break;  // an episode that ended within the tail: give up
  }
  const int64_t n = static_cast<int64_t>(reward.size());
  if (keep.empty()) return;
  std::vector<float> r(n);
  if (p.reward_model) {
    p.reward_model->Predict(obs.data(), acts.data(), n, r.data());
  } else {
    r = reward;
  }
  const double gamma = config_.agent.gamma, alpha = sac->alpha();
  const auto soft = SoftMonteCarloReturns(r, logp, episode_end, gamma, alpha);
  const auto plain = SoftMonteCarloReturns(r, logp, episode_end, gamma, 0.0);
  torch::NoGradGuard no_grad;
  const auto index = torch::tensor(keep);
  const auto rows =
      torch::from_blob(obs.data(), {n, obs_bytes}, torch::kUInt8).index_select(0, index);
  const auto o = DecodeObservations(rows, p.layout);
  const auto act = torch::from_blob(acts.data(), {n, act_size}, torch::kFloat32).index_select(0, index);
  const auto [q1, q2] = sac->Critic(o, act);
  const double q_min = torch::min(q1, q2).mean().item<double>();
  const double q_mean = (0.5 * (q1 + q2)).mean().item<double>();
  const double q_xi = p.q_xi ? p.q_xi->Q(o, act).mean().item<double>() : NAN;
  double g_soft = 0, g_plain = 0;
  for (const int64_t t : keep) {
    g_soft += soft[t];
    g_plain += plain[t];
  }
  const double m = static_cast<double>(keep.size());
  g_soft /= m;
  g_plain /= m;
  const auto bias = [](double q, double g) { return g != 0 ? (q - g) / std::fabs(g) : NAN; };
  values_csv_.Write({static_cast<double>(step_), m, alpha, g_soft, q_min, bias(q_min, g_soft),
                     q_mean, bias(q_mean, g_soft), g_plain, q_xi});
}

void Trainer::EvaluateNow() {
  ResolvePendingRewards();  // the value accuracies read the graph and the replay
  Rng rng = EvalRng(config_.seed, step_);
  const EvalResult r = Evaluate(*eval_env_, *parts_->agent, config_.train.eval_episodes, rng);
  if (parts_->learner && parts_->layout.num_actions > 0) {
    // Value accuracy on the rooms of the last training episodes (Q̂ only knows training states).
    EvalTrace trace;
    Rng trace_rng = EvalRng(config_.seed, step_).Derive("values");
    Evaluate(*eval_env_, *parts_->agent, 0, trace_rng, &trace, &recent_seeds_);
    ValueAccuracy(trace);
  } else if (WritesValues()) {
    ContinuousValueAccuracy();
  }
  last_eval_return_ = r.mean_return;
  std::vector<double> row = {static_cast<double>(step_), static_cast<double>(episode_),
                             r.mean_return, r.mean_return, r.success_rate,
                             static_cast<double>(parts_->total_feedback),
                             static_cast<double>(parts_->labeled_feedback)};
  const std::string& predicate = eval_env_->spec().predicate;
  if (!predicate.empty()) row.push_back(r.predicate_fraction);
  // NaN for a task without D4RL's references (no such column then).
  const double d4rl = D4rlNormalizedScore(config_.task, r.mean_return);
  if (!std::isnan(d4rl)) row.push_back(d4rl);
  eval_csv_.Write(row);
  char buf[200];
  std::snprintf(buf, sizeof(buf), "eval step %ld: return %.3f, success %.2f (%d held-out episodes)",
                step_, r.mean_return, r.success_rate, config_.train.eval_episodes);
  std::string line = buf;
  if (!std::isnan(d4rl)) {
    std::snprintf(buf, sizeof(buf), ", D4RL score %.2f", d4rl);
    line += buf;
  }
  if (!predicate.empty()) {
    std::snprintf(buf, sizeof(buf), ", %s %.3f of the steps", predicate.c_str(),
                  r.predicate_fraction);
    line += buf;
  }
  Say(line);
}

void Trainer::SaveCheckpoint() {
  ResolvePendingRewards();  // a checkpoint holds every r̂ (the rows hold the same bits either way)
  const Parts& p = *parts_;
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
  w.Put(sessions_done_);
  w.Put(p.total_feedback);
  w.Put(p.labeled_feedback);
  w.Put(p.next_session_step);
  w.Put<uint8_t>(p.reward_trained);
  for (const auto& r : p.rng) w.Put(r.state());
  a.Put("trainer", w.Take());
  a.Put("env", env_->State());
  p.agent->Save(a, "agent/");
  if (p.replay) a.Put("replay", p.replay->Save());
  if (p.episodes) a.Put("episodes", p.episodes->Save());
  if (p.dataset) a.Put("dataset", p.dataset->Serialize());
  if (p.reward_model) a.Put("reward_model", p.reward_model->Save());
  if (p.graph) a.Put("graph", p.graph->Save());
  if (p.q_xi) p.q_xi->Save(a, "q_xi/");
  // A session still open with a person (absent for scripts: they answer at once).
  if (p.teacher) {
    auto t = p.teacher->SaveState();
    if (!t.empty()) a.Put("teacher", std::move(t));
  }
  if (config_.surf.enabled || config_.mrn.enabled) {
    ByteWriter m;
    m.Put(p.surf_rng.state());
    m.Put(p.mrn_rng.state());
    m.Put(p.last_meta_step);
    a.Put("method_state", m.Take());
    if (p.unlabeled) a.Put("surf_unlabeled", p.unlabeled->Serialize());
  }
  {
    ByteWriter u;
    u.Put(update_count_);
    u.Put<uint64_t>(update_sums_.size());
    for (const auto& [k, v] : update_sums_) {
      u.PutString(k);
      u.Put(v);
    }
    a.Put("update_stats", u.Take());
    ByteWriter c;
    c.Put<uint64_t>(update_stat_counts_.size());
    for (const auto& [k, n] : update_stat_counts_) {
      c.PutString(k);
      c.Put(n);
    }
    a.Put("update_stat_counts", c.Take());
  }
  if (p.entropy) {
    ByteWriter e;
    e.Put(p.entropy->stats().state());
    a.Put("entropy_stats", e.Take());
  }
  a.Put("recent_seeds", std::vector<uint8_t>(
                            reinterpret_cast<const uint8_t*>(recent_seeds_.data()),
                            reinterpret_cast<const uint8_t*>(recent_seeds_.data()) +
                                recent_seeds_.size() * sizeof(uint64_t)));
  const std::string file =
      run_dir_.checkpoint_dir() + "/step_" + std::to_string(step_) + ".ckpt";
  a.Save(file);
  run_dir_.CommitCheckpoint(file, config_.train.checkpoint_keep);
}

void Trainer::LoadCheckpoint(const ArchiveReader& a) {
  Parts& p = *parts_;
  const std::string& path = a.path();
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
  sessions_done_ = r.Get<int64_t>();
  p.total_feedback = r.Get<int64_t>();
  p.labeled_feedback = r.Get<int64_t>();
  p.next_session_step = r.Get<int64_t>();
  p.reward_trained = r.Get<uint8_t>() != 0;
  for (auto& rng : p.rng) rng.set_state(r.Get<Rng::State>());
  r.ExpectEnd();
  ts_ = env_->Restore(a.Get("env"));
  p.agent->Load(a, "agent/");
  if (p.replay) p.replay->Load(a.Get("replay"));
  if (p.episodes) p.episodes->Load(a.Get("episodes"));
  if (p.dataset) p.dataset->Deserialize(a.Get("dataset"), "checkpoint '" + path + "' dataset");
  if (p.reward_model) p.reward_model->Load(a.Get("reward_model"));
  if (p.graph) p.graph->Load(a.Get("graph"));
  if (p.q_xi) p.q_xi->Load(a, "q_xi/");
  if (p.teacher && a.Has("teacher")) {
    p.teacher->LoadState(a.Get("teacher"), "checkpoint '" + path + "' entry 'teacher'");
    session_sampling_ = "asked before the restart";
    session_start_ = std::chrono::steady_clock::now();
  }
  if (config_.surf.enabled || config_.mrn.enabled) {
    ByteReader m(a.Get("method_state"), "checkpoint '" + path + "' entry 'method_state'");
    p.surf_rng.set_state(m.Get<Rng::State>());
    p.mrn_rng.set_state(m.Get<Rng::State>());
    p.last_meta_step = m.Get<int64_t>();
    m.ExpectEnd();
    if (p.unlabeled) {
      p.unlabeled->Deserialize(a.Get("surf_unlabeled"), "checkpoint '" + path + "' SURF buffer");
    }
  }
  update_sums_.clear();
  update_stat_counts_.clear();
  update_count_ = 0;
  if (a.Has("update_stats")) {
    ByteReader u(a.Get("update_stats"), "checkpoint '" + path + "' update stats");
    update_count_ = u.Get<int64_t>();
    const auto n = u.Get<uint64_t>();
    for (uint64_t i = 0; i < n; ++i) {
      std::string k = u.GetString();
      update_sums_[k] = u.Get<double>();
      update_stat_counts_[k] = update_count_;  // checkpoints before per-stat counts
    }
    u.ExpectEnd();
  }
  if (a.Has("update_stat_counts")) {
    ByteReader c(a.Get("update_stat_counts"), "checkpoint '" + path + "' update stat counts");
    const auto n = c.Get<uint64_t>();
    for (uint64_t i = 0; i < n; ++i) {
      std::string k = c.GetString();
      update_stat_counts_[k] = c.Get<int64_t>();
    }
    c.ExpectEnd();
  }
  if (p.teacher) p.teacher->set_sessions(static_cast<int>(sessions_done_));
  recent_seeds_.clear();
  if (a.Has("recent_seeds")) {  // (absent in checkpoints written before values.csv existed)
    const auto& b = a.Get("recent_seeds");
    if (b.size() % sizeof(uint64_t) != 0) throw Error("checkpoint '" + path + "': bad recent_seeds");
    recent_seeds_.resize(b.size() / sizeof(uint64_t));
    std::memcpy(recent_seeds_.data(), b.data(), b.size());
  }
  if (p.entropy) {
    ByteReader e(a.Get("entropy_stats"), "checkpoint '" + path + "' entropy stats");
    p.entropy->stats().set_state(e.Get<RunningMeanStd::State>());
    e.ExpectEnd();
  }
}

Trainer::Outcome Trainer::Run() {
  Parts& p = *parts_;
  const int64_t total = config_.train.steps;
  Progress progress(total, step_, stdout, Progress::IsTerminal(stdout),
                    config_.train.progress_seconds);
  const auto start = std::chrono::steady_clock::now();
  const int64_t start_step = step_;
  const int64_t budget = config_.pref.enabled ? config_.pref.budget : 0;
  char buf[400];
  std::snprintf(buf, sizeof(buf),
                "train %s with %s (agent %s): steps %ld..%ld, seed %ld, feedback budget %ld",
                config_.task.c_str(), config_.method.c_str(), config_.agent.kind.c_str(), step_,
                total, config_.seed, budget);
  Say(buf);
  const int64_t actor_every = config_.train.actor_every;
  if (actor_every > 0 && step_ == 0) SaveActor(*p.agent, run_dir_, 0);
  while (step_ < total) {
    if (StopSignal().load() != 0 || (stop_at_step_ && step_ >= *stop_at_step_)) {
      progress.Finish();
      SaveCheckpoint();
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      Say("stopped at step " + std::to_string(step_) + " after " + FormatDuration(wall) +
          "; checkpoint written; continue with: seer train --resume " + run_dir_.path());
      return Outcome::kInterrupted;
    }
    // A session still open with a person: blocking, the agent waits for it (a wait cut short by
    // a stop goes back to the stop check); keeping on stepping, a cheap look every
    // kPollEvery steps.
    if (p.teacher && p.teacher->pending()) {
      if (!config_.pref.human_keep_stepping) {
        if (!CollectFeedback(true)) continue;
      } else if (step_ % kPollEvery == 0) {
        CollectFeedback(false);
      }
    }
    EnvStep();
    if (FeedbackDue()) {
      // The next session waits for the open one: the schedule stays at fixed steps.
      if (p.teacher->pending()) CollectFeedback(true);
      if (!p.teacher->pending() && FeedbackDue()) FeedbackSession();
    }
    // The last labels go into the last checkpoint.
    if (step_ == total && p.teacher && p.teacher->pending()) CollectFeedback(true);
    if (p.learner && step_ >= config_.train.seed_steps &&
        step_ % config_.agent.update_every == 0 && p.replay->size() >= 1) {
      UpdateAgent();
    }
    // Before the checkpoint of the same step, so that a resumed run has every earlier save.
    if (actor_every > 0 && (step_ % actor_every == 0 || step_ == total)) {
      SaveActor(*p.agent, run_dir_, step_);
    }
    if (step_ % config_.train.eval_every == 0 || step_ == total) {
      WriteUpdateStats();
      EvaluateNow();
      SaveCheckpoint();
    }
    progress.Update(step_, last_eval_return_, p.labeled_feedback, budget);
  }
  progress.Finish();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Learning curves of this run (gnuplot); a missing gnuplot is reported, not fatal.
  try {
    PlotCurves(LoadRuns({run_dir_.path()}), PlotOptions{}, run_dir_.File("curves.png"));
    Say("wrote " + run_dir_.File("curves.png"));
  } catch (const Error& e) {
    Say(std::string("no plot: ") + e.what());
  }
  std::snprintf(buf, sizeof(buf),
                "finished %ld steps (%ld this session) in %s (%.0f steps/s); feedback %ld labels "
                "of %ld asked (budget %ld); final evaluation return %.3f over %d held-out "
                "episodes (a uniform random policy: %.3f); run directory %s",
                step_, step_ - start_step, FormatDuration(wall).c_str(),
                wall > 0 ? (step_ - start_step) / wall : 0.0, p.labeled_feedback,
                p.total_feedback, budget, last_eval_return_.value_or(NAN),
                config_.train.eval_episodes, random_return_.value_or(NAN),
                run_dir_.path().c_str());
  Say(buf);
  return Outcome::kFinished;
}

}  // namespace seer
