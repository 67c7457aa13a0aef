// DQN (Mnih et al. 2015) on the paper's discrete network, with SEER's regularizer:
//   L(θ) = E[(Q_θ(s,a) − y)²] + η · KL(π_θ(s) ‖ π̂(s)),  y = r̂ + γ (1 − d) max_a′ Q_θ̄(s′, a′)
// (paper §3.2.1: the TD loss eq. and L_reg; decisions.md items 3 and 5). ε-greedy exploration
// decays linearly; the target network is copied every `target_update_every` environment steps.
#pragma once

#include <memory>
#include <string>

#include "seer/rl/learner.h"
#include "seer/rl/q_network.h"

namespace seer {

enum class TdLoss { kSquared, kHuber };

struct DqnConfig {
  double lr = 1e-4;                  // Adam learning rate (paper table: 1e-4)
  double gamma = 0.99;               // γ, discount
  int64_t target_update_every = 8000;  // hard target update period in env steps (paper: 8000)
  double eps_start = 1.0;            // ε at the first step
  double eps_end = 0.01;             // ε after the decay
  double eps_fraction = 0.5;         // share of the run over which ε decays (CEER: half)
  int64_t total_steps = 1000000;     // run length, for the ε schedule
  TdLoss loss = TdLoss::kSquared;    // the paper's squared TD error; Huber as CEER
  int64_t hidden = 128;              // FC width (paper: 128)
  int64_t conv_channels = 16;        // conv kernels (paper: 16)
};

// Pure pieces, testable on hand-made numbers.
// TD target y = r + γ · not_done · max_a′ q_next(s′, a′); q_next: [B, A].
torch::Tensor DqnTarget(const torch::Tensor& reward, const torch::Tensor& not_done,
                        const torch::Tensor& q_next, double gamma);
torch::Tensor TdLossValue(const torch::Tensor& q_sa, const torch::Tensor& target, TdLoss loss);
// ε at environment step t.
double EpsilonAt(const DqnConfig& c, int64_t step);

class DqnAgent : public Learner {
 public:
  DqnAgent(const StepLayout& layout, std::vector<int64_t> obs_shape, DqnConfig config, Rng& rng);

  Action Act(const ObsView& obs, ActMode mode, Rng& rng) override;
  void OnStep(int64_t env_step) override { step_ = env_step; }
  UpdateStats Update(const ReplayBatch& batch, const DiscreteRegularizer* reg,
                     int64_t env_step) override;
  void ResetCritic(Rng& rng) override;
  torch::Tensor QValues(const torch::Tensor& obs) override;
  void Save(ArchiveWriter& archive, const std::string& prefix) const override;
  void Load(const ArchiveReader& archive, const std::string& prefix) override;

 private:
  void Build(Rng& rng);

  StepLayout layout_;
  std::vector<int64_t> shape_;
  DqnConfig config_;
  QNetwork q_{nullptr}, q_target_{nullptr};
  std::unique_ptr<torch::optim::Adam> opt_;
  int64_t step_ = 0;
  int64_t last_target_update_ = 0;
  torch::Tensor obs_buf_;  // [1, obs_size] reused by Act
};

// Decodes one observation into a [1, obs_size] float tensor (reusing `buf`).
void ObservationToTensor(const ObsView& obs, const StepLayout& layout, torch::Tensor& buf);

}  // namespace seer
