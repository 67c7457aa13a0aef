// Offline SEER (paper Algorithm 2, continuous setting; §4 "Offline Settings"): on a dataset
// relabelled by the learned reward r̂, each iteration samples one batch and
//   1. updates the conservative estimate (eq. loss_q_xi with T^β of eq. logsumexp_Q, read as
//      decisions.md item 6): V_ξ(s) ≈ β log E_{a∼D(·|s)} exp(Q_ξ(s, a)/β) by Gumbel regression,
//      Q_ξ(s, a) → r̂ + γ · not_done · V̄_ξ(s′), on the batch's own (s, a) only
//      (qhat/conservative_critic.h);
//   2. updates the backbone critic and the policy (eq. q_loss and continuous_pi_loss). The
//      backbone is IQL (rl/iql.h): V_θ by expectile regression on Q̄_θ, Q_θ → r̂ + γ V_θ(s′), and
//      the policy extracted by advantage-weighted regression, as the paper's offline paragraph
//      says ("to avoid out-of-sample actions ... advantage weighted regression"); the
//      regularizer η·L_reg (eq. pi_regularize) toward π̂(a|s) ∝ exp(Q_ξ(s, a)/τ_reg) is added to
//      the AWR actor loss, with ξ held constant. Two estimates of L_reg:
//        reverse_kl (the printed KL(π ‖ π̂), less log Z(s), constant in φ):
//          η · E_s E_{a∼π(·|s)}[log π(a|s) − Q_ξ(s, clip(a))/τ_reg],
//          a = tanh(μ(s)) + σ ε reparameterised, clip to the action box — out of sample for Q_ξ;
//        awr (the default; in-sample, the forward KL(π̂_D ‖ π) up to terms constant in φ, with
//          π̂_D ∝ D(a|s) exp(Q_ξ/τ_reg) the data-supported π̂):
//          η · (−E_D[min(exp((Q_ξ(s, a) − V_ξ(s))/τ_reg), clip) · log π(a|s)]).
// docs/algorithms/offline.md, "Offline SEER", lists the details and the deviations.
#pragma once

#include <torch/torch.h>

#include <memory>
#include <string>

#include "seer/qhat/conservative_critic.h"
#include "seer/rl/iql.h"
#include "seer/rl/offline_seer_config.h"

namespace seer {

// ---- Pure pieces (tested on hand-computed numbers). ----
// reverse_kl: η · mean(log_prob − q_xi / τ_reg), with log_prob = log π(a|s) and q_xi = Q_ξ(s, a)
// at actions a drawn from π (differentiable in both).
torch::Tensor OfflineSeerReverseKlLoss(const torch::Tensor& log_prob, const torch::Tensor& q_xi,
                                       double eta, double tau_reg);
// awr: η · (−mean(min(exp((q_xi − v_xi)/τ_reg), max_weight) · log_prob)) at the dataset's
// actions; the weights carry no gradient. `weights`, when given, receives them.
torch::Tensor OfflineSeerAwrLoss(const torch::Tensor& log_prob, const torch::Tensor& q_xi,
                                 const torch::Tensor& v_xi, double eta, double tau_reg,
                                 double max_weight, torch::Tensor* weights = nullptr);
// The reparameterised sample of N(mean, σ²), a = mean + exp(log_std) · eps ([B, A], log_std
// [A]), and that sample clipped to the action box [−1, 1] (the action Q_ξ is asked about).
struct BoxSample {
  torch::Tensor raw, clipped;
};
BoxSample ReparameterisedBoxSample(const torch::Tensor& mean, const torch::Tensor& log_std,
                                   const torch::Tensor& eps);
// The entropy of the diagonal Gaussian with log σ `log_std` [A]: Σ_i (log σ_i + ½ log(2πe)).
double DiagonalGaussianEntropy(const torch::Tensor& log_std);

// "awr" or "reverse_kl"; throws seer::Error naming the key offline_seer.reg otherwise.
void CheckOfflineSeerConfig(const OfflineSeerConfig& config);

class OfflineSeerAgent : public Agent {
 public:
  // The IQL backbone from `rng` exactly as IqlAgent draws it (so η = 0 is IQL's run bit for bit),
  // Q_ξ and V_ξ from `q_xi_rng`, the reverse-KL noise stream from `q_xi_rng` after them.
  OfflineSeerAgent(const StepLayout& layout, IqlConfig iql, OfflineSeerConfig seer, Rng& rng,
                   Rng& q_xi_rng);

  // IQL's deterministic action tanh(μ(s)).
  Action Act(const ObsView& obs, ActMode mode, Rng& rng) override;
  // One iteration of Algorithm 2 on a batch of the relabelled dataset: Q_ξ and V_ξ, then IQL's
  // update with η·L_reg in the actor loss. Stats: IQL's, xi_q_loss, xi_q_mean, xi_v_loss,
  // xi_v_mean, xi_z_clipped (ConservativeCritic's), entropy (of π, state-independent), and with
  // η > 0 reg_loss (η·L_reg) plus, for awr, reg_weight (the mean clipped weight) and xi_adv
  // (mean Q_ξ − V_ξ at the dataset's actions), for reverse_kl, kl (L_reg: the KL less log Z).
  UpdateStats Update(const ReplayBatch& batch);
  void Save(ArchiveWriter& archive, const std::string& prefix) const override;
  void Load(const ArchiveReader& archive, const std::string& prefix) override;

  int64_t updates() const { return iql_.updates(); }
  // The backbone's min_j Q_j(s, a) and Q_ξ(s, a), each [B], without gradient (the
  // value-accuracy report's Q_θ and Q_ξ).
  torch::Tensor QTheta(const torch::Tensor& obs, const torch::Tensor& act);
  torch::Tensor QXi(const torch::Tensor& obs, const torch::Tensor& act);

 private:
  OfflineSeerConfig config_;
  IqlAgent iql_;
  std::unique_ptr<ConservativeCritic> q_xi_;
  Rng noise_rng_;  // reverse_kl's ε, one generator seed per update
};

}  // namespace seer
