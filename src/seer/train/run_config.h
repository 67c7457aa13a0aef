// The configuration of one `seer train` run, and how it is composed.
//
// Composition (Hydra's order): the defaults below → configs/task/<task>.yaml (if present) →
// configs/method/<method>.yaml → `key=value` overrides from the command line, in order.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "seer/core/config.h"
#include "seer/pref/surf.h"

namespace seer {

struct TrainSchedule {
  int64_t steps = 20000;          // environment steps of the whole run
  int64_t seed_steps = 1000;      // uniformly random actions first, no updates (PEBBLE: 1000)
  int64_t unsup_steps = 0;        // then updates on the kNN state-entropy reward (PEBBLE; B-Pref's
                                  // DMC scripts: 9000; the paper's discrete table lists none)
  int64_t eval_every = 10000;     // steps between evaluations (paper: 10k)
  int eval_episodes = 10;         // held-out episodes per evaluation (paper: 10)
  int checkpoint_keep = 2;        // newest checkpoints kept in checkpoints/
  double progress_seconds = 30;   // seconds between plain progress lines when not on a terminal
  bool late_rewards = true;       // r̂ of new transitions computed in blocks when first needed
                                  // (false: at every step; the same values, issue 17)
  int64_t replay_capacity = 1000000;  // transitions kept (paper: 1e6); the graph holds the same
  int64_t value_states = 10000;   // continuous SAC: visited states per value-accuracy check at
                                  // each evaluation (paper's value figure: 10,000); 0 = none
  int64_t value_tail = 500;       // last steps of each such episode left out, so the Monte-Carlo
                                  // return's cut-off tail weighs at most γ^500 (0.7% at 0.99)
  int64_t actor_every = 0;        // save the agent to actors/step_<N>.ckpt at step 0 and every
                                  // this many steps (seer dataset make; 0: never)
};

struct AgentConfig {
  std::string kind = "random";    // random | dqn | sac_discrete | sac | td3
  double lr = 1e-4;               // Adam learning rate (paper: 1e-4)
  double gamma = 0.99;            // discount γ
  int64_t batch = 256;            // minibatch (paper: 256)
  int64_t update_every = 4;       // environment steps per gradient update (paper: 4)
  int64_t target_update_every = 8000;  // hard target update period, env steps (paper: 8000)
  double eps_start = 1.0;         // DQN ε-greedy start
  double eps_end = 0.01;          // DQN ε-greedy end
  double eps_fraction = 0.5;      // DQN: share of the run over which ε decays
  std::string td_loss = "squared";  // DQN TD loss: squared (paper) | huber (CEER)
  double init_temperature = 0.2;  // SAC-discrete initial α (paper: 0.2)
  double target_entropy_scale = 0.98;  // SAC-discrete target entropy = scale · log|A|
  std::string preset = "cpu";     // continuous SAC/TD3 networks: cpu (256×2) | paper (1024×2)
  int64_t hidden = 0;             // continuous: hidden width (0: the preset's)
  double sac_lr = 0.0;            // continuous: actor/critic learning rate (0: the preset's)
};

// Preference learning (PEBBLE / SEER): budget, schedule, teacher, reward model.
struct PrefConfig {
  bool enabled = false;           // learn the reward from preferences (else the true reward)
  int64_t budget = 300;           // preference labels asked in total (max_feedback)
  int sessions = 10;              // the budget is spent in sessions of budget / sessions queries
  int64_t feedback_every = 2000;  // env steps between sessions (paper, discrete: 2000)
  int64_t segment = 50;           // segment length H (paper: 50)
  std::string sampling = "disagreement";  // query selection after the first session
  bool first_uniform = true;      // the first session samples uniformly (PEBBLE)
  double label_smoothing = 0.0;   // λ (SEER: 0.05)
  int reward_epochs = 200;        // reward_update: epochs per session (paper: 200)
  int members = 3;                // reward ensemble size
  double reward_lr = 3e-4;        // reward model Adam learning rate
  std::string teacher = "oracle"; // scripted teacher preset, or human (the label store)
  // pref.teacher=human (docs/human.md): a person answers at `seer label serve RUN_DIR`.
  double human_timeout = 900;     // seconds a session stays open; its unanswered pairs are then
                                  // withdrawn (not counted); 0: no limit
  double human_gold_rate = 0.1;   // share of a session's pairs that repeat an earlier answered
                                  // pair (consistency only, never trained on)
  bool human_keep_stepping = false;  // act and update on the current reward while a session is
                                     // open (false: the agent waits, as with a script)
  int human_frame_size = 0;       // clip frame width = height (0: image tasks as they are, else 128)
  std::string human_instruction;  // what the labeller is asked for, shown by `seer label serve`
                                  // (its --instruction wins); "": none (task presets set it)
  std::string ties = "equal";     // label of exactly equal returns: equal | first (B-Pref)
  bool reset_critic = true;       // PEBBLE's critic reset after the first session
  int reset_updates = 100;        // updates right after the reset (PEBBLE: 100)
  int heldout_pairs = 200;        // oracle-labelled pairs drawn per session for held-out accuracy
  bool shuffle_labels = false;    // negative control: each session's labels permuted at random
};

// SEER's conservative estimate and regularizer (discrete: the graph memory Q̂).
struct SeerConfig {
  bool graph = false;             // build the graph memory Q̂ from the replay transitions
  double eta = 6.0;               // η, weight of KL(π ‖ π̂) (paper: 6); 0 disables the term
  double temperature = 1.0;       // softmax temperature of π and π̂
  bool reverse_kl = false;        // KL(π̂ ‖ π) (CEER's direction)
  int64_t update_batch = 32;      // graph vertex updates per episode end (paper: 32)
  bool q_xi = false;              // continuous: learn the conservative critic Q_ξ, V_ξ
  double beta = 6.0;              // continuous: β of T^β (paper: 6)
  double tau_reg = 1.0;           // continuous: π̂ ∝ exp(Q_ξ / τ_reg) (paper: 1)
  // Continuous SAC: π̂ ∝ exp(Q_ξ / α) and the KL weighted by α (SAC's units) instead of τ_reg;
  // not the paper's printed form (results/dmc/PLAN.md change 3). Default off.
  bool tau_reg_alpha = false;
};

// MRN's bi-level reward update (Liu et al. 2022; algorithms.md §b.4, §c.7; docs/algorithms/mrn.md).
struct MrnConfig {
  bool enabled = false;        // meta steps of the reward model through a virtual critic
  int64_t meta_steps = 5000;   // num_meta_steps: a meta step where step % meta_steps == 0 while
                               // the budget lasts (MRN default 5000; walker 1000; door 10000)
  double outer_weight = 0.1;   // weight of the outer loss CE(Q_1′) + CE(Q_2′) (MRN: 0.1); 0 takes
                               // no reward step (the reward, and so the run, is PEBBLE's)
};

struct RunConfig {
  std::string task = "sokoban-push-5x5-1";  // registered task (seer env list)
  std::string method = "seer";              // preset in configs/method/
  int64_t seed = 1;                         // seed of every RNG of the run
  int threads = 1;                          // torch + OpenBLAS threads
  std::string name;                         // run name; empty: <date>-<time>_seed<seed>
  std::string runs_dir = "runs";            // root of run directories
  TrainSchedule train;
  AgentConfig agent;
  PrefConfig pref;
  SeerConfig seer;
  SurfConfig surf;   // SURF (pref/surf.h; docs/algorithms/surf.md)
  MrnConfig mrn;
};

// Registers every field of `c` with `b`.
void Bind(ConfigBinder& b, RunConfig& c);

// Method presets available in `config_dir`/method (file stems, sorted); continuous tasks read
// `config_dir`/method/continuous/<method>.yaml when it exists.
std::vector<std::string> MethodPresets(const std::string& config_dir);

// Composes a RunConfig from presets and overrides (see the file comment). Throws seer::Error
// naming the key and its source on any bad value. `binder_out`, when given, receives the binder
// (for printing the resolved config with sources).
RunConfig ComposeRunConfig(const std::string& config_dir, const std::vector<std::string>& overrides,
                           std::string* resolved_yaml = nullptr,
                           std::string* described = nullptr);

// Reads a resolved config.yaml back (resume).
RunConfig LoadResolvedConfig(const std::string& path);
// The same from its text (an actor save's copy); `what` names it in errors.
RunConfig ParseResolvedConfig(const std::string& yaml, const std::string& what);

}  // namespace seer
