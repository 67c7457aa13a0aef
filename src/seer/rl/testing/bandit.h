// A one-state continuous bandit for the offline agents' tests (IQL, offline SEER): half the
// dataset plays a = +0.8 for reward 1, half a = −0.8 for reward 0, and every transition ends the
// episode, so the critics learn r exactly and the value of each answer is known by hand.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "seer/core/rng.h"
#include "seer/replay/replay_buffer.h"
#include "seer/rl/agent.h"

namespace seer::testing {

// n transitions of the bandit (2-d zero state, 1-d action), alternating good and bad.
inline ReplayBatch BanditBatch(int64_t n) {
  ReplayBatch b;
  b.obs = torch::zeros({n, 2});
  b.next_obs = torch::zeros({n, 2});
  auto good = (torch::arange(n) % 2 == 0).to(torch::kFloat32);
  b.action = (good * 1.6f - 0.8f).unsqueeze(1);
  b.reward = good;
  b.not_done = torch::zeros({n});
  b.index = torch::arange(n);
  return b;
}

// The agent's evaluation action at the bandit's state.
inline double BanditAction(Agent& agent) {
  const std::vector<float> s(2, 0.0f);
  Rng rng(0);
  return agent.Act(ObsView{DType::kFloat32, s.data(), nullptr, 2}, ActMode::kEvaluate, rng)
      .values[0];
}

}  // namespace seer::testing
