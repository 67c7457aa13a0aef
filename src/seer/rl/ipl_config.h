// The IPL settings, torch-free so that the offline trainer's config can hold them (rl/ipl.h has
// the learner). Defaults: IPL-IQL's locomotion settings (algorithms.md §b.6).
#pragma once

#include <cstdint>

namespace seer {

struct IplConfig {
  double chi2_coeff = 0.5;        // c of the χ² regularizer c · E[r²] (IPL locomotion: 0.5)
  double replay_weight = 0.5;     // w: share of the unlabelled dataset batch in every mixed mean
                                  // (χ², V, π; IPL: 0.5 each)
  bool target_clipping = true;    // clip V(s′) in r to ±1 / (c (1 − γ)) (IPL locomotion: on)
  int64_t feedback_pairs = 8;     // labelled segment pairs per update (IPL: 8)
  int64_t feedback_steps = 64;    // steps of each segment per update, a window at a random
                                  // offset (IPL: 100-step segments subsampled to 64)
};

}  // namespace seer
