// TD3 (Fujimoto et al. 2018), SEER's secondary continuous backbone (decisions.md item 8): a
// deterministic actor μ_φ(s) = tanh(Mlp(s)), a double-Q critic on [s, a], target copies of both
// updated softly (τ 0.005) with the actor every `policy_delay` critic updates.
//   critic:  ã′ = clip(μ̄(s′) + clip(σ̃ ε, −c, c), −1, 1),  ε ∼ N(0, I)  (target policy smoothing)
//            y = r̂ + γ · not_done · min_j Q̄_j(s′, ã′);  L = Σ_j E[(Q_j(s, a) − y)²]
//   actor:   −E_s[Q_1(s, μ_φ(s))]
//            + SEER: −(η/τ_reg) · E_{s,ε}[Q_ξ(s, clip(μ_φ(s) + σ ε, −1, 1))]
// The SEER term: read the deterministic policy as N(μ_φ(s), σ² I) with σ the exploration noise.
// KL(π_φ ‖ π̂) with π̂ ∝ exp(Q_ξ/τ_reg) is then E_{a∼π_φ}[log π_φ(a|s)] − E[Q_ξ(s, a)]/τ_reg +
// log Z(s); the first term is the Gaussian's negative entropy, constant in φ, and log Z does not
// depend on φ, so only −(η/τ_reg) E_ε[Q_ξ(s, μ_φ(s) + σ ε)] remains (one ε per state; the sample
// is clipped to the action box, where Q_ξ has seen data, which zeroes its gradient outside it).
#pragma once

#include <memory>
#include <string>

#include "seer/rl/sac.h"

namespace seer {

struct Td3Config {
  int64_t hidden = 256;               // width of every hidden layer (Fujimoto: 256)
  int depth = 2;                      // hidden layers
  int64_t batch = 256;                // minibatch size; the trainer samples it (Fujimoto: 256)
  double actor_lr = 3e-4;             // actor learning rate (Fujimoto: 3e-4)
  double critic_lr = 3e-4;            // critic learning rate (Fujimoto: 3e-4)
  double beta1 = 0.9, beta2 = 0.999;  // Adam betas
  OptimizerKind optimizer = OptimizerKind::kAdam;  // Adam or AdamW
  double weight_decay = 0.01;      // AdamW's decoupled weight decay (unused with Adam)
  double gamma = 0.99;             // γ
  double tau = 0.005;              // soft target update rate
  int64_t policy_delay = 2;        // actor and targets step every this many critic updates
  double policy_noise = 0.2;       // σ̃ of the target policy smoothing
  double noise_clip = 0.5;         // c, clip of the smoothing noise
  double exploration_noise = 0.1;  // σ of the Gaussian exploration noise (also the σ of the
                                   // regularizer's reading of the policy)
};

// Target policy smoothing: clip(mu_next + clip(policy_noise · eps, −c, c), −1, 1).
torch::Tensor Td3SmoothedAction(const torch::Tensor& mu_next, const torch::Tensor& eps,
                                double policy_noise, double noise_clip);
// y = r + γ · not_done · min_q_next.
torch::Tensor Td3CriticTarget(const torch::Tensor& reward, const torch::Tensor& not_done,
                              const torch::Tensor& min_q_next, double gamma);
// One TD3 critic step, shared with TD3+BC (td3bc.h): the smoothed target action ã′ from
// `actor_target` with ε drawn from `gen`, y = r + γ · not_done · min_j Q̄_j(s′, ã′) without
// gradient, then one step of `critic_opt` on L = Σ_j E[(Q_j(s, a) − y)²]. Returns L and Q_1(s, a).
struct Td3CriticStepResult {
  torch::Tensor loss;
  torch::Tensor q1;
};
Td3CriticStepResult Td3CriticStep(const ReplayBatch& b, Mlp& actor_target, DoubleQCritic& critic,
                                  DoubleQCritic& critic_target, torch::optim::Optimizer& critic_opt,
                                  at::Generator& gen, double gamma, double policy_noise,
                                  double noise_clip);
// The SEER surrogate −(η/τ_reg) · E[q_xi] of Q_ξ at the noisy actions.
torch::Tensor Td3RegularizerTerm(const torch::Tensor& q_xi, double eta, double tau_reg);

class Td3Agent : public Learner {
 public:
  Td3Agent(const StepLayout& layout, Td3Config config, Rng& rng);

  // kExplore: clip(μ(s) + σ ε, −1, 1), ε from `rng`; kEvaluate: μ(s).
  Action Act(const ObsView& obs, ActMode mode, Rng& rng) override;
  // One critic update, and every policy_delay-th call an actor and target update. `reg` must be
  // null (SetRegularizer gives the continuous one). Stats: critic_loss; actor_loss (and reg, the
  // SEER surrogate's value, when on) on actor steps.
  UpdateStats Update(const ReplayBatch& batch, const DiscreteRegularizer* reg,
                     int64_t env_step) override;
  // New critic, critic target and critic optimizer; the actor is kept.
  void ResetCritic(Rng& rng) override;
  // min_j Q_j(s, μ(s)): [B, 1].
  torch::Tensor QValues(const torch::Tensor& obs) override;
  void Save(ArchiveWriter& archive, const std::string& prefix) const override;
  void Load(const ArchiveReader& archive, const std::string& prefix) override;

  void SetRegularizer(ContinuousQ q_xi, double eta, double tau_reg = 1.0);
  void ClearRegularizer() { reg_ = ContinuousRegularizer{}; }
  // As SacAgent::EnableRegularizer.
  void EnableRegularizer(bool on) { reg_.enabled = on; }
  bool regularizer_active() const { return reg_.active(); }
  // The update stat holding the regularizer's surrogate (logged when it is active).
  static constexpr const char* kRegularizerStat = "reg";
  int64_t updates() const { return updates_; }

 private:
  void BuildCritic(Rng& rng);

  StepLayout layout_;
  Td3Config config_;
  Mlp actor_{nullptr}, actor_target_{nullptr};
  DoubleQCritic critic_{nullptr}, critic_target_{nullptr};
  std::unique_ptr<torch::optim::Optimizer> actor_opt_, critic_opt_;
  int64_t updates_ = 0;
  Rng noise_rng_;
  ContinuousRegularizer reg_;
  torch::Tensor obs_buf_;
  std::vector<float> act_buf_;
};

}  // namespace seer
