#include "seer/rl/discrete_kl.h"

namespace seer {

torch::Tensor DiscreteKl(const torch::Tensor& logits, const torch::Tensor& q_hat_logits,
                         const torch::Tensor& mask, const torch::Tensor& valid, bool reverse) {
  const auto rows = valid.nonzero().squeeze(1);
  if (rows.numel() == 0) return logits.sum() * 0.0;
  const auto m = mask.index_select(0, rows);
  const double neg = -1e9;  // masked logits: probability 0, finite to keep gradients clean
  const auto z = logits.index_select(0, rows).masked_fill(~m, neg);
  const auto zh = q_hat_logits.index_select(0, rows).masked_fill(~m, neg);
  const auto logp = torch::log_softmax(z, 1), logq = torch::log_softmax(zh, 1);
  const auto mf = m.to(torch::kFloat32);
  const auto kl = reverse ? (logq.exp() * (logq - logp) * mf).sum(1)
                          : (logp.exp() * (logp - logq) * mf).sum(1);
  return kl.mean();
}

}  // namespace seer
