// Implicit Q-Learning (Kostrikov, Nair & Levine 2022; algorithms.md §b.6), the offline learner of
// `seer offline method=iql` and the backbone of the learned-reward methods. Every loss below uses
// only dataset actions, never an action the policy proposes:
//   value (eq. 5):   L_V = E[ L_2^τ( min_j Q̄_j(s, a) − V(s) ) ],  L_2^τ(u) = |τ − 1(u < 0)| · u²
//   critic (eq. 6):  L_Q = Σ_j E[ (r + γ · not_done · V(s′) − Q_j(s, a))² ]
//   actor (eq. 7):   L_π = −E[ min(exp(β · (min_j Q̄_j(s, a) − V(s))), 100) · log π(a|s) ]
// with Q̄ the Polyak-averaged target critic (rate 0.005). One update runs them in the reference
// code's order: V on Q̄, then the actor on Q̄ and the new V, then Q on the new V, then Q̄.
// The policy is a Gaussian N(tanh(μ(s)), σ²) with a state-independent log σ clipped to [−5, 2]
// (tanh on the mean, no tanh-squashed distribution); evaluation acts with tanh(μ(s)). The actor's
// learning rate follows a cosine decay to 0 over `schedule_steps` updates.
// docs/algorithms/offline.md lists the implementation details and the deviations.
#pragma once

#include <torch/torch.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "seer/nn/mlp.h"
#include "seer/replay/replay_buffer.h"
#include "seer/rl/iql_config.h"
#include "seer/rl/learner.h"
#include "seer/rl/sac.h"

namespace seer {

// ---- Pure losses (tested on hand-computed numbers). ----
// L_2^τ(u) averaged: mean(|τ − 1(u < 0)| · u²), u = q − v.
torch::Tensor ExpectileLoss(const torch::Tensor& diff, double expectile);
// The AWR weights min(exp(β · adv), max_weight), without gradient.
torch::Tensor AwrWeights(const torch::Tensor& adv, double temperature, double max_weight);
// −mean(weights · log_prob).
torch::Tensor AwrActorLoss(const torch::Tensor& log_prob, const torch::Tensor& weights);
// log N(a; mean, exp(log_std)²) summed over the action dimensions: [B, A] → [B]; log_std [A].
torch::Tensor DiagonalGaussianLogProb(const torch::Tensor& a, const torch::Tensor& mean,
                                      const torch::Tensor& log_std);
// lr · ½ (1 + cos(π · min(t, T) / T)) (optax's cosine_decay_schedule with α = 0).
double CosineLearningRate(double lr, int64_t t, int64_t total);

// The IQL policy: μ(s) = tanh(Mlp(s)), log σ a free parameter per action dimension.
class IqlActorImpl : public torch::nn::Module {
 public:
  IqlActorImpl(int64_t obs, int64_t act, int64_t hidden, int depth);
  // tanh(μ(s)): [B, A].
  torch::Tensor Mean(const torch::Tensor& obs);
  // log σ clipped to [lo, hi]: [A].
  torch::Tensor LogStd(double lo, double hi) const;

 private:
  Mlp net_{nullptr};
  torch::Tensor log_std_;
};
TORCH_MODULE(IqlActor);

// An extra term of IQL's actor loss (offline SEER's regularizer, rl/offline_seer.h). Given the
// batch, π's mean tanh(μ(s)) [B, A], its clipped log σ [A] and log π(a|s) of the batch's actions
// [B] (all three differentiable in π's parameters), it returns a scalar that is added to L_π
// before the actor's step, and may add its own statistics to `stats`.
using IqlActorTerm =
    std::function<torch::Tensor(const ReplayBatch& batch, const torch::Tensor& mean,
                                const torch::Tensor& log_std, const torch::Tensor& log_prob,
                                UpdateStats& stats)>;

class IqlAgent : public Agent {
 public:
  // A continuous task's layout; networks drawn from `rng`.
  IqlAgent(const StepLayout& layout, IqlConfig config, Rng& rng);

  // tanh(μ(s)) in both modes (IQL evaluates with temperature 0; exploration is never needed
  // offline). Draws nothing from `rng`.
  Action Act(const ObsView& obs, ActMode mode, Rng& rng) override;
  // One IQL update on a batch of dataset transitions (actions already clipped to ±(1 − 1e-5)).
  // Stats: value_loss, critic_loss, actor_loss, q (mean min Q̄), v, adv (mean Q̄ − V),
  // weight (mean AWR weight), log_std (mean), actor_lr. `extra`, when given, is added to the
  // actor's loss (actor_loss stays the AWR term alone); without it the update is plain IQL.
  UpdateStats Update(const ReplayBatch& batch, const IqlActorTerm& extra = {});
  void Save(ArchiveWriter& archive, const std::string& prefix) const override;
  void Load(const ArchiveReader& archive, const std::string& prefix) override;
  int64_t updates() const { return updates_; }
  // π's log σ clipped as the update uses it: [A], without gradient.
  torch::Tensor log_std() const;
  // min_j Q_j(s, a) of the online critic [B], without gradient (the value-accuracy report's Q_θ).
  torch::Tensor Q(const torch::Tensor& obs, const torch::Tensor& act);

 protected:
  // Learners on IQL's networks (IPL, rl/ipl.h) share them, Act, Save and Load.
  StepLayout layout_;
  IqlConfig config_;
  IqlActor actor_{nullptr};
  DoubleQCritic critic_{nullptr}, critic_target_{nullptr};
  Mlp value_{nullptr};
  std::unique_ptr<torch::optim::Optimizer> actor_opt_, critic_opt_, value_opt_;
  int64_t updates_ = 0;
  torch::Tensor obs_buf_;
  std::vector<float> act_buf_;
};

}  // namespace seer
