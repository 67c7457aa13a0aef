// Tests for rl/mrn: the functional twin critic equals DoubleQCritic, and MRN's meta-gradient
// (through one differentiable SGD step) matches finite differences on a tiny network.
#include "seer/rl/mrn.h"

#include <gtest/gtest.h>

#include "seer/rl/sac.h"

namespace seer {
namespace {

TEST(Mrn, FunctionalTwinQEqualsTheModule) {
  torch::manual_seed(1);  // test data only
  DoubleQCritic critic(3, 2, 8, 2);
  const auto obs = torch::randn({5, 3}), act = torch::randn({5, 2});
  torch::NoGradGuard ng;
  const auto [q1, q2] = critic->forward(obs, act);
  const auto [f1, f2] = FunctionalTwinQ(critic->parameters(), torch::cat({obs, act}, 1));
  EXPECT_TRUE(torch::equal(q1, f1));
  EXPECT_TRUE(torch::equal(q2, f2));
}

// The outer loss of a tiny problem as a function of the reward parameters ψ: r̂ = x_r · ψ,
// y = r̂ + c, one SGD step of a 1-hidden-layer twin critic, CE over the virtual Q at 3 pairs.
torch::Tensor OuterLoss(const torch::Tensor& psi, const std::vector<torch::Tensor>& theta,
                        const torch::Tensor& x_r, const torch::Tensor& c,
                        const torch::Tensor& x_inner, const torch::Tensor& x_outer,
                        const torch::Tensor& labels) {
  const auto target = torch::mv(x_r, psi) + c;
  const auto [q1, q2] = MrnVirtualQ(theta, x_inner, target, x_outer, 0.05);
  namespace F = torch::nn::functional;
  return F::cross_entropy(q1.view({-1, 2}), labels) + F::cross_entropy(q2.view({-1, 2}), labels);
}

TEST(Mrn, MetaGradientMatchesFiniteDifferences) {
  torch::manual_seed(2);  // test data only
  const auto opts = torch::TensorOptions().dtype(torch::kFloat64);
  const int64_t in = 4, hidden = 5, B = 6;
  std::vector<torch::Tensor> theta;
  for (int q = 0; q < 2; ++q) {
    theta.push_back(torch::randn({hidden, in}, opts).requires_grad_(true));
    theta.push_back(torch::randn({hidden}, opts).requires_grad_(true));
    theta.push_back(torch::randn({1, hidden}, opts).requires_grad_(true));
    theta.push_back(torch::randn({1}, opts).requires_grad_(true));
  }
  const auto x_r = torch::randn({B, 3}, opts), c = torch::randn({B}, opts);
  const auto x_inner = torch::randn({B, in}, opts), x_outer = torch::randn({6, in}, opts);
  const auto labels = torch::tensor({0, 1, 0}, torch::kLong);
  auto psi = torch::randn({3}, opts).requires_grad_(true);
  const auto loss = OuterLoss(psi, theta, x_r, c, x_inner, x_outer, labels);
  const auto grad = torch::autograd::grad({loss}, {psi})[0];
  // The critic's parameters are fixed points here: the outer loss reaches ψ only through θ′.
  const double eps = 1e-6;
  for (int64_t i = 0; i < 3; ++i) {
    auto plus = psi.detach().clone(), minus = psi.detach().clone();
    plus[i] += eps;
    minus[i] -= eps;
    const double fd = (OuterLoss(plus, theta, x_r, c, x_inner, x_outer, labels).item<double>() -
                       OuterLoss(minus, theta, x_r, c, x_inner, x_outer, labels).item<double>()) /
                      (2 * eps);
    EXPECT_NEAR(grad[i].item<double>(), fd, 1e-6 * std::max(1.0, std::fabs(fd))) << i;
  }
  EXPECT_GT(grad.abs().sum().item<double>(), 1e-6);  // the meta-gradient is not trivially zero
  // Without the SGD step (lr 0) the virtual critic does not depend on ψ: zero meta-gradient.
  const auto target = torch::mv(x_r, psi) + c;
  const auto [q1, q2] = MrnVirtualQ(theta, x_inner, target, x_outer, 0.0);
  const auto flat = torch::autograd::grad({(q1 + q2).sum()}, {psi}, {}, false, false, true)[0];
  EXPECT_TRUE(!flat.defined() || flat.abs().sum().item<double>() == 0.0);
}

// ---- Discrete: SAC-discrete's twin QNetworks --------------------------------------------------

TEST(Mrn, FunctionalQNetworkEqualsTheModule) {
  torch::manual_seed(3);  // test data only
  for (const std::vector<int64_t>& shape : {std::vector<int64_t>{5, 6, 3}, {7}}) {
    const QNetworkOptions o{shape, 4, 2, 8};
    QNetwork q(o);
    int64_t size = 1;
    for (int64_t d : shape) size *= d;
    const auto obs = torch::rand({5, size});
    torch::NoGradGuard ng;
    ASSERT_EQ(q->parameters().size(), QNetworkParameterCount(o));
    EXPECT_TRUE(torch::equal(q->forward(obs), FunctionalQNetwork(o, q->parameters(), 0, obs)))
        << shape.size();
  }
}

// The discrete outer loss as a function of ψ: r̂ = x_r · ψ, y = r̂ + c, one SGD step of two tiny
// image QNetworks (3×3×1 images, 2 kernels, 4 hidden, 3 actions), CE over Q′(s, a) at 3 pairs.
torch::Tensor DiscreteOuterLoss(const torch::Tensor& psi, const QNetworkOptions& o,
                                const std::vector<torch::Tensor>& theta, const torch::Tensor& x_r,
                                const torch::Tensor& c, const torch::Tensor& obs_inner,
                                const torch::Tensor& act_inner, const torch::Tensor& obs_outer,
                                const torch::Tensor& act_outer, const torch::Tensor& labels) {
  const auto target = torch::mv(x_r, psi) + c;
  const auto [q1, q2] = MrnVirtualQDiscrete(o, theta, obs_inner, act_inner, target, obs_outer,
                                            act_outer, 0.05);
  namespace F = torch::nn::functional;
  return F::cross_entropy(q1.view({-1, 2}), labels) + F::cross_entropy(q2.view({-1, 2}), labels);
}

TEST(Mrn, DiscreteMetaGradientMatchesFiniteDifferences) {
  torch::manual_seed(4);  // test data only
  const auto opts = torch::TensorOptions().dtype(torch::kFloat64);
  const QNetworkOptions o{{3, 3, 1}, 3, 2, 4};
  const int64_t B = 6, flat = 2 * 1 * 1;  // 2 kernels over a 1×1 output
  std::vector<torch::Tensor> theta;
  for (int q = 0; q < 2; ++q) {
    theta.push_back(torch::randn({2, 1, 3, 3}, opts).requires_grad_(true));
    theta.push_back(torch::randn({2}, opts).requires_grad_(true));
    theta.push_back(torch::randn({4, flat}, opts).requires_grad_(true));
    theta.push_back(torch::randn({4}, opts).requires_grad_(true));
    theta.push_back(torch::randn({3, 4}, opts).requires_grad_(true));
    theta.push_back(torch::randn({3}, opts).requires_grad_(true));
  }
  const auto x_r = torch::randn({B, 3}, opts), c = torch::randn({B}, opts);
  const auto obs_inner = torch::rand({B, 9}, opts), obs_outer = torch::rand({6, 9}, opts);
  const auto act_inner = torch::tensor({0, 1, 2, 2, 1, 0}, torch::kLong);
  const auto act_outer = torch::tensor({1, 2, 0, 0, 2, 1}, torch::kLong);
  const auto labels = torch::tensor({1, 0, 1}, torch::kLong);
  auto loss_at = [&](const torch::Tensor& psi) {
    return DiscreteOuterLoss(psi, o, theta, x_r, c, obs_inner, act_inner, obs_outer, act_outer,
                             labels);
  };
  auto psi = torch::randn({3}, opts).requires_grad_(true);
  const auto grad = torch::autograd::grad({loss_at(psi)}, {psi})[0];
  const double eps = 1e-6;
  for (int64_t i = 0; i < 3; ++i) {
    auto plus = psi.detach().clone(), minus = psi.detach().clone();
    plus[i] += eps;
    minus[i] -= eps;
    const double fd =
        (loss_at(plus).item<double>() - loss_at(minus).item<double>()) / (2 * eps);
    EXPECT_NEAR(grad[i].item<double>(), fd, 1e-6 * std::max(1.0, std::fabs(fd))) << i;
  }
  EXPECT_GT(grad.abs().sum().item<double>(), 1e-6);  // the meta-gradient is not trivially zero
}

}  // namespace
}  // namespace seer
