// What the trainer needs from an agent (DESIGN §3). Acting and learning are separate calls so the
// trainer can relabel, pre-train and query between them. This header is torch-free.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "seer/core/archive.h"
#include "seer/core/env.h"
#include "seer/core/rng.h"

namespace seer {

enum class ActMode { kExplore, kEvaluate };

class Agent {
 public:
  virtual ~Agent() = default;
  // An action for `obs`. The returned Action may view memory owned by the agent until the next
  // call. Every random draw comes from `rng`, which the trainer owns and checkpoints.
  virtual Action Act(const ObsView& obs, ActMode mode, Rng& rng) = 0;
  // Told the environment step before each training Act (exploration schedules).
  virtual void OnStep(int64_t env_step) {}
  // Stores what the agent needs to continue bit-identically under entries prefixed `prefix`.
  virtual void Save(ArchiveWriter& archive, const std::string& prefix) const = 0;
  virtual void Load(const ArchiveReader& archive, const std::string& prefix) = 0;
};

// Uniformly random actions (a baseline and the default until learning agents exist).
class RandomAgent : public Agent {
 public:
  explicit RandomAgent(const EnvSpec& spec);
  Action Act(const ObsView& obs, ActMode mode, Rng& rng) override;
  void Save(ArchiveWriter&, const std::string&) const override {}
  void Load(const ArchiveReader&, const std::string&) override {}

 private:
  Space action_space_;
  std::vector<float> values_;
};

std::unique_ptr<Agent> MakeAgent(const std::string& kind, const EnvSpec& spec);

}  // namespace seer
