// Tests for replay/episode_store: capacity, segments, padding and masks, save/load.
#include "seer/replay/episode_store.h"

#include <gtest/gtest.h>

#include "seer/core/error.h"
#include "seer/envs/registry.h"

namespace seer {
namespace {

StepLayout VectorLayout() { return StepLayout{.obs_size = 2, .act_size = 1}; }

// Adds an episode of `len` steps with observation (episode, t), action t, reward t.
void AddEpisode(EpisodeStore& s, int id, int len) {
  s.BeginEpisode(id, {});
  for (int t = 0; t < len; ++t) {
    const float obs[2] = {static_cast<float>(id), static_cast<float>(t)};
    const float act[1] = {static_cast<float>(t)};
    s.AddStep(ObsView{DType::kFloat32, obs, nullptr, 2}, Action::Continuous(act), t);
  }
  s.EndEpisode();
}

TEST(EpisodeStore, KeepsTheNewestEpisodes) {
  EpisodeStore s(VectorLayout(), 3);
  for (int i = 0; i < 5; ++i) AddEpisode(s, i, 4);
  ASSERT_EQ(s.size(), 3);
  EXPECT_EQ(s.episode(0).id, 2u);
  EXPECT_EQ(s.episode(2).id, 4u);
  EXPECT_EQ(s.total_steps(), 12);
  EXPECT_DOUBLE_EQ(s.MeanRecentReturn(2), 6.0);  // 0+1+2+3 per episode
}

TEST(EpisodeStore, SegmentsAndPadding) {
  EpisodeStore s(VectorLayout(), 10);
  AddEpisode(s, 0, 10);
  AddEpisode(s, 1, 3);
  const Segment a = s.Extract(0, 4, 5);
  EXPECT_EQ(a.valid_steps(), 5);
  EXPECT_DOUBLE_EQ(a.TrueReturn(), 4 + 5 + 6 + 7 + 8);
  // A 3-step episode gives a 5-step segment whose last two steps are padding.
  const Segment b = s.Extract(1, 0, 5);
  EXPECT_EQ(b.valid_steps(), 3);
  EXPECT_EQ(b.mask, (std::vector<float>{1, 1, 1, 0, 0}));
  EXPECT_DOUBLE_EQ(b.TrueReturn(), 0 + 1 + 2);
  // Sampled starts stay inside [0, T − H].
  Rng rng(1);
  for (int i = 0; i < 200; ++i) {
    int ep;
    int64_t start;
    const Segment c = s.Sample(rng, 5, &ep, &start);
    if (ep == 0) {
      EXPECT_LE(start, 5);
      EXPECT_EQ(c.valid_steps(), 5);
    } else {
      EXPECT_EQ(start, 0);
    }
  }
}

TEST(EpisodeStore, PartialEpisodesAreNotStored) {
  EpisodeStore s(VectorLayout(), 10);
  s.BeginEpisode(0, {});
  const float obs[2] = {0, 0}, act[1] = {0};
  s.AddStep(ObsView{DType::kFloat32, obs, nullptr, 2}, Action::Continuous(act), 1.0);
  s.AbandonEpisode();
  EXPECT_EQ(s.size(), 0);
  Rng rng(0);
  EXPECT_THROW(s.Sample(rng, 5), Error);
}

TEST(EpisodeStore, SaveLoadRoundTrip) {
  EpisodeStore s(VectorLayout(), 10);
  AddEpisode(s, 0, 6);
  AddEpisode(s, 1, 2);
  s.mutable_episode(0).r_hat.assign(6, 0.5f);
  EpisodeStore t(VectorLayout(), 10);
  t.Load(s.Save());
  ASSERT_EQ(t.size(), 2);
  EXPECT_EQ(t.episode(0).obs, s.episode(0).obs);
  EXPECT_EQ(t.episode(0).r_hat, s.episode(0).r_hat);
  EXPECT_EQ(t.episode(1).reward, s.episode(1).reward);
  EpisodeStore wrong(StepLayout{.obs_size = 3, .act_size = 1}, 10);
  EXPECT_THROW(wrong.Load(s.Save()), Error);
}

TEST(EpisodeStore, StoresImageBytesFromAnEnv) {
  auto env = MakeEnv("sokoban-push-5x5-1");
  EpisodeStore s(StepLayout::FromSpec(env->spec()), 5);
  TimeStep ts = env->Reset(3);
  s.BeginEpisode(env->episode_seed(), env->State());
  Rng rng(0);
  while (!ts.done()) {
    const ObsView obs = ts.observation;
    std::vector<uint8_t> copy(obs.u8, obs.u8 + obs.size);
    const Action a = Action::Discrete(rng.Below(8));
    ts = env->Step(a);
    s.AddStep(ObsView{DType::kUint8, nullptr, copy.data(), obs.size}, a, ts.reward);
  }
  s.EndEpisode();
  ASSERT_EQ(s.size(), 1);
  EXPECT_EQ(s.layout().obs_bytes(), 75);
  EXPECT_EQ(s.layout().num_actions, 8);
  // The stored start state replays the episode exactly.
  auto replay = MakeEnv("sokoban-push-5x5-1");
  replay->Restore(s.episode(0).start_state);
  double ret = 0;
  for (int64_t t = 0; t < s.episode(0).length; ++t) {
    ret += replay->Step(Action::Discrete(static_cast<int64_t>(s.episode(0).act[t]))).reward;
  }
  double stored = 0;
  for (float r : s.episode(0).reward) stored += r;
  EXPECT_NEAR(ret, stored, 1e-5);
}

}  // namespace
}  // namespace seer
