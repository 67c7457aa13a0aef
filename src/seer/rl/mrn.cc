#include "seer/rl/mrn.h"

#include "seer/core/error.h"

namespace seer {

torch::Tensor FunctionalMlp(const std::vector<torch::Tensor>& params, size_t begin, size_t layers,
                            torch::Tensor x, Activation act) {
  SEER_CHECK(begin + 2 * layers <= params.size() && layers >= 1) << "FunctionalMlp: bad layers";
  for (size_t l = 0; l < layers; ++l) {
    x = torch::nn::functional::linear(x, params[begin + 2 * l], params[begin + 2 * l + 1]);
    if (l + 1 < layers) x = Activate(x, act);
  }
  return x;
}

std::pair<torch::Tensor, torch::Tensor> FunctionalTwinQ(const std::vector<torch::Tensor>& params,
                                                        const torch::Tensor& x) {
  SEER_CHECK(params.size() % 4 == 0) << "FunctionalTwinQ: two Mlps of (W, b) pairs expected";
  const size_t layers = params.size() / 4;
  return {FunctionalMlp(params, 0, layers, x).squeeze(1),
          FunctionalMlp(params, 2 * layers, layers, x).squeeze(1)};
}

std::vector<torch::Tensor> DifferentiableSgdStep(const torch::Tensor& loss,
                                                 const std::vector<torch::Tensor>& params,
                                                 double lr) {
  const auto grads = torch::autograd::grad({loss}, params, /*grad_outputs=*/{},
                                           /*retain_graph=*/true, /*create_graph=*/true);
  std::vector<torch::Tensor> out;
  out.reserve(params.size());
  for (size_t i = 0; i < params.size(); ++i) out.push_back(params[i] - lr * grads[i]);
  return out;
}

std::pair<torch::Tensor, torch::Tensor> MrnVirtualQ(const std::vector<torch::Tensor>& params,
                                                    const torch::Tensor& x_inner,
                                                    const torch::Tensor& target,
                                                    const torch::Tensor& x_outer, double lr) {
  const auto [q1, q2] = FunctionalTwinQ(params, x_inner);
  const auto inner = torch::mse_loss(q1, target) + torch::mse_loss(q2, target);
  return FunctionalTwinQ(DifferentiableSgdStep(inner, params, lr), x_outer);
}

}  // namespace seer
