#include "seer/data/make.h"

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "seer/core/archive.h"
#include "seer/core/config.h"
#include "seer/core/error.h"
#include "seer/core/fs.h"
#include "seer/core/run_dir.h"
#include "seer/envs/mujoco/gym_mujoco.h"
#include "seer/envs/registry.h"
#include "seer/nn/runtime.h"
#include "seer/replay/replay_buffer.h"
#include "seer/rl/sac.h"
#include "seer/train/run_config.h"
#include "seer/train/trainer.h"

namespace seer::data {
namespace {

namespace fs = std::filesystem;
using Say = std::function<void(const std::string&)>;

std::string Str(int64_t v) { return std::to_string(v); }
std::string ActorPath(const std::string& run, int64_t step) {
  return run + "/actors/step_" + Str(step) + ".ckpt";
}

// The actor saves of a run, by step.
std::map<int64_t, std::string> ListSaves(const std::string& run) {
  std::map<int64_t, std::string> saves;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(run + "/actors", ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("step_", 0) != 0 || e.path().extension() != ".ckpt") continue;
    const std::string digits = name.substr(5, name.size() - 5 - 5);
    char* end = nullptr;
    const long long step = std::strtoll(digits.c_str(), &end, 10);
    if (!digits.empty() && *end == '\0') saves[step] = e.path().string();
  }
  return saves;
}

// The SAC agent the trainer builds for `cfg` (MakeRunAgent; MakeDataset has checked that
// agent.kind is sac), its weights to be loaded.
std::unique_ptr<SacAgent> MakeSac(const RunConfig& cfg, const EnvSpec& spec) {
  Rng init(0);
  std::unique_ptr<Agent> agent = MakeRunAgent(cfg, spec, init);
  SEER_CHECK(dynamic_cast<SacAgent*>(agent.get()) != nullptr)
      << "MakeSac: agent.kind " << cfg.agent.kind << " is not sac";
  return std::unique_ptr<SacAgent>(static_cast<SacAgent*>(agent.release()));
}

std::unique_ptr<SacAgent> LoadActor(const RunConfig& cfg, const EnvSpec& spec,
                                    const std::string& path) {
  auto sac = MakeSac(cfg, spec);
  sac->Load(ArchiveReader::Load(path), "agent/");
  return sac;
}

std::unique_ptr<GymMujocoEnv> MakeGymEnv(const std::string& task) {
  std::unique_ptr<Env> env = MakeEnv(task);
  auto* gym = dynamic_cast<GymMujocoEnv*>(env.get());
  if (gym == nullptr) {
    throw Error("task '" + task + "': seer dataset make needs a gym-MuJoCo task (gym-hopper, " +
                "gym-walker2d)");
  }
  env.release();
  return std::unique_ptr<GymMujocoEnv>(gym);
}

// Trains (resumes) a run until its final actor save exists.
void FinishRun(const std::string& run, const RunConfig& cfg, const Say& say) {
  if (fs::exists(ActorPath(run, cfg.train.steps))) return;
  say("run " + run + " has not finished (no " + ActorPath(run, cfg.train.steps) +
      "): resuming it from its newest checkpoint");
  auto trainer = Trainer::Resume(RunDir::Open(run), std::nullopt);
  if (trainer->Run() != Trainer::Outcome::kFinished) {
    throw Error("interrupted while training " + run +
                "; run the same seer dataset make command again to continue");
  }
  if (!fs::exists(ActorPath(run, cfg.train.steps))) {
    throw Error(run + ": finished without " + ActorPath(run, cfg.train.steps));
  }
}

// Mean return of every save on `episodes` held-out episodes, cached in actors/returns.csv
// ("step,mean_return,episodes"; rows of another episode count are recomputed).
std::map<int64_t, double> SaveReturns(const std::string& run, const RunConfig& cfg,
                                      const std::map<int64_t, std::string>& saves, int episodes,
                                      const Say& say) {
  const std::string cache = run + "/actors/returns.csv";
  std::map<int64_t, double> returns;
  {
    std::ifstream in(cache);
    std::string line;
    while (std::getline(in, line)) {
      long long step = 0, n = 0;
      double r = 0;
      if (std::sscanf(line.c_str(), "%lld,%lf,%lld", &step, &r, &n) == 3 && n == episodes &&
          saves.count(step)) {
        returns[step] = r;
      }
    }
  }
  auto env = MakeGymEnv(cfg.task);
  bool changed = false;
  for (const auto& [step, path] : saves) {
    if (returns.count(step)) continue;
    if (StopSignal().load() != 0) break;  // keep what is evaluated; stop below
    auto sac = LoadActor(cfg, env->spec(), path);
    Rng rng = Rng(static_cast<uint64_t>(cfg.seed)).Derive("dataset_eval@" + Str(step));
    returns[step] = Evaluate(*env, *sac, episodes, rng).mean_return;
    changed = true;
    char buf[160];
    std::snprintf(buf, sizeof(buf), "actor step %" PRId64 ": mean return %.3f (%d episodes)", step,
                  returns[step], episodes);
    say(buf);
  }
  if (changed) {
    std::string text = "step,mean_return,episodes\n";
    char buf[96];
    for (const auto& [step, r] : returns) {
      std::snprintf(buf, sizeof(buf), "%" PRId64 ",%.17g,%d\n", step, r, episodes);
      text += buf;
    }
    WriteFileAtomic(cache, text);
  }
  if (StopSignal().load() != 0) throw Error(run + ": interrupted while evaluating the actor saves");
  return returns;
}

MetadataEntry Text(const std::string& name, const std::string& text) {
  MetadataEntry m;
  m.name = name;
  m.kind = MetadataEntry::Kind::kString;
  m.text = text;
  return m;
}
MetadataEntry Integer(const std::string& name, int64_t v) {
  MetadataEntry m;
  m.name = name;
  m.kind = MetadataEntry::Kind::kInteger;
  m.ints = {v};
  return m;
}

// `rows` steps of the saved actor acting by sampling, episodes seeded from `rng`.
D4rlDataset Rollouts(const RunConfig& cfg, const std::string& actor, int64_t rows, Rng rng,
                     const Say& say) {
  auto env = MakeGymEnv(cfg.task);
  auto sac = LoadActor(cfg, env->spec(), actor);
  const mjModel* m = env->model();
  D4rlDataset d;
  d.rows = rows;
  const StepLayout layout = StepLayout::FromSpec(env->spec());
  d.obs_dim = static_cast<int>(layout.obs_size);
  d.act_dim = static_cast<int>(layout.act_size);
  d.nq = m->nq;
  d.nv = m->nv;
  d.observations.reserve(rows * d.obs_dim);
  d.next_observations.reserve(rows * d.obs_dim);
  d.actions.reserve(rows * d.act_dim);
  d.qpos.reserve(rows * d.nq);
  d.qvel.reserve(rows * d.nv);
  env->Seed(rng.Next());
  Rng act_rng = rng.Derive("act");
  const auto start = std::chrono::steady_clock::now();
  TimeStep ts;
  bool need_reset = true;
  for (int64_t r = 0; r < rows; ++r) {
    // Ctrl-C: nothing is written (the file is written whole at the end); the command starts
    // the rollouts again.
    if (r % 1000 == 0 && StopSignal().load() != 0) {
      throw Error("interrupted during the rollouts of " + actor + " at row " + Str(r));
    }
    if (need_reset) ts = env->Reset();
    need_reset = false;
    // s_t with the physics state that produced it, then a_t ~ π(·|s_t) and its log-probability.
    const float* o = ts.observation.f32;
    d.observations.insert(d.observations.end(), o, o + d.obs_dim);
    for (int k = 0; k < d.nq; ++k) d.qpos.push_back(static_cast<float>(env->data()->qpos[k]));
    for (int k = 0; k < d.nv; ++k) d.qvel.push_back(static_cast<float>(env->data()->qvel[k]));
    double logp = 0;
    const Action a = sac->ActWithLogProb(ts.observation, act_rng, &logp);
    d.actions.insert(d.actions.end(), a.values.begin(), a.values.end());
    d.action_log_probs.push_back(static_cast<float>(logp));
    ts = env->Step(a);
    d.rewards.push_back(static_cast<float>(ts.reward));
    d.terminals.push_back(ts.terminated ? 1 : 0);
    d.timeouts.push_back(!ts.terminated && (ts.truncated || r == rows - 1) ? 1 : 0);
    const float* n = ts.observation.f32;
    d.next_observations.insert(d.next_observations.end(), n, n + d.obs_dim);
    need_reset = ts.done();
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  char buf[200];
  std::snprintf(buf, sizeof(buf), "rollouts of %s: %" PRId64 " rows in %.1f s (%.0f steps/s)",
                actor.c_str(), rows, wall, wall > 0 ? rows / wall : 0.0);
  say(buf);
  return d;
}

std::vector<float> ToVector(const torch::Tensor& t) {
  const auto c = t.to(torch::kFloat32).contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

// Whether two saves hold the same agent: the same counters (updates, α, noise stream) and the
// same values min Q(s, tanh μ(s)) on `obs` bit for bit, which involves the actor and both
// critics. (The saved bytes themselves differ: libtorch keys optimizer state by tensor address.)
bool SameAgent(const RunConfig& cfg, const EnvSpec& spec, const std::string& a,
               const std::string& b, const torch::Tensor& obs) {
  if (ArchiveReader::Load(a).Get("agent/counters") != ArchiveReader::Load(b).Get("agent/counters")) {
    return false;
  }
  auto x = LoadActor(cfg, spec, a), y = LoadActor(cfg, spec, b);
  torch::NoGradGuard no_grad;
  return torch::equal(x->QValues(obs), y->QValues(obs));
}

// Every training transition up to `step`, from a deterministic rerun of the run's config to
// that step (resumed when it exists unfinished).
D4rlDataset MediumReplay(const std::string& run, const RunConfig& cfg, int64_t step,
                         const Say& say) {
  if (step > cfg.train.replay_capacity) {
    throw Error("medium-replay: the medium step " + Str(step) + " exceeds the run's replay " +
                "capacity " + Str(cfg.train.replay_capacity) + " (train.replay_capacity)");
  }
  RunConfig rc = cfg;
  rc.train.steps = step;
  rc.train.actor_every = step;  // saves at 0 and `step`: the check against the run's save
  rc.runs_dir = run + "/rerun";
  rc.name = "to_step_" + Str(step);
  const std::string path = rc.runs_dir + "/" + rc.task + "/" + rc.method + "/" + rc.name;
  const std::string rerun_actor = ActorPath(path, step);
  if (!fs::exists(rerun_actor)) {
    std::unique_ptr<Trainer> trainer;
    if (fs::exists(path + "/checkpoints/LATEST")) {
      say("resuming the rerun " + path);
      trainer = Trainer::Resume(RunDir::Open(path), std::nullopt);
    } else {
      if (fs::exists(path)) fs::remove_all(path);  // started, never checkpointed
      say("rerunning the SAC run to the medium step " + Str(step) + " in " + path);
      ConfigBinder b;
      Bind(b, rc);
      const std::string yaml = "# written by seer dataset make: rerun of " + run + " to step " +
                               Str(step) + "\n" + b.ToYaml();
      trainer = std::make_unique<Trainer>(rc, RunDir::Create(rc.runs_dir, rc.task, rc.method,
                                                             rc.name),
                                          yaml);
    }
    if (trainer->Run() != Trainer::Outcome::kFinished) {
      throw Error("interrupted while rerunning " + path +
                  "; run the same seer dataset make command again to continue");
    }
  }
  // The rerun's last checkpoint holds every transition in its replay buffer, in order.
  const auto latest = RunDir::Inspect(path).LatestCheckpoint();
  if (!latest) throw Error(path + ": no checkpoint after the rerun");
  const ArchiveReader ckpt = ArchiveReader::Load(*latest);
  auto env = MakeGymEnv(cfg.task);
  const StepLayout layout = StepLayout::FromSpec(env->spec());
  ReplayBuffer replay(layout, cfg.train.replay_capacity);
  replay.Load(ckpt.Get("replay"));
  if (replay.size() != step) {
    throw Error(*latest + ": the replay buffer holds " + Str(replay.size()) +
                " transitions, expected " + Str(step));
  }
  torch::NoGradGuard no_grad;
  const ReplayBatch all = replay.Gather(torch::arange(step, torch::kLong));
  if (!SameAgent(cfg, env->spec(), rerun_actor, ActorPath(run, step), all.obs)) {
    throw Error("medium-replay: the rerun's agent at step " + Str(step) + " (" + rerun_actor +
                ") differs from " + ActorPath(run, step) +
                ": the rerun is only deterministic on the same CPU, BLAS and threads");
  }
  std::vector<uint8_t> terminals(step);
  const auto not_done = ToVector(all.not_done);
  for (int64_t i = 0; i < step; ++i) terminals[i] = not_done[i] == 0.0f ? 1 : 0;
  D4rlDataset d = TransitionsToD4rl(
      static_cast<int>(layout.obs_size), static_cast<int>(layout.act_size), ToVector(all.obs),
      ToVector(all.action), ToVector(all.reward), ToVector(all.next_obs), terminals,
      env->spec().max_episode_steps);
  d.float_type = FloatType::kFloat64;
  return d;
}

}  // namespace

std::vector<std::string> DatasetKinds() {
  return {"random", "medium", "medium-replay", "expert", "medium-expert"};
}

D4rlDataset TransitionsToD4rl(int obs_dim, int act_dim, const std::vector<float>& obs,
                              const std::vector<float>& actions, const std::vector<float>& rewards,
                              const std::vector<float>& next_obs,
                              const std::vector<uint8_t>& terminals, int64_t max_episode_steps) {
  const int64_t n = static_cast<int64_t>(rewards.size());
  SEER_CHECK(obs.size() == static_cast<size_t>(n * obs_dim) && next_obs.size() == obs.size() &&
             actions.size() == static_cast<size_t>(n * act_dim) &&
             terminals.size() == static_cast<size_t>(n))
      << "TransitionsToD4rl: column sizes";
  D4rlDataset d;
  d.rows = n;
  d.obs_dim = obs_dim;
  d.act_dim = act_dim;
  d.observations = obs;
  d.actions = actions;
  d.rewards = rewards;
  d.next_observations = next_obs;
  d.terminals = terminals;
  d.timeouts.assign(n, 0);
  // Episodes restart after a terminal or after max_episode_steps steps (the time limit).
  int64_t length = 0;
  for (int64_t i = 0; i < n; ++i) {
    ++length;
    const bool cut = !terminals[i] && (length == max_episode_steps || i == n - 1);
    d.timeouts[i] = cut ? 1 : 0;
    const bool ends = terminals[i] || cut;
    if (ends) length = 0;
    if (!ends && i + 1 < n) {
      for (int j = 0; j < obs_dim; ++j) {
        if (next_obs[i * obs_dim + j] != obs[(i + 1) * obs_dim + j]) {
          throw Error("training transitions: row " + Str(i) + "'s next observation is not row " +
                      Str(i + 1) + "'s observation, though no episode ends there");
        }
      }
    }
  }
  return d;
}

std::unique_ptr<Agent> LoadActorSave(const std::string& path, const EnvSpec& spec,
                                     RunConfig* config) {
  const ArchiveReader archive = ArchiveReader::Load(path);
  const RunConfig cfg = ParseResolvedConfig(archive.GetText("config.yaml"), path + ": config.yaml");
  if (cfg.agent.kind == "random") {
    throw Error(path + ": a run of the random agent (agent.kind random) saves no policy");
  }
  if (cfg.task != spec.name) {
    // Tasks of one body (cheetah run, cheetah on its hind legs; Sokoban rooms of one size) share
    // a policy's sizes.
    const EnvSpec own = MakeEnv(cfg.task)->spec();
    const auto actions = [](const Space& s) {
      return std::holds_alternative<Box>(s) ? std::get<Box>(s).size() : -std::get<Discrete>(s).n();
    };
    if (own.observation.size() != spec.observation.size() ||
        actions(own.action) != actions(spec.action)) {
      throw Error(path + ": a policy of task " + cfg.task + ", whose sizes are not " + spec.name +
                  "'s");
    }
  }
  Rng init(0);  // every weight is then loaded
  std::unique_ptr<Agent> agent = MakeRunAgent(cfg, spec, init);
  agent->Load(archive, "agent/");
  if (config) *config = cfg;
  return agent;
}

D4rlDataset Concatenate(const D4rlDataset& a, const D4rlDataset& b) {
  SEER_CHECK(a.obs_dim == b.obs_dim && a.act_dim == b.act_dim && a.nq == b.nq && a.nv == b.nv)
      << "Concatenate: sizes differ";
  D4rlDataset d = a;
  d.metadata.clear();
  d.rows = a.rows + b.rows;
  const auto append = [](std::vector<float>& x, const std::vector<float>& y) {
    x.insert(x.end(), y.begin(), y.end());
  };
  append(d.observations, b.observations);
  append(d.actions, b.actions);
  append(d.rewards, b.rewards);
  append(d.next_observations, b.next_observations);
  append(d.qpos, b.qpos);
  append(d.qvel, b.qvel);
  append(d.action_log_probs, b.action_log_probs);
  d.terminals.insert(d.terminals.end(), b.terminals.begin(), b.terminals.end());
  d.timeouts.insert(d.timeouts.end(), b.timeouts.begin(), b.timeouts.end());
  return d;
}

D4rlDataset MakeDataset(const MakeOptions& o, const Say& say) {
  const auto kinds = DatasetKinds();
  if (std::find(kinds.begin(), kinds.end(), o.kind) == kinds.end()) {
    throw Error("--kind: '" + o.kind + "' is not one of: random, medium, medium-replay, expert, " +
                "medium-expert");
  }
  if (o.rows <= 0) throw Error("--rows: " + Str(o.rows) + " is not positive");
  if (o.eval_episodes <= 0) throw Error("--eval-episodes: must be positive");
  if (!fs::exists(o.run + "/config.yaml")) {
    throw Error("--run: '" + o.run + "' is not a run directory (no config.yaml); make one with " +
                "seer train task=gym-hopper method=sac train.actor_every=10000 ... (docs/data.md)");
  }
  const RunConfig cfg = LoadResolvedConfig(o.run + "/config.yaml");
  if (!o.task.empty() && o.task != cfg.task) {
    throw Error("--task " + o.task + ": the run " + o.run + " trained task " + cfg.task);
  }
  if (cfg.agent.kind != "sac" || cfg.pref.enabled) {
    throw Error("--run: " + o.run + " is not SAC on the true reward (agent.kind " +
                cfg.agent.kind + (cfg.pref.enabled ? ", preferences on" : "") + ")");
  }
  if (cfg.train.actor_every <= 0) {
    throw Error("--run: " + o.run + " saves no actors (train.actor_every is 0); train it with " +
                "train.actor_every=10000");
  }
  MakeGymEnv(cfg.task);  // the task check before any training
  SetThreads(cfg.threads);
  FinishRun(o.run, cfg, say);
  const auto saves = ListSaves(o.run);
  if (!saves.count(0)) throw Error(o.run + ": no actor save at step 0 (" + ActorPath(o.run, 0) + ")");
  const int64_t expert_step = saves.rbegin()->first;
  Rng root(o.seed);

  D4rlDataset d;
  const auto policy_meta = [&](D4rlDataset& x, int64_t step) {
    x.metadata = {Text("algorithm", "SAC (seer)"), Integer("iteration", step),
                  Text("seer/run", o.run), Text("seer/task", cfg.task)};
  };
  if (o.kind == "random") {
    d = Rollouts(cfg, saves.at(0), o.rows, root.Derive("random"), say);
  } else if (o.kind == "expert") {
    d = Rollouts(cfg, saves.at(expert_step), o.rows, root.Derive("expert"), say);
    policy_meta(d, expert_step);
  } else {
    // medium: the first save after step 0 with at least a third of the expert's return.
    const auto returns = SaveReturns(o.run, cfg, saves, o.eval_episodes, say);
    const double expert_return = returns.at(expert_step);
    std::optional<int64_t> medium;
    for (const auto& [step, r] : returns) {
      if (step > 0 && r >= expert_return / 3.0) {
        medium = step;
        break;
      }
    }
    if (!medium) throw Error(o.run + ": no actor save reaches a third of the expert's return");
    char buf[200];
    std::snprintf(buf, sizeof(buf),
                  "expert: step %" PRId64 ", return %.3f; medium: step %" PRId64
                  ", return %.3f (>= %.3f)",
                  expert_step, expert_return, *medium, returns.at(*medium), expert_return / 3.0);
    say(buf);
    if (o.kind == "medium") {
      d = Rollouts(cfg, saves.at(*medium), o.rows, root.Derive("medium"), say);
      policy_meta(d, *medium);
    } else if (o.kind == "medium-expert") {
      d = Concatenate(Rollouts(cfg, saves.at(*medium), o.rows, root.Derive("medium"), say),
                      Rollouts(cfg, saves.at(expert_step), o.rows, root.Derive("expert"), say));
    } else {
      d = MediumReplay(o.run, cfg, *medium, say);
      d.metadata = {Text("algorithm", "SAC (seer)"), Integer("iteration", *medium)};
    }
  }
  WriteD4rl(o.out, d);
  say("wrote " + o.out + ": " + o.kind + ", " + Str(d.rows) + " rows");
  return d;
}

}  // namespace seer::data
