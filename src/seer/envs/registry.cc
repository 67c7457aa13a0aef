#include "seer/envs/registry.h"

#include "seer/core/error.h"
#include "seer/core/strings.h"
#include "seer/envs/mujoco/dmc.h"
#include "seer/envs/mujoco/gym_mujoco.h"
#include "seer/envs/craft/craft.h"
#include "seer/envs/debug/chain.h"
#include "seer/envs/debug/pointmass.h"
#include "seer/envs/sokoban/sokoban.h"

namespace seer {

const std::vector<TaskInfo>& Tasks() {
  static const std::vector<TaskInfo> tasks = [] {
    std::vector<TaskInfo> t;
    for (const SokobanTask& s : SokobanTasks()) {
      t.push_back({s.name, s.description, [s] { return std::make_unique<SokobanEnv>(s); }});
    }
    for (const DmcTask& d : DmcTasks()) {
      t.push_back({d.name, d.description, [d] { return DmcEnv::Make(d); }});
    }
    for (const GymMujocoTask& g : GymMujocoTasks()) {
      t.push_back({g.name, g.description, [g] { return GymMujocoEnv::Make(g); }});
    }
    for (const CraftTask& c : CraftTasks()) {
      t.push_back({c.name, c.description, [c] { return std::make_unique<CraftEnv>(c); }});
    }
    t.push_back({"debug-chain-8", "8-state chain, 2 actions, +1 per step at the right end (tests, smoke runs)",
                 [] { return std::make_unique<ChainEnv>(8); }});
    t.push_back({"debug-pointmass", "1-D point mass to a goal, 20 steps (tests, smoke runs)",
                 [] { return std::make_unique<PointMassEnv>(); }});
    return t;
  }();
  return tasks;
}

std::vector<std::string> TaskNames() {
  std::vector<std::string> names;
  for (const auto& t : Tasks()) names.push_back(t.name);
  return names;
}

std::unique_ptr<Env> MakeEnv(std::string_view name) {
  for (const auto& t : Tasks()) {
    if (t.name == name) return t.make();
  }
  const auto names = TaskNames();
  throw Error("unknown task '" + std::string(name) + "' (did you mean '" +
              NearestMatch(name, names) + "'?); tasks: " + Join(names));
}

}  // namespace seer
