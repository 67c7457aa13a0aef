// Tests for rl/discrete_kl: value and gradient against the analytic KL on a hand-made example.
#include "seer/rl/discrete_kl.h"

#include <gtest/gtest.h>

#include <cmath>

namespace seer {
namespace {

TEST(DiscreteKl, ValueAndGradientMatchAnalytic) {
  // One state with ∂A = {0, 2} of 3 actions; logits z = (1, 5, 0), Q̂ = (0.5, 9, 1.5).
  auto z = torch::tensor({{1.0f, 5.0f, 0.0f}}).requires_grad_(true);
  const auto q_hat = torch::tensor({{0.5f, 9.0f, 1.5f}});
  const auto mask = torch::tensor({{true, false, true}});
  const auto valid = torch::tensor({true});
  const auto kl = DiscreteKl(z, q_hat, mask, valid, false);
  // π on ∂A: softmax(1, 0) = (0.731059, 0.268941); π̂: softmax(0.5, 1.5) = (0.268941, 0.731059).
  const double p0 = 1 / (1 + std::exp(-1.0)), p2 = 1 - p0;
  const double q0 = 1 / (1 + std::exp(1.0)), q2 = 1 - q0;
  const double expected = p0 * std::log(p0 / q0) + p2 * std::log(p2 / q2);
  EXPECT_NEAR(kl.item<double>(), expected, 1e-5);
  kl.backward();
  // ∂KL/∂z_i = p_i (log p_i − log q_i − KL) on ∂A, 0 off it.
  const auto g = z.grad();
  EXPECT_NEAR(g[0][0].item<double>(), p0 * (std::log(p0 / q0) - expected), 1e-5);
  EXPECT_NEAR(g[0][2].item<double>(), p2 * (std::log(p2 / q2) - expected), 1e-5);
  EXPECT_NEAR(g[0][1].item<double>(), 0.0, 1e-7);
}

TEST(DiscreteKl, OnlyValidRowsAndZeroWhenEqual) {
  const auto z = torch::tensor({{1.0f, 2.0f}, {3.0f, -1.0f}});
  const auto mask = torch::ones({2, 2}, torch::kBool);
  // Row 0 has π = π̂ (same logits); row 1 is not in the graph.
  const auto q_hat = torch::tensor({{1.0f, 2.0f}, {0.0f, 0.0f}});
  const auto valid = torch::tensor({true, false});
  EXPECT_NEAR(DiscreteKl(z, q_hat, mask, valid, false).item<double>(), 0.0, 1e-7);
  EXPECT_EQ(DiscreteKl(z, q_hat, mask, torch::tensor({false, false}), false).item<double>(), 0.0);
  // The reverse direction differs from the forward one in general.
  const auto q2 = torch::tensor({{0.0f, 4.0f}, {0.0f, 0.0f}});
  const double fwd = DiscreteKl(z, q2, mask, valid, false).item<double>();
  const double rev = DiscreteKl(z, q2, mask, valid, true).item<double>();
  EXPECT_GT(fwd, 0);
  EXPECT_GT(rev, 0);
  EXPECT_NE(fwd, rev);
}

}  // namespace
}  // namespace seer

namespace seer {
namespace {

// The fused node against the torch-op composition on random batches: values and gradients, both
// directions, a temperature, rows outside the graph and states with a single recorded action.
TEST(DiscreteKl, FusedMatchesReference) {
  torch::manual_seed(7);
  for (const bool reverse : {false, true}) {
    for (const double temperature : {1.0, 0.5}) {
      const int64_t B = 64, A = 9;
      const auto x = (torch::randn({B, A}) * 3).requires_grad_(true);
      const auto x_ref = x.detach().clone().requires_grad_(true);
      const auto q_hat = torch::randn({B, A}) * 2;
      auto mask = torch::rand({B, A}) < 0.6;
      mask.index_put_({torch::indexing::Slice(), 0}, true);  // ∂A(s) non-empty, but row 4's
      mask[3].fill_(false);
      mask[3][5] = true;                              // one recorded action: KL 0
      mask[4].fill_(false);                           // none recorded: KL 0, no gradient
      auto valid = torch::rand({B}) < 0.8;
      valid[4] = true;
      const auto kl = DiscreteKl(x, q_hat, mask, valid, reverse, temperature);
      const auto kl_ref = DiscreteKlReference(x_ref, q_hat, mask, valid, reverse, temperature);
      EXPECT_NEAR(kl.item<double>(), kl_ref.item<double>(), 1e-5 * (1 + kl_ref.item<double>()));
      EXPECT_GT(kl.item<double>(), 0.0);
      (2.5 * kl).backward();
      (2.5 * kl_ref).backward();
      EXPECT_TRUE(torch::allclose(x.grad(), x_ref.grad(), 1e-4, 1e-6))
          << "max difference " << (x.grad() - x_ref.grad()).abs().max().item<double>();
      // No gradient off ∂A(s) or on rows outside the graph.
      const auto off = ~mask | ~valid.unsqueeze(1);
      EXPECT_EQ(x.grad().masked_select(off).abs().max().item<float>(), 0.0f);
    }
  }
}

// td + η · KL as one node gives the composition's bits: the loss, the TD input's gradient and
// the logits' gradient (which meets the TD path's gradient in the logits, as in the DQN update),
// for both directions, η = 6 and 0.1, and a batch with no valid row.
TEST(DiscreteKl, PenaltyIsTheCompositionBitForBit) {
  torch::manual_seed(11);
  for (const bool reverse : {false, true}) {
    for (const double eta : {6.0, 0.1}) {
      for (const bool none_valid : {false, true}) {
        const auto base = torch::randn({37, 8}) * 3;
        const auto q_hat = torch::randn({37, 8});
        const auto mask = torch::rand({37, 8}) > 0.4;
        const auto valid = none_valid ? torch::zeros({37}, torch::kBool) : torch::rand({37}) > 0.3;
        const auto target = torch::randn({37});
        const auto action = torch::randint(0, 8, {37}, torch::kLong);
        torch::Tensor loss[2], grad[2];
        double kl_stat = -1;
        for (int fused = 0; fused < 2; ++fused) {
          auto z = base.clone().requires_grad_(true);
          const auto td = (z.gather(1, action.unsqueeze(1)).squeeze(1) - target).pow(2).mean();
          loss[fused] = fused ? DiscreteKlPenalty(td, z, q_hat, mask, valid, reverse, 1.0, eta, &kl_stat)
                              : td + eta * DiscreteKl(z, q_hat, mask, valid, reverse);
          loss[fused].backward();
          grad[fused] = z.grad().clone();
        }
        EXPECT_TRUE(torch::equal(loss[0], loss[1])) << reverse << " " << eta << " " << none_valid;
        EXPECT_TRUE(torch::equal(grad[0], grad[1])) << reverse << " " << eta << " " << none_valid;
        EXPECT_EQ(kl_stat, DiscreteKl(base, q_hat, mask, valid, reverse).item<double>());
      }
    }
  }
}

TEST(DiscreteKl, RejectsMismatchedShapes) {
  const auto z = torch::zeros({2, 3});
  EXPECT_THROW(DiscreteKl(z, torch::zeros({2, 2}), torch::ones({2, 3}, torch::kBool),
                          torch::ones({2}, torch::kBool), false),
               std::exception);
  EXPECT_THROW(DiscreteKl(z, z, torch::ones({2, 3}, torch::kBool), torch::ones({2}, torch::kBool),
                          false, 0.0),
               std::exception);
}

}  // namespace
}  // namespace seer
