#include "seer/nn/mlp.h"

#include "seer/core/error.h"

namespace seer {

torch::Tensor Activate(const torch::Tensor& x, Activation a) {
  switch (a) {
    case Activation::kReLU: return torch::relu(x);
    case Activation::kLeakyReLU: return torch::leaky_relu(x, 0.01);
    case Activation::kTanh: return torch::tanh(x);
    case Activation::kNone: return x;
  }
  return x;
}

MlpImpl::MlpImpl(const MlpOptions& o) : options_(o) {
  SEER_CHECK(o.input > 0 && o.output > 0 && o.hidden > 0 && o.depth >= 0)
      << "MlpOptions: input, output and hidden must be positive";
  int64_t in = o.input;
  for (int i = 0; i <= o.depth; ++i) {
    const int64_t out = i == o.depth ? o.output : o.hidden;
    layers_.push_back(register_module("fc" + std::to_string(i), torch::nn::Linear(in, out)));
    in = out;
  }
}

torch::Tensor MlpImpl::forward(torch::Tensor x) {
  for (size_t i = 0; i + 1 < layers_.size(); ++i) x = Activate(layers_[i]->forward(x), options_.activation);
  return Activate(layers_.back()->forward(x), options_.output_activation);
}

}  // namespace seer
