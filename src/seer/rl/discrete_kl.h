// SEER's discrete policy regularizer (paper §3.2.1 eq. for L_reg; decisions.md item 5):
// η · KL(π(s) ‖ π̂(s)) over the recorded actions ∂A(s), with π = softmax of the agent's logits
// restricted to ∂A(s) (DQN: Q_θ / T; SAC-discrete: the actor's distribution renormalised on
// ∂A(s)) and π̂ = softmax(Q̂ / T) on ∂A(s). Averaged over the batch states that are in the graph.
//
// With z = logits / T, p = softmax over ∂A(s) of z and q that of Q̂ / T, the gradient of one
// state's KL is, on ∂A(s) (0 off it):
//   KL(p ‖ q):  ∂/∂z_a = p_a (log p_a − log q_a − KL)
//   KL(q ‖ p):  ∂/∂z_a = p_a − q_a
// `DiscreteKl` computes the value and this gradient in one pass over the rows (one autograd
// node; issue 17: the composition of ~20 small torch ops and their backward was most of SEER's
// discrete overhead). `DiscreteKlReference` is the same function written with torch ops; the
// fused one is tested against it.
#pragma once

#include <torch/torch.h>

namespace seer {

// logits: [B, A] float (divided by `temperature` inside); q_hat: [B, A] float (likewise; a
// constant target, no gradient); mask: [B, A] bool; valid: [B] bool. Returns the mean KL over the
// valid rows (0 when none), differentiable in `logits`. reverse: KL(π̂ ‖ π).
torch::Tensor DiscreteKl(const torch::Tensor& logits, const torch::Tensor& q_hat,
                         const torch::Tensor& mask, const torch::Tensor& valid, bool reverse,
                         double temperature = 1.0);

// The DQN loss with the regularizer, td + eta · DiscreteKl(logits, ...), as one autograd node
// (td: the TD loss, a float scalar): the same bits, forward and backward, as that composition,
// without its multiply and add nodes. *kl, if given, receives the KL (the `kl` statistic).
torch::Tensor DiscreteKlPenalty(const torch::Tensor& td, const torch::Tensor& logits,
                               const torch::Tensor& q_hat, const torch::Tensor& mask,
                               const torch::Tensor& valid, bool reverse, double temperature,
                               double eta, double* kl = nullptr);

// The same value and gradient composed of torch ops (autograd), for tests and benchmarks.
torch::Tensor DiscreteKlReference(const torch::Tensor& logits, const torch::Tensor& q_hat,
                                  const torch::Tensor& mask, const torch::Tensor& valid,
                                  bool reverse, double temperature = 1.0);

}  // namespace seer
