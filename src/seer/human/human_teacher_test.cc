// Tests for human/human_teacher: segment records, rendering by replay, gold pairs, publishing a
// session, reading its answers back, reusing a session published before a restart, the seeded
// left/right swap, and MuJoCo clips rendered by replay.
#include "seer/human/human_teacher.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "seer/core/error.h"
#include "seer/envs/registry.h"
#include "seer/human/feedback_session.h"

namespace fs = std::filesystem;

namespace seer {
namespace {

// `episodes` random-action Sokoban episodes in an episode store, as the trainer builds them.
EpisodeStore SokobanEpisodes(int episodes, uint64_t seed) {
  auto env = MakeEnv("sokoban-push-5x5-1");
  env->Seed(seed);
  EpisodeStore store(StepLayout::FromSpec(env->spec()), 100);
  Rng rng(seed);
  const auto n = std::get<Discrete>(env->spec().action).n();
  for (int e = 0; e < episodes; ++e) {
    TimeStep ts = env->Reset();
    store.BeginEpisode(env->episode_seed(), env->State());
    std::vector<uint8_t> obs;
    while (!ts.done()) {
      const auto bytes = ts.observation.bytes();
      obs.assign(bytes.begin(), bytes.end());
      const Action a = Action::Discrete(static_cast<int64_t>(rng.Below(n)));
      ts = env->Step(a);
      store.AddStep(ObsView{DType::kUint8, nullptr, obs.data(), static_cast<int64_t>(obs.size())},
                    a, ts.reward);
    }
    store.EndEpisode();
  }
  return store;
}

fs::path TempStore(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "seer_human_teacher_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir / "labels.sqlite";
}

TEST(HumanTeacher, SegmentRecordRoundTripsAndRejectsGarbage) {
  const EpisodeStore store = SokobanEpisodes(2, 3);
  const Segment s = store.Extract(1, 2, 10);
  const Segment back = DecodeSegment(EncodeSegment(s), "record");
  EXPECT_EQ(back.episode_id, s.episode_id);
  EXPECT_EQ(back.start, s.start);
  EXPECT_EQ(back.obs, s.obs);
  EXPECT_EQ(back.act, s.act);
  EXPECT_EQ(back.reward, s.reward);
  EXPECT_EQ(back.mask, s.mask);
  auto bad = EncodeSegment(s);
  bad.resize(bad.size() - 3);
  EXPECT_THROW(DecodeSegment(bad, "record"), Error);
  const std::vector<uint8_t> junk = {1, 2, 3};
  EXPECT_THROW(DecodeSegment(junk, "record"), Error);
}

TEST(HumanTeacher, RendersSegmentsByReplayingTheEpisode) {
  const EpisodeStore store = SokobanEpisodes(3, 7);
  auto env = MakeEnv("sokoban-push-5x5-1");
  // Sokoban frames as they are: the observation's own size.
  const auto [w, h] = FrameSize(env->spec(), 0);
  EXPECT_EQ(w, static_cast<int>(env->spec().observation.shape()[1]));
  EXPECT_EQ(h, static_cast<int>(env->spec().observation.shape()[0]));
  const Episode& e = store.episode(2);
  const Segment s = store.Extract(2, 3, 8);
  const auto frames = RenderSegment(*env, e, s, w, h);
  // One frame per real step, then the state after the last one.
  ASSERT_EQ(static_cast<int64_t>(frames.size()), s.valid_steps() + 1);
  // At native size a Sokoban frame is its observation.
  const int64_t ob = store.layout().obs_bytes();
  for (int64_t k = 0; k < s.valid_steps(); ++k) {
    EXPECT_TRUE(std::equal(frames[k].rgb.begin(), frames[k].rgb.end(), s.obs.begin() + k * ob))
        << "frame " << k;
  }
  // An episode whose replay does not lead to its stored observations is refused.
  Episode wrong = e;
  wrong.obs[5 * ob] ^= 1;
  try {
    RenderSegment(*env, wrong, s, w, h);
    ADD_FAILURE() << "a replay that differs from the stored episode was rendered";
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("does not reproduce its stored observation at step 5"),
              std::string::npos)
        << err.what();
  }
  EXPECT_EQ(FrameSize(MakeEnv("debug-pointmass")->spec(), 0), std::make_pair(128, 128));
  EXPECT_EQ(FrameSize(MakeEnv("debug-pointmass")->spec(), 64), std::make_pair(64, 64));
}

// MuJoCo clips are rendered by replay too (DESIGN §1b; docs/human.md): a cheetah episode of
// random actions, rendered live after every step, and its segment rendered later from the
// stored start state and actions give the same pixels, frame by frame.
TEST(HumanTeacher, RendersMujocoSegmentsByReplayingTheEpisode) {
  auto env = MakeEnv("dmc-cheetah-run");
  env->Seed(3);
  EpisodeStore store(StepLayout::FromSpec(env->spec()), 100);
  const int64_t n = std::get<Box>(env->spec().action).size();
  Rng rng(3);
  constexpr int kW = 48, kH = 48, kSteps = 30;
  std::vector<Image> live;
  TimeStep ts = env->Reset();
  store.BeginEpisode(env->episode_seed(), env->State());
  std::vector<float> obs, act(n);
  for (int t = 0; t < kSteps; ++t) {
    live.push_back(env->Render(kW, kH));  // the state before step t
    const auto f = ts.observation.f32;
    obs.assign(f, f + ts.observation.size);
    for (auto& x : act) x = static_cast<float>(rng.Below(2001)) / 1000.f - 1.f;
    const Action a = Action::Continuous(act);
    ts = env->Step(a);
    store.AddStep(ObsView{DType::kFloat32, obs.data(), nullptr, static_cast<int64_t>(obs.size())},
                  a, ts.reward);
  }
  live.push_back(env->Render(kW, kH));
  store.EndEpisode();
  // Another instance of the task, as the trainer's renderer is.
  auto other = MakeEnv("dmc-cheetah-run");
  const Segment s = store.Extract(0, 12, 10);
  const auto frames = RenderSegment(*other, store.episode(0), s, kW, kH);
  ASSERT_EQ(static_cast<int64_t>(frames.size()), s.valid_steps() + 1);
  bool moved = false;
  for (size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(frames[k].rgb, live[12 + k].rgb) << "frame " << k;
    moved = moved || frames[k].rgb != frames[0].rgb;
  }
  EXPECT_TRUE(moved) << "the clip shows motion";
}

TEST(HumanTeacher, GoldPairsAreTheirShareOfTheSession) {
  EXPECT_EQ(GoldPairs(10, 0.0), 0);
  EXPECT_EQ(GoldPairs(9, 0.1), 1);    // 1 of 10
  EXPECT_EQ(GoldPairs(20, 0.1), 2);   // 2 of 22
  EXPECT_EQ(GoldPairs(10, 0.5), 10);  // half
  EXPECT_EQ(GoldPairs(0, 0.3), 0);
}

// Answers every unanswered pair of the session by the pair id's parity (`skip_every`: skips).
void AnswerAll(LabelStore& store, int64_t session, int skip_every = 0) {
  while (const auto p = store.NextUnlabelled(session)) {
    const ScreenChoice c = skip_every > 0 && p->id % skip_every == 0 ? ScreenChoice::kSkip
                           : p->id % 2 == 0                         ? ScreenChoice::kLeft
                                                                    : ScreenChoice::kRight;
    ASSERT_EQ(store.AddLabel(p->id, "web-test", c, 1, 2), StoreResult::kOk);
  }
}

std::vector<SegmentPair> Queries(const EpisodeStore& store, int n, uint64_t seed) {
  Rng rng(seed);
  std::vector<SegmentPair> q;
  for (int i = 0; i < n; ++i) q.push_back({store.Sample(rng, 8), store.Sample(rng, 8)});
  return q;
}

TEST(HumanTeacher, PublishesCollectsAndReusesASessionAfterARestart) {
  const auto path = TempStore("publish");
  const EpisodeStore episodes = SokobanEpisodes(6, 11);
  HumanTeacherConfig c;
  c.store_path = path.string();
  c.task = "sokoban-push-5x5-1";
  c.seed = 4;
  c.timeout_s = 0;
  c.gold_rate = 0.3;
  c.poll_s = 0.01;
  std::vector<std::string> said;
  const auto say = [&](const std::string& l) { said.push_back(l); };
  FeedbackQueries q{100, Queries(episodes, 6, 1), {0.9, 0.1, 0.5, 0.2, 0.8, 0.6}};
  {
    HumanTeacher t(c, &episodes, say);
    t.Ask(q);
    ASSERT_TRUE(t.pending());
    EXPECT_FALSE(t.Answers(false, nullptr).has_value());  // nobody has answered yet
    LabelStore& s = t.store();
    const auto id = s.SessionAtStep(100);
    ASSERT_TRUE(id.has_value());
    const auto pairs = s.SessionPairs(*id);
    ASSERT_EQ(pairs.size(), 6u);  // no earlier answers: no gold pairs yet
    for (size_t i = 0; i < pairs.size(); ++i) {
      EXPECT_EQ(pairs[i].spec.first.episode_id, static_cast<int64_t>(q.pairs[i].first.episode_id));
      EXPECT_DOUBLE_EQ(*pairs[i].spec.model_p, q.model_p[i]);
      const auto clip = s.PairClip(pairs[i].id, true);
      ASSERT_TRUE(clip.has_value());
      EXPECT_EQ(clip->frames, q.pairs[i].second.valid_steps() + 1);
      EXPECT_TRUE(s.PairSegmentData(pairs[i].id, false).has_value());
    }
    AnswerAll(s, *id, 3);
    const auto a = t.Answers(true, nullptr);
    ASSERT_TRUE(a.has_value());
    EXPECT_FALSE(t.pending());
    EXPECT_FALSE(s.SessionOpen(*id));
    // Labels and skips are answers, in pair order, with the pairs as published.
    ASSERT_EQ(a->pairs.size(), 6u);
    const auto labels = s.SessionLabels(*id);
    for (size_t i = 0; i < 6; ++i) {
      EXPECT_EQ(a->pairs[i].first.obs, q.pairs[i].first.obs);
      EXPECT_EQ(a->pairs[i].second.act, q.pairs[i].second.act);
      EXPECT_STREQ(LabelName(a->labels[i]), ToString(labels[i].preference));
    }
    // The next session repeats round(6 · 0.3 / 0.7) = 3 earlier decisive answers.
    t.Ask(FeedbackQueries{200, Queries(episodes, 6, 2), {}});
    const auto id2 = s.SessionAtStep(200);
    int gold = 0;
    for (const auto& p : s.SessionPairs(*id2)) {
      if (!p.spec.gold_of) continue;
      ++gold;
      const auto original = s.Pair(*p.spec.gold_of);
      EXPECT_EQ(original->session_id, *id);
      EXPECT_EQ(s.PairSegmentData(p.id, false), s.PairSegmentData(original->id, false));
    }
    EXPECT_EQ(gold, 3);
    EXPECT_EQ(s.SessionPairs(*id2).size(), 9u);
    // Three answered, then the trainer "dies" with the session open.
    for (int k = 0; k < 3; ++k) {
      const auto p = s.NextUnlabelled(*id2);
      ASSERT_EQ(s.AddLabel(p->id, "web-test", ScreenChoice::kLeft, 1, 2), StoreResult::kOk);
    }
  }
  // A restarted trainer asks at step 200 again, with other queries: the published session is
  // reused, and its answers are the published pairs, gold answers left out.
  HumanTeacher t(c, &episodes, say);
  t.Ask(FeedbackQueries{200, Queries(episodes, 6, 99), {}});
  EXPECT_NE(said.back().find("already holds it"), std::string::npos) << said.back();
  LabelStore& s = t.store();
  const auto id2 = *s.SessionAtStep(200);
  EXPECT_EQ(s.Sessions().size(), 2u);
  AnswerAll(s, id2);
  const auto a = t.Answers(true, nullptr);
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->gold, 3);
  ASSERT_EQ(a->pairs.size(), 6u);
  const auto published = Queries(episodes, 6, 2);
  for (size_t i = 0; i < 6; ++i) EXPECT_EQ(a->pairs[i].first.obs, published[i].first.obs);
  EXPECT_GT(s.GoldConsistency().compared, 0);
}

// Left and right are randomised per pair from the run's seed and the swap is recorded: a
// session of 64 pairs swaps about half (a fixed draw: 16..48 holds for any fair one but a
// 1-in-15,000 one), and the same seed publishes the same pattern into another store.
TEST(HumanTeacher, LeftAndRightAreRandomisedBySeedAndRecorded) {
  const EpisodeStore episodes = SokobanEpisodes(6, 11);
  const auto pattern = [&](const std::string& name, uint64_t seed) {
    HumanTeacherConfig c;
    c.store_path = TempStore(name).string();
    c.task = "sokoban-push-5x5-1";
    c.seed = seed;
    c.timeout_s = 0;
    c.gold_rate = 0;
    HumanTeacher t(c, &episodes, [](const std::string&) {});
    t.Ask(FeedbackQueries{100, Queries(episodes, 64, 5), {}});
    std::vector<bool> swapped;
    for (const auto& p : t.store().SessionPairs(*t.store().SessionAtStep(100))) {
      swapped.push_back(p.spec.swapped);
    }
    return swapped;
  };
  const std::vector<bool> a = pattern("swap_a", 4), b = pattern("swap_b", 4);
  const std::vector<bool> other = pattern("swap_c", 5);
  ASSERT_EQ(a.size(), 64u);
  const auto n = std::count(a.begin(), a.end(), true);
  EXPECT_GE(n, 16);
  EXPECT_LE(n, 48);
  EXPECT_EQ(a, b);      // the run's seed decides
  EXPECT_NE(a, other);  // and another seed decides otherwise
}

TEST(HumanTeacher, TimeoutWithdrawsAndAPendingSessionSurvivesACheckpoint) {
  const auto path = TempStore("timeout");
  const EpisodeStore episodes = SokobanEpisodes(4, 5);
  HumanTeacherConfig c;
  c.store_path = path.string();
  c.task = "sokoban-push-5x5-1";
  c.timeout_s = 0.3;
  c.gold_rate = 0;
  c.poll_s = 0.01;
  std::vector<uint8_t> state;
  {
    HumanTeacher t(c, &episodes, [](const std::string&) {});
    t.Ask(FeedbackQueries{50, Queries(episodes, 4, 3), {}});
    state = t.SaveState();
  }
  // The checkpoint's pending session is taken up again; the timeout restarts.
  HumanTeacher t(c, &episodes, [](const std::string&) {});
  t.LoadState(state, "checkpoint");
  ASSERT_TRUE(t.pending());
  LabelStore& s = t.store();
  const auto id = *s.SessionAtStep(50);
  const auto p = s.NextUnlabelled(id);
  ASSERT_EQ(s.AddLabel(p->id, "web-test", ScreenChoice::kRight, 1, 2), StoreResult::kOk);
  const auto a = t.Answers(true, nullptr);
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->pairs.size(), 1u);
  EXPECT_EQ(a->withdrawn, 3);
  EXPECT_EQ(s.SessionProgress(id).withdrawn, 3);
  // A checkpoint naming a session the store does not hold is refused.
  HumanTeacher other(c, &episodes, [](const std::string&) {});
  auto forged = state;
  forged[1] ^= 0x40;  // another session id
  EXPECT_THROW(other.LoadState(forged, "checkpoint"), Error);
}

}  // namespace
}  // namespace seer
