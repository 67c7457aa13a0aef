#include "seer/pref/surf_loss.h"

namespace seer {

torch::Tensor CropMask(const std::vector<CropDraw>& crops, int64_t W) {
  const int64_t B = static_cast<int64_t>(crops.size());
  auto m = torch::zeros({B, 2, W});
  auto a = m.accessor<float, 3>();
  for (int64_t i = 0; i < B; ++i) {
    for (int side = 0; side < 2; ++side) {
      const int64_t s = crops[i].start[side];
      for (int64_t k = s; k < s + crops[i].length && k < W; ++k) a[i][side][k] = 1.0f;
    }
  }
  return m;
}

PseudoLabels SelectPseudoLabels(const torch::Tensor& logits, double threshold) {
  torch::NoGradGuard ng;
  const auto p = torch::softmax(logits.detach(), 1);
  const auto [conf, arg] = p.max(1);
  return {arg, (conf >= threshold).to(torch::kFloat32)};
}

torch::Tensor UnlabeledLoss(const torch::Tensor& logits, const PseudoLabels& pseudo,
                            double lambda_u) {
  const auto ce = -torch::log_softmax(logits, 1).gather(1, pseudo.labels.unsqueeze(1)).squeeze(1);
  return lambda_u * (ce * pseudo.mask).mean();
}

}  // namespace seer
