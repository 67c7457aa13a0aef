// IPL's feedback batches (rl/ipl.h) over an offline label file: the labelled pairs of the
// prepared dataset (train/offline_data.h) cut into step-aligned windows.
//
// Per update, P pairs are drawn uniformly with replacement from the training pairs, and for each
// pair one offset o uniform in [0, H − T]; both segments contribute their steps [o, o + T) (the
// pair's two windows share the offset, so that they cover the same share of the segment). The
// steps are the prepared dataset's rows — IQL's clipped actions, s′ and not_done — so the
// feedback steps and the dataset batch are read the same way. Labels become IPL's target
// y = P(σ2 ≻ σ1): σ2 preferred 1, σ1 preferred 0, equal 0.5. The draws come from the run's
// "ipl-pairs" stream, which the trainer checkpoints. docs/algorithms/ipl.md, items 9 and 11.
#pragma once

#include <cstdint>
#include <vector>

#include "seer/core/rng.h"
#include "seer/data/labels.h"
#include "seer/rl/ipl.h"
#include "seer/train/offline_data.h"

namespace seer {

class OfflinePairSampler {
 public:
  // `pairs`: segments of H transitions of the view (data::ReadLabels checked them); windows of
  // T steps, 1 ≤ T ≤ H. Throws seer::Error for no pairs or a T outside [1, H].
  OfflinePairSampler(std::vector<data::OfflinePair> pairs, int64_t H, int64_t T);

  // P pairs drawn from `rng` (P draws of the pair, then its offset, pair by pair), their windows
  // read from `data`.
  PreferenceBatch Sample(const OfflineTransitions& data, int64_t P, Rng& rng) const;
  // Every pair with its whole segments (T = H), in order: the held-out accuracy's batch.
  PreferenceBatch All(const OfflineTransitions& data) const;

  int64_t size() const { return static_cast<int64_t>(pairs_.size()); }
  int64_t window() const { return T_; }

 private:
  PreferenceBatch Build(const OfflineTransitions& data, const std::vector<int64_t>& which,
                        const std::vector<int64_t>& offsets, int64_t T) const;

  std::vector<data::OfflinePair> pairs_;
  int64_t H_, T_;
};

// IPL's target for a label: P(σ2 ≻ σ1).
float IplTarget(Label label);

}  // namespace seer
