// The reward model r̂_ψ: an ensemble of independently initialised networks trained on preferences
// (PEBBLE / B-Pref; SEER's label smoothing, paper §3.1). Torch stays behind this header.
//
// Networks: for vector observations an MLP [s, a] → 3 × 256 LeakyReLU → 1 → tanh (B-Pref); for
// image observations (H×W×3, Sokoban) the paper's encoder: Conv2d(3→16, 3×3, stride 1, no padding)
// → ReLU → flatten, concatenated with the one-hot action → Linear 128 → ReLU → Linear 1 → tanh.
// Discrete actions enter as one-hot vectors.
//
// Training as B-Pref: each "epoch" passes once over the dataset in minibatches of 128, every
// member with its own permutation; member losses are summed and one Adam step (lr 3e-4) is taken
// per minibatch; training stops early once the members' mean training accuracy exceeds 0.97.
// Every random draw (initialisation, permutations) comes from seer::Rng.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "seer/core/rng.h"
#include "seer/pref/dataset.h"
#include "seer/pref/query.h"
#include "seer/pref/surf.h"

namespace at {
class Tensor;
}  // namespace at

namespace seer {

enum class RewardNet { kMlp, kConv };

struct RewardModelConfig {
  int members = 3;               // ensemble size (B-Pref, paper: 3)
  int64_t hidden = 256;          // MLP hidden width
  int depth = 3;                 // MLP hidden layers
  int64_t conv_channels = 16;    // conv encoder kernels (paper: 16, 3×3, stride 1, no padding)
  int64_t conv_hidden = 128;     // conv encoder's fully connected width (paper: 128)
  double lr = 3e-4;              // Adam learning rate (B-Pref reward_lr)
  int64_t batch = 128;           // minibatch of pairs (B-Pref: 128)
  int max_epochs = 200;          // reward_update: epochs per session (paper: 200; DMC: 50)
  double stop_accuracy = 0.97;   // early stop on mean training accuracy (B-Pref)
  double label_smoothing = 0.0;  // λ (SEER: 0.05; 0 = PEBBLE)
  SurfConfig surf;               // SURF's pseudo-labels and temporal cropping (off: PEBBLE)
};

struct RewardTrainStats {
  int epochs = 0;
  double loss = 0;              // mean loss of the last epoch (summed over members / members)
  double train_accuracy = 0;    // members' mean accuracy in the last epoch (equal labels excluded)
  double seconds = 0;
  // SURF only (NaN otherwise).
  int64_t iterations = 0;       // minibatch steps taken
  double pseudo_labels = NAN;   // accepted pseudo-labels per unlabelled batch (mean)
  double pseudo_accept = NAN;   // share of unlabelled pairs whose confidence reached τ_u
  double crop_length = NAN;     // mean crop length L of the labelled pairs
};

class RewardEnsemble {
 public:
  // obs_shape: the observation Box's shape ({H, W, 3} selects the conv encoder).
  RewardEnsemble(const StepLayout& layout, std::vector<int64_t> obs_shape,
                 RewardModelConfig config, Rng& init_rng);
  ~RewardEnsemble();
  RewardEnsemble(const RewardEnsemble&) = delete;
  RewardEnsemble& operator=(const RewardEnsemble&) = delete;

  int members() const { return config_.members; }
  RewardNet net() const { return net_; }
  const RewardModelConfig& config() const { return config_; }

  // Per-member r̂ of n steps (rows of obs bytes and actions), written step-major to
  // out[t * members + m]: the layout of Episode::r_hat. Batched, no autograd.
  void PredictMembers(const uint8_t* obs, const float* act, int64_t n, float* out) const;
  // Ensemble mean r̂ of n steps into out[n]. Computed in fixed blocks of rows (reward_model.cc),
  // step i of the call at place position + i: a step evaluated at the same place gives the same
  // bits in any call, whatever the other steps (pass the replay row of the first step).
  void Predict(const uint8_t* obs, const float* act, int64_t n, float* out,
               int64_t position = 0) const;
  // Fills Episode::r_hat for every episode of the store (relabeling).
  void Relabel(EpisodeStore& store) const;

  // PEBBLE's training; with config().surf.enabled SURF's (TrainSurf), whose segments are the
  // stored windows of H + 2 · window steps, with `unlabeled` pairs (may be null or empty) and the
  // crops and unlabelled batches drawn from `aug_rng` (required then).
  RewardTrainStats Train(const PreferenceDataset& data, Rng& rng,
                         const PreferenceDataset* unlabeled = nullptr, Rng* aug_rng = nullptr);

  // MRN (meta-reward-net's bi-level step): the ensemble-mean r̂ of decoded observations
  // [B, obs_size] and actions ([B, act] floats, or [B] indices) with autograd, ...
  at::Tensor MeanRewardWithGrad(const at::Tensor& obs, const at::Tensor& act);
  // ... and one reward-optimizer step on the gradient of `loss` in the reward parameters only.
  void StepOnLoss(const at::Tensor& loss);
  // Member probabilities P(σ1 ≻ σ2) for pairs (computed by the networks).
  PairProbabilities Probabilities(const std::vector<SegmentPair>& pairs) const;
  // Accuracy of the ensemble-mean preference (mean r̂ summed over each segment) against labels;
  // pairs labelled equal are excluded. Returns NaN when no pair counts.
  double Accuracy(const std::vector<SegmentPair>& pairs, const std::vector<Label>& labels) const;

  // Everything needed to continue bit-identically: parameters and Adam state.
  std::vector<uint8_t> Save() const;
  void Load(std::span<const uint8_t> data);

 private:
  struct Impl;
  RewardTrainStats TrainSurf(const PreferenceDataset& data, Rng& rng,
                             const PreferenceDataset* unlabeled, Rng& aug_rng);
  RewardModelConfig config_;
  RewardNet net_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace seer
