#include "seer/train/run_config.h"

#include <algorithm>
#include <filesystem>

#include "seer/core/error.h"
#include "seer/core/fs.h"
#include "seer/core/strings.h"
#include "seer/envs/registry.h"
#include "seer/pref/teacher.h"

namespace fs = std::filesystem;

namespace seer {

void Bind(ConfigBinder& b, RunConfig& c) {
  b.Add("task", &c.task, "registered task (seer env list)").Choices(TaskNames());
  b.Add("method", &c.method, "method preset (configs/method/<method>.yaml)");
  b.Add("seed", &c.seed, "seed of every RNG of the run").Range(0, 9.0e15);
  b.Add("threads", &c.threads, "torch and OpenBLAS threads").Range(1, 256);
  b.Add("name", &c.name, "run name (empty: <date>-<time>_seed<seed>)");
  b.Add("runs_dir", &c.runs_dir, "root of run directories");
  b.Add("train.steps", &c.train.steps, "environment steps of the run").Range(1, 1.0e12);
  b.Add("train.seed_steps", &c.train.seed_steps, "random-action steps before learning")
      .Range(0, 1.0e12);
  b.Add("train.unsup_steps", &c.train.unsup_steps, "state-entropy pre-training steps")
      .Range(0, 1.0e12);
  b.Add("train.eval_every", &c.train.eval_every, "steps between evaluations").Range(1, 1.0e12);
  b.Add("train.eval_episodes", &c.train.eval_episodes, "held-out episodes per evaluation")
      .Range(1, 100000);
  b.Add("train.checkpoint_keep", &c.train.checkpoint_keep, "newest checkpoints kept")
      .Range(1, 1000);
  b.Add("train.progress_seconds", &c.train.progress_seconds,
        "seconds between progress lines when not on a terminal")
      .Range(0.1, 86400);
  b.Add("train.late_rewards", &c.train.late_rewards,
        "r-hat of new transitions in blocks when first needed (false: every step; same values)");
  b.Add("train.replay_capacity", &c.train.replay_capacity, "replay (and graph) capacity")
      .Range(1, 1.0e9);
  b.Add("train.value_states", &c.train.value_states,
        "continuous SAC: visited states per value-accuracy check (0: none)")
      .Range(0, 1.0e7);
  b.Add("train.value_tail", &c.train.value_tail,
        "last steps of an episode not counted in the value check")
      .Range(0, 1.0e9);
  b.Add("train.actor_every", &c.train.actor_every,
        "steps between saves of the agent to actors/ (0: none; seer dataset make)")
      .Range(0, 1.0e12);
  b.Add("agent.kind", &c.agent.kind, "agent that acts")
      .Choices({"random", "dqn", "sac_discrete", "sac", "td3"});
  b.Add("agent.lr", &c.agent.lr, "Adam learning rate").Range(1e-8, 1);
  b.Add("agent.gamma", &c.agent.gamma, "discount").Range(0, 1);
  b.Add("agent.batch", &c.agent.batch, "minibatch size").Range(1, 1e6);
  b.Add("agent.update_every", &c.agent.update_every, "env steps per update").Range(1, 1e6);
  b.Add("agent.target_update_every", &c.agent.target_update_every, "hard target period (steps)")
      .Range(1, 1e9);
  b.Add("agent.eps_start", &c.agent.eps_start, "DQN epsilon at start").Range(0, 1);
  b.Add("agent.eps_end", &c.agent.eps_end, "DQN epsilon at the end").Range(0, 1);
  b.Add("agent.eps_fraction", &c.agent.eps_fraction, "DQN share of the run to decay epsilon")
      .Range(0, 1);
  b.Add("agent.td_loss", &c.agent.td_loss, "DQN TD loss").Choices({"squared", "huber"});
  b.Add("agent.init_temperature", &c.agent.init_temperature, "SAC-discrete initial alpha")
      .Range(1e-6, 100);
  b.Add("agent.target_entropy_scale", &c.agent.target_entropy_scale,
        "SAC-discrete target entropy / log|A|").Range(0, 1);
  b.Add("agent.preset", &c.agent.preset, "continuous network preset").Choices({"cpu", "paper"});
  b.Add("agent.hidden", &c.agent.hidden, "continuous hidden width (0: preset)").Range(0, 1e6);
  b.Add("agent.sac_lr", &c.agent.sac_lr, "continuous learning rate (0: preset)").Range(0, 1);
  b.Add("pref.enabled", &c.pref.enabled, "learn the reward from preferences");
  b.Add("pref.budget", &c.pref.budget, "labels asked in total").Range(1, 1e9);
  b.Add("pref.sessions", &c.pref.sessions, "sessions the budget is spent in").Range(1, 1e6);
  b.Add("pref.feedback_every", &c.pref.feedback_every, "env steps between sessions")
      .Range(1, 1e12);
  b.Add("pref.segment", &c.pref.segment, "segment length H").Range(1, 100000);
  b.Add("pref.sampling", &c.pref.sampling, "query selection")
      .Choices({"uniform", "disagreement", "entropy"});
  b.Add("pref.first_uniform", &c.pref.first_uniform, "first session samples uniformly");
  b.Add("pref.label_smoothing", &c.pref.label_smoothing, "label smoothing lambda").Range(0, 0.5);
  b.Add("pref.reward_epochs", &c.pref.reward_epochs, "reward epochs per session").Range(1, 1e6);
  b.Add("pref.members", &c.pref.members, "reward ensemble size").Range(1, 100);
  b.Add("pref.reward_lr", &c.pref.reward_lr, "reward model learning rate").Range(1e-8, 1);
  std::vector<std::string> teachers = TeacherPresetNames();
  teachers.push_back("human");
  b.Add("pref.teacher", &c.pref.teacher, "scripted teacher, or human (seer label serve RUN_DIR)")
      .Choices(teachers);
  b.Add("pref.human_timeout", &c.pref.human_timeout,
        "human: seconds a session stays open (0: no limit)")
      .Range(0, 1e9);
  b.Add("pref.human_gold_rate", &c.pref.human_gold_rate,
        "human: share of a session's pairs repeating an earlier answered pair")
      .Range(0, 0.5);
  b.Add("pref.human_keep_stepping", &c.pref.human_keep_stepping,
        "human: keep acting and updating while a session is open");
  b.Add("pref.human_frame_size", &c.pref.human_frame_size,
        "human: clip frame size (0: image tasks as they are, else 128)")
      .Range(0, 4096);
  b.Add("pref.human_instruction", &c.pref.human_instruction,
        "human: the task as the labeller reads it (seer label serve shows it)");
  b.Add("pref.ties", &c.pref.ties, "label of exactly tied returns (B-Pref: first)")
      .Choices({"equal", "first"});
  b.Add("pref.reset_critic", &c.pref.reset_critic, "reset the critic after the first session");
  b.Add("pref.reset_updates", &c.pref.reset_updates, "updates after the reset").Range(0, 1e6);
  b.Add("pref.heldout_pairs", &c.pref.heldout_pairs, "held-out oracle pairs per session")
      .Range(0, 1e6);
  b.Add("pref.shuffle_labels", &c.pref.shuffle_labels,
        "negative control: permute each session's labels");
  b.Add("seer.graph", &c.seer.graph, "build the graph memory Q-hat");
  b.Add("seer.eta", &c.seer.eta, "KL regularizer weight eta").Range(0, 1e6);
  b.Add("seer.temperature", &c.seer.temperature, "softmax temperature").Range(1e-6, 1e6);
  b.Add("seer.reverse_kl", &c.seer.reverse_kl, "KL(pi_hat || pi) instead of KL(pi || pi_hat)");
  b.Add("seer.update_batch", &c.seer.update_batch, "graph updates per episode end")
      .Range(0, 1e9);
  b.Add("seer.q_xi", &c.seer.q_xi, "continuous: learn the conservative critic Q_xi");
  b.Add("seer.beta", &c.seer.beta, "continuous: beta of T^beta").Range(1e-6, 1e6);
  b.Add("seer.tau_reg", &c.seer.tau_reg, "continuous: temperature of pi_hat").Range(1e-6, 1e6);
  b.Add("seer.tau_reg_alpha", &c.seer.tau_reg_alpha,
        "continuous SAC: pi_hat temperature alpha and the KL weighted by alpha");
  b.Add("surf.enabled", &c.surf.enabled, "SURF: pseudo-labels and temporal cropping");
  b.Add("surf.threshold", &c.surf.threshold, "SURF: pseudo-label confidence tau_u").Range(0.5, 1);
  b.Add("surf.lambda_u", &c.surf.lambda_u, "SURF: unlabelled loss weight").Range(0, 1e6);
  b.Add("surf.mu", &c.surf.mu, "SURF: unlabelled pairs per labelled pair in a batch")
      .Range(1, 1e4);
  b.Add("surf.inv_label_ratio", &c.surf.inv_label_ratio,
        "SURF: unlabelled pairs drawn per query").Range(0, 1e6);
  b.Add("surf.window", &c.surf.window, "SURF: extra steps stored on each side of a segment")
      .Range(0, 1e5);
  b.Add("surf.crop", &c.surf.crop, "SURF: +- jitter of the crop length").Range(0, 1e5);
  b.Add("surf.fixed_iterations", &c.surf.fixed_iterations,
        "SURF: ceil(reward_epochs * labels / 128) steps, no early stop (false: PEBBLE's epochs)");
  b.Add("surf.unlabeled_capacity", &c.surf.unlabeled_capacity, "SURF: unlabelled pairs kept")
      .Range(1, 1e9);
  b.Add("mrn.enabled", &c.mrn.enabled, "MRN: bi-level reward update through a virtual critic");
  b.Add("mrn.meta_steps", &c.mrn.meta_steps, "MRN: env steps between meta steps").Range(1, 1e12);
  b.Add("mrn.outer_weight", &c.mrn.outer_weight, "MRN: weight of the outer loss").Range(0, 1e6);
}

std::vector<std::string> MethodPresets(const std::string& config_dir) {
  std::vector<std::string> names;
  for (const fs::path& dir : {fs::path(config_dir) / "method",
                             fs::path(config_dir) / "method" / "continuous"}) {
    const auto stems = YamlStems(dir.string());
    names.insert(names.end(), stems.begin(), stems.end());
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

RunConfig ComposeRunConfig(const std::string& config_dir, const std::vector<std::string>& overrides,
                           std::string* resolved_yaml, std::string* described) {
  RunConfig c;
  ConfigBinder b;
  Bind(b, c);
  // The group choices come first: they select which presets load before the overrides.
  for (const auto& arg : overrides) {
    auto [k, v] = SplitOverride(arg);
    if (k == "task" || k == "method") b.Set(k, v, "command line");
  }
  const std::string task = c.task, method = c.method;
  const fs::path task_file = fs::path(config_dir) / "task" / (task + ".yaml");
  fs::path method_file = fs::path(config_dir) / "method" / (method + ".yaml");
  // Continuous tasks have their own versions of the methods (SAC instead of DQN, Q_ξ, ...).
  const bool continuous = std::holds_alternative<Box>(MakeEnv(task)->spec().action);
  const fs::path continuous_file =
      fs::path(config_dir) / "method" / "continuous" / (method + ".yaml");
  if (continuous && fs::exists(continuous_file)) method_file = continuous_file;
  if (!fs::exists(method_file)) {
    const auto presets = MethodPresets(config_dir);
    throw Error("config key 'method': no preset '" + method + "' in " +
                (fs::path(config_dir) / "method").string() + " (did you mean '" +
                NearestMatch(method, presets) + "'?); presets: " + Join(presets));
  }
  if (fs::exists(task_file)) b.ApplyYamlFile(task_file.string());
  b.ApplyYamlFile(method_file.string());
  for (const auto& arg : overrides) b.ApplyOverride(arg);
  if (c.task != task || c.method != method) {
    throw Error("presets may not change 'task' or 'method'; choose them on the command line");
  }
  if (resolved_yaml) *resolved_yaml = b.ToYaml();
  if (described) *described = b.Describe();
  return c;
}

RunConfig LoadResolvedConfig(const std::string& path) {
  RunConfig c;
  ConfigBinder b;
  Bind(b, c);
  b.ApplyYamlFile(path);
  return c;
}

RunConfig ParseResolvedConfig(const std::string& yaml, const std::string& what) {
  RunConfig c;
  ConfigBinder b;
  Bind(b, c);
  b.ApplyYamlText(yaml, what);
  return c;
}

}  // namespace seer
