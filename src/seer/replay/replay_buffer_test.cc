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
  b.Relabel([](int64_t, const uint8_t* obs, const float*, int64_t n, float* out) {
    for (int64_t i = 0; i < n; ++i) out[i] = obs[i * 4];
  }, 7);
  const auto batch = b.Gather(torch::tensor({10, 49}, torch::kLong));
  EXPECT_EQ(batch.reward[0].item<float>(), 10.0f);
  EXPECT_EQ(batch.reward[1].item<float>(), 49.0f);
}

// Late rewards: pending rows are the newest, sampling sees whether a batch reaches one, and
// resolving writes them (in two runs when they wrap around the ring) in the order they came.
TEST(ReplayBuffer, PendingRewardsAreResolvedInOrder) {
  ReplayBuffer b(kImage, 8);
  auto add = [&](int i, bool pending) {
    const uint8_t o[4] = {uint8_t(i), 1, 2, 3};
    if (pending) {
      b.AddPending(o, Action::Discrete(0), 0.0f, o, false);
    } else {
      b.Add(o, Action::Discrete(0), 100.0f + i, 0.0f, o, false);
    }
  };
  for (int i = 0; i < 6; ++i) add(i, false);
  for (int i = 6; i < 10; ++i) add(i, true);  // rows 6, 7, 0, 1
  EXPECT_EQ(b.pending(), 4);
  EXPECT_TRUE(b.AnyPending(torch::tensor({3, 0}, torch::kLong)));
  EXPECT_FALSE(b.AnyPending(torch::tensor({2, 3, 4, 5}, torch::kLong)));
  std::vector<std::pair<int64_t, int64_t>> runs;
  const auto rows = b.ResolvePending([&](int64_t first, const uint8_t* obs, const float*,
                                         int64_t n, float* out) {
    runs.emplace_back(first, n);
    for (int64_t i = 0; i < n; ++i) out[i] = 100.0f + obs[i * 4];
  });
  EXPECT_EQ(rows, (std::vector<int64_t>{6, 7, 0, 1}));
  EXPECT_EQ(runs, (std::vector<std::pair<int64_t, int64_t>>{{6, 2}, {0, 2}}));
  EXPECT_EQ(b.pending(), 0);
  EXPECT_FALSE(b.AnyPending(torch::tensor({0, 1, 6, 7}, torch::kLong)));
  const auto batch = b.Gather(torch::arange(8));
  for (int i = 0; i < 8; ++i) EXPECT_EQ(batch.reward[i].item<float>(), 100.0f + (i < 2 ? i + 8 : i));
  // A checkpoint never holds pending rows, nor may a plain row or a relabel come after them.
  add(10, true);
  EXPECT_THROW(b.Save(), std::exception);
  EXPECT_THROW(add(11, false), std::exception);
  EXPECT_THROW(b.Relabel([](int64_t, const uint8_t*, const float*, int64_t, float*) {}),
               std::exception);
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
