#include "seer/train/run_config.h"

#include <algorithm>
#include <filesystem>

#include "seer/core/error.h"
#include "seer/core/strings.h"
#include "seer/envs/registry.h"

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
  b.Add("train.eval_every", &c.train.eval_every, "steps between evaluations").Range(1, 1.0e12);
  b.Add("train.eval_episodes", &c.train.eval_episodes, "held-out episodes per evaluation")
      .Range(1, 100000);
  b.Add("train.checkpoint_keep", &c.train.checkpoint_keep, "newest checkpoints kept")
      .Range(1, 1000);
  b.Add("train.progress_seconds", &c.train.progress_seconds,
        "seconds between progress lines when not on a terminal")
      .Range(0.1, 86400);
  b.Add("agent.kind", &c.agent.kind, "agent that acts").Choices({"random"});
}

std::vector<std::string> MethodPresets(const std::string& config_dir) {
  std::vector<std::string> names;
  const fs::path dir = fs::path(config_dir) / "method";
  if (fs::is_directory(dir)) {
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
    }
  }
  std::sort(names.begin(), names.end());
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
  const fs::path method_file = fs::path(config_dir) / "method" / (method + ".yaml");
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

}  // namespace seer
