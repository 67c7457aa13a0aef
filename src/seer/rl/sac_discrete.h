// SAC for discrete actions (Christodoulou 2019) on the paper's network, PEBBLE's backbone for
// Sokoban (decisions.md item 3): actor π_φ(·|s) = softmax(logits), twin critics Q_1, Q_2 with hard
// target copies every `target_update_every` env steps (paper table: τ = 1, period 8000), a learned
// temperature α (initial 0.2). With SEER, the actor loss adds η · KL(π_∂A ‖ π̂), π renormalised
// over ∂A(s) (decisions.md item 5).
//   critic:  y = r̂ + γ (1 − d) Σ_a′ π(a′|s′) [min_j Q̄_j(s′, a′) − α log π(a′|s′)]
//   actor:   E_s Σ_a π(a|s) [α log π(a|s) − min_j Q_j(s, a)]
//   α:       −E_s Σ_a π(a|s) log α · (log π(a|s) + H̄),  H̄ = target entropy
#pragma once

#include <memory>

#include "seer/rl/learner.h"
#include "seer/rl/q_network.h"

namespace seer {

struct SacDiscreteConfig {
  double lr = 1e-4;                    // Adam learning rate of actor, critics and α (paper: 1e-4)
  double gamma = 0.99;                 // γ
  int64_t target_update_every = 8000;  // hard target update period, env steps (paper: 8000)
  double init_temperature = 0.2;       // α at the start (paper: 0.2)
  double target_entropy_scale = 0.98;  // H̄ = scale · log|A| (Christodoulou 2019)
  int64_t hidden = 128;                // FC width (paper: 128)
  int64_t conv_channels = 16;          // conv kernels (paper: 16)
};

// V(s′) = Σ_a π(a|s′) [min Q̄(s′, a) − α log π(a|s′)] from logits and the min target Q: [B].
torch::Tensor SoftValue(const torch::Tensor& logits, const torch::Tensor& min_q, double alpha);

class SacDiscreteAgent : public Learner, public MetaCritic {
 public:
  SacDiscreteAgent(const StepLayout& layout, std::vector<int64_t> obs_shape,
                   SacDiscreteConfig config, Rng& rng);

  Action Act(const ObsView& obs, ActMode mode, Rng& rng) override;
  UpdateStats Update(const ReplayBatch& batch, const DiscreteRegularizer* reg,
                     int64_t env_step) override;
  void ResetCritic(Rng& rng) override;
  torch::Tensor QValues(const torch::Tensor& obs) override;
  void Save(ArchiveWriter& archive, const std::string& prefix) const override;
  void Load(const ArchiveReader& archive, const std::string& prefix) override;
  double alpha() const { return log_alpha_.exp().item<double>(); }

  // MRN's inner step (MetaCritic) on the twin critics: V̄(s′) = Σ_a′ π(a′|s′) [min Q̄(s′, a′) −
  // α log π(a′|s′)] exactly (no draw; `rng` is unused), the inner loss the critic's own
  // (Q_1(s)[a] − y)² + (Q_2(s)[a] − y)², the SGD step with the agent's lr.
  std::pair<torch::Tensor, torch::Tensor> MrnVirtualQ(const ReplayBatch& batch,
                                                      const torch::Tensor& r_hat,
                                                      const torch::Tensor& outer_obs,
                                                      const torch::Tensor& outer_act,
                                                      Rng& rng) override;

 private:
  void BuildCritics(Rng& rng);
  void SetLearningRates();

  StepLayout layout_;
  std::vector<int64_t> shape_;
  SacDiscreteConfig config_;
  QNetwork actor_{nullptr}, q1_{nullptr}, q2_{nullptr}, q1_target_{nullptr}, q2_target_{nullptr};
  torch::Tensor log_alpha_;
  std::unique_ptr<torch::optim::Adam> actor_opt_, critic_opt_, alpha_opt_;
  double target_entropy_ = 0;
  int64_t last_target_update_ = 0;
  torch::Tensor obs_buf_;
};

}  // namespace seer
