// Tests for rl/offline_seer: the two regularizer losses, the reparameterised box sample and the
// Gaussian entropy on hand-computed numbers; η = 0 is the IQL backbone bit for bit; on a
// one-state bandit whose backbone only clones (β = 0), the regularizer alone moves the policy
// toward the action Q_ξ prefers; save/load continues bit-identically for both regularizers.
#include "seer/rl/offline_seer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "seer/core/archive.h"
#include "seer/core/error.h"
#include "seer/rl/testing/bandit.h"

namespace seer {
namespace {

TEST(OfflineSeer, ReverseKlLossOnHandComputedNumbers) {
  // η = 0.1, τ_reg = 2: mean(−1 − 2/2, 0.5 + 4/2) = mean(−2, 2.5) = 0.25; × 0.1 = 0.025.
  auto lp = torch::tensor({-1.0f, 0.5f}).requires_grad_(true);
  auto q = torch::tensor({2.0f, -4.0f}).requires_grad_(true);
  const auto loss = OfflineSeerReverseKlLoss(lp, q, 0.1, 2.0);
  EXPECT_NEAR(loss.item<float>(), 0.025, 1e-7);
  loss.backward();
  // ∂/∂log π = η / B = 0.05; ∂/∂Q_ξ = −η / (τ_reg B) = −0.025.
  EXPECT_NEAR(lp.grad()[0].item<float>(), 0.05, 1e-7);
  EXPECT_NEAR(q.grad()[1].item<float>(), -0.025, 1e-7);
}

TEST(OfflineSeer, AwrLossOnHandComputedNumbers) {
  // Q_ξ − V_ξ = (0, 2, −2), τ_reg = 2: exp(0, 1, −1) = (1, e → clip 2, 0.36787944);
  // log π = (−1, −2, 0.5): −mean(−1, −4, 0.18393972) = 1.60535343; × η = 0.5 → 0.80267671.
  auto lp = torch::tensor({-1.0f, -2.0f, 0.5f}).requires_grad_(true);
  const auto q = torch::tensor({1.0f, 3.0f, 0.0f});
  const auto v = torch::tensor({1.0f, 1.0f, 2.0f});
  torch::Tensor w;
  const auto loss = OfflineSeerAwrLoss(lp, q, v, 0.5, 2.0, 2.0, &w);
  EXPECT_NEAR(loss.item<float>(), 0.80267671, 1e-6);
  EXPECT_FLOAT_EQ(w[1].item<float>(), 2.0f);
  EXPECT_NEAR(w[2].item<float>(), 0.36787944, 1e-7);
  EXPECT_FALSE(w.requires_grad());
  loss.backward();
  // ∂/∂log π_i = −η w_i / B.
  EXPECT_NEAR(lp.grad()[0].item<float>(), -0.5 * 1 / 3.0, 1e-7);
  EXPECT_NEAR(lp.grad()[1].item<float>(), -0.5 * 2 / 3.0, 1e-7);
  EXPECT_NEAR(lp.grad()[2].item<float>(), -0.5 * 0.36787944 / 3.0, 1e-7);
}

TEST(OfflineSeer, BoxSampleAndEntropyOnHandComputedNumbers) {
  // mean (0.5, −0.9) and (0.1, 0), σ = (1, 0.5), ε = (1, −1) and (−0.2, 0.4):
  // raw (1.5, −1.4) → clipped (1, −1); raw (−0.1, 0.2) stays inside the box.
  auto mean = torch::tensor({{0.5f, -0.9f}, {0.1f, 0.0f}}).requires_grad_(true);
  const auto log_std = torch::tensor({0.0f, static_cast<float>(std::log(0.5))});
  const auto eps = torch::tensor({{1.0f, -1.0f}, {-0.2f, 0.4f}});
  const BoxSample a = ReparameterisedBoxSample(mean, log_std, eps);
  EXPECT_NEAR(a.raw[0][0].item<float>(), 1.5, 1e-6);
  EXPECT_NEAR(a.raw[0][1].item<float>(), -1.4, 1e-6);
  EXPECT_FLOAT_EQ(a.clipped[0][0].item<float>(), 1.0f);
  EXPECT_FLOAT_EQ(a.clipped[0][1].item<float>(), -1.0f);
  EXPECT_NEAR(a.clipped[1][0].item<float>(), -0.1, 1e-6);
  EXPECT_NEAR(a.clipped[1][1].item<float>(), 0.2, 1e-6);
  // The clip passes no gradient outside the box, the identity's inside.
  a.clipped.sum().backward();
  EXPECT_EQ(mean.grad()[0][0].item<float>(), 0.0f);
  EXPECT_EQ(mean.grad()[1][1].item<float>(), 1.0f);
  // Entropy of σ = (1, 2): log 2 + 2 · ½ log(2πe) = 0.693147181 + 2.837877066.
  EXPECT_NEAR(DiagonalGaussianEntropy(torch::tensor({0.0f, static_cast<float>(std::log(2.0))})),
              3.531024247, 1e-6);
}

TEST(OfflineSeer, ConfigErrorsNameTheKey) {
  OfflineSeerConfig c;
  c.reg = "forward";
  try {
    CheckOfflineSeerConfig(c);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("offline_seer.reg"), std::string::npos);
  }
  c.reg = "reverse_kl";
  CheckOfflineSeerConfig(c);
}

using testing::BanditAction;
using testing::BanditBatch;

const StepLayout kLayout{.obs_size = 2, .obs_dtype = DType::kFloat32, .act_size = 1};

IqlConfig SmallIql() {
  IqlConfig c;
  c.hidden = 32;
  c.cosine_schedule = false;
  c.actor_lr = c.critic_lr = c.value_lr = 3e-3;
  return c;
}

OfflineSeerConfig SmallSeer(const std::string& reg, double eta) {
  OfflineSeerConfig c;
  c.reg = reg;
  c.eta = eta;
  c.hidden = 32;
  c.q_lr = c.v_lr = 3e-3;
  return c;
}

TEST(OfflineSeer, EtaZeroIsTheIqlBackboneBitForBit) {
  const ReplayBatch batch = BanditBatch(32);
  Rng r1(3), r2(3), xi(9);
  IqlAgent iql(kLayout, SmallIql(), r1);
  OfflineSeerAgent seer(kLayout, SmallIql(), SmallSeer("reverse_kl", 0.0), r2, xi);
  for (int i = 0; i < 20; ++i) {
    const auto a = iql.Update(batch), b = seer.Update(batch);
    for (const auto& [k, v] : a) EXPECT_EQ(v, b.at(k)) << k << " at update " << i;
  }
  EXPECT_EQ(BanditAction(iql), BanditAction(seer));
}

// The backbone clones (β = 0: every dataset action weighted 1), which gives the mixture's mean
// action 0; only the regularizer knows that +0.8 is better, through Q_ξ. The criterion, fixed
// before the run: η = 0 stays within 0.15 of 0, and η = 1 with a sharp π̂ (τ_reg = 0.1) moves
// the mean action past +0.4, half-way to the better action, with either estimate.
TEST(OfflineSeer, RegularizerAlonePullsTowardTheActionQXiPrefers) {
  const ReplayBatch batch = BanditBatch(64);
  IqlConfig clone = SmallIql();
  clone.temperature = 0.0;
  for (const std::string reg : {"awr", "reverse_kl"}) {
    double mean[2];
    for (int k = 0; k < 2; ++k) {
      OfflineSeerConfig c = SmallSeer(reg, k == 0 ? 0.0 : 1.0);
      c.tau_reg = 0.1;
      Rng r(1), xi(2);
      OfflineSeerAgent agent(kLayout, clone, c, r, xi);
      UpdateStats s;
      for (int i = 0; i < 600; ++i) s = agent.Update(batch);
      mean[k] = BanditAction(agent);
      for (const auto& [key, v] : s) EXPECT_TRUE(std::isfinite(v)) << reg << " " << key;
      if (k == 1) {
        EXPECT_TRUE(s.count("reg_loss")) << reg;
        EXPECT_NEAR(s.at("xi_q_mean"), 0.5, 0.1) << "Q_ξ learns r̂ ∈ {0, 1}";
      }
    }
    std::printf("%s: mean action %.3f (η = 0), %.3f (η = 1)\n", reg.c_str(), mean[0], mean[1]);
    EXPECT_NEAR(mean[0], 0.0, 0.15) << reg;
    EXPECT_GT(mean[1], 0.4) << reg;
  }
}

TEST(OfflineSeer, SaveLoadContinuesBitIdentically) {
  const ReplayBatch batch = BanditBatch(32);
  for (const std::string reg : {"awr", "reverse_kl"}) {
    IqlConfig iql = SmallIql();
    iql.cosine_schedule = true;
    iql.schedule_steps = 20;
    Rng r1(5), x1(6), r2(7), x2(8);
    OfflineSeerAgent a(kLayout, iql, SmallSeer(reg, 0.5), r1, x1);
    OfflineSeerAgent b(kLayout, iql, SmallSeer(reg, 0.5), r2, x2);
    for (int i = 0; i < 7; ++i) a.Update(batch);
    ArchiveWriter w;
    a.Save(w, "agent/");
    const std::string path = ::testing::TempDir() + "/offline_seer_agent.ckpt";
    w.Save(path);
    b.Load(ArchiveReader::Load(path), "agent/");
    EXPECT_EQ(b.updates(), 7);
    for (int i = 0; i < 5; ++i) {
      const auto sa = a.Update(batch), sb = b.Update(batch);
      ASSERT_EQ(sa.size(), sb.size());
      for (const auto& [k, v] : sa) EXPECT_EQ(v, sb.at(k)) << reg << " " << k << " at " << i;
    }
    EXPECT_EQ(BanditAction(a), BanditAction(b)) << reg;
  }
}

}  // namespace
}  // namespace seer
