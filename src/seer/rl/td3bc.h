// TD3+BC (Fujimoto & Gu 2021, "A minimalist approach to offline reinforcement learning"): TD3 on
// a fixed dataset with a behaviour-cloning term in the actor loss and normalised states.
//   states:  s ← (s − μ_s) / (σ_s + 1e-3), μ_s and σ_s the dataset's per-dimension mean and std
//            (applied to s and s′ of the data once, and to every observation the agent acts on)
//   critic:  ã′ = clip(π̄(s′) + clip(σ̃ ε, −c, c), −1, 1), y = r + γ · not_done · min_j Q̄_j(s′, ã′)
//            L = Σ_j E[(Q_j(s, a) − y)²]                       (TD3's, rl/td3.h)
//   actor (every `policy_delay` critic updates, eq. 3 of the paper):
//            λ = α / E[|Q_1(s, π(s))|] (no gradient),  L_π = −λ · E[Q_1(s, π(s))] + E[(π(s) − a)²]
//   targets: Q̄ and π̄ Polyak-averaged (0.005) after each actor step.
// The reward is the dataset's, not normalised. docs/algorithms/offline.md lists the details.
#pragma once

#include <torch/torch.h>

#include <memory>
#include <string>
#include <vector>

#include "seer/nn/mlp.h"
#include "seer/replay/replay_buffer.h"
#include "seer/rl/learner.h"
#include "seer/rl/sac.h"
#include "seer/rl/td3bc_config.h"

namespace seer {

// ---- Pure pieces (tested on hand-computed numbers). ----
// λ = α / mean(|q|), as a number (no gradient).
double Td3BcLambda(const torch::Tensor& q, double alpha);
// −λ · mean(q) + mean((pi − a)²) with λ = Td3BcLambda(q, alpha); q [B], pi and a [B, A].
torch::Tensor Td3BcActorLoss(const torch::Tensor& q, const torch::Tensor& pi,
                             const torch::Tensor& a, double alpha);

// The dataset's per-dimension mean and σ + ε of `n` rows of `dim` floats (σ the population std, as
// numpy's default), accumulated in double.
void StateMoments(const float* rows, int64_t n, int dim, int64_t stride, double eps,
                  std::vector<float>* mean, std::vector<float>* denom);
// x ← (x − mean) / denom for `dim` floats at `x` (float arithmetic, the same wherever applied).
void NormalizeState(float* x, int dim, const std::vector<float>& mean,
                    const std::vector<float>& denom);

class Td3BcAgent : public Agent {
 public:
  Td3BcAgent(const StepLayout& layout, Td3BcConfig config, Rng& rng);

  // The state normalisation (StateMoments of the dataset's observations); Act applies it, and it
  // is saved with the agent. Unset: the identity.
  void SetStateNormalization(std::vector<float> mean, std::vector<float> denom);
  // π(normalised s) in both modes (offline evaluation acts deterministically; draws nothing).
  Action Act(const ObsView& obs, ActMode mode, Rng& rng) override;
  // One TD3+BC update on normalised states. The smoothing noise comes from the agent's own
  // stream (saved with it). Stats: critic_loss, q (mean Q_1 on the batch); on actor steps
  // actor_loss, lambda, bc_mse.
  UpdateStats Update(const ReplayBatch& batch);
  void Save(ArchiveWriter& archive, const std::string& prefix) const override;
  void Load(const ArchiveReader& archive, const std::string& prefix) override;
  int64_t updates() const { return updates_; }
  // min(Q_1, Q_2)(s, a) [B] of raw (unnormalised) observations [B, S], the state normalisation
  // applied as Act applies it, without gradient (the value-accuracy report's Q_θ).
  torch::Tensor Q(const torch::Tensor& obs, const torch::Tensor& act);

 private:
  StepLayout layout_;
  Td3BcConfig config_;
  Mlp actor_{nullptr}, actor_target_{nullptr};
  DoubleQCritic critic_{nullptr}, critic_target_{nullptr};
  std::unique_ptr<torch::optim::Optimizer> actor_opt_, critic_opt_;
  int64_t updates_ = 0;
  Rng noise_rng_;
  std::vector<float> state_mean_, state_denom_;  // μ_s and σ_s + ε; empty: no normalisation
  torch::Tensor obs_buf_;
  std::vector<float> act_buf_;
};

}  // namespace seer
