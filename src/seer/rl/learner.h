// What the trainer needs from a learning agent beyond acting (torch side of train/agent.h).
#pragma once

#include <torch/torch.h>

#include <map>
#include <string>
#include <utility>

#include "seer/replay/replay_buffer.h"
#include "seer/rl/agent.h"

namespace seer {

// SEER's discrete regularizer inputs for one batch (paper §3.2.1, decisions.md item 5): for each
// batch state in the graph memory, ∂A(s) as a mask and Q̂(s, ·) on it.
struct DiscreteRegularizer {
  torch::Tensor mask;   // [B, A] bool: a ∈ ∂A(s)
  torch::Tensor q_hat;  // [B, A] float: Q̂(s, a) where mask, 0 elsewhere
  torch::Tensor valid;  // [B] bool: s is a vertex with ∂A(s) non-empty
  double valid_share = 0;  // the share of valid rows (the graph_share stat)
  double eta = 6.0;           // η
  double temperature = 1.0;   // softmax temperature of π and π̂
  bool reverse = false;       // KL(π̂ ‖ π) (CEER's direction) instead of KL(π ‖ π̂)
};

using UpdateStats = std::map<std::string, double>;

class Learner : public Agent {
 public:
  // One gradient update on `batch` at environment step `env_step`; reg may be null.
  virtual UpdateStats Update(const ReplayBatch& batch, const DiscreteRegularizer* reg,
                             int64_t env_step) = 0;
  // PEBBLE's reset after the first feedback session: new critic (Q_θ for DQN), target and
  // optimizer, drawn from `rng`; the actor and temperature are kept.
  virtual void ResetCritic(Rng& rng) = 0;
  // Q-values of the current critic for a batch of observations [B, A] (diagnostics).
  virtual torch::Tensor QValues(const torch::Tensor& obs) = 0;
};

// MRN's inner problem (rl/mrn.h, docs/algorithms/mrn.md) on an agent's twin critic: the TD
// target y = r_hat + γ · not_done · V̄(s′) with r_hat's graph kept (V̄ from the target critics and
// the actor, detached), one differentiable plain-SGD step (lr = the critic's) on a copy of the
// critic's parameters, and the virtual critic's (Q_1′, Q_2′) at (outer_obs, outer_act), [P] each.
// outer_act: [P, act_size] floats (a discrete action is its index). The agent's networks,
// optimizers, gradients and streams are untouched; random draws, if any, come from `rng`.
class MetaCritic {
 public:
  virtual ~MetaCritic() = default;
  virtual std::pair<torch::Tensor, torch::Tensor> MrnVirtualQ(const ReplayBatch& batch,
                                                              const torch::Tensor& r_hat,
                                                              const torch::Tensor& outer_obs,
                                                              const torch::Tensor& outer_act,
                                                              Rng& rng) = 0;
};

}  // namespace seer
