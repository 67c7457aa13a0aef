#include "seer/rl/agent.h"

#include "seer/core/error.h"

namespace seer {

RandomAgent::RandomAgent(const EnvSpec& spec) : action_space_(spec.action) {
  if (const auto* box = std::get_if<Box>(&action_space_)) values_.resize(box->size());
}

Action RandomAgent::Act(const ObsView&, ActMode, Rng& rng) {
  if (const auto* d = std::get_if<Discrete>(&action_space_)) {
    return Action::Discrete(static_cast<int64_t>(rng.Below(d->n())));
  }
  const auto& box = std::get<Box>(action_space_);
  for (int64_t i = 0; i < box.size(); ++i) {
    values_[i] = static_cast<float>(rng.Uniform(box.low(i), box.high(i)));
  }
  return Action::Continuous(values_);
}

std::unique_ptr<Agent> MakeAgent(const std::string& kind, const EnvSpec& spec) {
  if (kind == "random") return std::make_unique<RandomAgent>(spec);
  throw Error("config key 'agent.kind': unknown agent '" + kind + "'");
}

}  // namespace seer
