#include "seer/train/offline_trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <set>

#include "seer/core/archive.h"
#include "seer/core/bytes.h"
#include "seer/core/csv.h"
#include "seer/core/error.h"
#include "seer/core/fs.h"
#include "seer/core/progress.h"
#include "seer/data/d4rl.h"
#include "seer/data/labels.h"
#include "seer/envs/mujoco/gym_mujoco.h"
#include "seer/envs/registry.h"
#include "seer/report/report.h"
#include "seer/rl/ipl.h"
#include "seer/rl/iql.h"
#include "seer/rl/offline_seer.h"
#include "seer/rl/td3bc.h"
#include "seer/train/offline_data.h"
#include "seer/train/preference_pairs.h"
#include "seer/train/trainer.h"

namespace fs = std::filesystem;

namespace seer {

namespace {

const std::vector<std::string> kEvalColumns = {"step", "true_episode_reward", "d4rl_score",
                                               "success_rate"};
const std::vector<std::string> kTrainColumns = {"step", "samples", "epochs"};
// values.csv (OfflineValueStates): Q_θ and (seer) Q_ξ against the MC return of the method's reward.
const std::vector<std::string> kValueColumns = {"step",
                                                "states",
                                                "episodes_terminated",
                                                "mc_return",
                                                "q_theta",
                                                "q_theta_relative_bias",
                                                "q_xi",
                                                "q_xi_relative_bias"};

// As the online trainer: the evaluation stream depends only on (seed, step).
Rng OfflineEvalRng(int64_t seed, int64_t step) {
  return Rng(static_cast<uint64_t>(seed)).Derive("eval@" + std::to_string(step));
}

// D4RL's normalised score where the task has D4RL's references (gym-MuJoCo), else NaN.
double D4rlScore(const std::string& task, double episode_return) {
  for (const GymMujocoTask& g : GymMujocoTasks()) {
    if (g.name == task) return D4rlNormalizedScore(g, episode_return);
  }
  return NAN;
}

OfflinePreprocessing Preprocessing(const OfflineDataConfig& d) {
  OfflinePreprocessing p;
  p.normalize_reward = d.normalize_reward;
  p.reward_scale = d.reward_scale;
  p.reward_shift = d.reward_shift;
  p.action_clip = d.action_clip;
  p.normalize_states = d.normalize_states;
  return p;
}

// labels= belongs to the methods that learn a reward, and they need it.
void CheckLabelsKey(const OfflineConfig& c) {
  if (OfflineMethodUsesLabels(c.method) && c.labels.empty()) {
    throw Error("config key 'labels': required by method '" + c.method +
                "', which learns its reward from preference labels (an offline label file, "
                "labels=FILE; seer dataset labels writes one)");
  }
  if (!OfflineMethodUsesLabels(c.method) && !c.labels.empty()) {
    throw Error("config key 'labels': method '" + c.method +
                "' trains on the dataset's true reward and takes no labels (labels=" + c.labels +
                "); methods mr, pt, lstm, seer and ipl learn from them");
  }
  // Only TD3+BC's actor normalises the states it acts on; any other learner would train on
  // normalised states and act on raw ones.
  if (c.data.normalize_states && c.method != "td3bc") {
    throw Error(
        "config key 'data.normalize_states': only method td3bc normalises the states it "
        "acts on, not '" +
        c.method + "'");
  }
}

// A label budget (reward.queries) larger than the file: the run would train on fewer labels than
// it says.
void CheckBudget(const OfflineConfig& c, const data::OfflineLabels& labels) {
  const auto n = static_cast<int64_t>(labels.pairs.size());
  if (c.reward.queries > n) {
    throw Error(
        "config key 'reward.queries': a budget of " + std::to_string(c.reward.queries) +
        " labels, but " + c.labels + " holds " + std::to_string(n) +
        " labelled pairs (make more with seer dataset labels --pairs, or lower the budget)");
  }
}

}  // namespace

bool OfflineMethodUsesLabels(const std::string& method) {
  return method == "mr" || method == "pt" || method == "lstm" || method == "seer" ||
         method == "ipl";
}

namespace {
// The sequence reward model's keys under `prefix` ("pt" or "lstm").
void BindSequence(ConfigBinder& b, const std::string& prefix, SequenceRewardConfig& c) {
  const std::string m = prefix + ": ";
  if (c.net == SequenceNet::kTransformer) {
    b.Add(prefix + ".embd", &c.embd, m + "token embedding width").Range(1, 1e6);
    b.Add(prefix + ".layers", &c.layers, m + "transformer blocks").Range(1, 100);
    b.Add(prefix + ".heads", &c.heads, m + "attention heads (divide embd)").Range(1, 1024);
    b.Add(prefix + ".dropout", &c.dropout, m + "embedding, attention, residual dropout")
        .Range(0, 0.9);
    b.Add(prefix + ".n_positions", &c.n_positions, m + "timestep embedding rows").Range(1, 1e7);
    b.Add(prefix + ".pref_attn_embd", &c.pref_attn_embd,
          m + "query/key width D of the preference attention")
        .Range(1, 1e6);
    b.Add(prefix + ".weighted_sum", &c.weighted_sum,
          m + "segment score: preference-attention weighted sum (true) or mean (false)");
  } else {
    b.Add(prefix + ".embd", &c.embd,
          m + "width E: encoder E, E/2, E/2; LSTM E/2; head E/2, E/4, E/4 (a multiple of 4)")
        .Range(4, 1e6);
    b.Add(prefix + ".dropout", &c.dropout, m + "dropout after every hidden layer").Range(0, 0.9);
  }
  b.Add(prefix + ".lr", &c.lr, m + "AdamW base learning rate").Range(0, 1);
  b.Add(prefix + ".peak_factor", &c.peak_factor, m + "warm-up peak = peak_factor * lr")
      .Range(0, 1e6);
  b.Add(prefix + ".warmup", &c.warmup, m + "share of the planned steps warming up").Range(0, 1);
  b.Add(prefix + ".weight_decay", &c.weight_decay, m + "AdamW weight decay").Range(0, 1);
  b.Add(prefix + ".batch", &c.batch, m + "pairs per minibatch").Range(1, 1e6);
  b.Add(prefix + ".epochs", &c.max_epochs, m + "epoch cap (the schedule's length)").Range(1, 1e7);
  b.Add(prefix + ".patience", &c.patience,
        m + "epochs without a better held-out loss before stopping")
      .Range(1, 1e7);
  b.Add(prefix + ".keep", &c.keep,
        m + "parameters kept: best_loss (the best held-out loss's epoch) or last (every epoch)")
      .Choices({"best_loss", "last"});
  b.Add(prefix + ".min_delta", &c.min_delta,
        m + "a better held-out loss is lower by more than this (PT: 1e-3)")
      .Range(0, 1e6);
  b.Add(prefix + ".seq_len", &c.seq_len, m + "relabelling window (steps)").Range(1, 1e6);
}

// The sequence model configuration of a method (null: not a sequence method).
const SequenceRewardConfig* SequenceConfigOf(const OfflineConfig& c) {
  if (c.method == "pt") return &c.pt;
  if (c.method == "lstm") return &c.lstm;
  return nullptr;
}
}  // namespace

void Bind(ConfigBinder& b, OfflineConfig& c) {
  b.Add("task", &c.task, "registered continuous task whose env evaluates (seer env list)")
      .Choices(TaskNames());
  b.Add("dataset", &c.dataset, "D4RL-layout HDF5 file");
  b.Add("method", &c.method, "offline method (configs/offline/<method>.yaml)")
      .Choices({"iql", "td3bc", "mr", "pt", "lstm", "seer", "ipl"});
  b.Add("preset", &c.preset,
        "dataset preset: task and the paper's label budget (configs/offline/dataset/)");
  b.Add("labels", &c.labels,
        "offline label file (methods mr, pt, lstm, seer, ipl; seer dataset labels)");
  b.Add("seed", &c.seed, "seed of every RNG of the run").Range(0, 9.0e15);
  b.Add("threads", &c.threads, "torch and OpenBLAS threads").Range(1, 256);
  b.Add("name", &c.name, "run name (empty: <date>-<time>_seed<seed>)");
  b.Add("runs_dir", &c.runs_dir, "root of run directories");
  b.Add("train.steps", &c.train.steps, "learner updates of the run").Range(1, 1.0e12);
  b.Add("train.batch", &c.train.batch, "transitions per update").Range(1, 1.0e6);
  b.Add("train.eval_every", &c.train.eval_every, "updates between evaluations").Range(1, 1.0e12);
  b.Add("train.eval_episodes", &c.train.eval_episodes, "held-out episodes per evaluation")
      .Range(1, 100000);
  b.Add("train.checkpoint_keep", &c.train.checkpoint_keep, "newest checkpoints kept")
      .Range(1, 1000);
  b.Add("train.progress_seconds", &c.train.progress_seconds,
        "seconds between progress lines when not on a terminal")
      .Range(0.1, 86400);
  b.Add("train.value_tail", &c.train.value_tail,
        "values.csv: last steps of an episode cut by the time limit left out of the value "
        "accuracy (its Monte-Carlo return's missing tail weighs at most gamma^value_tail)")
      .Range(0, 1.0e9);
  b.Add("score.expert_return", &c.score.expert_return,
        "seer's own expert's mean return (dataset make's final actor save) for eval.csv's "
        "own_score = 100 (G - G_random) / (G_expert - G_random); 0: none")
      .Range(-1e12, 1e12);
  b.Add("data.normalize_reward", &c.data.normalize_reward,
        "r * reward_scale / (max - min trajectory return) + reward_shift");
  b.Add("data.reward_scale", &c.data.reward_scale, "scale of the reward normalisation")
      .Range(1e-9, 1e12);
  b.Add("data.reward_shift", &c.data.reward_shift, "added after the reward normalisation")
      .Range(-1e12, 1e12);
  b.Add("data.action_clip", &c.data.action_clip, "actions clipped to +-(1 - eps); 0: none")
      .Range(0, 0.5);
  b.Add("data.normalize_states", &c.data.normalize_states,
        "states (s - mean) / (std + 1e-3) over the dataset (TD3+BC)");
  b.Add("iql.hidden", &c.iql.hidden, "IQL hidden width").Range(1, 1e6);
  b.Add("iql.depth", &c.iql.depth, "IQL hidden layers").Range(1, 100);
  b.Add("iql.actor_lr", &c.iql.actor_lr, "IQL actor learning rate (start of the cosine)")
      .Range(0, 1);
  b.Add("iql.critic_lr", &c.iql.critic_lr, "IQL critic learning rate").Range(0, 1);
  b.Add("iql.value_lr", &c.iql.value_lr, "IQL value learning rate").Range(0, 1);
  b.Add("iql.gamma", &c.iql.gamma, "IQL discount").Range(0, 1);
  b.Add("iql.tau", &c.iql.tau, "IQL target critic Polyak rate").Range(0, 1);
  b.Add("iql.expectile", &c.iql.expectile, "IQL expectile tau").Range(1e-6, 1 - 1e-6);
  b.Add("iql.temperature", &c.iql.temperature, "IQL AWR inverse temperature beta (0: cloning)")
      .Range(0, 1e6);
  b.Add("iql.max_weight", &c.iql.max_weight, "IQL clip of the AWR weights").Range(1e-6, 1e12);
  b.Add("iql.log_std_min", &c.iql.log_std_min, "IQL log-std lower clip").Range(-100, 100);
  b.Add("iql.log_std_max", &c.iql.log_std_max, "IQL log-std upper clip").Range(-100, 100);
  b.Add("iql.cosine_schedule", &c.iql.cosine_schedule, "IQL cosine decay of the actor lr");
  b.Add("iql.schedule_steps", &c.iql.schedule_steps, "IQL cosine length (0: train.steps)")
      .Range(0, 1e12);
  b.Add("td3bc.hidden", &c.td3bc.hidden, "TD3+BC hidden width").Range(1, 1e6);
  b.Add("td3bc.depth", &c.td3bc.depth, "TD3+BC hidden layers").Range(1, 100);
  b.Add("td3bc.actor_lr", &c.td3bc.actor_lr, "TD3+BC actor learning rate").Range(0, 1);
  b.Add("td3bc.critic_lr", &c.td3bc.critic_lr, "TD3+BC critic learning rate").Range(0, 1);
  b.Add("td3bc.gamma", &c.td3bc.gamma, "TD3+BC discount").Range(0, 1);
  b.Add("td3bc.tau", &c.td3bc.tau, "TD3+BC Polyak rate").Range(0, 1);
  b.Add("td3bc.policy_noise", &c.td3bc.policy_noise, "TD3+BC target smoothing sigma").Range(0, 10);
  b.Add("td3bc.noise_clip", &c.td3bc.noise_clip, "TD3+BC smoothing noise clip").Range(0, 10);
  b.Add("td3bc.policy_delay", &c.td3bc.policy_delay, "TD3+BC critic updates per actor update")
      .Range(1, 1e6);
  b.Add("td3bc.alpha", &c.td3bc.alpha, "TD3+BC alpha of lambda = alpha / mean|Q|").Range(0, 1e6);
  b.Add("reward.members", &c.reward.members, "reward model: ensemble members").Range(1, 100);
  b.Add("reward.hidden", &c.reward.hidden, "reward model: hidden width").Range(1, 1e6);
  b.Add("reward.depth", &c.reward.depth, "reward model: hidden layers").Range(1, 100);
  b.Add("reward.lr", &c.reward.lr, "reward model: Adam learning rate").Range(0, 1);
  b.Add("reward.batch", &c.reward.batch, "reward model: pairs per minibatch").Range(1, 1e6);
  b.Add("reward.epochs", &c.reward.epochs, "reward model: passes over the labels at most")
      .Range(1, 1e6);
  b.Add("reward.stop_accuracy", &c.reward.stop_accuracy,
        "reward model: stop once the mean training accuracy exceeds this")
      .Range(0, 1);
  b.Add("reward.label_smoothing", &c.reward.label_smoothing,
        "reward model: label smoothing lambda (0: none)")
      .Range(0, 0.5);
  b.Add("reward.heldout", &c.reward.heldout,
        "reward model: share of the labels held out for the accuracy (seeded)")
      .Range(0, 0.9);
  b.Add("reward.queries", &c.reward.queries,
        "reward model: labels used, the file's last N (PT's rule); 0: all")
      .Range(0, 1e9);
  BindSequence(b, "pt", c.pt);
  BindSequence(b, "lstm", c.lstm);
  b.Add("offline_seer.eta", &c.offline_seer.eta,
        "offline SEER: weight eta of the regularizer toward exp(Q_xi / tau_reg) (0: off)")
      .Range(0, 1e6);
  b.Add("offline_seer.tau_reg", &c.offline_seer.tau_reg,
        "offline SEER: temperature tau_reg of pi_hat ~ exp(Q_xi / tau_reg)")
      .Range(1e-6, 1e6);
  b.Add("offline_seer.reg", &c.offline_seer.reg,
        "offline SEER: awr (forward KL on dataset actions) or reverse_kl (KL(pi || pi_hat) on "
        "sampled actions)")
      .Choices({"awr", "reverse_kl"});
  b.Add("offline_seer.reg_max_weight", &c.offline_seer.reg_max_weight,
        "offline SEER, awr: clip of exp((Q_xi - V_xi) / tau_reg)")
      .Range(1e-6, 1e12);
  b.Add("offline_seer.beta", &c.offline_seer.beta, "offline SEER: beta of T^beta (V_xi)")
      .Range(1e-6, 1e6);
  b.Add("offline_seer.max_z", &c.offline_seer.max_z,
        "offline SEER: clip of z = (Q_xi - V_xi) / beta in the Gumbel loss")
      .Range(1e-3, 100);
  b.Add("offline_seer.hidden", &c.offline_seer.hidden, "offline SEER: Q_xi, V_xi hidden width")
      .Range(1, 1e6);
  b.Add("offline_seer.depth", &c.offline_seer.depth, "offline SEER: Q_xi, V_xi hidden layers")
      .Range(1, 100);
  b.Add("offline_seer.q_lr", &c.offline_seer.q_lr, "offline SEER: Q_xi Adam learning rate")
      .Range(0, 1);
  b.Add("offline_seer.v_lr", &c.offline_seer.v_lr, "offline SEER: V_xi Adam learning rate")
      .Range(0, 1);
  b.Add("offline_seer.tau", &c.offline_seer.tau, "offline SEER: Polyak rate of the V_xi target")
      .Range(0, 1);
  b.Add("ipl.chi2_coeff", &c.ipl.chi2_coeff, "IPL: c of the chi^2 regularizer c * E[r^2]")
      .Range(1e-9, 1e9);
  b.Add("ipl.replay_weight", &c.ipl.replay_weight,
        "IPL: share w of the dataset batch in the chi^2, V and pi mixtures")
      .Range(0, 1);
  b.Add("ipl.target_clipping", &c.ipl.target_clipping,
        "IPL: clip V(s') in r = Q - gamma V(s') to +-1/(c (1 - gamma))");
  b.Add("ipl.feedback_pairs", &c.ipl.feedback_pairs, "IPL: labelled pairs per update")
      .Range(1, 1e6);
  b.Add("ipl.feedback_steps", &c.ipl.feedback_steps,
        "IPL: steps of each segment per update (a window at a random offset; at most the "
        "segment length)")
      .Range(1, 1e6);
}

std::vector<std::string> OfflinePresets(const std::string& config_dir) {
  return YamlStems((fs::path(config_dir) / "offline").string());
}

std::vector<std::string> OfflineDatasetPresets(const std::string& config_dir) {
  return YamlStems((fs::path(config_dir) / "offline" / "dataset").string());
}

OfflineConfig ComposeOfflineConfig(const std::string& config_dir,
                                   const std::vector<std::string>& overrides,
                                   std::string* resolved_yaml, std::string* described) {
  OfflineConfig c;
  ConfigBinder b;
  Bind(b, c);
  // The method and the dataset preset choose the presets that load before the overrides.
  for (const auto& arg : overrides) {
    auto [k, v] = SplitOverride(arg);
    if (k == "method" || k == "preset") b.Set(k, v, "command line");
  }
  const std::string method = c.method, dataset_preset = c.preset;
  const fs::path preset = fs::path(config_dir) / "offline" / (method + ".yaml");
  if (fs::exists(preset)) b.ApplyYamlFile(preset.string());
  if (!dataset_preset.empty()) {
    const fs::path file = fs::path(config_dir) / "offline" / "dataset" / (dataset_preset + ".yaml");
    if (!fs::exists(file)) {
      std::string known;
      for (const auto& n : OfflineDatasetPresets(config_dir))
        known += (known.empty() ? "" : ", ") + n;
      throw Error("config key 'preset': no dataset preset '" + dataset_preset + "' (" +
                  (known.empty() ? std::string("none in ") + file.parent_path().string() : known) +
                  ")");
    }
    b.ApplyYamlFile(file.string());
  }
  for (const auto& arg : overrides) b.ApplyOverride(arg);
  if (c.method != method)
    throw Error("presets may not change 'method'; choose it on the command line");
  if (c.preset != dataset_preset) {
    throw Error("presets may not change 'preset'; choose it on the command line");
  }
  if (c.dataset.empty()) {
    throw Error("config key 'dataset': required (a D4RL-layout HDF5 file, dataset=FILE)");
  }
  b.Set("dataset", fs::absolute(c.dataset).lexically_normal().string(), "command line");
  // IQL's cosine length, resolved here so that config.yaml records it: a resume that extends
  // train.steps keeps the schedule the run started with.
  if (c.iql.schedule_steps == 0) {
    b.Set("iql.schedule_steps", std::to_string(c.train.steps), "train.steps");
  }
  CheckLabelsKey(c);
  if (!c.labels.empty()) {
    b.Set("labels", fs::absolute(c.labels).lexically_normal().string(), "command line");
  }
  if (resolved_yaml) *resolved_yaml = b.ToYaml();
  if (described) *described = b.Describe();
  return c;
}

OfflineConfig LoadOfflineConfig(const std::string& path) {
  OfflineConfig c;
  ConfigBinder b;
  Bind(b, c);
  b.ApplyYamlFile(path);
  return c;
}

std::string WithTrainSteps(const std::string& config_yaml, int64_t steps) {
  // The resolved config again with train.steps replaced; the file's leading comment lines (the
  // version and source it was written by) are kept above it.
  OfflineConfig c;
  ConfigBinder b;
  Bind(b, c);
  b.ApplyYamlText(config_yaml, "config.yaml");
  b.Set("train.steps", std::to_string(steps), "--resume");
  std::string header;
  size_t at = 0;
  while (at < config_yaml.size() && config_yaml[at] == '#') {
    const size_t end = config_yaml.find('\n', at);
    const size_t next = end == std::string::npos ? config_yaml.size() : end + 1;
    header += config_yaml.substr(at, next - at);
    at = next;
  }
  if (!header.empty() && header.back() != '\n') header += '\n';
  return header + b.ToYaml();
}

// ---- The learning parts ---------------------------------------------------------------------

struct OfflineTrainer::Parts {
  StepLayout layout;
  std::unique_ptr<Env> eval_env;
  std::unique_ptr<OfflineTransitions> data;  // absent in `seer offline eval`
  // mr: the qlearning view until it is relabelled and prepared, and the reward model.
  std::optional<data::TransitionStore> view;
  std::unique_ptr<OfflineRewardModel> reward;
  std::optional<OfflineRewardReport> reward_report;
  std::unique_ptr<Agent> agent;
  std::function<UpdateStats(const ReplayBatch&)> update;
  Rng sample_rng;
  // ipl: the training pairs, the held-out pairs (absent when none is held out), their stream.
  std::unique_ptr<OfflinePairSampler> pairs, heldout_pairs;
  Rng pair_rng;
  std::string ipl_summary;
  // The uniform random policy's return (Start; recomputed on resume when needed).
  std::optional<double> random_return;
  CsvWriter eval_csv, train_csv, updates_csv, values_csv;
  std::map<std::string, double> update_sums;
  std::map<std::string, int64_t> update_counts;
  std::vector<std::string> update_columns;
  int64_t period_updates = 0;
};

namespace {

// The env and the learner of a config (no dataset); throws naming the key on a discrete task.
void BuildLearner(const OfflineConfig& config, StepLayout* layout, std::unique_ptr<Env>* env,
                  std::unique_ptr<Agent>* agent,
                  std::function<UpdateStats(const ReplayBatch&)>* update) {
  *env = MakeEnv(config.task);
  const EnvSpec& spec = (*env)->spec();
  if (!std::holds_alternative<Box>(spec.action)) {
    throw Error("config key 'task': offline methods need a continuous action space; task '" +
                config.task + "' is discrete");
  }
  *layout = StepLayout::FromSpec(spec);
  Rng init = Rng(static_cast<uint64_t>(config.seed)).Derive("init");
  IqlConfig iql = config.iql;
  if (iql.schedule_steps == 0) iql.schedule_steps = config.train.steps;
  if (config.method == "ipl") {
    // IQL's networks from "init"; the trainer sets the update once the pair sampler exists.
    auto a = std::make_unique<IplAgent>(*layout, iql, config.ipl, init);
    *update = [](const ReplayBatch&) -> UpdateStats {
      throw Error("ipl: the update needs the trainer's labelled pairs");
    };
    *agent = std::move(a);
  } else if (config.method == "iql" || config.method == "mr" || config.method == "pt" ||
             config.method == "lstm") {
    auto a = std::make_unique<IqlAgent>(*layout, iql, init);
    IqlAgent* p = a.get();
    *update = [p](const ReplayBatch& b) { return p->Update(b); };
    *agent = std::move(a);
  } else if (config.method == "seer") {
    // The backbone from "init" as IQL's (η = 0 is mr's run bit for bit), Q_ξ from its own stream.
    Rng q_xi = Rng(static_cast<uint64_t>(config.seed)).Derive("q-xi-init");
    auto a = std::make_unique<OfflineSeerAgent>(*layout, iql, config.offline_seer, init, q_xi);
    OfflineSeerAgent* p = a.get();
    *update = [p](const ReplayBatch& b) { return p->Update(b); };
    *agent = std::move(a);
  } else if (config.method == "td3bc") {
    auto a = std::make_unique<Td3BcAgent>(*layout, config.td3bc, init);
    Td3BcAgent* p = a.get();
    *update = [p](const ReplayBatch& b) { return p->Update(b); };
    *agent = std::move(a);
  } else {
    throw Error("config key 'method': unknown offline method '" + config.method +
                "' (iql, td3bc, mr, pt, lstm, seer, ipl)");
  }
}

OfflineEval EvaluatePolicy(Env& env, Agent& agent, const std::string& task, int episodes, Rng& rng,
                           EvalTrace* trace = nullptr) {
  const EvalResult r = Evaluate(env, agent, episodes, rng, trace);
  return OfflineEval{r.mean_return, r.success_rate, D4rlScore(task, r.mean_return)};
}

// The uniform random policy on the run's held-out episodes (random_baseline.csv's return and
// the own normalisation's G_random): deterministic in the seed.
OfflineEval RandomBaseline(const OfflineConfig& config, Env& env) {
  auto random = MakeAgent("random", env.spec());
  Rng rng = Rng(static_cast<uint64_t>(config.seed)).Derive("random-baseline");
  return EvaluatePolicy(env, *random, config.task, config.train.eval_episodes, rng);
}

// 100 (G − G_random) / (G_expert − G_random); NaN without an expert return.
double OwnScore(const OfflineConfig& config, double random_return, double episode_return) {
  const double expert = config.score.expert_return;
  if (expert == 0 || expert == random_return) return NAN;
  return 100.0 * (episode_return - random_return) / (expert - random_return);
}

std::vector<std::string> EvalColumns(const OfflineConfig& config) {
  std::vector<std::string> c = kEvalColumns;
  if (config.score.expert_return != 0) c.push_back("own_score");
  return c;
}

}  // namespace

OfflineTrainer::OfflineTrainer(OfflineConfig config)
    : config_(std::move(config)), parts_(std::make_unique<Parts>()) {
  Parts& p = *parts_;
  CheckLabelsKey(config_);
  BuildLearner(config_, &p.layout, &p.eval_env, &p.agent, &p.update);
  // The dataset: read and checked (layout, dtypes, finite values), then of this task's sizes.
  const std::string& file = config_.dataset;
  if (file.empty()) throw Error("config key 'dataset': required (a D4RL-layout HDF5 file)");
  data::D4rlDataset d = data::ReadD4rl(file);
  data::ExpectDimensions(d, static_cast<int>(p.layout.obs_size),
                         static_cast<int>(p.layout.act_size), "dataset '" + file + "'",
                         config_.task);
  p.view = data::QLearningView(d);
  const auto read_labels = [&] {
    try {
      return data::ReadLabels(config_.labels, d, *p.view);
    } catch (const Error& e) {
      throw Error(std::string("config key 'labels': ") + e.what());
    }
  };
  if (config_.method == "ipl") {
    // No reward model: the dataset is prepared now, the labels are read per update.
    const data::OfflineLabels labels = read_labels();
    CheckBudget(config_, labels);
    PrepareData();
    PrepareIpl(labels);
  } else if (OfflineMethodUsesLabels(config_.method)) {
    // The labels: read and checked against this dataset (checksum, size, every segment); the
    // segments are copied out of the view now, the reward model is trained in Start.
    const data::OfflineLabels labels = read_labels();
    CheckBudget(config_, labels);
    const auto pairs = data::LastPairs(labels, config_.reward.queries);
    if (pairs.empty()) {
      throw Error("config key 'labels': " + config_.labels + " holds no labelled pair");
    }
    p.reward = std::make_unique<OfflineRewardModel>(
        *p.view, pairs, labels.segment, p.layout, config_.reward,
        static_cast<uint64_t>(config_.seed), SequenceConfigOf(config_));
  } else {
    PrepareData();
  }
  p.sample_rng = Rng(static_cast<uint64_t>(config_.seed)).Derive("sample");
}

void OfflineTrainer::PrepareData() {
  Parts& p = *parts_;
  SEER_CHECK(p.view.has_value()) << "the dataset is prepared once";
  try {
    p.data = std::make_unique<OfflineTransitions>(std::move(*p.view), Preprocessing(config_.data));
  } catch (const Error& e) {
    throw Error("dataset '" + config_.dataset + "': " + e.what());
  }
  p.view.reset();
  if (auto* td3bc = dynamic_cast<Td3BcAgent*>(p.agent.get());
      td3bc && config_.data.normalize_states) {
    td3bc->SetStateNormalization(p.data->state_mean(), p.data->state_denom());
  }
}

void OfflineTrainer::PrepareIpl(const data::OfflineLabels& labels) {
  // The pairs the reward models would train on: the file's last reward.queries, less the
  // pairs that HeldOutPairs holds out for the accuracy (the same split for every method).
  Parts& p = *parts_;
  const auto pairs = data::LastPairs(labels, config_.reward.queries);
  if (pairs.empty()) {
    throw Error("config key 'labels': " + config_.labels + " holds no labelled pair");
  }
  const auto held = HeldOutPairs(static_cast<int64_t>(pairs.size()), config_.reward.heldout,
                                 static_cast<uint64_t>(config_.seed));
  std::vector<data::OfflinePair> train, heldout;
  int64_t equal = 0;
  for (size_t i = 0; i < pairs.size(); ++i) {
    (held[i] ? heldout : train).push_back(pairs[i]);
    equal += pairs[i].label == Label::kEqual;
  }
  p.pairs = std::make_unique<OfflinePairSampler>(std::move(train), labels.segment,
                                                 config_.ipl.feedback_steps);
  if (!heldout.empty()) {
    p.heldout_pairs =
        std::make_unique<OfflinePairSampler>(std::move(heldout), labels.segment, labels.segment);
  }
  p.pair_rng = Rng(static_cast<uint64_t>(config_.seed)).Derive("ipl-pairs");
  auto* agent = static_cast<IplAgent*>(p.agent.get());
  p.update = [agent, &p, P = config_.ipl.feedback_pairs](const ReplayBatch& batch) {
    return agent->Update(p.pairs->Sample(*p.data, P, p.pair_rng), batch);
  };
  char buf[300];
  std::snprintf(buf, sizeof(buf),
                "ipl: %zu labelled pairs (%ld equal), %ld for training, %ld held out for the "
                "accuracy; per update %ld pairs, windows of %ld of their %ld steps",
                pairs.size(), equal, p.pairs->size(),
                p.heldout_pairs ? p.heldout_pairs->size() : int64_t{0}, config_.ipl.feedback_pairs,
                config_.ipl.feedback_steps, labels.segment);
  p.ipl_summary = buf;
}

void OfflineTrainer::TrainRewardModel() {
  Parts& p = *parts_;
  if (const SequenceRewardConfig* sc = SequenceConfigOf(config_)) {
    const std::string rule =
        sc->keep == "last" ? std::to_string(sc->max_epochs) + " epochs, the last one kept"
                           : "at most " + std::to_string(sc->max_epochs) +
                                 " epochs, early stopping after " + std::to_string(sc->patience) +
                                 " without a better held-out loss; the best one kept";
    Say("training the reward model on " + config_.labels + " (" + config_.method + ", " + rule +
        ")");
  } else {
    Say("training the reward model on " + config_.labels + " (" +
        std::to_string(config_.reward.members) + " members, at most " +
        std::to_string(config_.reward.epochs) + " epochs)");
  }
  std::vector<float> rhat;
  const OfflineRewardReport report = p.reward->Train(*p.view, &rhat);
  p.reward_report = report;
  WriteFileAtomic(run_dir_->File("reward_model.csv"), report.Csv());
  Say(report.Line());
  // Every transition relabelled with the ensemble mean, then the method's preparation.
  SetViewRewards(*p.view, rhat);
  PrepareData();
  // A checkpoint before the first update: a resume never trains the reward model again.
  SaveCheckpoint();
}

OfflineTrainer::~OfflineTrainer() = default;

void OfflineTrainer::Start(RunDir run_dir, const std::string& resolved_yaml) {
  run_dir_.emplace(std::move(run_dir));
  WriteFileAtomic(run_dir_->File("config.yaml"), resolved_yaml);
  OpenMetrics(std::nullopt);
  // The floor a learner must clear: a uniform random policy on the same held-out episodes.
  Parts& p = *parts_;
  const OfflineEval r = RandomBaseline(config_, *p.eval_env);
  p.random_return = r.mean_return;
  WriteFileAtomic(run_dir_->File(kRandomBaselineFile),
                  "episodes,true_episode_reward,d4rl_score,success_rate\n" +
                      std::to_string(config_.train.eval_episodes) + "," + CsvNumber(r.mean_return) +
                      "," + CsvNumber(r.d4rl_score) + "," + CsvNumber(r.success_rate) + "\n");
  char buf[200];
  std::snprintf(buf, sizeof(buf),
                "a uniform random policy on the %d held-out episodes: return %.3f, D4RL score %.2f",
                config_.train.eval_episodes, r.mean_return, r.d4rl_score);
  Say(buf);
  if (!p.ipl_summary.empty()) Say(p.ipl_summary);
  if (p.reward && !p.data) TrainRewardModel();
}

void OfflineTrainer::OpenMetrics(std::optional<int64_t> keep_through_step) {
  parts_->eval_csv.Open(run_dir_->File("eval.csv"), EvalColumns(config_), keep_through_step);
  parts_->train_csv.Open(run_dir_->File("train.csv"), kTrainColumns, keep_through_step);
  // (A run resumed from before values.csv existed starts a new one.)
  const bool values_exist = fs::exists(run_dir_->File("values.csv"));
  parts_->values_csv.Open(run_dir_->File("values.csv"), kValueColumns,
                          values_exist ? keep_through_step : std::nullopt);
}

void OfflineTrainer::Say(const std::string& line) {
  if (Progress::IsTerminal(stdout)) std::fputs("\r\033[2K", stdout);
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
  if (run_dir_) run_dir_->Log(line);
}

void OfflineTrainer::EvaluateNow() {
  Parts& p = *parts_;
  Rng rng = OfflineEvalRng(config_.seed, step_);
  EvalTrace trace;
  OfflineEval e =
      EvaluatePolicy(*p.eval_env, *p.agent, config_.task, config_.train.eval_episodes, rng, &trace);
  ValueAccuracy(trace);
  std::vector<double> row = {static_cast<double>(step_), e.mean_return, e.d4rl_score,
                             e.success_rate};
  if (config_.score.expert_return != 0) {
    if (!p.random_return) p.random_return = RandomBaseline(config_, *p.eval_env).mean_return;
    e.own_score = OwnScore(config_, *p.random_return, e.mean_return);
    row.push_back(e.own_score);
  }
  last_eval_ = e;
  p.eval_csv.Write(row);
  const double samples = static_cast<double>(step_) * static_cast<double>(config_.train.batch);
  p.train_csv.Write({static_cast<double>(step_), samples, samples / p.data->size()});
  char buf[240];
  std::snprintf(buf, sizeof(buf),
                "eval step %ld: return %.3f, D4RL score %.2f, success %.2f (%d held-out episodes)",
                step_, e.mean_return, e.d4rl_score, e.success_rate, config_.train.eval_episodes);
  std::string line = buf;
  if (!std::isnan(e.own_score)) {
    std::snprintf(buf, sizeof(buf), "; own score %.2f", e.own_score);
    line += buf;
  }
  Say(line);
}

std::vector<int64_t> OfflineValueStates(const std::vector<uint8_t>& episode_end,
                                        const std::vector<uint8_t>& terminated, int64_t tail) {
  SEER_CHECK(episode_end.size() == terminated.size()) << "one flag of each kind per step";
  std::vector<int64_t> keep;
  int64_t begin = 0;
  const auto n = static_cast<int64_t>(episode_end.size());
  for (int64_t t = 0; t < n; ++t) {
    if (!episode_end[t] && t + 1 < n) continue;
    // [begin, t]: one episode (an unfinished last one counts as cut).
    const int64_t end = terminated[t] && episode_end[t] ? t + 1 : t + 1 - tail;
    for (int64_t i = begin; i < end; ++i) keep.push_back(i);
    begin = t + 1;
  }
  return keep;
}

void OfflineTrainer::ValueAccuracy(const EvalTrace& trace) {
  // OfflineValueStates' comment has the definition. The evaluation episodes become a view
  // (one trajectory per episode: a gap in the source rows between them), so the reward models
  // relabel them as they relabelled the dataset.
  Parts& p = *parts_;
  const int64_t n = static_cast<int64_t>(trace.reward.size());
  const int od = static_cast<int>(p.layout.obs_size), ad = static_cast<int>(p.layout.act_size);
  SEER_CHECK(p.layout.obs_bytes() == od * static_cast<int64_t>(sizeof(float)))
      << "offline tasks have float32 vector observations";
  data::TransitionStore ep;
  ep.size = n;
  ep.obs_dim = od;
  ep.act_dim = ad;
  ep.values.resize(static_cast<size_t>(n) * ep.stride());
  ep.source_row.resize(n);
  const auto* obs = reinterpret_cast<const float*>(trace.obs.data());
  const auto* final_obs = reinterpret_cast<const float*>(trace.final_obs.data());
  int64_t episode = 0, terminated = 0;
  std::vector<int64_t> ends;  // one past each episode's last step
  for (int64_t t = 0; t < n; ++t) {
    float* row = ep.values.data() + t * ep.stride();
    std::copy_n(obs + t * od, od, row);
    std::copy_n(trace.action_values.data() + t * ad, ad, row + ep.action_offset());
    row[ep.reward_offset()] = trace.reward[t];
    const float* next = trace.episode_end[t] ? final_obs + episode * od : obs + (t + 1) * od;
    std::copy_n(next, od, row + ep.next_observation_offset());
    row[ep.done_offset()] = trace.terminated[t] ? 1.0f : 0.0f;
    ep.source_row[t] = t + episode;
    if (trace.episode_end[t]) {
      ++episode;
      ends.push_back(t + 1);
      terminated += trace.terminated[t];
    }
  }

  torch::NoGradGuard no_grad;
  const auto table = torch::from_blob(ep.values.data(), {n, ep.stride()}, torch::kFloat32);
  const auto s = table.narrow(1, 0, od);
  const auto a = table.narrow(1, ep.action_offset(), ad);
  // The reward the critic learns on.
  std::vector<float> r(n);
  if (auto* ipl = dynamic_cast<IplAgent*>(p.agent.get())) {
    const auto implied = ipl->ImpliedReward(s, a, table.narrow(1, ep.next_observation_offset(), od),
                                            1.0f - table.select(1, ep.done_offset()));
    std::copy_n(implied.contiguous().data_ptr<float>(), n, r.data());
  } else {
    if (p.reward) {
      r = p.reward->Predict(ep);
    } else {
      r = trace.reward;
    }
    for (float& x : r) x = p.data->PreparedReward(x);
  }
  const double gamma = config_.method == "td3bc" ? config_.td3bc.gamma : config_.iql.gamma;
  const auto g = SoftMonteCarloReturns(r, std::vector<double>(n, 0.0), ends, gamma, 0.0);
  const std::vector<int64_t> keep =
      OfflineValueStates(trace.episode_end, trace.terminated, config_.train.value_tail);
  const double m = static_cast<double>(keep.size());
  double mc = NAN, q_theta = NAN, q_xi = NAN;
  if (!keep.empty()) {
    const auto index = torch::tensor(keep);
    const auto ks = s.index_select(0, index), ka = a.index_select(0, index);
    torch::Tensor q, qx;
    if (auto* seer = dynamic_cast<OfflineSeerAgent*>(p.agent.get())) {
      q = seer->QTheta(ks, ka);
      qx = seer->QXi(ks, ka);
    } else if (auto* td3bc = dynamic_cast<Td3BcAgent*>(p.agent.get())) {
      q = td3bc->Q(ks, ka);
    } else {
      q = static_cast<IqlAgent*>(p.agent.get())->Q(ks, ka);
    }
    mc = 0;
    for (const int64_t t : keep) mc += g[t];
    mc /= m;
    q_theta = q.mean().item<double>();
    if (qx.defined()) q_xi = qx.mean().item<double>();
  }
  const auto bias = [](double q, double g) { return g != 0 ? (q - g) / std::fabs(g) : NAN; };
  p.values_csv.Write({static_cast<double>(step_), m, static_cast<double>(terminated), mc, q_theta,
                      bias(q_theta, mc), q_xi, bias(q_xi, mc)});
}

void OfflineTrainer::WriteUpdateStats() {
  // Means of the update statistics since the last evaluation.
  Parts& p = *parts_;
  if (p.period_updates == 0) return;
  if (p.heldout_pairs) {
    // ipl: the preference accuracy of the implied reward on the held-out pairs' whole segments.
    auto* agent = static_cast<IplAgent*>(p.agent.get());
    const PreferenceBatch all = p.heldout_pairs->All(*p.data);
    const double accuracy = IplAccuracy(agent->PairLogits(all), all.label);
    if (!std::isnan(accuracy)) {  // NaN: every held-out label is equal
      p.update_sums["heldout_accuracy"] = accuracy;
      p.update_counts["heldout_accuracy"] = 1;
    }
  }
  if (p.update_columns.empty()) {
    std::set<std::string> keys;
    for (const auto& kv : p.update_sums) keys.insert(kv.first);
    if (config_.method == "td3bc") keys.insert({"actor_loss", "lambda", "bc_mse"});
    p.update_columns = {"step", "updates"};
    p.update_columns.insert(p.update_columns.end(), keys.begin(), keys.end());
    const bool exists = fs::exists(run_dir_->File("updates.csv"));
    p.updates_csv.Open(run_dir_->File("updates.csv"), p.update_columns,
                       exists && resumed_at_ ? resumed_at_ : std::nullopt);
  }
  std::vector<double> row = {static_cast<double>(step_), static_cast<double>(p.period_updates)};
  for (size_t i = 2; i < p.update_columns.size(); ++i) {
    const auto it = p.update_sums.find(p.update_columns[i]);
    row.push_back(it == p.update_sums.end() ? NAN : it->second / p.update_counts.at(it->first));
  }
  p.updates_csv.Write(row);
  p.update_sums.clear();
  p.update_counts.clear();
  p.period_updates = 0;
}

void OfflineTrainer::SaveCheckpoint() {
  const Parts& p = *parts_;
  ArchiveWriter a;
  a.PutText("config.yaml", ReadTextFile(run_dir_->File("config.yaml")));
  ByteWriter w;
  w.Put(step_);
  w.Put<uint8_t>(last_eval_.has_value());
  const OfflineEval e = last_eval_.value_or(OfflineEval{});
  w.Put(e.mean_return);
  w.Put(e.success_rate);
  w.Put(e.d4rl_score);
  w.Put(p.sample_rng.state());
  w.Put(p.period_updates);
  w.Put<uint64_t>(p.update_sums.size());
  for (const auto& [k, v] : p.update_sums) {
    w.PutString(k);
    w.Put(v);
    w.Put(p.update_counts.at(k));
  }
  a.Put("offline", w.Take());
  ByteWriter d;
  d.Put(p.data->size());
  d.Put(p.data->fingerprint());
  a.Put("dataset", d.Take());
  p.agent->Save(a, "agent/");
  if (p.pairs) {
    ByteWriter q;
    q.Put(p.pair_rng.state());
    a.Put("ipl_pairs", q.Take());
  }
  if (p.reward) {
    a.Put("reward_model", p.reward->Save());
    a.Put("reward_report", p.reward_report.value().Serialize());
  }
  const std::string file = run_dir_->checkpoint_dir() + "/step_" + std::to_string(step_) + ".ckpt";
  a.Save(file);
  run_dir_->CommitCheckpoint(file, config_.train.checkpoint_keep);
}

void OfflineTrainer::LoadCheckpoint(const ArchiveReader& a) {
  Parts& p = *parts_;
  const std::string what = "checkpoint '" + a.path() + "'";
  ByteReader r(a.Get("offline"), what + " entry 'offline'");
  step_ = r.Get<int64_t>();
  const bool has_eval = r.Get<uint8_t>() != 0;
  OfflineEval e;
  e.mean_return = r.Get<double>();
  e.success_rate = r.Get<double>();
  e.d4rl_score = r.Get<double>();
  last_eval_ = has_eval ? std::optional<OfflineEval>(e) : std::nullopt;
  p.sample_rng.set_state(r.Get<Rng::State>());
  p.period_updates = r.Get<int64_t>();
  const auto n = r.Get<uint64_t>();
  p.update_sums.clear();
  p.update_counts.clear();
  for (uint64_t i = 0; i < n; ++i) {
    std::string k = r.GetString();
    p.update_sums[k] = r.Get<double>();
    p.update_counts[k] = r.Get<int64_t>();
  }
  r.ExpectEnd();
  if (p.pairs) {
    if (!a.Has("ipl_pairs")) {
      throw Error(what + ": no 'ipl_pairs' entry (the run was not trained with method 'ipl')");
    }
    ByteReader q(a.Get("ipl_pairs"), what + " entry 'ipl_pairs'");
    p.pair_rng.set_state(q.Get<Rng::State>());
    q.ExpectEnd();
  }
  if (p.reward) {
    // mr: the reward model the run trained, the dataset relabelled by it and prepared.
    if (!a.Has("reward_model") || !a.Has("reward_report")) {
      throw Error(what + ": no 'reward_model' entry (the run was not trained with method '" +
                  config_.method + "')");
    }
    p.reward->Load(a.Get("reward_model"));
    p.reward_report =
        OfflineRewardReport::Deserialize(a.Get("reward_report"), what + " entry 'reward_report'");
    if (p.view) {
      SetViewRewards(*p.view, p.reward->Predict(*p.view));
      PrepareData();
    }
  }
  if (p.data) {
    ByteReader d(a.Get("dataset"), what + " entry 'dataset'");
    const auto size = d.Get<int64_t>();
    const auto fingerprint = d.Get<uint64_t>();
    d.ExpectEnd();
    if (size != p.data->size() || fingerprint != p.data->fingerprint()) {
      throw Error("--resume: dataset '" + config_.dataset +
                  "' is not the one the run trained on (" + std::to_string(p.data->size()) +
                  " transitions, fingerprint " + std::to_string(p.data->fingerprint()) +
                  "; the checkpoint's: " + std::to_string(size) + ", " +
                  std::to_string(fingerprint) + ")");
    }
  }
  p.agent->Load(a, "agent/");
}

std::unique_ptr<OfflineTrainer> OfflineTrainer::Resume(RunDir run_dir,
                                                       std::optional<int64_t> new_steps,
                                                       const std::string& log_first) {
  OfflineConfig config = LoadOfflineConfig(run_dir.File("config.yaml"));
  const int64_t saved_steps = config.train.steps;
  if (new_steps) config.train.steps = *new_steps;
  // The newest intact checkpoint (the damaged ones before it are named and set aside), then
  // the trainer (it reads the dataset), then the checkpoint into it.
  RunDir::IntactCheckpoint found = run_dir.OpenNewestIntactCheckpoint();
  if (!log_first.empty()) run_dir.Log(log_first);
  const ArchiveReader* archive = &found.archive;
  const auto& tried = found.skipped;
  auto t = std::make_unique<OfflineTrainer>(config);
  t->run_dir_.emplace(std::move(run_dir));
  for (const auto& line : tried) t->Say("skipped checkpoint " + line);
  t->LoadCheckpoint(*archive);
  if (config.train.steps < t->step_) {
    throw Error("config key 'train.steps': " + std::to_string(config.train.steps) +
                " is below the checkpoint's step " + std::to_string(t->step_));
  }
  if (config.train.steps != saved_steps) {
    // Everything loaded: config.yaml now records the extended budget (the next checkpoint
    // carries it too).
    WriteFileAtomic(
        t->run_dir_->File("config.yaml"),
        WithTrainSteps(ReadTextFile(t->run_dir_->File("config.yaml")), config.train.steps));
    t->Say("train.steps " + std::to_string(saved_steps) + " -> " +
           std::to_string(config.train.steps) + " (config.yaml updated)");
  }
  t->OpenMetrics(t->step_);
  t->resumed_at_ = t->step_;
  t->Say("resumed from " + archive->path() + " at step " + std::to_string(t->step_));
  if (t->parts_->reward_report) t->Say("the run's " + t->parts_->reward_report->Line());
  if (!tried.empty()) t->run_dir_->CommitCheckpoint(archive->path(), config.train.checkpoint_keep);
  return t;
}

OfflineTrainer::Outcome OfflineTrainer::Run() {
  SEER_CHECK(run_dir_.has_value()) << "OfflineTrainer::Run before Start";
  Parts& p = *parts_;
  const int64_t total = config_.train.steps;
  Progress progress(total, step_, stdout, Progress::IsTerminal(stdout),
                    config_.train.progress_seconds);
  const auto start = std::chrono::steady_clock::now();
  const int64_t start_step = step_;
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "train %s offline with %s (dataset %s): steps %ld..%ld (updates), batch %ld, seed "
                "%ld; %ld transitions in %ld trajectories, returns %.3f..%.3f, reward factor %.6g",
                config_.task.c_str(), config_.method.c_str(), config_.dataset.c_str(), step_, total,
                config_.train.batch, config_.seed, p.data->size(), p.data->trajectories(),
                p.data->return_min(), p.data->return_max(), p.data->reward_factor());
  Say(buf);
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  while (step_ < total) {
    if (StopSignal().load() != 0 || (stop_at_step_ && step_ >= *stop_at_step_)) {
      progress.Finish();
      SaveCheckpoint();
      Say("stopped at step " + std::to_string(step_) + " after " + FormatDuration(elapsed()) +
          "; checkpoint written; continue with: seer offline --resume " + run_dir_->path());
      return Outcome::kInterrupted;
    }
    const ReplayBatch batch = p.data->Sample(config_.train.batch, p.sample_rng);
    for (const auto& [k, v] : p.update(batch)) {
      if (!std::isfinite(v)) {
        progress.Finish();
        throw Error("update " + std::to_string(step_ + 1) + ": '" + k + "' is " + CsvNumber(v) +
                    "; the last good checkpoint is kept in " + run_dir_->checkpoint_dir());
      }
      p.update_sums[k] += v;
      ++p.update_counts[k];
    }
    ++p.period_updates;
    ++step_;
    if (step_ % config_.train.eval_every == 0 || step_ == total) {
      WriteUpdateStats();
      EvaluateNow();
      SaveCheckpoint();
    }
    progress.Update(
        step_, last_eval_ ? std::optional<double>(last_eval_->mean_return) : std::nullopt, 0, 0);
  }
  progress.Finish();
  const double wall = elapsed();
  try {
    PlotCurves(LoadRuns({run_dir_->path()}), PlotOptions{}, run_dir_->File("curves.png"));
    Say("wrote " + run_dir_->File("curves.png"));
  } catch (const Error& e) {
    Say(std::string("no plot: ") + e.what());
  }
  const OfflineEval e = last_eval_.value_or(OfflineEval{NAN, NAN, NAN});
  std::snprintf(buf, sizeof(buf),
                "finished %ld updates (%ld this session) in %s (%.0f updates/s); final evaluation "
                "return %.3f, D4RL score %.2f over %d held-out episodes; run directory %s",
                step_, step_ - start_step, FormatDuration(wall).c_str(),
                wall > 0 ? (step_ - start_step) / wall : 0.0, e.mean_return, e.d4rl_score,
                config_.train.eval_episodes, run_dir_->path().c_str());
  Say(buf);
  return Outcome::kFinished;
}

OfflineEvalReport EvaluateOfflineRun(const std::string& run_path, int episodes,
                                     const std::string& checkpoint) {
  const fs::path dir(run_path);
  const OfflineConfig config = LoadOfflineConfig((dir / "config.yaml").string());
  OfflineEvalReport report;
  if (!checkpoint.empty()) {
    report.checkpoint = checkpoint;
  } else {
    const auto latest = RunDir::Inspect(run_path).LatestCheckpoint();
    if (!latest) throw Error("'" + run_path + "': the run has no checkpoint yet");
    report.checkpoint = *latest;
  }
  const ArchiveReader a = ArchiveReader::Load(report.checkpoint);
  ByteReader r(a.Get("offline"), "checkpoint '" + report.checkpoint + "' entry 'offline'");
  report.step = r.Get<int64_t>();
  StepLayout layout;
  std::unique_ptr<Env> env;
  std::unique_ptr<Agent> agent;
  std::function<UpdateStats(const ReplayBatch&)> update;
  BuildLearner(config, &layout, &env, &agent, &update);
  agent->Load(a, "agent/");
  report.episodes = episodes > 0 ? episodes : config.train.eval_episodes;
  Rng rng = OfflineEvalRng(config.seed, report.step);
  report.eval = EvaluatePolicy(*env, *agent, config.task, report.episodes, rng);
  if (config.score.expert_return != 0) {
    report.eval.own_score =
        OwnScore(config, RandomBaseline(config, *env).mean_return, report.eval.mean_return);
  }
  return report;
}

}  // namespace seer
