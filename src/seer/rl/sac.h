// SAC for continuous actions as in B_Pref / PEBBLE (Haarnoja et al. 2018; algorithms.md §b.1):
// a double-Q critic Q_1, Q_2 on [s, a], a tanh-Gaussian actor with log σ bounded to [−5, 2] by
// B_Pref's tanh rescaling, a learned temperature α (initial 0.1, target entropy −|A|), soft target
// updates (τ 0.005) every `critic_target_update_frequency` updates, orthogonal initialisation with
// zero biases. Actions lie in [−1, 1]^|A| (the environment rescales).
//   critic:  y = r̂ + γ · not_done · (min_j Q̄_j(s′, ã′) − α log π(ã′|s′)),  ã′ ∼ π(·|s′)
//            L = E[(Q_1(s, a) − y)²] + E[(Q_2(s, a) − y)²]
//   actor:   E_s[α log π(ã|s) − min_j Q_j(s, ã)],  ã ∼ π(·|s) reparameterised
//            + η · E_s[log π(ã|s) − Q_ξ(s, ã)/τ_reg] with SEER's regularizer (decisions.md item 7:
//            KL(π_φ ‖ π̂) with π̂ ∝ exp(Q_ξ/τ_reg), less log Z(s), which is constant in φ)
//   α:       E_s[α · (−log π(ã|s) − H̄)] with the log-probability detached (B_Pref's form)
// The "lean" form of performance.md: targets under NoGradGuard, no critic weight gradients in the
// actor step (critic parameters are frozen there), every random draw from seer::Rng.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "seer/nn/init.h"
#include "seer/nn/mlp.h"
#include "seer/rl/learner.h"

namespace seer {

enum class OptimizerKind { kAdam, kAdamW };

struct SacConfig {
  int64_t hidden = 1024;                  // width of every hidden layer, actor and critic (B_Pref DMC: 1024)
  int depth = 2;                          // hidden layers (B_Pref DMC: 2)
  int64_t batch = 1024;                   // minibatch size; the trainer samples it (B_Pref DMC: 1024)
  double actor_lr = 1e-4;                 // actor learning rate (per task: 5e-4 cheetah/walker, 1e-4 quadruped)
  double critic_lr = 1e-4;                // critic learning rate (same per-task values)
  double alpha_lr = 1e-4;                 // temperature learning rate (B_Pref: 1e-4)
  double beta1 = 0.9, beta2 = 0.999;      // Adam betas, all three optimizers (B_Pref: 0.9, 0.999)
  OptimizerKind optimizer = OptimizerKind::kAdam;  // Adam (B_Pref) or AdamW
  double weight_decay = 0.01;             // AdamW's decoupled weight decay (unused with Adam)
  double gamma = 0.99;                    // γ, discount
  double tau = 0.005;                     // soft target update rate (B_Pref critic_tau)
  int64_t critic_target_update_frequency = 2;  // soft target update every this many updates
  int64_t actor_update_frequency = 1;     // actor and α step every this many updates
  double init_temperature = 0.1;          // α at the start (B_Pref: 0.1)
  bool learnable_temperature = true;      // tune α towards the target entropy
  double target_entropy_per_dim = -1.0;   // H̄ = this · |A| (B_Pref: −|A|)
  double log_std_min = -5.0, log_std_max = 2.0;  // log σ bounds (B_Pref: [−5, 2])
};

// Presets (decisions.md item 12). `task` names the DMC task: "cheetah_run", "walker_walk",
// "quadruped_walk" (also accepted with a "dmc-"/"dmc_" prefix and '-' for '_'); lr 5e-4 for
// cheetah and walker, 1e-4 for quadruped; unknown tasks get B_Pref's default 1e-4.
SacConfig SacPaperPreset(const std::string& task);  // 1024 × 2, batch 1024
SacConfig SacCpuPreset(const std::string& task);    // 256 × 2, batch 256

// (InitOrthogonal and SoftUpdate live in nn/init.h.)

// ---- Pure pieces, testable on hand-made numbers. ----
// B_Pref's log σ bound: log σ = lo + ½ (hi − lo)(tanh(raw) + 1).
torch::Tensor BoundLogStd(const torch::Tensor& raw, double lo, double hi);
// log π(tanh u | s) for pre-squash samples u [B, A] of N(μ, σ²): [B]. The change of variables uses
// the numerically stable form of B_Pref/SB3, log(1 − tanh(u)²) = 2 (log 2 − u − softplus(−2u)),
// which is exact (no ε): log π = Σ_i [log N(u_i; μ_i, σ_i) − 2 (log 2 − u_i − softplus(−2 u_i))].
torch::Tensor TanhGaussianLogProb(const torch::Tensor& u, const torch::Tensor& mu,
                                  const torch::Tensor& log_std);
// The reparameterised tanh-Gaussian sample and its log-probability as one autograd node (the
// composition BoundLogStd → u = μ + σ ε → (tanh u, TanhGaussianLogProb) is ≈ 25 small tensor
// ops forward and as many backward, ≈ 3% of a 256-wide SAC update). raw: the actor's output
// [B, 2A] = (μ, raw log σ); eps: ε ~ N(0, 1) [B, A], no gradient. Returns (a = tanh u [B, A],
// log π(a | s) [B]), computed per element in single precision. The backward uses z = ε exactly
// (the composition's (u − μ)/σ, whose gradient in μ and log σ is zero in exact arithmetic):
//   ∂logπ/∂u = 2a, ∂logπ/∂log σ = −1 (direct), ∂a/∂u = 1 − a², ∂u/∂μ = 1, ∂u/∂log σ = σ ε,
//   ∂log σ/∂raw = ½ (hi − lo)(1 − tanh(raw)²).
std::pair<torch::Tensor, torch::Tensor> TanhGaussianSample(const torch::Tensor& raw,
                                                           const torch::Tensor& eps, double lo,
                                                           double hi);
// y = r + γ · not_done · (min_q_next − α · logp_next), all [B].
torch::Tensor SacCriticTarget(const torch::Tensor& reward, const torch::Tensor& not_done,
                              const torch::Tensor& min_q_next, const torch::Tensor& logp_next,
                              double alpha, double gamma);
// E[α logp − min_q].
torch::Tensor SacActorLoss(const torch::Tensor& logp, const torch::Tensor& min_q, double alpha);
// E[α · (−logp − H̄)], logp detached; its gradient in log α is α · E[−logp − H̄].
torch::Tensor TemperatureLoss(const torch::Tensor& log_alpha, const torch::Tensor& logp,
                              double target_entropy);
// The soft Monte-Carlo return the critic target estimates, for every step of consecutive
// episodes (`episode_end` = one past each episode's last step, increasing):
//   G_t = r_t + γ (G_{t+1} − α logp_{t+1}),  G = r at an episode's last step.
// α = 0 gives the plain discounted return.
std::vector<double> SoftMonteCarloReturns(const std::vector<float>& reward,
                                          const std::vector<double>& logp,
                                          const std::vector<int64_t>& episode_end, double gamma,
                                          double alpha);
// SEER's KL term less log Z: E[logp − q_xi / τ_reg] (decisions.md item 7).
torch::Tensor ContinuousKlTerm(const torch::Tensor& logp, const torch::Tensor& q_xi, double tau_reg);
// The actor loss's regularizer term: η · ContinuousKlTerm(logp, q_xi, τ_reg), or with
// `alpha_temperature` η · α · ContinuousKlTerm(logp, q_xi, α) = η · E[α logp − q_xi].
torch::Tensor ContinuousRegularizerLoss(const torch::Tensor& logp, const torch::Tensor& q_xi,
                                        double eta, double tau_reg, bool alpha_temperature,
                                        double alpha);

// Q_ξ(obs [B, S], act [B, A]) → [B], differentiable in act (the regularizer's reference critic;
// ConservativeCritic::Q fits, see qhat/conservative_critic.h). rl does not depend on qhat's class.
using ContinuousQ = std::function<torch::Tensor(const torch::Tensor& obs, const torch::Tensor& act)>;

// SEER's continuous regularizer: weight η and the reference temperature τ_reg (paper: 1).
// `enabled` lets the trainer switch it off for PEBBLE's unsupervised pre-training, which comes
// before Algorithm 1's loop (the paper regularizes only there: from the first r̂ on, with Q_ξ
// untrained at that step and learning alongside the actor, as Algorithm 1 updates them).
// `alpha_temperature` (SAC only; not the paper's printed form, results/dmc/PLAN.md change 3):
// π̂ ∝ exp(Q_ξ/α) with SAC's current α in place of τ_reg, and the KL weighted by α as SAC's own
// actor loss α·KL(π ‖ exp(Q_θ/α)/Z) is, so the term is η·E[α log π − Q_ξ] and the policy's
// entropy stays under SAC's temperature tuning.
struct ContinuousRegularizer {
  ContinuousQ q_xi;
  double eta = 6.0;
  double tau_reg = 1.0;
  bool alpha_temperature = false;
  bool enabled = true;
  bool active() const { return q_xi && eta > 0 && enabled; }
};

// Twin critics, each an Mlp on [s, a] → 1.
class DoubleQCriticImpl : public torch::nn::Module {
 public:
  DoubleQCriticImpl(int64_t obs, int64_t act, int64_t hidden, int depth);
  // (Q_1(s, a), Q_2(s, a)), each [B].
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& obs, const torch::Tensor& act);

 private:
  Mlp q1_{nullptr}, q2_{nullptr};
};
TORCH_MODULE(DoubleQCritic);

// Tanh-Gaussian actor: an Mlp s → (μ, raw log σ), log σ bounded by BoundLogStd.
class GaussianActorImpl : public torch::nn::Module {
 public:
  GaussianActorImpl(int64_t obs, int64_t act, int64_t hidden, int depth, double log_std_min,
                    double log_std_max);
  // (μ, log σ), each [B, A].
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& obs);
  // The network's output (μ, raw log σ) [B, 2A], before the bound.
  torch::Tensor raw(const torch::Tensor& obs) { return net_->forward(obs); }
  double log_std_min() const { return lo_; }
  double log_std_max() const { return hi_; }

 private:
  Mlp net_{nullptr};
  int64_t act_;
  double lo_, hi_;
};
TORCH_MODULE(GaussianActor);

// Adam or AdamW over `params` (shared by SAC and TD3).
std::unique_ptr<torch::optim::Optimizer> MakeOptimizer(std::vector<torch::Tensor> params, double lr,
                                                       double beta1, double beta2,
                                                       OptimizerKind kind, double weight_decay);
// Re-sets the learning rate of every group (libtorch 1.13 does not restore it on load).
void SetLearningRate(torch::optim::Optimizer& opt, double lr, OptimizerKind kind);

// A twin critic, its frozen target copy (equal at the start) and the critic's optimizer, the
// critic orthogonally initialised from `rng` (shared by SAC and TD3, and by their ResetCritic).
struct TwinCritic {
  DoubleQCritic critic{nullptr}, target{nullptr};
  std::unique_ptr<torch::optim::Optimizer> optimizer;
};
TwinCritic MakeTwinCritic(const StepLayout& layout, int64_t hidden, int depth, double lr,
                          double beta1, double beta2, OptimizerKind kind, double weight_decay,
                          Rng& rng);
// SEER's continuous regularizer with its arguments checked (τ_reg > 0).
ContinuousRegularizer MakeContinuousRegularizer(ContinuousQ q_xi, double eta, double tau_reg);

class SacAgent : public Learner, public MetaCritic {
 public:
  SacAgent(const StepLayout& layout, SacConfig config, Rng& rng);

  // kExplore: tanh(μ + σ ε), ε ∼ N(0, I) drawn from `rng`; kEvaluate: tanh(μ).
  Action Act(const ObsView& obs, ActMode mode, Rng& rng) override;
  // kExplore's draw (the same draws from `rng`) and its log-probability log π(a|s), the term the
  // critic's target subtracts (value diagnostics).
  Action ActWithLogProb(const ObsView& obs, Rng& rng, double* log_prob);
  // One SAC update. `reg` (discrete) must be null; the continuous regularizer is SetRegularizer's.
  // The reparameterisation noise of the update comes from the agent's own stream (seeded from the
  // constructor's Rng, saved with the agent). Stats: critic_loss, actor_loss, alpha, entropy
  // (−mean log π of the actor's samples), alpha_loss; kl when the regularizer is on.
  UpdateStats Update(const ReplayBatch& batch, const DiscreteRegularizer* reg,
                     int64_t env_step) override;
  void ResetCritic(Rng& rng) override;
  // min_j Q_j(s, tanh μ(s)): [B, 1] (the value of the evaluation action; diagnostics).
  torch::Tensor QValues(const torch::Tensor& obs) override;
  void Save(ArchiveWriter& archive, const std::string& prefix) const override;
  void Load(const ArchiveReader& archive, const std::string& prefix) override;

  // SEER's regularizer (decisions.md item 7); an empty q_xi or η = 0 turns it off.
  void SetRegularizer(ContinuousQ q_xi, double eta, double tau_reg = 1.0,
                      bool alpha_temperature = false);
  void ClearRegularizer() { reg_ = ContinuousRegularizer{}; }
  // Switches a set regularizer off (the unsupervised phase) or on again; no state is saved.
  void EnableRegularizer(bool on) { reg_.enabled = on; }
  bool regularizer_active() const { return reg_.active(); }
  // The update stat holding the KL term (logged when the regularizer is active).
  static constexpr const char* kRegularizerStat = "kl";

  // MRN's inner step (MetaCritic): V̄(s′) = min Q̄(s′, ã′) − α log π(ã′|s′), ã′ drawn with
  // noise from `rng`.
  std::pair<torch::Tensor, torch::Tensor> MrnVirtualQ(const ReplayBatch& batch,
                                                      const torch::Tensor& r_hat,
                                                      const torch::Tensor& outer_obs,
                                                      const torch::Tensor& outer_act,
                                                      Rng& rng) override;

  // The critic's pair (Q_1, Q_2) on a batch (no gradient).
  std::pair<torch::Tensor, torch::Tensor> Critic(const torch::Tensor& obs, const torch::Tensor& act);
  double alpha() const { return log_alpha_.exp().item<double>(); }
  int64_t updates() const { return updates_; }
  const SacConfig& config() const { return config_; }

 private:
  void BuildCritic(Rng& rng);
  void SetLearningRates();
  // Act's draw; with `log_prob`, also log π(a|s) of the explored action.
  Action Draw(const ObsView& obs, ActMode mode, Rng& rng, double* log_prob);
  // A draw of tanh-Gaussian actions and their log-probabilities, noise from `gen`.
  std::pair<torch::Tensor, torch::Tensor> Sample(const torch::Tensor& obs, at::Generator& gen);

  StepLayout layout_;
  SacConfig config_;
  GaussianActor actor_{nullptr};
  DoubleQCritic critic_{nullptr}, critic_target_{nullptr};
  torch::Tensor log_alpha_;
  std::unique_ptr<torch::optim::Optimizer> actor_opt_, critic_opt_, alpha_opt_;
  double target_entropy_ = 0;
  int64_t updates_ = 0;
  Rng noise_rng_;  // seeds the update's torch generator; part of the saved state
  ContinuousRegularizer reg_;
  torch::Tensor obs_buf_;
  std::vector<float> act_buf_;
};

}  // namespace seer
