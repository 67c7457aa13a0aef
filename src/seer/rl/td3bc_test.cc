// Tests for rl/td3bc: the actor loss and λ on hand-computed numbers (λ takes no gradient), the
// state moments, the normalisation applied when acting, and save/load continuing bit-identically.
#include "seer/rl/td3bc.h"

#include <gtest/gtest.h>

#include <cmath>

#include "seer/core/archive.h"

namespace seer {
namespace {

TEST(Td3Bc, ActorLossOnHandComputedNumbers) {
  // q = [−2, 4]: λ = 2.5 / 3; π − a = [0.5, −1]: mse 0.625; −λ · mean(q) + mse = −0.8333 + 0.625.
  auto q = torch::tensor({-2.0f, 4.0f}).requires_grad_(true);
  const auto pi = torch::tensor({{0.5f}, {0.0f}}), a = torch::tensor({{0.0f}, {1.0f}});
  EXPECT_NEAR(Td3BcLambda(q, 2.5), 2.5 / 3.0, 1e-6);
  const auto loss = Td3BcActorLoss(q, pi, a, 2.5);
  EXPECT_NEAR(loss.item<float>(), -2.5 / 3.0 + 0.625, 1e-6);
  // λ is a constant: d loss / d q_i = −λ / B, no term from |q| inside λ.
  loss.backward();
  EXPECT_NEAR(q.grad()[0].item<float>(), -2.5 / 3.0 / 2.0, 1e-6);
  EXPECT_NEAR(q.grad()[1].item<float>(), -2.5 / 3.0 / 2.0, 1e-6);
}

TEST(Td3Bc, StateMomentsOnHandComputedNumbers) {
  // Rows (1, 10), (3, 10), (5, 16) in a stride of 3 (the third float is not a state).
  const std::vector<float> rows = {1, 10, -7, 3, 10, -7, 5, 16, -7};
  std::vector<float> mean, denom;
  StateMoments(rows.data(), 3, 2, 3, 1e-3, &mean, &denom);
  EXPECT_FLOAT_EQ(mean[0], 3.0f);
  EXPECT_FLOAT_EQ(mean[1], 12.0f);
  EXPECT_NEAR(denom[0], std::sqrt(8.0 / 3.0) + 1e-3, 1e-6);  // population std
  EXPECT_NEAR(denom[1], std::sqrt(8.0) + 1e-3, 1e-6);
  std::vector<float> x = {5, 12};
  NormalizeState(x.data(), 2, mean, denom);
  EXPECT_NEAR(x[0], 2.0 / denom[0], 1e-6);
  EXPECT_FLOAT_EQ(x[1], 0.0f);
}

TEST(Td3Bc, ActNormalizesTheObservation) {
  const StepLayout layout{.obs_size = 2, .obs_dtype = DType::kFloat32, .act_size = 2};
  Td3BcConfig c;
  c.hidden = 16;
  Rng r1(3), r2(3);
  Td3BcAgent normalized(layout, c, r1), plain(layout, c, r2);
  normalized.SetStateNormalization({1.0f, -2.0f}, {2.0f, 0.5f});
  const std::vector<float> s = {3.0f, -1.0f}, z = {1.0f, 2.0f};  // z = (s − μ) / denom
  Rng rng(0);
  const auto a = normalized.Act(ObsView{DType::kFloat32, s.data(), nullptr, 2}, ActMode::kEvaluate, rng).values;
  const std::vector<float> av(a.begin(), a.end());
  const auto b = plain.Act(ObsView{DType::kFloat32, z.data(), nullptr, 2}, ActMode::kEvaluate, rng).values;
  EXPECT_EQ(av, std::vector<float>(b.begin(), b.end()));
  EXPECT_THROW(normalized.SetStateNormalization({1.0f}, {1.0f}), std::exception);
}

ReplayBatch RandomBatch(int64_t n, int64_t obs, int64_t act, uint64_t seed) {
  auto gen = at::detail::createCPUGenerator(seed);
  ReplayBatch b;
  b.obs = torch::randn({n, obs}, gen);
  b.next_obs = torch::randn({n, obs}, gen);
  b.action = torch::rand({n, act}, gen) * 2 - 1;
  b.reward = torch::randn({n}, gen);
  b.not_done = torch::ones({n});
  b.index = torch::arange(n);
  return b;
}

TEST(Td3Bc, UpdatesAndSaveLoadContinueBitIdentically) {
  const StepLayout layout{.obs_size = 3, .obs_dtype = DType::kFloat32, .act_size = 2};
  Td3BcConfig c;
  c.hidden = 16;
  Rng r1(7), r2(8);
  Td3BcAgent a(layout, c, r1), b(layout, c, r2);
  a.SetStateNormalization({0, 0, 1}, {1, 2, 3});
  UpdateStats s;
  for (int i = 0; i < 5; ++i) s = a.Update(RandomBatch(32, 3, 2, i));
  EXPECT_EQ(s.count("actor_loss"), 0u);  // the 5th update is not an actor step (delay 2)
  s = a.Update(RandomBatch(32, 3, 2, 5));
  ASSERT_EQ(s.count("actor_loss"), 1u);
  EXPECT_GT(s.at("lambda"), 0.0);
  ArchiveWriter w;
  a.Save(w, "agent/");
  const std::string path = testing::TempDir() + "/td3bc_agent.ckpt";
  w.Save(path);
  b.Load(ArchiveReader::Load(path), "agent/");
  for (int i = 0; i < 4; ++i) {
    const auto batch = RandomBatch(32, 3, 2, 100 + i);
    const auto sa = a.Update(batch), sb = b.Update(batch);
    ASSERT_EQ(sa.size(), sb.size());
    for (const auto& [k, v] : sa) EXPECT_EQ(v, sb.at(k)) << k;
  }
  const std::vector<float> obs = {0.3f, -0.2f, 1.0f};
  Rng rng(0);
  const auto x = a.Act(ObsView{DType::kFloat32, obs.data(), nullptr, 3}, ActMode::kEvaluate, rng).values;
  const std::vector<float> xa(x.begin(), x.end());
  const auto y = b.Act(ObsView{DType::kFloat32, obs.data(), nullptr, 3}, ActMode::kEvaluate, rng).values;
  EXPECT_EQ(xa, std::vector<float>(y.begin(), y.end()));  // the normalisation was restored too
}

}  // namespace
}  // namespace seer
