// The preference loss (torch). Bradley–Terry logits are the segment sums of r̂ (PEBBLE eq. 2–3);
// SEER smooths the labels (paper §3.1): the target is (1 − λ, λ) toward the preferred segment and
// (0.5, 0.5) for "equal"; the loss is the soft cross-entropy −Σ_j y_j log softmax(logits)_j,
// averaged over the batch. λ = 0 gives PEBBLE's cross-entropy.
#pragma once

#include <torch/torch.h>

namespace seer {

// labels: int64 [B] with 0 = σ1 preferred, 1 = σ2 preferred, 2 = equal. Returns [B, 2].
torch::Tensor SmoothedTargets(const torch::Tensor& labels, double lambda);

// logits: [B, 2] (sum of r̂ over σ1, over σ2). Returns the scalar mean loss.
torch::Tensor PreferenceLoss(const torch::Tensor& logits, const torch::Tensor& labels,
                             double lambda);

}  // namespace seer
