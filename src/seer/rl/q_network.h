// The paper's discrete network (Table "Hyperparameters of SAC"): for image observations
// Conv2d(3→16, 3×3, stride 1, no padding) → ReLU → flatten → Linear 128 → ReLU → Linear |A|;
// for vector observations the same without the convolution. Used for Q_θ, the SAC-discrete
// critics and its actor (logits).
#pragma once

#include <torch/torch.h>

#include <vector>

namespace seer {

struct QNetworkOptions {
  std::vector<int64_t> obs_shape;  // {H, W, C} for images (HWC), {n} for vectors
  int64_t num_actions = 0;
  int64_t conv_channels = 16;
  int64_t hidden = 128;
};

class QNetworkImpl : public torch::nn::Module {
 public:
  explicit QNetworkImpl(const QNetworkOptions& o);
  // obs: [B, obs_size] floats (images flattened HWC). Returns [B, |A|].
  torch::Tensor forward(const torch::Tensor& obs);

 private:
  QNetworkOptions o_;
  torch::nn::Conv2d conv_{nullptr};
  torch::nn::Linear fc1_{nullptr}, fc2_{nullptr};
};
TORCH_MODULE(QNetwork);

}  // namespace seer
