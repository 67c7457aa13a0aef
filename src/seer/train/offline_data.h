// The offline learners' view of a dataset: d4rl's qlearning view (data/d4rl.h) prepared once
// for a method — rewards normalised, actions clipped, states normalised, as the method's paper
// does — and a batch sampler over it.
//
// The transitions stay in TransitionStore's one contiguous float32 buffer; a [N, stride] tensor
// is made over it (no copy), and a batch is one index_select of B rows by indices drawn
// uniformly, with replacement, from the run's Rng, then split into its columns.
//
// Reward normalisation (algorithms.md §c.9, environments.md §7.3; IQL's and PT's locomotion
// rule): r ← r · scale / (max_traj G − min_traj G) + shift, G the undiscounted return of each
// trajectory of the qlearning view. A trajectory of the view ends at a done transition, before a
// transition whose source row does not follow its own (a row dropped by a timeout lies between),
// and at the view's end — IQL's `dones_float` (obs[i+1] ≠ next_obs[i] or terminal) on the view.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "seer/core/rng.h"
#include "seer/data/d4rl.h"
#include "seer/replay/replay_buffer.h"

namespace seer {

struct OfflinePreprocessing {
  bool normalize_reward = false;  // r · scale / (max G − min G) + shift (IQL, PT)
  double reward_scale = 1000.0;   // the scale of that rule (IQL locomotion: 1000)
  double reward_shift = 0.0;      // added after scaling (PT with a learned reward: +0.5)
  double action_clip = 0.0;       // ε > 0: actions clipped to ±(1 − ε) (IQL: 1e-5); 0: none
  bool normalize_states = false;  // s, s′ ← (s − μ_s) / (σ_s + state_eps) (TD3+BC)
  double state_eps = 1e-3;        // (TD3+BC: 1e-3)
};

// Returns of the trajectories of the qlearning view (the rule in the file comment).
std::vector<double> ViewTrajectoryReturns(const data::TransitionStore& store);

class OfflineTransitions {
 public:
  // Takes the store and prepares it; throws seer::Error when it holds no transition, or when
  // reward normalisation meets trajectories that all have the same return.
  OfflineTransitions(data::TransitionStore store, const OfflinePreprocessing& prep);

  int64_t size() const { return store_.size; }
  int obs_dim() const { return store_.obs_dim; }
  int act_dim() const { return store_.act_dim; }
  const data::TransitionStore& store() const { return store_; }

  // B rows drawn uniformly with replacement (B draws of rng.Below(N)).
  ReplayBatch Sample(int64_t batch, Rng& rng) const;
  // The batch of the given rows ([B] int64).
  ReplayBatch Gather(const torch::Tensor& rows) const;

  // What the preparation found (for the log and the checks on resume).
  int64_t trajectories() const { return trajectories_; }
  double return_min() const { return return_min_; }
  double return_max() const { return return_max_; }
  double reward_factor() const { return reward_factor_; }  // 1 when not normalised
  // A reward as the preparation transformed the dataset's: r · factor + shift when rewards are
  // normalised, else r (the value accuracy applies it to the evaluation episodes' rewards).
  float PreparedReward(float r) const {
    return normalized_ ? static_cast<float>(r * reward_factor_ + reward_shift_) : r;
  }
  const std::vector<float>& state_mean() const { return state_mean_; }    // empty when off
  const std::vector<float>& state_denom() const { return state_denom_; }  // σ_s + ε
  // FNV-1a of the prepared values: a resumed run checks that it reads the same data.
  uint64_t fingerprint() const { return fingerprint_; }

 private:
  data::TransitionStore store_;
  torch::Tensor table_;  // [N, stride] over store_.values
  int64_t trajectories_ = 0;
  double return_min_ = 0, return_max_ = 0, reward_factor_ = 1, reward_shift_ = 0;
  bool normalized_ = false;
  std::vector<float> state_mean_, state_denom_;
  uint64_t fingerprint_ = 0;
};

}  // namespace seer
