// Tests for qhat/conservative_critic: the Gumbel-regression minimiser is β log mean exp(Q/β),
// T^β's limits, and the whole Q_ξ/V_ξ update on a one-state data set whose answer is known.
#include "seer/qhat/conservative_critic.h"

#include <gtest/gtest.h>

#include "seer/nn/runtime.h"

namespace seer {
namespace {

TEST(GumbelRegression, MinimiserIsLogMeanExp) {
  const auto q = torch::tensor({-1.0f, 0.0f, 0.5f, 2.0f, 3.0f, -2.0f, 1.0f, 4.0f});
  for (const double beta : {0.5, 2.0, 6.0}) {
    auto v = torch::zeros({1}, torch::requires_grad());
    torch::optim::Adam opt({v}, torch::optim::AdamOptions(0.05));
    for (int i = 0; i < 4000; ++i) {
      const auto loss = GumbelRegressionLoss(q, v.expand({q.size(0)}), beta, 7.0);
      opt.zero_grad();
      loss.backward();
      opt.step();
    }
    const double expected = LogMeanExp(q, beta).item<double>();
    // By hand for β = 2: 2 log mean exp(q/2).
    if (beta == 2.0) {
      double m = 0;
      for (float x : {-1.0f, 0.0f, 0.5f, 2.0f, 3.0f, -2.0f, 1.0f, 4.0f}) m += std::exp(x / 2.0) / 8;
      EXPECT_NEAR(expected, 2.0 * std::log(m), 1e-5);
    }
    EXPECT_NEAR(v.item<double>(), expected, 2e-3) << "β = " << beta;
  }
}

TEST(GumbelRegression, ClipBoundsTheLoss) {
  // z = (100 − 0)/1 is clipped at 7: the loss is exp(7) − 7 − 1 and gives no gradient.
  const auto v = torch::zeros({1}, torch::requires_grad());
  const auto loss = GumbelRegressionLoss(torch::tensor({100.0f}), v, 1.0, 7.0);
  EXPECT_NEAR(loss.item<double>(), std::exp(7.0) - 8.0, 1e-2);
  loss.backward();
  EXPECT_EQ(v.grad().item<float>(), 0.0f);
}

// The loss as one node against the op-by-op composition it replaced, in double precision:
// L = mean(exp(z) − z − 1), z = min((q − v)/β, max_z), q without gradient; the value and ∂L/∂v,
// including clipped rows (gradient 0) and rows far below the clip.
TEST(GumbelRegression, OneNodeMatchesTheComposition) {
  torch::manual_seed(5);
  const double beta = 2.0, max_z = 3.0;
  const auto q = torch::randn({300}) * 4;
  const auto v0 = torch::randn({300}) * 4;
  const auto q64 = q.to(torch::kFloat64);
  const auto v64 = v0.to(torch::kFloat64).requires_grad_(true);
  const auto z = ((q64 - v64) / beta).clamp_max(max_z);
  const auto ref = (torch::exp(z) - z - 1.0).mean();
  ref.backward();
  const auto v = v0.clone().requires_grad_(true);
  const auto loss = GumbelRegressionLoss(q, v, beta, max_z);
  loss.backward();
  // Some rows are clipped and some are not: both branches are compared.
  const auto clipped = ((q64 - v64.detach()) / beta > max_z).sum().item<int64_t>();
  EXPECT_GT(clipped, 10);
  EXPECT_LT(clipped, 290);
  EXPECT_NEAR(loss.item<double>(), ref.item<double>(), 1e-6 * ref.item<double>());
  const auto g = v.grad().to(torch::kFloat64), g_ref = v64.grad();
  EXPECT_LT((g - g_ref).abs().max().item<double>(), 1e-6 * g_ref.abs().max().item<double>());
  EXPECT_TRUE(torch::equal(g == 0, g_ref == 0));  // the same rows clipped
  // q takes no gradient.
  const auto qg = q.clone().requires_grad_(true);
  GumbelRegressionLoss(qg, v0.clone().requires_grad_(true), beta, max_z).backward();
  EXPECT_FALSE(qg.grad().defined());
}

TEST(LogSumExpOperator, TendsToMeanAndMax) {
  const auto q = torch::tensor({-1.0f, 0.0f, 0.5f, 2.0f, 3.0f});
  const double mean = q.mean().item<double>(), max = q.max().item<double>();
  EXPECT_NEAR(LogMeanExp(q, 1e4).item<double>(), mean, 1e-2);
  EXPECT_NEAR(LogMeanExp(q, 1e-3).item<double>(), max, 1e-2);
  // Between the two, decreasing in β.
  double last = max + 1;
  for (const double beta : {0.01, 0.1, 1.0, 6.0, 100.0}) {
    const double t = LogMeanExp(q, beta).item<double>();
    EXPECT_LT(t, last);
    EXPECT_GE(t, mean - 1e-6);
    EXPECT_LE(t, max + 1e-6);
    last = t;
  }
}

// One state, three stored actions with rewards 0, 1, 3, terminal transitions: Q_ξ(s, a_i) → r_i
// and V_ξ(s) → β log mean exp(r/β) over the stored actions.
ReplayBatch OneStateBatch() {
  const auto a = torch::tensor({-0.5f, 0.5f, 1.0f}).repeat({22}).unsqueeze(1);
  const auto r = torch::tensor({0.0f, 1.0f, 3.0f}).repeat({22});
  const int64_t n = a.size(0);
  ReplayBatch b;
  b.obs = torch::full({n, 2}, 0.3f);
  b.next_obs = torch::full({n, 2}, -0.3f);
  b.action = a;
  b.reward = r;
  b.not_done = torch::zeros({n});
  b.index = torch::arange(n);
  return b;
}

TEST(ConservativeCritic, FitsQAndTheInSampleLogSumExp) {
  SetThreads(1);
  ConservativeCriticConfig c;
  c.hidden = 32;
  c.beta = 1.0;
  c.q_lr = c.v_lr = 3e-3;
  Rng rng(1);
  ConservativeCritic critic(2, 1, c, rng);
  const ReplayBatch b = OneStateBatch();
  for (int i = 0; i < 1500; ++i) critic.Update(b);
  const auto q = critic.Q(b.obs.narrow(0, 0, 3), b.action.narrow(0, 0, 3)).detach();
  EXPECT_NEAR(q[0].item<double>(), 0.0, 0.05);
  EXPECT_NEAR(q[1].item<double>(), 1.0, 0.05);
  EXPECT_NEAR(q[2].item<double>(), 3.0, 0.05);
  const double expected = std::log((1 + std::exp(1.0) + std::exp(3.0)) / 3);  // 2.071
  EXPECT_NEAR(critic.V(b.obs.narrow(0, 0, 1)).item<double>(), expected, 0.05);
}

TEST(ConservativeCritic, QIsDifferentiableInTheActionOnly) {
  Rng rng(2);
  ConservativeCritic critic(2, 1, ConservativeCriticConfig{}, rng);
  const auto act = torch::zeros({4, 1}, torch::requires_grad());
  critic.Q(torch::ones({4, 2}), act).sum().backward();
  EXPECT_TRUE(act.grad().defined());
  // A later update works as usual (parameters are trainable inside Update only).
  const auto stats = critic.Update(OneStateBatch());
  std::vector<std::string> names;
  for (const auto& kv : stats) names.push_back(kv.first);
  EXPECT_EQ(names, ConservativeCritic::StatNames());  // both sorted
  EXPECT_TRUE(stats.count("v_loss") && stats.count("q_loss"));
}

TEST(ConservativeCritic, SaveLoadGivesIdenticalOutputsAndNextUpdate) {
  SetThreads(1);
  Rng r1(3), r2(4);
  ConservativeCritic a(2, 1, ConservativeCriticConfig{}, r1), b(2, 1, ConservativeCriticConfig{}, r2);
  const ReplayBatch batch = OneStateBatch();
  for (int i = 0; i < 5; ++i) a.Update(batch);
  ArchiveWriter w;
  a.Save(w, "qxi/");
  const std::string path = "/tmp/seer_conservative_critic_test.ckpt";
  w.Save(path);
  b.Load(ArchiveReader::Load(path), "qxi/");
  const auto s = batch.obs.narrow(0, 0, 3), act = batch.action.narrow(0, 0, 3);
  EXPECT_TRUE(torch::equal(a.Q(s, act), b.Q(s, act)));
  EXPECT_TRUE(torch::equal(a.V(s), b.V(s)));
  a.Update(batch);
  b.Update(batch);
  EXPECT_TRUE(torch::equal(a.Q(s, act), b.Q(s, act)));
  EXPECT_TRUE(torch::equal(a.V(s), b.V(s)));
}

}  // namespace
}  // namespace seer
