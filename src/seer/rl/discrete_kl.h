// SEER's discrete policy regularizer (paper §3.2.1 eq. for L_reg; decisions.md item 5):
// η · KL(π(s) ‖ π̂(s)) over the recorded actions ∂A(s), with π = softmax of the agent's logits
// restricted to ∂A(s) (DQN: Q_θ / T; SAC-discrete: the actor's distribution renormalised on
// ∂A(s)) and π̂ = softmax(Q̂ / T) on ∂A(s). Averaged over the batch states that are in the graph.
#pragma once

#include <torch/torch.h>

namespace seer {

// logits: [B, A] (already divided by the temperature); q_hat_logits: [B, A] likewise; mask: [B, A]
// bool; valid: [B] bool. Returns the mean KL over valid rows (0 when none). reverse: KL(π̂ ‖ π).
torch::Tensor DiscreteKl(const torch::Tensor& logits, const torch::Tensor& q_hat_logits,
                         const torch::Tensor& mask, const torch::Tensor& valid, bool reverse);

}  // namespace seer
