// Tests for rl/dqn and rl/sac_discrete: hand-computed targets, the ε schedule, the regularizer
// hook (η = 0 gives the plain loss), and learning a tiny chain task with the true reward.
#include "seer/rl/dqn.h"

#include <gtest/gtest.h>

#include "seer/nn/runtime.h"
#include "seer/rl/sac_discrete.h"

namespace seer {
namespace {

TEST(Dqn, TargetAndLossOnHandComputedNumbers) {
  const auto r = torch::tensor({1.0f, 0.5f});
  const auto nd = torch::tensor({1.0f, 0.0f});
  const auto q_next = torch::tensor({{2.0f, 3.0f}, {10.0f, 0.0f}});
  const auto y = DqnTarget(r, nd, q_next, 0.9);
  EXPECT_NEAR(y[0].item<float>(), 1 + 0.9 * 3, 1e-6);
  EXPECT_NEAR(y[1].item<float>(), 0.5, 1e-6);  // terminal: no bootstrap
  const auto q = torch::tensor({3.0f, 2.5f});
  EXPECT_NEAR(TdLossValue(q, y, TdLoss::kSquared).item<float>(), (0.49 + 4.0) / 2, 1e-5);
  // Huber: 0.5·0.7² for |δ| < 1, |δ| − 0.5 beyond.
  EXPECT_NEAR(TdLossValue(q, y, TdLoss::kHuber).item<float>(), (0.5 * 0.49 + 1.5) / 2, 1e-5);
}

TEST(Dqn, EpsilonSchedule) {
  DqnConfig c;
  c.total_steps = 1000;
  c.eps_fraction = 0.5;
  EXPECT_DOUBLE_EQ(EpsilonAt(c, 0), 1.0);
  EXPECT_NEAR(EpsilonAt(c, 250), 0.505, 1e-12);
  EXPECT_NEAR(EpsilonAt(c, 500), 0.01, 1e-12);
  EXPECT_NEAR(EpsilonAt(c, 900), 0.01, 1e-12);
}

TEST(SacDiscrete, SoftValue) {
  // Uniform policy over 2 actions: V = mean(min Q) + α log 2.
  const auto v = SoftValue(torch::zeros({1, 2}), torch::tensor({{1.0f, 3.0f}}), 0.5);
  EXPECT_NEAR(v.item<float>(), 2.0 + 0.5 * std::log(2.0), 1e-5);
}

// A chain of 6 states (one-hot observations), actions 0 = left, 1 = right, start at 0; reaching
// state 5 ends the episode with +1, every other step costs 0.01; 20-step limit.
struct Chain {
  static constexpr int kN = 6;
  int s = 0, t = 0;
  float obs[kN] = {};
  ObsView View() {
    std::fill(obs, obs + kN, 0.0f);
    obs[s] = 1.0f;
    return ObsView{DType::kFloat32, obs, nullptr, kN};
  }
  void Reset() { s = t = 0; }
  // Returns (reward, terminated, truncated).
  std::tuple<float, bool, bool> Step(int64_t a) {
    s = std::clamp(s + (a == 1 ? 1 : -1), 0, kN - 1);
    ++t;
    if (s == kN - 1) return {1.0f, true, false};
    return {-0.01f, false, t >= 20};
  }
};

double GreedyReturn(Learner& agent) {
  Chain env;
  env.Reset();
  Rng rng(0);
  double ret = 0;
  for (;;) {
    const auto [r, term, trunc] = env.Step(agent.Act(env.View(), ActMode::kEvaluate, rng).index);
    ret += r;
    if (term || trunc) return ret;
  }
}

// Trains `agent` on the chain with the true reward: one update per step after 200 steps.
void TrainOnChain(Learner& agent, int steps, Rng& rng) {
  const StepLayout layout{.obs_size = Chain::kN, .act_size = 1, .num_actions = 2};
  ReplayBuffer buffer(layout, 10000);
  Chain env;
  env.Reset();
  for (int step = 0; step < steps; ++step) {
    const ObsView o = env.View();
    float before[Chain::kN];
    std::copy(o.f32, o.f32 + Chain::kN, before);
    agent.OnStep(step);
    const Action a = step < 200 ? Action::Discrete(rng.Below(2)) : agent.Act(o, ActMode::kExplore, rng);
    const auto [r, term, trunc] = env.Step(a.index);
    const ObsView next = env.View();
    buffer.Add(reinterpret_cast<const uint8_t*>(before), a, r, r,
               reinterpret_cast<const uint8_t*>(next.f32), term);
    if (term || trunc) env.Reset();
    if (step >= 200) agent.Update(buffer.Sample(64, rng), nullptr, step);
  }
}

TEST(Dqn, SolvesChainWithTrueReward) {
  SetThreads(1);
  DqnConfig c;
  c.lr = 1e-3;
  c.target_update_every = 100;
  c.total_steps = 3000;
  c.eps_fraction = 0.3;
  Rng rng(1);
  DqnAgent agent(StepLayout{.obs_size = Chain::kN, .act_size = 1, .num_actions = 2}, {Chain::kN},
                 c, rng);
  TrainOnChain(agent, 3000, rng);
  EXPECT_NEAR(GreedyReturn(agent), 1.0 - 0.04, 1e-5);  // five steps right
}

TEST(SacDiscrete, SolvesChainWithTrueReward) {
  SetThreads(1);
  SacDiscreteConfig c;
  c.lr = 1e-3;
  c.target_update_every = 100;
  // Reaching the goal ends the episode, and with it the entropy bonus: with the default target
  // entropy (0.98 log 2, a nearly uniform policy) α grows until lingering pays more than the
  // goal. A lower target entropy keeps the bonus below the goal's worth on this chain.
  c.target_entropy_scale = 0.3;
  c.init_temperature = 0.05;
  Rng rng(2);
  SacDiscreteAgent agent(StepLayout{.obs_size = Chain::kN, .act_size = 1, .num_actions = 2},
                         {Chain::kN}, c, rng);
  TrainOnChain(agent, 3000, rng);
  EXPECT_NEAR(GreedyReturn(agent), 1.0 - 0.04, 1e-5);
}

TEST(Dqn, ZeroEtaGivesThePlainLoss) {
  // The same update with a regularizer of weight 0 and with none leaves identical networks.
  const StepLayout layout{.obs_size = Chain::kN, .act_size = 1, .num_actions = 2};
  Rng r1(7), r2(7);
  DqnAgent a(layout, {Chain::kN}, DqnConfig{}, r1), b(layout, {Chain::kN}, DqnConfig{}, r2);
  ReplayBuffer buffer(layout, 100);
  float o[Chain::kN] = {1, 0, 0, 0, 0, 0}, n[Chain::kN] = {0, 1, 0, 0, 0, 0};
  for (int i = 0; i < 10; ++i) {
    buffer.Add(reinterpret_cast<uint8_t*>(o), Action::Discrete(i % 2), 0.5f, 0.5f,
               reinterpret_cast<uint8_t*>(n), false);
  }
  Rng s(8);
  const ReplayBatch batch = buffer.Sample(8, s);
  DiscreteRegularizer reg;
  reg.mask = torch::ones({8, 2}, torch::kBool);
  reg.q_hat = torch::randn({8, 2});
  reg.valid = torch::ones({8}, torch::kBool);
  reg.eta = 0.0;
  a.Update(batch, &reg, 1);
  b.Update(batch, nullptr, 1);
  const auto x = torch::tensor({{1.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f}});
  EXPECT_TRUE(torch::equal(a.QValues(x), b.QValues(x)));
  // With η > 0 the update differs.
  DqnAgent c(layout, {Chain::kN}, DqnConfig{}, r1 = Rng(7));
  reg.eta = 6.0;
  c.Update(batch, &reg, 1);
  EXPECT_FALSE(torch::equal(c.QValues(x), b.QValues(x)));
}

TEST(Dqn, SaveLoadRestoresNetworkAndOptimizer) {
  const StepLayout layout{.obs_size = Chain::kN, .act_size = 1, .num_actions = 2};
  Rng rng(3), other(4);
  DqnAgent a(layout, {Chain::kN}, DqnConfig{}, rng);
  DqnAgent b(layout, {Chain::kN}, DqnConfig{}, other);
  ReplayBuffer buffer(layout, 100);
  float o[Chain::kN] = {1, 0, 0, 0, 0, 0}, n[Chain::kN] = {0, 1, 0, 0, 0, 0};
  for (int i = 0; i < 10; ++i) {
    buffer.Add(reinterpret_cast<uint8_t*>(o), Action::Discrete(1), 0.5f, 0.5f,
               reinterpret_cast<uint8_t*>(n), false);
  }
  Rng s(5);
  a.Update(buffer.Sample(8, s), nullptr, 1);
  ArchiveWriter w;
  a.Save(w, "agent/");
  const std::string path = "/tmp/seer_dqn_test.ckpt";
  w.Save(path);
  b.Load(ArchiveReader::Load(path), "agent/");
  const auto x = torch::tensor({{1.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f}});
  EXPECT_TRUE(torch::equal(a.QValues(x), b.QValues(x)));
  // The optimizer's moments came along: the same update keeps them equal.
  Rng s1(6), s2(6);
  a.Update(buffer.Sample(8, s1), nullptr, 2);
  b.Update(buffer.Sample(8, s2), nullptr, 2);
  EXPECT_TRUE(torch::equal(a.QValues(x), b.QValues(x)));
}

}  // namespace
}  // namespace seer
