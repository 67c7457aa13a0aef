// Tests for rl/iql: the expectile and AWR losses, the Gaussian density and the cosine schedule on
// hand-computed numbers; advantage weighting on a one-state bandit (IQL picks the better dataset
// action, β = 0 clones the average); save/load continuing bit-identically.
#include "seer/rl/iql.h"

#include <gtest/gtest.h>

#include <cmath>

#include "seer/core/archive.h"
#include "seer/rl/testing/bandit.h"

namespace seer {
namespace {

TEST(Iql, ExpectileLossOnHandComputedNumbers) {
  // u = [2, −1, 0.5, −2], τ = 0.7: weights [0.7, 0.3, 0.7, 0.3], u² = [4, 1, 0.25, 4];
  // mean(2.8, 0.3, 0.175, 1.2) = 4.475 / 4.
  const auto u = torch::tensor({2.0f, -1.0f, 0.5f, -2.0f});
  EXPECT_NEAR(ExpectileLoss(u, 0.7).item<float>(), 1.11875, 1e-6);
  // τ = 0.5 is half the squared error.
  EXPECT_NEAR(ExpectileLoss(u, 0.5).item<float>(), 0.5 * (4 + 1 + 0.25 + 4) / 4, 1e-6);
  // Its gradient in V (u = q − v): −2 |τ − 1(u<0)| u / B.
  auto v = torch::zeros({2}).requires_grad_(true);
  ExpectileLoss(torch::tensor({1.0f, -1.0f}) - v, 0.9).backward();
  EXPECT_NEAR(v.grad()[0].item<float>(), -2 * 0.9 * 1 / 2.0, 1e-6);
  EXPECT_NEAR(v.grad()[1].item<float>(), -2 * 0.1 * -1 / 2.0, 1e-6);
}

TEST(Iql, AwrWeightsAndLossOnHandComputedNumbers) {
  // adv = [0, 1, −1, 2], β = 3: exp(0, 3, −3, 6) = [1, 20.0855, 0.049787, 403.43 → 100].
  const auto w = AwrWeights(torch::tensor({0.0f, 1.0f, -1.0f, 2.0f}), 3.0, 100.0);
  EXPECT_NEAR(w[0].item<float>(), 1.0, 1e-6);
  EXPECT_NEAR(w[1].item<float>(), 20.085536923, 1e-4);
  EXPECT_NEAR(w[2].item<float>(), 0.049787068, 1e-7);
  EXPECT_FLOAT_EQ(w[3].item<float>(), 100.0f);
  EXPECT_FALSE(w.requires_grad());
  // −mean(w · log π) with log π = [−1, −2, 0.5, −0.1]:
  // −(−1 − 40.171073846 + 0.024893534 − 10) / 4 = 12.786545078.
  auto lp = torch::tensor({-1.0f, -2.0f, 0.5f, -0.1f}).requires_grad_(true);
  const auto loss = AwrActorLoss(lp, w);
  EXPECT_NEAR(loss.item<float>(), 12.786545078, 1e-4);
  loss.backward();
  EXPECT_NEAR(lp.grad()[3].item<float>(), -100.0 / 4, 1e-5);  // −w / B
  // β = 0 weighs everything 1: behaviour cloning.
  EXPECT_TRUE(torch::equal(AwrWeights(torch::tensor({5.0f, -5.0f}), 0.0, 100.0), torch::ones({2})));
}

TEST(Iql, GaussianLogProbOnHandComputedNumbers) {
  // a = (0.5, −0.5), mean 0, σ = (1, 2):
  // (−0.125 − 0 − 0.918938533) + (−0.03125 − 0.693147181 − 0.918938533) = −2.687274247.
  const auto lp = DiagonalGaussianLogProb(torch::tensor({{0.5f, -0.5f}}), torch::zeros({1, 2}),
                                          torch::tensor({0.0f, static_cast<float>(std::log(2.0))}));
  ASSERT_EQ(lp.sizes(), (torch::IntArrayRef{1}));
  EXPECT_NEAR(lp[0].item<float>(), -2.687274247, 1e-5);
}

TEST(Iql, CosineScheduleOnHandComputedNumbers) {
  EXPECT_DOUBLE_EQ(CosineLearningRate(3e-4, 0, 90), 3e-4);
  EXPECT_NEAR(CosineLearningRate(1.0, 30, 90), 0.75, 1e-12);  // ½(1 + cos(π/3))
  EXPECT_NEAR(CosineLearningRate(1.0, 45, 90), 0.5, 1e-12);
  EXPECT_NEAR(CosineLearningRate(1.0, 90, 90), 0.0, 1e-12);
  EXPECT_NEAR(CosineLearningRate(1.0, 200, 90), 0.0, 1e-12);  // stays at 0 past T
}

using testing::BanditAction;
using testing::BanditBatch;

IqlConfig SmallConfig() {
  IqlConfig c;
  c.hidden = 32;
  c.cosine_schedule = false;
  c.actor_lr = c.critic_lr = c.value_lr = 3e-3;
  return c;
}

TEST(Iql, AdvantageWeightingPrefersTheBetterDatasetAction) {
  const StepLayout layout{.obs_size = 2, .obs_dtype = DType::kFloat32, .act_size = 1};
  const ReplayBatch batch = BanditBatch(64);
  IqlConfig iql = SmallConfig();
  IqlConfig clone = SmallConfig();
  clone.temperature = 0.0;  // AWR with unit weights: behaviour cloning
  Rng r1(1), r2(1);
  IqlAgent a(layout, iql, r1), b(layout, clone, r2);
  UpdateStats s;
  for (int i = 0; i < 600; ++i) {
    s = a.Update(batch);
    b.Update(batch);
  }
  // V is the 0.7-expectile of Q ∈ {0, 1}: 0.7 (Q learns r exactly, not_done = 0).
  EXPECT_NEAR(s.at("v"), 0.7, 0.05);
  EXPECT_GT(BanditAction(a), 0.6) << "IQL should move toward the rewarded action +0.8";
  EXPECT_NEAR(BanditAction(b), 0.0, 0.15) << "cloning the mixture gives its mean, 0";
  for (const char* k : {"value_loss", "critic_loss", "actor_loss", "weight", "log_std"}) {
    EXPECT_TRUE(std::isfinite(s.at(k))) << k;
  }
}

TEST(Iql, SaveLoadContinuesBitIdentically) {
  const StepLayout layout{.obs_size = 2, .obs_dtype = DType::kFloat32, .act_size = 1};
  const ReplayBatch batch = BanditBatch(32);
  IqlConfig c = SmallConfig();
  c.cosine_schedule = true;
  c.schedule_steps = 20;
  Rng r1(5), r2(6);
  IqlAgent a(layout, c, r1), b(layout, c, r2);
  for (int i = 0; i < 7; ++i) a.Update(batch);
  ArchiveWriter w;
  a.Save(w, "agent/");
  const std::string path = ::testing::TempDir() + "/iql_agent.ckpt";
  w.Save(path);
  b.Load(ArchiveReader::Load(path), "agent/");
  EXPECT_EQ(b.updates(), 7);
  for (int i = 0; i < 5; ++i) {
    const auto sa = a.Update(batch), sb = b.Update(batch);
    for (const auto& [k, v] : sa) EXPECT_EQ(v, sb.at(k)) << k << " at update " << i;
  }
  EXPECT_EQ(BanditAction(a), BanditAction(b));
}

}  // namespace
}  // namespace seer
