// Tests for rl/sac and rl/td3: losses on hand-computed numbers, the tanh-Gaussian density against
// a numerical one, orthogonal initialisation, learning a 1-D point mass with the true reward,
// SEER's continuous regularizer (pulling the policy to the mode of exp(Q_ξ/τ_reg)), save/load
// and determinism.
#include "seer/rl/sac.h"

#include <gtest/gtest.h>

#include <cmath>

#include "seer/nn/runtime.h"
#include "seer/qhat/conservative_critic.h"
#include "seer/rl/td3.h"

namespace seer {
namespace {

TEST(Sac, CriticTargetOnHandComputedNumbers) {
  const auto y = SacCriticTarget(torch::tensor({1.0f, 0.5f}), torch::tensor({1.0f, 0.0f}),
                                 torch::tensor({2.0f, 10.0f}), torch::tensor({-1.0f, 3.0f}), 0.1, 0.9);
  EXPECT_NEAR(y[0].item<float>(), 1 + 0.9 * (2 + 0.1), 1e-6);  // 2.89
  EXPECT_NEAR(y[1].item<float>(), 0.5, 1e-6);                  // terminal: no bootstrap
}

TEST(Sac, ActorTemperatureAndKlLossesOnHandComputedNumbers) {
  const auto logp = torch::tensor({-1.0f, 2.0f}), min_q = torch::tensor({2.0f, 10.0f});
  // mean(0.1·(−1) − 2, 0.1·2 − 10) = (−2.1 − 9.8)/2.
  EXPECT_NEAR(SacActorLoss(logp, min_q, 0.1).item<float>(), -5.95, 1e-6);
  // α · mean(−logp − H̄) with H̄ = −1: 0.1 · mean(2, −1) = 0.05; d/d log α is the same.
  auto log_alpha = torch::full({1}, std::log(0.1f)).requires_grad_(true);
  const auto t = TemperatureLoss(log_alpha, logp, -1.0);
  EXPECT_NEAR(t.item<float>(), 0.05, 1e-6);
  t.backward();
  EXPECT_NEAR(log_alpha.grad().item<float>(), 0.05, 1e-6);
  // KL less log Z: mean(logp − q_ξ/τ) with τ = 2: mean(−1 − 1.5, 2 − 0.5) = −0.5.
  EXPECT_NEAR(ContinuousKlTerm(logp, torch::tensor({3.0f, 1.0f}), 2.0).item<float>(), -0.5, 1e-6);
  // The actor loss's term, η = 2: with τ_reg = 2, 2 · ContinuousKlTerm; with α = 0.5 in place of
  // τ_reg and the KL weighted by α, 2 · mean(0.5 · logp − q_xi).
  const auto lp = torch::tensor({1.0f, 3.0f}), q = torch::tensor({3.0f, 1.0f});
  EXPECT_NEAR(ContinuousRegularizerLoss(lp, q, 2.0, 2.0, false, 0.5).item<float>(), 2.0, 1e-6);
  EXPECT_NEAR(ContinuousRegularizerLoss(lp, q, 2.0, 2.0, true, 0.5).item<float>(), -2.0, 1e-6);
}

TEST(Sac, SoftMonteCarloReturnsByHand) {
  // Two episodes: [1, 2, 3] and [4]; γ = 0.5, α = 0.1, log π = [−1, −2, −3, −4].
  const std::vector<float> r = {1, 2, 3, 4};
  const std::vector<double> logp = {-1, -2, -3, -4};
  const auto g = SoftMonteCarloReturns(r, logp, {3, 4}, 0.5, 0.1);
  // G_2 = 3; G_1 = 2 + 0.5 (3 + 0.3) = 3.65; G_0 = 1 + 0.5 (3.65 + 0.2) = 2.925; G_3 = 4.
  ASSERT_EQ(g.size(), 4u);
  EXPECT_DOUBLE_EQ(g[2], 3.0);
  EXPECT_DOUBLE_EQ(g[1], 3.65);
  EXPECT_DOUBLE_EQ(g[0], 2.925);
  EXPECT_DOUBLE_EQ(g[3], 4.0);
  const auto plain = SoftMonteCarloReturns(r, logp, {3, 4}, 0.5, 0.0);
  EXPECT_DOUBLE_EQ(plain[0], 1 + 0.5 * (2 + 0.5 * 3));
  EXPECT_THROW(SoftMonteCarloReturns(r, logp, {5}, 0.5, 0.1), std::exception);
}

TEST(Sac, LogStdBounds) {
  EXPECT_NEAR(BoundLogStd(torch::tensor({0.0f}), -5, 2).item<float>(), -1.5, 1e-6);
  EXPECT_NEAR(BoundLogStd(torch::tensor({50.0f}), -5, 2).item<float>(), 2.0, 1e-6);
  EXPECT_NEAR(BoundLogStd(torch::tensor({-50.0f}), -5, 2).item<float>(), -5.0, 1e-6);
}

TEST(Sac, TanhGaussianLogProbByHandAndNumerically) {
  // u = 0.5, μ = 0.2, σ = 0.5: log N = −½ 0.6² − log 0.5 − ½ log 2π; log(1 − tanh² 0.5).
  const double by_hand = -0.18 - std::log(0.5) - 0.5 * std::log(2 * M_PI) -
                         std::log(1 - std::pow(std::tanh(0.5), 2));
  const auto lp = TanhGaussianLogProb(torch::tensor({{0.5f}}), torch::tensor({{0.2f}}),
                                      torch::tensor({{std::log(0.5f)}}));
  EXPECT_NEAR(lp.item<double>(), by_hand, 1e-5);
  // The density of a = tanh(u), u ∼ N(μ, σ²) is d/da Φ((atanh(a) − μ)/σ): compare with a central
  // difference of that CDF at several a, in two dimensions (the density factorises).
  const double mu[2] = {0.3, -1.0}, sigma[2] = {0.7, 1.5};
  auto cdf = [](double x, double m, double s) {
    return 0.5 * std::erfc(-(std::atanh(x) - m) / (s * std::sqrt(2.0)));
  };
  for (const double a0 : {-0.9, -0.2, 0.4, 0.95}) {
    const double a1 = -a0 * 0.5;
    double numeric = 0;
    const double h = 1e-5, a[2] = {a0, a1};
    for (int i = 0; i < 2; ++i) {
      numeric += std::log((cdf(a[i] + h, mu[i], sigma[i]) - cdf(a[i] - h, mu[i], sigma[i])) / (2 * h));
    }
    const auto u = torch::tensor({{static_cast<float>(std::atanh(a0)), static_cast<float>(std::atanh(a1))}});
    const auto m = torch::tensor({{0.3f, -1.0f}});
    const auto ls = torch::tensor({{std::log(0.7f), std::log(1.5f)}});
    EXPECT_NEAR(TanhGaussianLogProb(u, m, ls).item<double>(), numeric, 2e-3) << "a = " << a0;
  }
}

// The fused sample-and-log-probability node against the composition it replaces: values to
// float rounding, and the gradients of a loss that reads both outputs, in double precision where
// the composition's own rounding is negligible.
TEST(Sac, TanhGaussianSampleMatchesTheComposition) {
  const double lo = -5, hi = 2;
  torch::manual_seed(3);
  const auto raw64 = (2 * torch::randn({7, 6}, torch::kFloat64)).requires_grad_(true);
  const auto eps64 = torch::randn({7, 3}, torch::kFloat64);
  const auto w = torch::randn({7, 3}, torch::kFloat64);
  const auto c = torch::randn({7}, torch::kFloat64);
  // The composition, in double.
  const auto mu = raw64.narrow(1, 0, 3);
  const auto log_std = BoundLogStd(raw64.narrow(1, 3, 3), lo, hi);
  const auto u = mu + log_std.exp() * eps64;
  const auto a_ref = torch::tanh(u);
  const auto lp_ref = TanhGaussianLogProb(u, mu, log_std);
  ((a_ref * w).sum() + (lp_ref * c).sum()).backward();
  const auto grad_ref = raw64.grad().clone();
  // The fused node, in float.
  const auto raw = raw64.detach().to(torch::kFloat32).requires_grad_(true);
  const auto [a, lp] = TanhGaussianSample(raw, eps64.to(torch::kFloat32), lo, hi);
  ((a * w.to(torch::kFloat32)).sum() + (lp * c.to(torch::kFloat32)).sum()).backward();
  EXPECT_LT((a.to(torch::kFloat64) - a_ref).abs().max().item<double>(), 1e-6);
  EXPECT_LT((lp.to(torch::kFloat64) - lp_ref).abs().max().item<double>(), 1e-5);
  EXPECT_LT((raw.grad().to(torch::kFloat64) - grad_ref).abs().max().item<double>(), 1e-5);
  // One output alone: the other's gradient counts as zero.
  raw.mutable_grad().reset();
  TanhGaussianSample(raw, eps64.to(torch::kFloat32), lo, hi).second.sum().backward();
  raw64.mutable_grad().reset();
  const auto log_std2 = BoundLogStd(raw64.narrow(1, 3, 3), lo, hi);
  const auto u2 = raw64.narrow(1, 0, 3) + log_std2.exp() * eps64;
  TanhGaussianLogProb(u2, raw64.narrow(1, 0, 3), log_std2).sum().backward();
  EXPECT_LT((raw.grad().to(torch::kFloat64) - raw64.grad()).abs().max().item<double>(), 1e-5);
  // Bad shapes name the function.
  EXPECT_THROW(TanhGaussianSample(torch::zeros({2, 5}), torch::zeros({2, 3}), lo, hi), std::exception);
}

TEST(Sac, OrthogonalInitialisation) {
  torch::nn::Sequential net(torch::nn::Linear(5, 8), torch::nn::Linear(8, 3), torch::nn::Linear(4, 4));
  Rng rng(1);
  InitOrthogonal(*net, rng);
  for (const auto& p : net->named_parameters()) {
    const auto& w = p.value();
    if (p.key().find("bias") != std::string::npos) {
      EXPECT_EQ(w.abs().max().item<float>(), 0.0f);
      continue;
    }
    // Orthonormal rows when wide, orthonormal columns when tall.
    const auto g = w.size(0) <= w.size(1) ? w.mm(w.t()) : w.t().mm(w);
    EXPECT_TRUE(torch::allclose(g, torch::eye(g.size(0)), 1e-5, 1e-5)) << p.key();
  }
  // Drawn from the Rng: the same seed gives the same weights, another seed others.
  torch::nn::Linear a(6, 6), b(6, 6), c(6, 6);
  Rng r1(2), r2(2), r3(3);
  InitOrthogonal(*a, r1);
  InitOrthogonal(*b, r2);
  InitOrthogonal(*c, r3);
  EXPECT_TRUE(torch::equal(a->weight, b->weight));
  EXPECT_FALSE(torch::equal(a->weight, c->weight));
}

TEST(Sac, Presets) {
  const SacConfig p = SacPaperPreset("dmc-cheetah-run"), q = SacPaperPreset("quadruped_walk");
  EXPECT_EQ(p.hidden, 1024);
  EXPECT_EQ(p.batch, 1024);
  EXPECT_EQ(p.depth, 2);
  EXPECT_DOUBLE_EQ(p.actor_lr, 5e-4);
  EXPECT_DOUBLE_EQ(q.critic_lr, 1e-4);
  const SacConfig c = SacCpuPreset("walker_walk");
  EXPECT_EQ(c.hidden, 256);
  EXPECT_EQ(c.batch, 256);
  EXPECT_DOUBLE_EQ(c.critic_lr, 5e-4);
  EXPECT_DOUBLE_EQ(c.init_temperature, 0.1);
  EXPECT_EQ(c.critic_target_update_frequency, 2);
}

// A 1-D point mass: x′ = clip(x + 0.1 a, −1, 1), reward −|x′ − 0.5|, 20 steps, never terminal.
// Training episodes start at x ∼ U(−1, 1); evaluation from −1, 0 and 1.
struct PointMass {
  static constexpr float kGoal = 0.5f;
  static constexpr int kSteps = 20;
  float x = 0;
  int t = 0;
  ObsView View() const { return ObsView{DType::kFloat32, &x, nullptr, 1}; }
  void Reset(float x0) { x = x0, t = 0; }
  // (reward, truncated)
  std::pair<float, bool> Step(float a) {
    x = std::clamp(x + 0.1f * std::clamp(a, -1.0f, 1.0f), -1.0f, 1.0f);
    ++t;
    return {-std::abs(x - kGoal), t >= kSteps};
  }
};

constexpr float kEvalStarts[3] = {-1.0f, 0.0f, 1.0f};

template <class Policy>
double EpisodeReturn(float x0, Policy policy) {
  PointMass env;
  env.Reset(x0);
  double ret = 0;
  for (;;) {
    const auto [r, trunc] = env.Step(policy(env));
    ret += r;
    if (trunc) return ret;
  }
}

// The optimal return from x0: full speed to the goal, then stay (−10.5, −1.0, −1.0).
double OptimalReturn(float x0) {
  return EpisodeReturn(x0, [](const PointMass& e) { return (PointMass::kGoal - e.x) / 0.1f; });
}

double EvalReturn(Agent& agent, float x0) {
  Rng rng(0);
  return EpisodeReturn(x0, [&](const PointMass& e) {
    return agent.Act(e.View(), ActMode::kEvaluate, rng).values[0];
  });
}

const StepLayout kPointLayout{.obs_size = 1, .act_size = 1};

// Trains on the point mass with the true reward: `seed_steps` random steps, then one update of
// batch 128 per step. Returns the last update's stats.
UpdateStats TrainOnPointMass(Learner& agent, int steps, Rng& rng, int seed_steps = 500) {
  ReplayBuffer buffer(kPointLayout, 20000);
  PointMass env;
  env.Reset(static_cast<float>(rng.Uniform(-1, 1)));
  UpdateStats last;
  for (int step = 0; step < steps; ++step) {
    const float before = env.x;
    agent.OnStep(step);
    float a;
    if (step < seed_steps) {
      a = static_cast<float>(rng.Uniform(-1, 1));
    } else {
      a = agent.Act(env.View(), ActMode::kExplore, rng).values[0];
    }
    const auto [r, trunc] = env.Step(a);
    buffer.Add(reinterpret_cast<const uint8_t*>(&before), Action::Continuous({&a, 1}), r, r,
               reinterpret_cast<const uint8_t*>(&env.x), false);
    if (trunc) env.Reset(static_cast<float>(rng.Uniform(-1, 1)));
    if (step >= seed_steps) last = agent.Update(buffer.Sample(128, rng), nullptr, step);
  }
  return last;
}

SacConfig SmallSac() {
  SacConfig c = SacCpuPreset("toy");
  c.hidden = 64;
  c.batch = 128;
  c.actor_lr = c.critic_lr = 1e-3;
  c.alpha_lr = 1e-3;
  return c;
}

// Each evaluation start must come within this of its optimal return (a policy that stays put
// scores −30, −10, −10; the optimum is −10.5, −1.0, −1.0).
constexpr double kReturnTolerance = 0.5;

TEST(Sac, SolvesPointMassWithTrueReward) {
  SetThreads(1);
  Rng rng(11);
  SacAgent agent(kPointLayout, SmallSac(), rng);
  const UpdateStats s = TrainOnPointMass(agent, 4000, rng);
  for (const float x0 : kEvalStarts) {
    const double ret = EvalReturn(agent, x0), best = OptimalReturn(x0);
    std::printf("SAC point mass from %+.1f: return %.3f (optimal %.3f)\n", x0, ret, best);
    EXPECT_GE(ret, best - kReturnTolerance) << "from " << x0;
  }
  std::printf("SAC last update: alpha %.4f entropy %.3f critic_loss %.4f\n", s.at("alpha"),
              s.at("entropy"), s.at("critic_loss"));
}

TEST(Td3, SolvesPointMassWithTrueReward) {
  SetThreads(1);
  Td3Config c;
  c.hidden = 64;
  c.actor_lr = c.critic_lr = 1e-3;
  Rng rng(12);
  Td3Agent agent(kPointLayout, c, rng);
  TrainOnPointMass(agent, 4000, rng);
  for (const float x0 : kEvalStarts) {
    const double ret = EvalReturn(agent, x0), best = OptimalReturn(x0);
    std::printf("TD3 point mass from %+.1f: return %.3f (optimal %.3f)\n", x0, ret, best);
    EXPECT_GE(ret, best - kReturnTolerance) << "from " << x0;
  }
}

TEST(Td3, PureFunctions) {
  const auto a = Td3SmoothedAction(torch::tensor({0.9f, 0.0f, -0.5f}), torch::tensor({1.0f, 5.0f, -1.0f}),
                                   0.2, 0.5);
  EXPECT_NEAR(a[0].item<float>(), 1.0, 1e-6);   // 0.9 + 0.2 clipped to the box
  EXPECT_NEAR(a[1].item<float>(), 0.5, 1e-6);   // noise 1.0 clipped to 0.5
  EXPECT_NEAR(a[2].item<float>(), -0.7, 1e-6);
  const auto y = Td3CriticTarget(torch::tensor({1.0f, 2.0f}), torch::tensor({1.0f, 0.0f}),
                                 torch::tensor({3.0f, 9.0f}), 0.9);
  EXPECT_NEAR(y[0].item<float>(), 3.7, 1e-6);
  EXPECT_NEAR(y[1].item<float>(), 2.0, 1e-6);
  EXPECT_NEAR(Td3RegularizerTerm(torch::tensor({1.0f, 3.0f}), 6.0, 2.0).item<float>(), -6.0, 1e-6);
}

// A batch of point-mass transitions with zero reward: the critic then carries no preference and
// only the regularizer moves the policy.
ReplayBatch ZeroRewardBatch(int64_t n, Rng& rng) {
  ReplayBatch b;
  std::vector<float> x(n), a(n);
  for (int64_t i = 0; i < n; ++i) x[i] = static_cast<float>(rng.Uniform(-1, 1)), a[i] = static_cast<float>(rng.Uniform(-1, 1));
  b.obs = torch::tensor(x).unsqueeze(1);
  b.action = torch::tensor(a).unsqueeze(1);
  b.next_obs = (b.obs + 0.1 * b.action).clamp(-1, 1);
  b.reward = torch::zeros({n});
  b.not_done = torch::ones({n});
  b.index = torch::arange(n);
  return b;
}

// Q_ξ(s, a) = −10 (a − 0.7)²: π̂ ∝ exp(Q_ξ) is a Gaussian of mean 0.7 (truncated to the box).
torch::Tensor QuadraticQxi(const torch::Tensor& obs, const torch::Tensor& act) {
  return -10.0 * (act.squeeze(1) - 0.7).pow(2);
}

TEST(Sac, RegularizerPullsThePolicyToTheReferenceMode) {
  SetThreads(1);
  Rng rng(21), data(22);
  SacConfig c = SmallSac();
  SacAgent agent(kPointLayout, c, rng);
  agent.SetRegularizer(QuadraticQxi, 6.0, 1.0);
  UpdateStats s;
  for (int i = 0; i < 400; ++i) s = agent.Update(ZeroRewardBatch(128, data), nullptr, i);
  ASSERT_TRUE(s.count("kl"));
  for (const float x : {-0.8f, 0.0f, 0.8f}) {
    Rng r(0);
    const float a = agent.Act(ObsView{DType::kFloat32, &x, nullptr, 1}, ActMode::kEvaluate, r).values[0];
    EXPECT_NEAR(a, 0.7, 0.1) << "at x = " << x;
  }
  // η = 0 is the plain SAC update: identical networks after the same updates.
  Rng ra(5), rb(5), d1(6), d2(6);
  SacAgent a(kPointLayout, c, ra), b(kPointLayout, c, rb);
  a.SetRegularizer(QuadraticQxi, 0.0, 1.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_FALSE(a.Update(ZeroRewardBatch(16, d1), nullptr, i).count("kl"));
    b.Update(ZeroRewardBatch(16, d2), nullptr, i);
  }
  const auto obs = torch::tensor({{0.1f}, {-0.4f}});
  EXPECT_TRUE(torch::equal(a.QValues(obs), b.QValues(obs)));
}

TEST(Sac, AlphaTemperatureRegularizerKeepsTheEntropyUnderSacsTuning) {
  // η · E[α log π − Q_ξ] with η = 6: the policy still moves to π̂'s mode, and its entropy falls
  // below that of the τ_reg = 1 form, whose η log π keeps the policy wide.
  SetThreads(1);
  SacConfig c = SmallSac();
  double entropy[2];
  for (int alpha_units = 0; alpha_units < 2; ++alpha_units) {
    Rng rng(21), data(22);
    SacAgent agent(kPointLayout, c, rng);
    agent.SetRegularizer(QuadraticQxi, 6.0, 1.0, alpha_units == 1);
    UpdateStats s;
    for (int i = 0; i < 400; ++i) s = agent.Update(ZeroRewardBatch(128, data), nullptr, i);
    entropy[alpha_units] = s.at("entropy");
    const float x = 0.3f;
    Rng r(0);
    const ObsView obs{DType::kFloat32, &x, nullptr, 1};
    const float a = agent.Act(obs, ActMode::kEvaluate, r).values[0];
    EXPECT_NEAR(a, 0.7, 0.1) << "alpha units " << alpha_units;
  }
  std::printf("entropy after 400 updates: tau_reg = 1 %.3f, alpha units %.3f\n", entropy[0],
              entropy[1]);
  EXPECT_LT(entropy[1], entropy[0] - 0.5);
}

TEST(Sac, RegularizerWithTheConservativeCritic) {
  // The pieces fit together: Q_ξ's Q as the regularizer's reference, ξ untouched by the actor.
  SetThreads(1);
  Rng rng(31), data(32);
  ConservativeCriticConfig qc;
  qc.hidden = 32;
  ConservativeCritic q_xi(1, 1, qc, rng, InitOrthogonal);
  SacAgent agent(kPointLayout, SmallSac(), rng);
  agent.SetRegularizer([&](const torch::Tensor& o, const torch::Tensor& a) { return q_xi.Q(o, a); },
                       6.0, 1.0);
  const ReplayBatch b = ZeroRewardBatch(64, data);
  q_xi.Update(b);
  const auto before = q_xi.Q(b.obs, b.action).detach();
  const UpdateStats s = agent.Update(b, nullptr, 0);
  EXPECT_TRUE(s.count("kl") && std::isfinite(s.at("kl")));
  EXPECT_TRUE(torch::equal(before, q_xi.Q(b.obs, b.action).detach()));
}

TEST(Td3, RegularizerPullsThePolicyToTheReferenceMode) {
  SetThreads(1);
  Rng rng(23), data(24);
  Td3Config c;
  c.hidden = 64;
  c.actor_lr = c.critic_lr = 1e-3;
  Td3Agent agent(kPointLayout, c, rng);
  agent.SetRegularizer(QuadraticQxi, 6.0, 1.0);
  for (int i = 0; i < 400; ++i) agent.Update(ZeroRewardBatch(128, data), nullptr, i);
  for (const float x : {-0.8f, 0.0f, 0.8f}) {
    Rng r(0);
    const float a = agent.Act(ObsView{DType::kFloat32, &x, nullptr, 1}, ActMode::kEvaluate, r).values[0];
    EXPECT_NEAR(a, 0.7, 0.1) << "at x = " << x;
  }
}

// Save, load into an agent built from another seed, then compare outputs and the next update.
template <class A, class Config>
void ExpectSaveLoadEquivalence(const Config& c, const std::string& path) {
  SetThreads(1);
  Rng r1(3), r2(4), data(5);
  A a(kPointLayout, c, r1), b(kPointLayout, c, r2);
  for (int i = 0; i < 5; ++i) a.Update(ZeroRewardBatch(32, data), nullptr, i);
  ArchiveWriter w;
  a.Save(w, "agent/");
  w.Save(path);
  b.Load(ArchiveReader::Load(path), "agent/");
  const auto obs = torch::tensor({{0.1f}, {-0.4f}, {0.9f}});
  EXPECT_TRUE(torch::equal(a.QValues(obs), b.QValues(obs)));
  for (const float x : {-0.3f, 0.6f}) {
    const ObsView o{DType::kFloat32, &x, nullptr, 1};
    Rng e1(9), e2(9);
    EXPECT_EQ(a.Act(o, ActMode::kEvaluate, e1).values[0], b.Act(o, ActMode::kEvaluate, e2).values[0]);
    EXPECT_EQ(a.Act(o, ActMode::kExplore, e1).values[0], b.Act(o, ActMode::kExplore, e2).values[0]);
  }
  // The optimizers' moments, the counters and the update's noise stream came along.
  for (int i = 0; i < 2; ++i) {
    const ReplayBatch batch = ZeroRewardBatch(32, data);
    const UpdateStats sa = a.Update(batch, nullptr, 10 + i), sb = b.Update(batch, nullptr, 10 + i);
    EXPECT_EQ(sa, sb);
  }
  EXPECT_TRUE(torch::equal(a.QValues(obs), b.QValues(obs)));
  const float x = 0.2f;
  Rng e1(9), e2(9);
  const ObsView o{DType::kFloat32, &x, nullptr, 1};
  EXPECT_EQ(a.Act(o, ActMode::kEvaluate, e1).values[0], b.Act(o, ActMode::kEvaluate, e2).values[0]);
}

TEST(Sac, ActWithLogProbMatchesActAndTheDensity) {
  SetThreads(1);
  Rng rng(61), data(62);
  SacAgent agent(kPointLayout, SmallSac(), rng);
  for (int i = 0; i < 20; ++i) agent.Update(ZeroRewardBatch(32, data), nullptr, i);
  for (const float x : {-0.6f, 0.1f, 0.7f}) {
    const ObsView o{DType::kFloat32, &x, nullptr, 1};
    Rng e1(5), e2(5), e3(5), ev(0);
    const float a = agent.Act(o, ActMode::kExplore, e1).values[0];
    double lp = 0;
    EXPECT_EQ(agent.ActWithLogProb(o, e2, &lp).values[0], a);  // the same draw
    EXPECT_EQ(e1.Next(), e2.Next());                           // and the same use of the stream
    // Rebuild u = μ + σ ε from the mean action and the stream's ε, then compare with the batched
    // density TanhGaussianLogProb.
    const double mu = std::atanh(static_cast<double>(agent.Act(o, ActMode::kEvaluate, ev).values[0]));
    const double eps = e3.Normal();
    const double u = std::atanh(static_cast<double>(a));
    const double log_std = std::log((u - mu) / eps);
    const double expected = TanhGaussianLogProb(torch::tensor({{u}}, torch::kFloat64),
                                                torch::tensor({{mu}}, torch::kFloat64),
                                                torch::tensor({{log_std}}, torch::kFloat64))
                                .item<double>();
    EXPECT_NEAR(lp, expected, 1e-3) << "at x = " << x;
  }
}

TEST(Sac, SaveLoadGivesIdenticalOutputsAndNextUpdate) {
  ExpectSaveLoadEquivalence<SacAgent>(SmallSac(), "/tmp/seer_sac_test.ckpt");
}

TEST(Sac, SaveLoadWithAdamW) {
  SacConfig c = SmallSac();
  c.optimizer = OptimizerKind::kAdamW;
  ExpectSaveLoadEquivalence<SacAgent>(c, "/tmp/seer_sac_adamw_test.ckpt");
}

TEST(Td3, SaveLoadGivesIdenticalOutputsAndNextUpdate) {
  Td3Config c;
  c.hidden = 64;
  ExpectSaveLoadEquivalence<Td3Agent>(c, "/tmp/seer_td3_test.ckpt");
}

TEST(Sac, DeterministicWithTheSameSeed) {
  SetThreads(1);
  auto run = [](uint64_t seed) {
    Rng rng(seed);
    SacAgent agent(kPointLayout, SmallSac(), rng);
    const UpdateStats s = TrainOnPointMass(agent, 700, rng, 300);
    return std::make_pair(s, agent.QValues(torch::tensor({{0.1f}, {-0.7f}})));
  };
  const auto [s1, q1] = run(7);
  const auto [s2, q2] = run(7);
  const auto [s3, q3] = run(8);
  EXPECT_EQ(s1, s2);
  EXPECT_TRUE(torch::equal(q1, q2));
  EXPECT_FALSE(torch::equal(q1, q3));
}

TEST(Sac, ResetCriticKeepsTheActor) {
  Rng rng(41), data(42);
  SacAgent agent(kPointLayout, SmallSac(), rng);
  for (int i = 0; i < 3; ++i) agent.Update(ZeroRewardBatch(32, data), nullptr, i);
  const float x = 0.3f;
  const ObsView o{DType::kFloat32, &x, nullptr, 1};
  Rng e(0);
  const float before = agent.Act(o, ActMode::kEvaluate, e).values[0];
  const auto q_before = agent.QValues(torch::tensor({{0.3f}}));
  agent.ResetCritic(rng);
  EXPECT_EQ(agent.Act(o, ActMode::kEvaluate, e).values[0], before);
  EXPECT_FALSE(torch::equal(agent.QValues(torch::tensor({{0.3f}})), q_before));
  agent.Update(ZeroRewardBatch(32, data), nullptr, 3);  // the new optimizer works
}

}  // namespace
}  // namespace seer
