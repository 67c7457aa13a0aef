#include "seer/pref/preference_loss.h"

namespace seer {

torch::Tensor SmoothedTargets(const torch::Tensor& labels, double lambda) {
  const auto first = (labels == 0).to(torch::kFloat32);
  const auto second = (labels == 1).to(torch::kFloat32);
  const auto equal = (labels == 2).to(torch::kFloat32);
  const auto hi = 1.0 - lambda, lo = lambda;
  auto t0 = first * hi + second * lo + equal * 0.5;
  auto t1 = first * lo + second * hi + equal * 0.5;
  return torch::stack({t0, t1}, 1);
}

torch::Tensor PreferenceLoss(const torch::Tensor& logits, const torch::Tensor& labels,
                             double lambda) {
  const auto targets = SmoothedTargets(labels, lambda);
  return -(targets * torch::log_softmax(logits, 1)).sum(1).mean();
}

}  // namespace seer
