// SEER's continuous conservative estimate (paper §3.2.2, decisions.md item 6): Q_ξ(s, a), an Mlp
// on [s, a] shaped like one SAC critic, and V_ξ(s) ≈ T^β Q_ξ(s) = β log E_{a∼D(·|s)} exp(Q_ξ(s,a)/β),
// the in-sample log-sum-exp that tends to the data's mean action value as β → ∞ and to its max as
// β → 0. V_ξ is fit by Gumbel regression as in Extreme Q-learning (Garg et al. 2023):
//   L_V = E_D[exp(z) − z − 1],  z = min((Q_ξ(s,a) − V_ξ(s)) / β, z_max),  Q_ξ held fixed,
// whose minimiser over V(s) is exactly T^β Q_ξ(s) when z stays below the clip. The clip caps
// exp(z) (XQL clips z at a maximum, 7 by default, for stability); a clipped row's loss is constant
// in V and gives no gradient, which is rare once V has caught up with Q. Then
//   L_Q = E_D[(Q_ξ(s,a) − r̂(s,a) − γ · not_done · V̄_ξ(s′))²]
// with V̄_ξ a soft target copy of V_ξ (τ 0.005). Both only ever see stored (s, a) pairs: the
// replay batches' observations and actions; no action is ever sampled or maximised over.
#pragma once

#include <torch/torch.h>

#include <functional>
#include <map>
#include <memory>
#include <string>

#include "seer/core/archive.h"
#include "seer/core/rng.h"
#include "seer/nn/mlp.h"
#include "seer/replay/replay_buffer.h"

namespace seer {

struct ConservativeCriticConfig {
  int64_t hidden = 256;     // width of Q_ξ's and V_ξ's hidden layers (a SAC critic's width)
  int depth = 2;            // hidden layers
  double q_lr = 3e-4;       // Adam learning rate of Q_ξ
  double v_lr = 3e-4;       // Adam learning rate of V_ξ
  double gamma = 0.99;      // γ
  double beta = 6.0;        // β of T^β (decisions.md item 6: 6)
  double max_z = 7.0;       // clip of z = (Q − V)/β from above (XQL's default max clip)
  double tau = 0.005;       // soft update rate of the V̄_ξ target
};

// ---- Pure pieces. ----
// Gumbel regression loss E[exp(z) − z − 1], z = min((q − v)/β, max_z); q is detached.
torch::Tensor GumbelRegressionLoss(const torch::Tensor& q, const torch::Tensor& v, double beta,
                                   double max_z);
// T^β of a sample: β log mean exp(q/β) (computed stably, via logsumexp), over dim 0.
torch::Tensor LogMeanExp(const torch::Tensor& q, double beta);

using ModuleInit = std::function<void(torch::nn::Module&, Rng&)>;

class ConservativeCritic {
 public:
  // Parameters drawn by `init` from `rng` (default: PyTorch's fan-in uniform, InitFanInUniform;
  // pass seer::InitOrthogonal from nn/init.h for SAC's initialisation).
  ConservativeCritic(int64_t obs_size, int64_t act_size, ConservativeCriticConfig config, Rng& rng,
                     const ModuleInit& init = {});

  // One V_ξ step (Gumbel regression on the batch's (s, a)), one Q_ξ step, one V̄ update. The
  // batch's reward column is r̂. Stats: v_loss, q_loss, q_mean, v_mean, z_clipped (the share of
  // the batch whose z reached the clip).
  std::map<std::string, double> Update(const ReplayBatch& batch);
  // The names of Update's stats, known before the first update (the trainer's updates.csv
  // columns).
  static std::vector<std::string> StatNames() {
    return {"q_loss", "q_mean", "v_loss", "v_mean", "z_clipped"};
  }
  // Q_ξ(obs [B, S], act [B, A]) → [B]. Differentiable in act; Q_ξ's own parameters take no
  // gradient outside Update (the regularizer treats ξ as constant).
  torch::Tensor Q(const torch::Tensor& obs, const torch::Tensor& act);
  // V_ξ(obs) → [B] (no gradient).
  torch::Tensor V(const torch::Tensor& obs);

  void Save(ArchiveWriter& archive, const std::string& prefix) const;
  void Load(const ArchiveReader& archive, const std::string& prefix);
  const ConservativeCriticConfig& config() const { return config_; }

 private:
  void SetTrainable(bool on);

  ConservativeCriticConfig config_;
  Mlp q_{nullptr}, v_{nullptr}, v_target_{nullptr};
  std::unique_ptr<torch::optim::Adam> q_opt_, v_opt_;
};

}  // namespace seer
