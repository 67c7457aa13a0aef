// Multi-layer perceptron: Linear → activation, repeated, → Linear (→ optional output activation).
#pragma once

#include <torch/torch.h>

#include <vector>

namespace seer {

enum class Activation { kReLU, kLeakyReLU, kTanh, kNone };

struct MlpOptions {
  int64_t input = 0;
  int64_t output = 0;
  int64_t hidden = 256;      // width of each hidden layer
  int depth = 2;             // number of hidden layers
  Activation activation = Activation::kReLU;
  Activation output_activation = Activation::kNone;
};

class MlpImpl : public torch::nn::Module {
 public:
  explicit MlpImpl(const MlpOptions& options);
  torch::Tensor forward(torch::Tensor x);
  const MlpOptions& options() const { return options_; }

 private:
  MlpOptions options_;
  std::vector<torch::nn::Linear> layers_;
};
TORCH_MODULE(Mlp);

torch::Tensor Activate(const torch::Tensor& x, Activation a);

}  // namespace seer
