// seer — preference-based reinforcement learning from the command line.
//
// Convention: configuration is always `key=value` (seer train task=… method=… seed=…); options
// that are not configuration are --flags (--resume RUN_DIR, --task, --seed, --png).
#include <CLI/CLI.hpp>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "seer/core/error.h"
#include "seer/core/process.h"
#include "seer/core/run_dir.h"
#include "seer/core/source_info.h"
#include "seer/data/d4rl.h"
#include "seer/data/dataset_command.h"
#include "seer/envs/mujoco/video.h"
#include "seer/envs/registry.h"
#include "seer/envs/craft/craft.h"
#include "seer/envs/sokoban/sokoban.h"
#include "seer/human/label_dataset.h"
#include "seer/human/serve_command.h"
#include "seer/nn/runtime.h"
#include "seer/report/report.h"
#include "seer/train/run_config.h"
#include "seer/train/offline_trainer.h"
#include "seer/train/trainer.h"
#include "seer/version.h"

namespace seer {
namespace {

constexpr int kExitError = 2;
constexpr int kExitInterrupted = 130;

void OnSignal(int sig) { StopSignal().store(sig); }

// Where the presets are: --config-dir, else $SEER_CONFIG_DIR, else an installed tree's
// <prefix>/share/seer/configs beside <prefix>/bin/seer, else the source's configs/.
std::string ConfigDir(const std::string& flag) {
  if (!flag.empty()) return flag;
  if (const char* env = std::getenv("SEER_CONFIG_DIR")) return env;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share" / "seer" / "configs";
    if (std::filesystem::is_directory(installed / "method", ec)) return installed.string();
  }
  return kSeerConfigDir;
}

// The runtime banner with the source the program was built from (every run logs it).
std::string Banner() { return RuntimeBanner() + " | " + SourceDescription(); }

// A resumed run keeps its resolved config; only the step budget may be extended: the value of
// a train.steps override, checked as the config type `Config` would check it.
template <typename Config>
std::optional<int64_t> ResumeSteps(const std::vector<std::string>& overrides) {
  std::optional<int64_t> steps;
  for (const auto& arg : overrides) {
    auto [k, v] = SplitOverride(arg);
    if (k != "train.steps") {
      throw Error("--resume keeps the run's config; only train.steps may be given, not '" + k +
                  "'");
    }
    Config probe;
    ConfigBinder b;
    Bind(b, probe);
    b.Set(k, v, "command line");
    steps = probe.train.steps;
  }
  return steps;
}

int Train(const std::vector<std::string>& overrides, const std::string& resume,
          const std::string& config_dir, bool print_config) {
  std::unique_ptr<Trainer> trainer;
  if (!resume.empty()) {
    // A resumed run keeps its resolved config; only the step budget may be extended.
    const std::optional<int64_t> steps = ResumeSteps<RunConfig>(overrides);
    RunDir dir = RunDir::Open(resume);
    const RunConfig saved = LoadResolvedConfig(dir.File("config.yaml"));
    SetThreads(saved.threads);
    std::printf("%s\n", Banner().c_str());
    trainer = Trainer::Resume(std::move(dir), steps, Banner());
  } else {
    std::string yaml, described;
    RunConfig config = ComposeRunConfig(config_dir, overrides, &yaml, &described);
    if (print_config) {
      std::printf("%s", yaml.c_str());
      return 0;
    }
    SetThreads(config.threads);
    std::printf("%s\n", Banner().c_str());
    std::printf("config:\n%s", described.c_str());
    if (config.name.empty()) config.name = DefaultRunName(config.seed);
    RunDir dir = RunDir::Create(config.runs_dir, config.task, config.method, config.name);
    dir.Log(Banner());
    yaml = std::string("# written by seer ") + kSeerVersion + ", " + SourceDescription() + "\n" + yaml;
    dir.Log("config:\n" + described);
    trainer = std::make_unique<Trainer>(config, std::move(dir), yaml);
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  return trainer->Run() == Trainer::Outcome::kFinished ? 0 : kExitInterrupted;
}

// `seer offline key=value ...` / `seer offline --resume RUN`: the offline trainer. The dataset
// is read and checked before the run directory is made, so bad input leaves nothing behind.
int Offline(const std::vector<std::string>& overrides, const std::string& resume,
            const std::string& config_dir, bool print_config) {
  std::unique_ptr<OfflineTrainer> trainer;
  if (!resume.empty()) {
    const std::optional<int64_t> steps = ResumeSteps<OfflineConfig>(overrides);
    RunDir dir = RunDir::Open(resume);
    SetThreads(LoadOfflineConfig(dir.File("config.yaml")).threads);
    std::printf("%s\n", Banner().c_str());
    trainer = OfflineTrainer::Resume(std::move(dir), steps, Banner());
  } else {
    std::string yaml, described;
    OfflineConfig config = ComposeOfflineConfig(config_dir, overrides, &yaml, &described);
    if (print_config) {
      std::printf("%s", yaml.c_str());
      return 0;
    }
    SetThreads(config.threads);
    trainer = std::make_unique<OfflineTrainer>(config);  // reads and checks the dataset
    std::printf("%s\n", Banner().c_str());
    std::printf("config:\n%s", described.c_str());
    if (config.name.empty()) config.name = DefaultRunName(config.seed);
    RunDir dir = RunDir::Create(config.runs_dir, config.task, config.method, config.name);
    dir.Log(Banner());
    dir.Log("config:\n" + described);
    trainer->Start(std::move(dir), std::string("# written by seer ") + kSeerVersion + ", " +
                                       SourceDescription() + "\n" + yaml);
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  return trainer->Run() == OfflineTrainer::Outcome::kFinished ? 0 : kExitInterrupted;
}

// `seer offline eval RUN`: a saved offline policy on held-out episodes.
int OfflineEvalCommand(const std::string& run, int episodes, const std::string& checkpoint) {
  SetThreads(1);
  const OfflineEvalReport r = EvaluateOfflineRun(run, episodes, checkpoint);
  std::printf("%s (step %ld): return %.3f, D4RL score %.2f, success %.2f over %d held-out "
              "episodes\n",
              r.checkpoint.c_str(), r.step, r.eval.mean_return, r.eval.d4rl_score,
              r.eval.success_rate, r.episodes);
  if (!std::isnan(r.eval.own_score)) std::printf("own score %.2f\n", r.eval.own_score);
  return 0;
}

int EnvList() {
  for (const auto& t : Tasks()) std::printf("%-22s %s\n", t.name.c_str(), t.description.c_str());
  return 0;
}

void PrintEnv(const Env& env) {
  if (const auto* s = dynamic_cast<const SokobanEnv*>(&env)) {
    std::printf("%s", s->ToText().c_str());
  } else if (const auto* c = dynamic_cast<const CraftEnv*>(&env)) {
    std::printf("%s", c->ToText().c_str());
  } else {
    std::printf("observation %s, action %s\n", env.spec().observation.ToString().c_str(),
                SpaceToString(env.spec().action).c_str());
  }
}

void MaybePng(const Env& env, const std::string& png, int size) {
  if (png.empty()) return;
  const auto& shape = env.spec().observation.shape();
  // Keep the room's aspect ratio: `size` pixels on the longer side.
  int w = size, h = size;
  if (shape.size() == 3 && shape[0] != shape[1]) {
    if (shape[0] > shape[1]) w = static_cast<int>(size * shape[1] / shape[0]);
    else h = static_cast<int>(size * shape[0] / shape[1]);
  }
  WritePng(env.Render(w, h), png);
  std::printf("wrote %s (%dx%d)\n", png.c_str(), w, h);
}

int EnvShow(const std::string& task, uint64_t seed, const std::string& png, int size) {
  auto env = MakeEnv(task);
  env->Reset(seed);
  std::printf("%s seed %lu (episode seed %lu)\n", task.c_str(), seed, env->episode_seed());
  PrintEnv(*env);
  MaybePng(*env, png, size);
  return 0;
}

int EnvPlay(const std::string& task, uint64_t seed, const std::string& actions,
            const std::string& actor, const std::string& png, int size) {
  auto env = MakeEnv(task);
  // Sokoban takes LURD strings, CraftEnv its per-car notation (docs/envs/craftenv.md).
  const auto* craft = dynamic_cast<const CraftEnv*>(env.get());
  if (craft == nullptr && dynamic_cast<SokobanEnv*>(env.get()) == nullptr) {
    throw Error(std::string(actor.empty() ? "--actions" : "--actor") +
                ": env play shows Sokoban and CraftEnv tasks only");
  }
  if (actor.empty() == actions.empty()) {
    throw Error("--actions, --actor: give exactly one of them");
  }
  TimeStep ts = env->Reset(seed);
  double ret = 0;
  size_t applied = 0, ignored = 0;
  if (!actor.empty()) {
    // The saved policy as evaluations act (greedy), every step shown, to the episode's end.
    const std::unique_ptr<Agent> agent = data::LoadActorSave(actor, env->spec());
    Rng rng(seed);
    PrintEnv(*env);
    while (!ts.done()) {
      const Action a = agent->Act(ts.observation, ActMode::kEvaluate, rng);
      ts = env->Step(a);
      ret += ts.reward;
      ++applied;
      std::printf("step %zu: action %ld, reward %+.2f\n", applied, a.index, ts.reward);
      PrintEnv(*env);
    }
  } else {
    const std::vector<int64_t> moves =
        craft != nullptr ? ParseCraftActions(actions, *craft) : SokobanEnv::ParseLurd(actions);
    for (int64_t a : moves) {
      if (ts.done()) break;
      ts = env->Step(Action::Discrete(a));
      ret += ts.reward;
      ++applied;
    }
    PrintEnv(*env);
    ignored = moves.size() - applied;
  }
  std::printf("steps %zu", applied);
  if (ignored > 0) std::printf(" (episode ended; %zu actions ignored)", ignored);
  std::printf(" | return %.1f | solved %s | terminated %s | truncated %s\n", ret,
              ts.info.success ? "yes" : "no", ts.terminated ? "yes" : "no",
              ts.truncated ? "yes" : "no");
  MaybePng(*env, png, size);
  return 0;
}

// `seer env video`: one episode under a policy as an animated WebP (clips for labellers).
int EnvVideo(const std::string& task, VideoOptions options, const std::string& size,
             const std::string& out, const std::string& actor) {
  // --size is WxH, or N for N x N.
  const size_t x = size.find('x');
  try {
    size_t used = 0;
    options.width = std::stoi(size.substr(0, x), &used);
    options.height = x == std::string::npos ? options.width : std::stoi(size.substr(x + 1));
    if (used != (x == std::string::npos ? size.size() : x)) throw std::invalid_argument(size);
  } catch (const std::exception&) {
    throw Error("--size: expected WxH (e.g. 480x480), got '" + size + "'");
  }
  if (options.width < 8 || options.height < 8 || options.width > 4096 || options.height > 4096) {
    throw Error("--size: each side must be 8..4096 pixels, got '" + size + "'");
  }
  auto env = MakeEnv(task);
  std::unique_ptr<Agent> agent;
  if (!actor.empty()) {
    // The saved policy as every evaluation acts (ActMode::kEvaluate: greedy, or the mean action).
    agent = data::LoadActorSave(actor, env->spec());
    options.act = [&agent](const ObsView& obs, Rng& rng) {
      return agent->Act(obs, ActMode::kEvaluate, rng);
    };
  }
  const VideoSummary v = RecordVideo(*env, options, out);
  std::printf("wrote %s (%dx%d, %d frames at %.4g fps, %d steps, every %d step%s shown) | "
              "return %.2f | %s\n",
              out.c_str(), options.width, options.height, v.frames, v.fps, v.steps, v.step_stride,
              v.step_stride == 1 ? "" : "s", v.episode_return, v.end.c_str());
  return 0;
}

// `seer plot` / `seer report`: learning curves and result tables from finished run directories.
// LoadRuns, less the runs not at `finished_at` (0: all), which are named on stderr.
std::vector<RunData> LoadFinishedRuns(const std::vector<std::string>& paths,
                                      const std::vector<std::string>& by, double finished_at,
                                      std::vector<std::string>* left_out) {
  auto runs = LoadRuns(paths, by);
  if (finished_at <= 0) return runs;
  runs = KeepFinished(std::move(runs), finished_at, left_out);
  for (const auto& d : *left_out) {
    std::fprintf(stderr, "left out (eval.csv not at step %g): %s\n", finished_at, d.c_str());
  }
  if (runs.empty()) throw Error("--finished-at: no run reached step " + CsvNumber(finished_at));
  return runs;
}

int PlotCommand(const std::vector<std::string>& runs, const std::string& metric,
                const std::vector<std::string>& by, const std::string& table,
                double finished_at, const std::string& out) {
  PlotOptions options;
  options.metric = metric;
  options.table = table;
  std::vector<std::string> left_out;
  PlotCurves(LoadFinishedRuns(runs, by, finished_at, &left_out), options, out);
  std::printf("wrote %s (data and gnuplot script next to it)\n", out.c_str());
  return 0;
}

int ReportCommand(const std::vector<std::string>& runs, const std::vector<std::string>& by,
                  double finished_at, ReportOptions options, const std::string& out, int argc,
                  char** argv) {
  // The exact command line, quoted where needed, goes into the report.
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    if (a.empty() || a.find_first_of(" \t'\"$`\\|&;<>()*?") != std::string::npos) {
      std::string q = "'";
      for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
      a = q + "'";
    }
    options.command_line += (i ? " " : "") + a;
  }
  const auto loaded = LoadFinishedRuns(runs, by, finished_at, &options.left_out);
  std::printf("%s", WriteReport(loaded, options, out).c_str());
  std::printf("wrote %s (and its .csv / _pairs.csv)\n", out.c_str());
  return 0;
}

int Main(int argc, char** argv) {
  CLI::App app{"seer: preference-based reinforcement learning (SEER, PEBBLE and baselines)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("seer ") + kSeerVersion);
  app.footer("Presets (configs/): " + ConfigDir("") +
             "\n(--config-dir DIR or $SEER_CONFIG_DIR choose others)");

  std::vector<std::string> overrides;
  std::string resume, config_dir;
  bool print_config = false;
  auto* train = app.add_subcommand("train", "train an agent: seer train key=value ...");
  train->add_option("overrides", overrides, "configuration as key=value (e.g. task=... seed=1)");
  train->add_option("--resume", resume, "continue the run in RUN_DIR from its last checkpoint");
  train->add_option("--config-dir", config_dir,
                    "folder of YAML presets (default: " + ConfigDir("") + ")");
  train->add_flag("--print-config", print_config, "print the resolved config and exit");
  auto* offline = app.add_subcommand(
      "offline",
      "offline RL on a D4RL-layout dataset: seer offline task=... dataset=FILE "
      "method=iql|td3bc|mr|pt|lstm|seer|ipl [labels=FILE]");
  offline->add_option("overrides", overrides, "configuration as key=value (dataset=FILE ...)");
  offline->add_option("--resume", resume, "continue the run in RUN_DIR from its last checkpoint");
  offline->add_option("--config-dir", config_dir,
                      "folder of YAML presets (default: " + ConfigDir("") + ")");
  offline->add_flag("--print-config", print_config, "print the resolved config and exit");
  std::string offline_run, offline_checkpoint;
  int offline_episodes = 0;
  auto* offline_eval = offline->add_subcommand("eval", "evaluate a saved offline policy");
  offline_eval->add_option("run", offline_run, "run directory")->required();
  offline_eval->add_option("--episodes", offline_episodes,
                           "held-out episodes (0: the run's train.eval_episodes)")
      ->default_val(0)
      ->check(CLI::NonNegativeNumber);
  offline_eval->add_option("--checkpoint", offline_checkpoint,
                           "checkpoint file (default: the run's newest)");

  auto* env = app.add_subcommand("env", "environments: list, show, play, video");
  env->require_subcommand(1);
  env->add_subcommand("list", "list the registered tasks");
  std::string task;
  uint64_t seed = 0;
  std::string png, actions;
  int size = 256;
  auto* show = env->add_subcommand("show", "print a task's first state (and a picture)");
  auto* play = env->add_subcommand("play", "apply actions to a Sokoban room or a CraftEnv scene");
  for (auto* c : {show, play}) {
    c->add_option("--task", task, "task name (seer env list)")->required();
    c->add_option("--seed", seed, "seed of the env's episode stream")->default_val(0);
    c->add_option("--png", png, "write a rendered picture to this PNG file");
    c->add_option("--size", size, "picture size in pixels")->default_val(256)->check(CLI::Range(8, 4096));
  }
  std::string play_actor;
  play->add_option("--actions", actions,
                   "Sokoban: LURD string, l/u/r/d move, L/U/R/D push (e.g. \"rrU\"); CraftEnv: "
                   "one character per car and step, w/s/a/d move, L D F U lift drop fold unfold, "
                   "< > rotate, . stop (e.g. \"dd LL\")");
  play->add_option("--actor", play_actor,
                   "instead of --actions: a run's actor save or checkpoint "
                   "(RUN/checkpoints/step_N.ckpt) acting greedily to the episode's end, every "
                   "step printed");
  VideoOptions video_options;
  std::string video_size = "480x480", video_out;
  auto* video = env->add_subcommand("video", "record an episode as an animated WebP clip");
  video->add_option("--task", task, "task name (seer env list)")->required();
  video->add_option("--seed", video_options.seed, "seed of the episode and the policy")
      ->default_val(0);
  video->add_option("--policy", video_options.policy, "random or zero")->default_val("random");
  std::string video_actor;
  video->add_option("--actor", video_actor,
                    "a run's actor save (RUN/actors/step_N.ckpt, train.actor_every) or "
                    "checkpoint (RUN/checkpoints/step_N.ckpt), acting as evaluations do (greedy, "
                    "or the mean action), instead of --policy");
  video->add_option("--out", video_out, "animated WebP file to write")->required();
  video->add_option("--frames", video_options.frames, "frames to record (0: the whole episode)")
      ->default_val(0);
  video->add_option("--size", video_size, "frame size WxH")->default_val("480x480");
  video->add_option("--camera", video_options.camera,
                    "camera name (MuJoCo tasks; default: the task's)");
  video->add_option("--fps", video_options.fps, "frame rate (0: real time, at most 50 fps)")
      ->default_val(0);
  auto* dataset = app.add_subcommand("dataset", "offline datasets in D4RL's HDF5 layout: info, labels, make");
  dataset->require_subcommand(1);
  std::string dataset_file;
  auto* dataset_info = dataset->add_subcommand("info", "keys, sizes, trajectories and returns");
  dataset_info->add_option("file", dataset_file, "HDF5 file")->required();
  // seer dataset labels: offline preference labels (docs/data.md, docs/formats.md).
  data::LabelsCommandOptions labels_options;
  auto* dataset_labels = dataset->add_subcommand(
      "labels", "segment pairs labelled by a scripted teacher, or PT's labels imported");
  dataset_labels->add_option("--dataset", labels_options.dataset, "HDF5 file")->required();
  dataset_labels->add_option("--out", labels_options.out, "label file to write")->required();
  dataset_labels->add_option("--task", labels_options.task, "check the dataset has its sizes");
  dataset_labels->add_option("--pairs", labels_options.pairs, "pairs drawn")->default_val(500);
  dataset_labels->add_option("--teacher", labels_options.teacher,
                             "oracle | noisy | myopic | mistake | skip | equal")
      ->default_val("oracle");
  dataset_labels->add_option("--ties", labels_options.ties, "label of equal returns: equal | first")
      ->default_val("equal");
  dataset_labels->add_option("--seed", labels_options.seed, "seed of pairs and teacher")
      ->default_val(1);
  dataset_labels->add_option("--segment", labels_options.segment, "segment length H")
      ->default_val(100);
  dataset_labels
      ->add_option("--draw", labels_options.draw,
                   "a segment's start: trajectory (one uniformly among those holding a "
                   "segment, then a start in it: PT's) | start (uniform over all)")
      ->default_val("trajectory");
  dataset_labels->add_option("--sampling", labels_options.sampling,
                             "uniform | disagreement (B-Pref's, in rounds; the first uniform)")
      ->default_val("uniform");
  dataset_labels->add_option("--rounds", labels_options.rounds,
                             "disagreement: rounds, each with pairs/rounds queries")
      ->default_val(1);
  dataset_labels->add_option("--multiplier", labels_options.multiplier,
                             "disagreement: candidates per query (B-Pref: 10)")
      ->default_val(10);
  dataset_labels->add_option("--equal-share", labels_options.equal_share,
                             "label this share of the pairs equal: the equal threshold set from "
                             "the drawn pairs' return gaps (uniform sampling; 0: the teacher's)")
      ->default_val(0);
  dataset_labels->add_option("--import-pt", labels_options.import_pt,
                             "PT's labels as text (scripts/pt_labels.py to-text) instead of a "
                             "teacher");
  // seer dataset make: D4RL-kind datasets from a SAC run's actor saves.
  data::MakeOptions make_options;
  auto* dataset_make = dataset->add_subcommand(
      "make", "random | medium | medium-replay | expert | medium-expert from a SAC run");
  dataset_make->add_option("--run", make_options.run,
                           "SAC run directory (seer train ... train.actor_every=10000)")
      ->required();
  dataset_make->add_option("--kind", make_options.kind, "dataset kind")->required();
  dataset_make->add_option("--out", make_options.out, "HDF5 file to write")->required();
  dataset_make->add_option("--task", make_options.task, "expected task of the run");
  dataset_make->add_option("--rows", make_options.rows, "rollout rows (medium-expert: each half)")
      ->default_val(1000000);
  dataset_make->add_option("--seed", make_options.seed, "seed of the rollouts")->default_val(0);
  dataset_make->add_option("--eval-episodes", make_options.eval_episodes,
                           "held-out episodes per actor save")
      ->default_val(10);
  // seer label serve RUN_DIR: the label server and page (docs/human.md).
  auto* label = app.add_subcommand("label", "human feedback: serve the label page, label a dataset");
  label->require_subcommand(1);
  auto* label_serve = label->add_subcommand("serve", "serve RUN_DIR's label store to a browser");
  std::string label_run;
  LabelServerOptions label_options;
  label_serve->add_option("run_dir", label_run, "run directory (its labels.sqlite)")->required();
  label_serve->add_option("--host", label_options.host, "address to bind")
      ->default_val("127.0.0.1");
  label_serve->add_option("--port", label_options.port, "port (0: any free port)")
      ->default_val(8000)
      ->check(CLI::Range(0, 65535));
  label_serve->add_option("--instruction", label_options.instruction,
                          "the task as the labeller reads it (e.g. \"run on the hind legs\")");
  label_serve->add_option("--fps", label_options.fps, "label.fps: environment steps per second")
      ->default_val(30)
      ->check(CLI::Range(1, 240));
  label_serve->add_option("--allow-host", label_options.extra_hosts,
                          "another Host name to accept (repeatable; loopback names always are)");
  label_serve->add_option("--rate", label_options.rate_per_s,
                          "requests per second per client address before 429")
      ->default_val(50)
      ->check(CLI::PositiveNumber);
  // seer label dataset FILE: a person labels an offline dataset's segment pairs (docs/human.md).
  auto* label_dataset =
      label->add_subcommand("dataset", "publish a dataset's segment pairs for a person to label "
                                       "and write the offline label file once answered");
  LabelDatasetOptions ld;
  label_dataset->add_option("file", ld.dataset, "HDF5 dataset (D4RL layout)")->required();
  label_dataset->add_option("--task", ld.task, "its task: renders the segments (gym-hopper, "
                                               "gym-walker2d)")->required();
  label_dataset->add_option("--pairs", ld.pairs, "pairs drawn (as seer dataset labels --seed)")
      ->default_val(100)
      ->check(CLI::PositiveNumber);
  label_dataset->add_option("--segment", ld.segment, "segment length H")
      ->default_val(data::kOfflineSegmentLength)
      ->check(CLI::PositiveNumber);
  label_dataset->add_option("--seed", ld.seed, "seed of the pair draws and swaps")->default_val(1);
  label_dataset->add_option("--dir", ld.dir, "directory of the store (serve it with seer label "
                                             "serve DIR)")->required();
  label_dataset->add_option("--out", ld.out, "label file (default DIR/offline_labels.txt)");
  label_dataset->add_option("--timeout", ld.timeout_s, "seconds to wait (0: until all answered)")
      ->default_val(0)
      ->check(CLI::NonNegativeNumber);
  label_dataset->add_option("--size", ld.frame_size, "frame width = height")->default_val(128);
  auto* version = app.add_subcommand("version", "print version, BLAS and thread settings");
  std::vector<std::string> result_runs;
  std::string result_out, result_metric = "true_episode_reward";
  std::vector<std::string> result_by;
  double result_finished_at = 0;
  ReportOptions report_options;
  auto* plot = app.add_subcommand("plot", "learning curves of runs (PNG drawn by gnuplot)");
  auto* report = app.add_subcommand("report", "final scores, seed statistics, bootstrap CIs");
  for (auto* c : {plot, report}) {
    c->add_option("runs", result_runs, "run directories, or folders searched for runs")->required();
    c->add_option("--out", result_out, c == plot ? "PNG to write" : "Markdown file to write")
        ->required();
    c->add_option("--metric", result_metric, "eval.csv column (e.g. success_rate)")
        ->default_val("true_episode_reward");
    c->add_option("--finished-at", result_finished_at,
                  "leave out runs whose eval.csv has not reached this step (named on stderr)")
        ->default_val(0)
        ->check(CLI::NonNegativeNumber);
    c->add_option("--by", result_by,
                  "config key whose value splits a method's runs into groups (e.g. seer.eta); "
                  "repeatable");
  }
  report->add_option("--last", report_options.last, "evaluations averaged for a final score")
      ->default_val(5)
      ->check(CLI::PositiveNumber);
  report->add_option("--seed", report_options.bootstrap.seed, "bootstrap seed")->default_val(0);
  std::string report_window;
  report->add_option("--window", report_window,
                     "FROM:TO: score a run by the mean of its evaluations at steps FROM..TO (an "
                     "area under the curve) instead of --last")
      ->excludes(report->get_option("--last"));
  std::string plot_table = "eval.csv";
  plot->add_option("--table", plot_table, "run file the metric comes from")
      ->check(CLI::IsMember({"eval.csv", "values.csv", "updates.csv"}))
      ->default_val("eval.csv");
  report->add_option("--normalize-by", report_options.normalize_by,
                     "method whose mean is 100% (e.g. sac): adds a column per group");
  report->add_option("--values-from", report_options.values_from,
                     "value-accuracy section: evaluations from this step on")
      ->default_val(0);

  CLI11_PARSE(app, argc, argv);
  if (train->parsed()) return Train(overrides, resume, ConfigDir(config_dir), print_config);
  if (offline_eval->parsed()) {
    return OfflineEvalCommand(offline_run, offline_episodes, offline_checkpoint);
  }
  if (offline->parsed()) return Offline(overrides, resume, ConfigDir(config_dir), print_config);
  if (plot->parsed()) {
    return PlotCommand(result_runs, result_metric, result_by, plot_table, result_finished_at,
                       result_out);
  }
  if (report->parsed()) {
    report_options.metric = result_metric;
    if (!report_window.empty()) {
      // FROM:TO, two non-negative numbers with FROM ≤ TO.
      const size_t colon = report_window.find(':');
      char* end = nullptr;
      bool ok = colon != std::string::npos;
      if (ok) {
        const std::string a = report_window.substr(0, colon), b = report_window.substr(colon + 1);
        report_options.window_from = std::strtod(a.c_str(), &end);
        ok = !a.empty() && *end == '\0';
        report_options.window_to = std::strtod(b.c_str(), &end);
        ok = ok && !b.empty() && *end == '\0' && report_options.window_from >= 0 &&
             report_options.window_from <= report_options.window_to;
      }
      if (!ok) {
        throw Error("--window: '" + report_window +
                    "' is not FROM:TO (two steps, FROM ≤ TO, e.g. 10000:200000)");
      }
    }
    return ReportCommand(result_runs, result_by, result_finished_at, report_options, result_out,
                         argc, argv);
  }
  if (label_serve->parsed()) {
    // Without --instruction, the run's own (pref.human_instruction of its config.yaml).
    const std::filesystem::path run_config = std::filesystem::path(label_run) / "config.yaml";
    if (label_options.instruction.empty() && std::filesystem::exists(run_config)) {
      label_options.instruction = LoadResolvedConfig(run_config.string()).pref.human_instruction;
    }
    return LabelServeCommand(label_run, label_options);
  }
  if (label_dataset->parsed()) {
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    return LabelDatasetCommand(ld, [] { return StopSignal().load() == 0; },
                               [](const std::string& line) {
                                 std::printf("%s\n", line.c_str());
                                 std::fflush(stdout);
                               });
  }
  if (dataset_labels->parsed()) return data::DatasetLabelsCommand(labels_options);
  if (dataset_make->parsed()) return data::DatasetMakeCommand(make_options);
  if (dataset_info->parsed()) {
    std::printf("%s", data::DatasetInfo(dataset_file).c_str());
    return 0;
  }
  if (version->parsed()) {
    SetThreads(1);
    std::printf("%s\n", Banner().c_str());
    return 0;
  }
  if (env->parsed()) {
    if (env->get_subcommand("list")->parsed()) return EnvList();
    if (show->parsed()) return EnvShow(task, seed, png, size);
    if (play->parsed()) return EnvPlay(task, seed, actions, play_actor, png, size);
    if (video->parsed()) return EnvVideo(task, video_options, video_size, video_out, video_actor);
  }
  return 0;
}

}  // namespace
}  // namespace seer

int main(int argc, char** argv) {
  seer::ConfigureProcess();
  try {
    return seer::Main(argc, argv);
  } catch (const seer::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return seer::kExitError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
