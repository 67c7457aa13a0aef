#include "seer/rl/mrn.h"

#include "seer/core/error.h"

namespace seer {

torch::Tensor FunctionalMlp(const std::vector<torch::Tensor>& params, size_t begin, size_t layers,
                            torch::Tensor x, Activation act, bool vector_output) {
  SEER_CHECK(begin + 2 * layers <= params.size() && layers >= 1) << "FunctionalMlp: bad layers";
  for (size_t l = 0; l < layers; ++l) {
    x = LinearLayer(x, params[begin + 2 * l], params[begin + 2 * l + 1], vector_output);
    if (l + 1 < layers) x = Activate(x, act);
  }
  return x;
}

std::pair<torch::Tensor, torch::Tensor> FunctionalTwinQ(const std::vector<torch::Tensor>& params,
                                                        const torch::Tensor& x) {
  SEER_CHECK(params.size() % 4 == 0) << "FunctionalTwinQ: two Mlps of (W, b) pairs expected";
  const size_t layers = params.size() / 4;
  return {FunctionalMlp(params, 0, layers, x, Activation::kReLU, true).squeeze(1),
          FunctionalMlp(params, 2 * layers, layers, x, Activation::kReLU, true).squeeze(1)};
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

size_t QNetworkParameterCount(const QNetworkOptions& o) {
  return o.obs_shape.size() == 3 ? 6 : 4;
}

torch::Tensor FunctionalQNetwork(const QNetworkOptions& o, const std::vector<torch::Tensor>& params,
                                 size_t begin, const torch::Tensor& obs) {
  SEER_CHECK(begin + QNetworkParameterCount(o) <= params.size()) << "FunctionalQNetwork: bad range";
  // The module's own sequence: HWC images to NCHW, 3×3 convolution, ReLU, flatten; then two
  // linear layers with a ReLU between.
  torch::Tensor x = obs;
  size_t i = begin;
  if (o.obs_shape.size() == 3) {
    const auto& s = o.obs_shape;
    x = torch::relu(torch::conv2d(x.view({-1, s[0], s[1], s[2]}).permute({0, 3, 1, 2}),
                                  params[i], params[i + 1]))
            .flatten(1);
    i += 2;
  }
  namespace F = torch::nn::functional;
  x = torch::relu(F::linear(x, params[i], params[i + 1]));
  return F::linear(x, params[i + 2], params[i + 3]);
}

std::pair<torch::Tensor, torch::Tensor> MrnVirtualQDiscrete(
    const QNetworkOptions& o, const std::vector<torch::Tensor>& params,
    const torch::Tensor& obs_inner, const torch::Tensor& act_inner, const torch::Tensor& target,
    const torch::Tensor& obs_outer, const torch::Tensor& act_outer, double lr) {
  const size_t n = QNetworkParameterCount(o);
  SEER_CHECK(params.size() == 2 * n) << "MrnVirtualQDiscrete: two QNetworks' tensors expected";
  auto q_at = [&](const std::vector<torch::Tensor>& p, size_t begin, const torch::Tensor& obs,
                  const torch::Tensor& act) {
    return FunctionalQNetwork(o, p, begin, obs).gather(1, act.unsqueeze(1)).squeeze(1);
  };
  const auto q1 = q_at(params, 0, obs_inner, act_inner), q2 = q_at(params, n, obs_inner, act_inner);
  const auto inner = (q1 - target).pow(2).mean() + (q2 - target).pow(2).mean();
  const auto theta = DifferentiableSgdStep(inner, params, lr);
  return {q_at(theta, 0, obs_outer, act_outer), q_at(theta, n, obs_outer, act_outer)};
}

}  // namespace seer
