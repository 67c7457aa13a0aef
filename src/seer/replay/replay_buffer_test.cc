// Tests for replay/replay_buffer: ring order, decoding, sampling, relabeling, save/load.
#include "seer/replay/replay_buffer.h"

#include <gtest/gtest.h>

#include "seer/core/error.h"

namespace seer {
namespace {

const StepLayout kImage{.obs_size = 4, .obs_dtype = DType::kUint8, .act_size = 1, .num_actions = 3};

TEST(ReplayBuffer, RingDecodeAndGather) {
  ReplayBuffer b(kImage, 3);
  for (int i = 0; i < 5; ++i) {
    const uint8_t o[4] = {uint8_t(i), 0, 0, 255}, n[4] = {uint8_t(i + 1), 0, 0, 0};
    b.Add(o, Action::Discrete(i % 3), 0.1f * i, float(i), n, i == 4);
  }
  EXPECT_EQ(b.size(), 3);
  // Rows 0..2 now hold transitions 3, 4, 2.
  const auto batch = b.Gather(torch::tensor({0, 1, 2}, torch::kLong));
  EXPECT_NEAR(batch.obs[0][0].item<float>(), 3 / 255.0, 1e-7);
  EXPECT_NEAR(batch.obs[0][3].item<float>(), 1.0, 1e-7);
  EXPECT_EQ(batch.action[1].item<int64_t>(), 1);
  EXPECT_EQ(batch.not_done[1].item<float>(), 0.0f);  // transition 4 was terminal
  EXPECT_EQ(batch.not_done[2].item<float>(), 1.0f);
  EXPECT_NEAR(batch.next_obs[2][0].item<float>(), 3 / 255.0, 1e-7);
}

TEST(ReplayBuffer, SamplingIsSeededAndRelabelReplacesRewards) {
  ReplayBuffer b(kImage, 100);
  for (int i = 0; i < 50; ++i) {
    const uint8_t o[4] = {uint8_t(i), 1, 2, 3};
    b.Add(o, Action::Discrete(0), 0.0f, 0.0f, o, false);
  }
  Rng r1(4), r2(4);
  EXPECT_TRUE(torch::equal(b.Sample(16, r1).index, b.Sample(16, r2).index));
  // Relabel: r̂ = first observation byte.
  b.Relabel([](const uint8_t* obs, const float*, int64_t n, float* out) {
    for (int64_t i = 0; i < n; ++i) out[i] = obs[i * 4];
  }, 7);
  const auto batch = b.Gather(torch::tensor({10, 49}, torch::kLong));
  EXPECT_EQ(batch.reward[0].item<float>(), 10.0f);
  EXPECT_EQ(batch.reward[1].item<float>(), 49.0f);
}

TEST(ReplayBuffer, SaveLoadRoundTrip) {
  ReplayBuffer b(kImage, 10);
  for (int i = 0; i < 12; ++i) {
    const uint8_t o[4] = {uint8_t(i), 1, 2, 3};
    b.Add(o, Action::Discrete(i % 3), float(i), float(-i), o, i % 5 == 0);
  }
  ReplayBuffer c(kImage, 10);
  c.Load(b.Save());
  EXPECT_EQ(c.size(), 10);
  EXPECT_TRUE(torch::equal(c.obs_rows(), b.obs_rows()));
  EXPECT_TRUE(torch::equal(c.rewards(), b.rewards()));
  EXPECT_EQ(c.newest(), b.newest());
  ReplayBuffer wrong(kImage, 11);
  EXPECT_THROW(wrong.Load(b.Save()), Error);
}

}  // namespace
}  // namespace seer
