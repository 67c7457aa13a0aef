#include "seer/rl/ipl.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "seer/core/archive.h"
#include "seer/core/rng.h"

namespace seer {
namespace {

torch::Tensor T(std::initializer_list<float> v) { return torch::tensor(std::vector<float>(v)); }

// ---- Hand-computed losses ---------------------------------------------------------------------

TEST(IplLoss, ImpliedRewardIsTheInverseBellmanOperator) {
  // r = q − γ · not_done · V(s′): γ 0.9; the second transition ends its episode.
  const auto r = IplImpliedReward(T({1.0f, 2.0f}), T({10.0f, 10.0f}), T({1.0f, 0.0f}), 0.9);
  EXPECT_NEAR(r[0].item<float>(), -8.0f, 1e-6);
  EXPECT_NEAR(r[1].item<float>(), 2.0f, 1e-6);
}

TEST(IplLoss, PreferenceLossOnSegmentSums) {
  // σ1 sums to 3, σ2 to 1: logit = 1 − 3 = −2.
  const auto r1 = T({1.0f, 2.0f}).reshape({1, 2}), r2 = T({0.5f, 0.5f}).reshape({1, 2});
  const double softplus2 = std::log1p(std::exp(2.0)), softplus_m2 = std::log1p(std::exp(-2.0));
  // y = 0 (σ1 preferred): −log(1 − σ(−2)) = log(1 + e^−2) = 0.126928.
  EXPECT_NEAR(IplPreferenceLoss(r1, r2, T({0.0f})).item<double>(), softplus_m2, 1e-6);
  EXPECT_NEAR(softplus_m2, 0.126928, 1e-6);
  // y = 1: log(1 + e^2) = 2.126928; y = 0.5: their mean.
  EXPECT_NEAR(IplPreferenceLoss(r1, r2, T({1.0f})).item<double>(), softplus2, 1e-6);
  EXPECT_NEAR(IplPreferenceLoss(r1, r2, T({0.5f})).item<double>(), 1.126928, 1e-6);
  // Two pairs: the mean of their losses.
  const auto r1b = T({1.0f, 2.0f, 0.0f, 0.0f}).reshape({2, 2});
  const auto r2b = T({0.5f, 0.5f, 1.0f, 1.0f}).reshape({2, 2});
  // Pair 2: logit 2, y = 1: log(1 + e^−2).
  EXPECT_NEAR(IplPreferenceLoss(r1b, r2b, T({0.0f, 1.0f})).item<double>(),
              0.5 * (softplus_m2 + softplus_m2), 1e-6);
}

TEST(IplLoss, Chi2OnTheMixture) {
  // c = 0.5, w = 0.5: r_fb² mean = (1 + 4 + 9)/3 = 14/3, r_data² mean = 4.
  const auto chi2 = Chi2Regularizer(T({1.0f, -2.0f, 3.0f}), T({2.0f}), 0.5, 0.5);
  EXPECT_NEAR(chi2.item<double>(), 0.5 * (0.5 * 14.0 / 3.0 + 0.5 * 4.0), 1e-6);
  // w = 0: the labelled steps only; w = 1: the dataset only.
  EXPECT_NEAR(Chi2Regularizer(T({1.0f, -2.0f, 3.0f}), T({2.0f}), 2.0, 0.0).item<double>(),
              2.0 * 14.0 / 3.0, 1e-5);
  EXPECT_NEAR(Chi2Regularizer(T({1.0f, -2.0f, 3.0f}), T({2.0f}), 2.0, 1.0).item<double>(), 8.0,
              1e-6);
  EXPECT_NEAR(IplValueBound(0.5, 0.99), 200.0, 1e-9);
}

// ---- The agent --------------------------------------------------------------------------------

StepLayout Layout() {
  StepLayout l;
  l.obs_size = 2;
  l.obs_dtype = DType::kFloat32;
  l.act_size = 1;
  return l;
}

IqlConfig SmallIql() {
  IqlConfig c;
  c.hidden = 32;
  c.depth = 2;
  c.schedule_steps = 400;
  return c;
}

// A one-step world: states s ~ N(0, 1)², actions a ∈ [−1, 1], every step ends its episode. The
// labeller prefers the segment whose actions are larger (an unseen reward r = a).
struct World {
  Rng rng{11};
  torch::Tensor Normal(std::vector<int64_t> shape) {
    torch::Tensor t = torch::empty(shape);
    float* p = t.data_ptr<float>();
    for (int64_t i = 0; i < t.numel(); ++i) p[i] = static_cast<float>(rng.Normal());
    return t;
  }
  torch::Tensor Uniform(std::vector<int64_t> shape) {
    torch::Tensor t = torch::empty(shape);
    float* p = t.data_ptr<float>();
    for (int64_t i = 0; i < t.numel(); ++i) p[i] = static_cast<float>(rng.Uniform(-1, 1));
    return t;
  }
  PreferenceBatch Pairs(int64_t P, int64_t T) {
    PreferenceBatch b;
    b.obs1 = Normal({P, T, 2});
    b.obs2 = Normal({P, T, 2});
    b.act1 = Uniform({P, T, 1});
    b.act2 = Uniform({P, T, 1});
    b.next_obs1 = Normal({P, T, 2});
    b.next_obs2 = Normal({P, T, 2});
    b.not_done1 = torch::zeros({P, T});
    b.not_done2 = torch::zeros({P, T});
    b.label = (b.act2.sum({1, 2}) > b.act1.sum({1, 2})).to(torch::kFloat32);
    return b;
  }
  ReplayBatch Data(int64_t n) {
    ReplayBatch d;
    d.obs = Normal({n, 2});
    d.action = Uniform({n, 1});
    d.next_obs = Normal({n, 2});
    d.not_done = torch::zeros({n});
    d.reward = torch::full({n}, 123.0f);  // never read
    return d;
  }
};

// The mean of π's mean action over the rows of `obs`.
double MeanAction(IplAgent& agent, const torch::Tensor& obs) {
  double sum = 0;
  Rng unused(0);
  for (int64_t i = 0; i < obs.size(0); ++i) {
    const torch::Tensor row = obs[i].contiguous();
    ObsView view;
    view.dtype = DType::kFloat32;
    view.f32 = row.data_ptr<float>();
    view.size = 2;
    sum += agent.Act(view, ActMode::kEvaluate, unused).values[0];
  }
  return sum / static_cast<double>(obs.size(0));
}

TEST(IplAgent, LearnsAnImpliedRewardThatRanksThePreferredActionsHigher) {
  torch::manual_seed(0);
  Rng init(3);
  IplAgent agent(Layout(), SmallIql(), IplConfig{}, init);
  World world;
  double first_accuracy = 0, last_accuracy = 0;
  for (int i = 0; i < 400; ++i) {
    const UpdateStats s = agent.Update(world.Pairs(16, 4), world.Data(64));
    ASSERT_TRUE(std::isfinite(s.at("critic_loss"))) << i;
    if (i < 20) first_accuracy += s.at("pref_accuracy") / 20;
    if (i >= 380) last_accuracy += s.at("pref_accuracy") / 20;
  }
  // Held out: the implied reward of a = +0.8 against a = −0.8 at the same states.
  World test;
  test.rng = Rng(99);
  const auto obs = test.Normal({256, 2}), next = test.Normal({256, 2});
  const auto nd = torch::zeros({256});
  const auto hi = agent.ImpliedReward(obs, torch::full({256, 1}, 0.8f), next, nd);
  const auto lo = agent.ImpliedReward(obs, torch::full({256, 1}, -0.8f), next, nd);
  const double ranked = (hi > lo).to(torch::kFloat64).mean().item<double>();
  EXPECT_GE(ranked, 0.95);
  EXPECT_GE(last_accuracy, 0.85) << "first 20 updates: " << first_accuracy;
  // The policy follows the implied advantage, by AWR on uniform dataset actions: its mean action
  // over held-out states is positive (the pull is small in 400 updates: about 0.1).
  EXPECT_GT(MeanAction(agent, obs), 0.0);
}

TEST(IplAgent, SameSeedSameUpdatesAndSaveLoadContinuesExactly) {
  torch::manual_seed(0);
  auto make = [] {
    Rng init(5);
    return std::make_unique<IplAgent>(Layout(), SmallIql(), IplConfig{}, init);
  };
  auto a = make(), b = make();
  World wa, wb;
  for (int i = 0; i < 5; ++i) {
    const UpdateStats sa = a->Update(wa.Pairs(4, 3), wa.Data(16));
    const UpdateStats sb = b->Update(wb.Pairs(4, 3), wb.Data(16));
    for (const auto& [k, v] : sa) {
      if (!std::isnan(v)) {
        EXPECT_EQ(v, sb.at(k)) << k << " at update " << i;
      }
    }
  }
  World probe;
  const torch::Tensor states = probe.Normal({32, 2});
  EXPECT_EQ(MeanAction(*a, states), MeanAction(*b, states));
  // Save a, load into a fresh agent, and continue both on the same batches.
  ArchiveWriter w;
  a->Save(w, "agent/");
  const std::string path = testing::TempDir() + "/ipl_agent.ckpt";
  w.Save(path);
  auto c = make();
  c->Load(ArchiveReader::Load(path), "agent/");
  EXPECT_EQ(c->updates(), 5);
  World w1 = wa, w2 = wa;
  for (int i = 0; i < 3; ++i) {
    const UpdateStats sa = a->Update(w1.Pairs(4, 3), w1.Data(16));
    const UpdateStats sc = c->Update(w2.Pairs(4, 3), w2.Data(16));
    for (const auto& [k, v] : sa) {
      if (!std::isnan(v)) {
        EXPECT_EQ(v, sc.at(k)) << k << " after the load, update " << i;
      }
    }
  }
  EXPECT_EQ(MeanAction(*a, states), MeanAction(*c, states));
  const auto obs = probe.Normal({8, 2}), act = probe.Uniform({8, 1}), next = probe.Normal({8, 2});
  EXPECT_TRUE(torch::equal(a->ImpliedReward(obs, act, next, torch::ones({8})),
                           c->ImpliedReward(obs, act, next, torch::ones({8}))));
}

}  // namespace
}  // namespace seer
