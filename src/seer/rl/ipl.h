// Inverse Preference Learning on the IQL backbone (Hejna & Sadigh 2023, "Inverse Preference
// Learning: Preference-based RL without a Reward Function"; algorithms.md §b.6, §c.11): no reward
// network. The reward a Q-function implies through the inverse Bellman operator,
//   r_j(s, a) = Q_j(s, a) − γ · not_done · V(s′)                        (IPL eq. 5, IQL's V)
// is summed over each segment of a labelled pair, and the preference loss is the Bradley–Terry
// cross-entropy on those sums (IPL eq. 6):
//   logit_j = Σ_t r_j(σ2_t) − Σ_t r_j(σ1_t),   L_p = Σ_j BCE(logit_j, y),  y = P(σ2 ≻ σ1)
// with the χ² regularizer of the implied reward over the labelled steps and the unlabelled
// dataset batch mixed (IPL eq. 8 with ψ(r) = c r²):
//   L_χ² = Σ_j c · [(1 − w) · E_fb[r_j²] + w · E_data[r_j²]]
// V(s′) inside r is the current value network without gradient, clipped to ±1/(c(1 − γ)) when
// target clipping is on (the largest value a χ²-regularised reward allows). V and π are IQL's
// (rl/iql.h: V the τ-expectile of min_j Q̄_j, π by AWR with exp(β(min Q̄ − V)) clipped at 100),
// each on the same (1 − w, w) mixture of labelled steps and dataset transitions. One update:
// V, then π, then Q on L_p + L_χ², then Q̄ (IQL's order). docs/algorithms/ipl.md has the details.
#pragma once

#include <torch/torch.h>

#include <memory>
#include <string>

#include "seer/nn/mlp.h"
#include "seer/replay/replay_buffer.h"
#include "seer/rl/iql.h"
#include "seer/rl/ipl_config.h"

namespace seer {

// Labelled segment pairs, step-aligned: P pairs of T steps each.
struct PreferenceBatch {
  torch::Tensor obs1, act1, next_obs1, not_done1;  // [P, T, ds], [P, T, da], [P, T, ds], [P, T]
  torch::Tensor obs2, act2, next_obs2, not_done2;
  torch::Tensor label;  // [P]: the target P(σ2 ≻ σ1): 1 σ2 preferred, 0 σ1, 0.5 equal
};

// ---- Pure losses (tested on hand-computed numbers). ----
// r = q − γ · not_done · v_next (all the same shape).
torch::Tensor IplImpliedReward(const torch::Tensor& q, const torch::Tensor& v_next,
                               const torch::Tensor& not_done, double gamma);
// BCE-with-logits of Σ_t r2 − Σ_t r1 against `label`, averaged over the pairs; r1, r2 [P, T].
torch::Tensor IplPreferenceLoss(const torch::Tensor& r1, const torch::Tensor& r2,
                                const torch::Tensor& label);
// (1 − w) · mean(a) + w · mean(b): the mixture of labelled steps and dataset transitions.
torch::Tensor MixedMean(const torch::Tensor& a, const torch::Tensor& b, double w);
// c · [(1 − w) · mean(r_fb²) + w · mean(r_data²)].
torch::Tensor Chi2Regularizer(const torch::Tensor& r_fb, const torch::Tensor& r_data, double c,
                              double w);
// The share of the decisive pairs (label not 0.5) whose logit has the label's sign (logit > 0:
// σ2 preferred); NaN without a decisive pair. logit, label [P].
double IplAccuracy(const torch::Tensor& logit, const torch::Tensor& label);
// The bound of V(s′) under target clipping: 1 / (c (1 − γ)).
double IplValueBound(double c, double gamma);

// IQL's networks, Act, Save and Load (the checkpoint is IQL's layout); only the update differs.
class IplAgent : public IqlAgent {
 public:
  // A continuous task's layout; networks drawn from `rng` as IQL's (π, V, Q, Q̄).
  IplAgent(const StepLayout& layout, IqlConfig iql, IplConfig ipl, Rng& rng);

  // One update on labelled pairs and a batch of dataset transitions (whose rewards are never
  // read). Stats: pref_loss, chi2, critic_loss (their sum), pref_accuracy (the members' mean
  // logit against the decisive labels; absent from an update whose pairs are all equal), r_fb,
  // r_data (mean implied reward), value_loss, actor_loss, q, v, adv, weight, log_std, actor_lr.
  UpdateStats Update(const PreferenceBatch& pref, const ReplayBatch& data);
  // The implied reward min_j r_j(s, a) of transitions (the value-accuracy report's reward).
  torch::Tensor ImpliedReward(const torch::Tensor& obs, const torch::Tensor& act,
                              const torch::Tensor& next_obs, const torch::Tensor& not_done);
  // The members' mean logit Σ_t r(σ2_t) − Σ_t r(σ1_t) of each pair [P], without gradient.
  torch::Tensor PairLogits(const PreferenceBatch& pref);

 private:
  // Both members' implied rewards [2, N] for N transitions, V(s′) without gradient.
  std::pair<torch::Tensor, torch::Tensor> Rewards(const torch::Tensor& obs, const torch::Tensor& act,
                                                  const torch::Tensor& next_obs,
                                                  const torch::Tensor& not_done);

  IplConfig ipl_;
};

}  // namespace seer
