#include "seer/rl/q_network.h"

#include "seer/core/error.h"

namespace seer {

QNetworkImpl::QNetworkImpl(const QNetworkOptions& o) : o_(o) {
  SEER_CHECK(o.num_actions > 0 && !o.obs_shape.empty()) << "QNetwork needs a shape and actions";
  int64_t in = 1;
  for (int64_t d : o.obs_shape) in *= d;
  if (o.obs_shape.size() == 3) {
    conv_ = register_module(
        "conv", torch::nn::Conv2d(torch::nn::Conv2dOptions(o.obs_shape[2], o.conv_channels, 3)));
    in = o.conv_channels * (o.obs_shape[0] - 2) * (o.obs_shape[1] - 2);
  }
  fc1_ = register_module("fc1", torch::nn::Linear(in, o.hidden));
  fc2_ = register_module("fc2", torch::nn::Linear(o.hidden, o.num_actions));
}

torch::Tensor QNetworkImpl::forward(const torch::Tensor& obs) {
  torch::Tensor x = obs;
  if (conv_) {
    const auto& s = o_.obs_shape;
    x = torch::relu(conv_->forward(x.view({-1, s[0], s[1], s[2]}).permute({0, 3, 1, 2})))
            .flatten(1);
  }
  return fc2_->forward(torch::relu(fc1_->forward(x)));
}

}  // namespace seer
