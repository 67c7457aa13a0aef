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
  // A last layer with one output (a critic's, a value's) as matrix-vector products (sgemv)
  // forward and for its weight gradient, instead of matrix products with an inner or outer size
  // of 1: ≈ 3 against ≈ 14 µs at 256 × 256 here, but other last bits than the product's.
  // Off for the reward model, whose r̂ committed runs reproduce bit for bit.
  bool vector_output = false;
};

// A 2-D forward that gradients must flow through runs as one autograd node (MlpFunction in
// mlp.cc) whose backward is written out as the same matrix products and activation derivatives
// that autograd would run layer by layer: bit-identical values and gradients at about half the
// cost (bench/README.md). Everything else — no gradient needed, inputs that are not 2-D — runs
// the layers as plain Linear modules. `forward_reference` always does; tests compare the two.
class MlpImpl : public torch::nn::Module {
 public:
  explicit MlpImpl(const MlpOptions& options);
  torch::Tensor forward(torch::Tensor x);
  torch::Tensor forward_reference(torch::Tensor x);
  const MlpOptions& options() const { return options_; }

 private:
  MlpOptions options_;
  std::vector<torch::nn::Linear> layers_;
};
TORCH_MODULE(Mlp);

torch::Tensor Activate(const torch::Tensor& x, Activation a);

// One layer's pre-activation x·Wᵀ + b as the Mlp computes it (differentiable): for 2-D x,
// addmm(b, x, Wᵀ), or, with `vector_output` and one output, addmv(b, x, W₀) as a column;
// other inputs through torch's linear.
torch::Tensor LinearLayer(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b,
                          bool vector_output);

}  // namespace seer
