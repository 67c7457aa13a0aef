// SURF's losses (torch; Park et al. 2022 eq. 4-6). Pure functions on logits and masks, so they
// can be checked on hand-made numbers.
#pragma once

#include <torch/torch.h>

#include <vector>

#include "seer/pref/surf.h"

namespace seer {

// The crop masks of a batch: [B, 2, W] with 1 on [start, start + length) of each segment.
torch::Tensor CropMask(const std::vector<CropDraw>& crops, int64_t W);

// Pseudo-labels from Bradley–Terry logits [B, 2] of the un-cropped segments (eq. 4): with
// P = softmax(logits) (no gradient), label = argmax_j P[j] and mask = (max_j P[j] ≥ τ_u).
struct PseudoLabels {
  torch::Tensor labels;  // [B] int64: 0 = σ1, 1 = σ2
  torch::Tensor mask;    // [B] float: 1 where accepted
};
PseudoLabels SelectPseudoLabels(const torch::Tensor& logits, double threshold);

// λ_u · (1/B) Σ_i mask_i · CE(logits_i, label_i) (eq. 5; the mean over the whole batch, accepted
// or not, as SURF's code averages).
torch::Tensor UnlabeledLoss(const torch::Tensor& logits, const PseudoLabels& pseudo,
                            double lambda_u);

}  // namespace seer
