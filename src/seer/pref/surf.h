// SURF (Park et al. 2022, "SURF: Semi-supervised Reward Learning with Data Augmentation for
// Feedback-efficient Preference-based RL"; algorithms.md §b.3, §c.6): the torch-free parts.
//
// SURF adds two things to PEBBLE's reward learning:
//  1. Pseudo-labels (paper §4.1, eq. 4-5): at every feedback session mb_size × inv_label_ratio
//     pairs are drawn uniformly into an unlabelled buffer; during reward training each member
//     labels an unlabelled batch with its own prediction on the un-cropped central segments,
//     keeps the pairs whose confidence max_j P_ψ[j] reaches τ_u, and adds
//     λ_u · CE(cropped logits, pseudo-label) to its loss.
//  2. Temporal cropping (paper §4.2, eq. 6): segments are stored with `window` extra steps on each
//     side (50 + 2 × 5 = 60); for every pair a length L ~ U{H − crop, ..., H + crop} is drawn for
//     both segments, each segment gets its own uniform start in the stored window, and the
//     Bradley–Terry logits are masked sums over the crop.
// Stored windows are read from the episode store around the sampled segment (segment start s,
// window [s − window, s + H + window)); steps before the episode's start or after its end are
// padding with mask 0, as the store pads short episodes (docs/algorithms/surf.md item 2).
#pragma once

#include <cstdint>
#include <vector>

#include "seer/core/rng.h"
#include "seer/replay/episode_store.h"

namespace seer {

struct SurfConfig {
  bool enabled = false;          // SURF's semi-supervised reward learning and cropping
  double threshold = 0.99;       // τ_u: confidence a pseudo-label needs (paper 0.95, README 0.99)
  double lambda_u = 1.0;         // λ_u: weight of the unlabelled loss (paper: 1)
  int mu = 4;                    // μ: unlabelled pairs per labelled pair in a batch (README: 4)
  int inv_label_ratio = 10;      // unlabelled pairs drawn per query, each session (walker: 100)
  int64_t window = 5;            // extra steps stored on each side of a segment (dataaug_window)
  int64_t crop = 5;              // ± jitter of the crop length around H (crop_range)
  bool fixed_iterations = true;  // ceil(reward_update × labels / batch) minibatch steps and no
                                 // early stop (SURF); false: PEBBLE's epochs with the 0.97 stop
  int64_t unlabeled_capacity = 500000;  // pairs kept in the unlabelled buffer (SURF: 5e5)
};

// The stored window around a segment of the store: steps [s − window, s + H + window) of its
// episode, mask 0 outside the episode. `central.episode_id` must still be in the store.
Segment ExtractWindow(const EpisodeStore& store, const Segment& central, int64_t window);

// n pairs drawn uniformly (as DrawCandidates: σ1 and σ2 independently), stored as windows.
std::vector<SegmentPair> DrawUnlabeledPairs(const EpisodeStore& store, int64_t n, int64_t H,
                                            int64_t window, Rng& rng);

// One pair's temporal crop: a length shared by both segments, a start per segment, both within
// the stored window of H + 2 · window steps.
struct CropDraw {
  int64_t length = 0;
  int64_t start[2] = {0, 0};
};
// L ~ U{H − crop, ..., H + crop} (clipped to [1, H + 2 · window]); starts ~ U{0, ..., W − L}.
CropDraw DrawCrop(int64_t H, int64_t window, int64_t crop, Rng& rng);

// SURF's number of minibatch steps per session: ceil(reward_update × labels / batch).
int64_t SurfIterations(int64_t reward_update, int64_t labels, int64_t batch);

}  // namespace seer
