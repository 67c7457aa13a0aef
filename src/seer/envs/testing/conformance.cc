#include "seer/envs/testing/conformance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <variant>
#include <vector>

#include "seer/core/error.h"

namespace seer::testing {
namespace {

// Draws random actions from a space; keeps the values of the last Box action alive.
class RandomPolicy {
 public:
  RandomPolicy(const Space& space, uint64_t seed) : space_(space), rng_(seed) {}

  Action Next() {
    if (const auto* d = std::get_if<Discrete>(&space_)) {
      return Action::Discrete(static_cast<int64_t>(rng_.Below(d->n())));
    }
    const Box& box = std::get<Box>(space_);
    values_.resize(box.size());
    for (int64_t i = 0; i < box.size(); ++i) {
      const float lo = box.low(i), hi = box.high(i);
      values_[i] = std::isfinite(lo) && std::isfinite(hi) ? static_cast<float>(rng_.Uniform(lo, hi))
                                                          : static_cast<float>(rng_.Normal());
    }
    return Action::Continuous(values_);
  }

 private:
  Space space_;
  Rng rng_;
  std::vector<float> values_;
};

// One recorded moment of a trajectory.
struct Frame {
  std::vector<uint8_t> obs;
  double reward = 0.0;
  bool terminated = false;
  bool truncated = false;
  bool success = false;
  bool operator==(const Frame&) const = default;
};

Frame Record(const TimeStep& ts) {
  const auto bytes = ts.observation.bytes();
  return Frame{
      {bytes.begin(), bytes.end()}, ts.reward, ts.terminated, ts.truncated, ts.info.success};
}

// Plays `steps` random steps (or until the episode ends) and records them.
std::vector<Frame> Play(Env& env, RandomPolicy& policy, int steps) {
  std::vector<Frame> frames;
  for (int i = 0; i < steps; ++i) {
    frames.push_back(Record(env.Step(policy.Next())));
    if (frames.back().terminated || frames.back().truncated) break;
  }
  return frames;
}

// Plays whole episodes with Reset() between them: the initial frame, then the steps.
std::vector<Frame> PlayEpisodes(Env& env, RandomPolicy& policy, int episodes) {
  std::vector<Frame> frames;
  for (int e = 0; e < episodes; ++e) {
    frames.push_back(Record(env.Reset()));
    const int limit = env.spec().max_episode_steps > 0 ? env.spec().max_episode_steps : 1000;
    for (const Frame& f : Play(env, policy, limit)) frames.push_back(f);
  }
  return frames;
}

void ExpectObservationValid(const Env& env, const TimeStep& ts, const std::string& where) {
  const Box& space = env.spec().observation;
  ASSERT_EQ(ts.observation.size, space.size()) << where;
  ASSERT_EQ(ts.observation.dtype, space.dtype()) << where;
  std::vector<float> values(space.size());
  ts.observation.DecodeTo(space, values);
  EXPECT_TRUE(space.Contains(values)) << where << ": observation outside " << space.ToString();
}

}  // namespace

void CheckRandomPlay(const EnvFactory& make, const ConformanceOptions& options) {
  auto env = make();
  const EnvSpec& spec = env->spec();
  RandomPolicy policy(spec.action, options.seed);
  env->Seed(options.seed);
  for (int e = 0; e < options.episodes; ++e) {
    const std::string episode = "episode " + std::to_string(e);
    const TimeStep first = env->Reset();
    ExpectObservationValid(*env, first, episode + " reset");
    EXPECT_FALSE(first.done()) << episode;
    EXPECT_EQ(env->episode_seed() & kEvalSeedBit, 0u)
        << "training episode seeds have the top bit clear";
    const int limit = spec.max_episode_steps > 0 ? spec.max_episode_steps : 100000;
    int length = 0;
    TimeStep ts;
    do {
      ts = env->Step(policy.Next());
      ++length;
      const std::string where = episode + " step " + std::to_string(length);
      ExpectObservationValid(*env, ts, where);
      EXPECT_TRUE(std::isfinite(ts.reward)) << where;
      EXPECT_FALSE(ts.terminated && ts.truncated) << where;
      if (ts.info.success) {
        EXPECT_TRUE(ts.done()) << where << ": success without an end";
      }
    } while (!ts.done() && length < limit);
    ASSERT_TRUE(ts.done()) << episode << ": not done at max_episode_steps " << limit;
    EXPECT_LE(length, limit) << episode;
    if (ts.truncated) {
      EXPECT_EQ(length, limit) << episode << ": truncated before the limit";
    }
    if (!ts.terminated) {
      EXPECT_TRUE(ts.truncated) << episode;
    }
    EXPECT_THROW(env->Step(policy.Next()), Error) << episode << ": Step after the end";
  }
}

void CheckInvalidActions(const EnvFactory& make, const ConformanceOptions& options) {
  auto env = make();
  const auto* discrete = std::get_if<Discrete>(&env->spec().action);
  if (discrete == nullptr) return;
  env->Reset(options.seed);
  EXPECT_THROW(env->Step(Action::Discrete(-1)), Error);
  EXPECT_THROW(env->Step(Action::Discrete(discrete->n())), Error);
  // A rejected action is not a step: the episode goes on.
  EXPECT_NO_THROW(env->Step(Action::Discrete(0)));
}

void CheckDeterminism(const EnvFactory& make, const ConformanceOptions& options) {
  const int episodes = 3;
  // Same seed, same actions: identical trajectories, on two envs.
  auto a = make(), b = make();
  RandomPolicy pa(a->spec().action, options.seed), pb(b->spec().action, options.seed);
  a->Seed(options.seed);
  b->Seed(options.seed);
  const auto ta = PlayEpisodes(*a, pa, episodes);
  const auto tb = PlayEpisodes(*b, pb, episodes);
  EXPECT_TRUE(ta == tb) << "same seed gave different trajectories";

  // A different seed (same actions) gives different episodes.
  auto c = make();
  RandomPolicy pc(c->spec().action, options.seed);
  c->Seed(options.seed + 1);
  const auto tc = PlayEpisodes(*c, pc, episodes);
  if (options.seed_varies_episodes) {
    EXPECT_FALSE(ta == tc) << "different seeds gave identical trajectories";
  }

  // An episode seed always gives the same first observation.
  const uint64_t e = a->episode_seed();
  const Frame f1 = Record(a->ResetToEpisode(e));
  a->Reset();
  const Frame f2 = Record(a->ResetToEpisode(e));
  EXPECT_TRUE(f1 == f2) << "ResetToEpisode(" << e << ") is not reproducible";
  EXPECT_TRUE(f1 == Record(b->ResetToEpisode(e)));
}

void CheckStateRestore(const EnvFactory& make, const ConformanceOptions& options) {
  auto env = make();
  RandomPolicy warmup(env->spec().action, options.seed);
  env->Reset(options.seed);
  // Go a few steps into the episode (staying short of its end).
  for (int i = 0; i < 5; ++i) {
    if (env->Step(warmup.Next()).done()) env->Reset();
  }
  const EnvState saved = env->State();
  const uint64_t saved_episode = env->episode_seed();
  const Frame now = Record(env->Restore(saved));
  EXPECT_EQ(now.reward, 0.0);

  // Continue, recording; then restore and redo the same actions.
  RandomPolicy p1(env->spec().action, options.seed + 7);
  const auto continued = Play(*env, p1, options.restore_steps);
  const Frame restored = Record(env->Restore(saved));
  EXPECT_TRUE(restored == now) << "Restore returned a different moment";
  EXPECT_EQ(env->episode_seed(), saved_episode);
  RandomPolicy p2(env->spec().action, options.seed + 7);
  EXPECT_TRUE(Play(*env, p2, options.restore_steps) == continued) << "replay after Restore differs";

  // A fresh env restored from the state continues the same way.
  auto other = make();
  EXPECT_TRUE(Record(other->Restore(saved)) == now);
  RandomPolicy p3(other->spec().action, options.seed + 7);
  EXPECT_TRUE(Play(*other, p3, options.restore_steps) == continued) << "replay on a fresh env";

  // The episode stream is part of the state: Reset after Restore starts the same next episode.
  env->Restore(saved);
  const Frame next = Record(env->Reset());
  const uint64_t next_episode = env->episode_seed();
  other->Restore(saved);
  EXPECT_TRUE(Record(other->Reset()) == next);
  EXPECT_EQ(other->episode_seed(), next_episode);

  // State of a finished episode round-trips too (Step still refuses).
  RandomPolicy p4(env->spec().action, options.seed + 9);
  const int limit = env->spec().max_episode_steps > 0 ? env->spec().max_episode_steps : 100000;
  Play(*env, p4, limit);
  const EnvState finished = env->State();
  other->Restore(finished);
  EXPECT_THROW(other->Step(p4.Next()), Error) << "restored finished episode accepts Step";
}

void CheckCorruptState(const EnvFactory& make, const ConformanceOptions& options) {
  auto env = make();
  RandomPolicy warmup(env->spec().action, options.seed);
  env->Reset(options.seed);
  for (int i = 0; i < 3; ++i) {
    if (env->Step(warmup.Next()).done()) env->Reset();
  }
  const EnvState saved = env->State();
  RandomPolicy p1(env->spec().action, options.seed + 3);
  const auto expected = Play(*env, p1, options.restore_steps);

  env->Restore(saved);
  // Truncations, a trailing byte, and a state naming another task are all rejected.
  std::vector<EnvState> bad;
  for (size_t n : {size_t{0}, size_t{1}, saved.size() / 2, saved.size() - 1}) {
    bad.emplace_back(saved.begin(), saved.begin() + n);
  }
  bad.push_back(saved);
  bad.back().push_back(0);
  bad.push_back(saved);
  bad.back()[sizeof(uint64_t)] ^= 0x20;  // first character of the task name
  for (size_t i = 0; i < bad.size(); ++i) {
    EXPECT_THROW(env->Restore(bad[i]), Error) << "corrupt state " << i << " accepted";
  }
  // The failed restores changed nothing.
  RandomPolicy p2(env->spec().action, options.seed + 3);
  EXPECT_TRUE(Play(*env, p2, options.restore_steps) == expected)
      << "a rejected Restore modified the env";
}

void CheckRender(const EnvFactory& make, const ConformanceOptions& options) {
  auto env = make();
  env->Reset(options.seed);
  const Image image = env->Render(84, 84);
  EXPECT_EQ(image.width, 84);
  EXPECT_EQ(image.height, 84);
  ASSERT_EQ(image.rgb.size(), size_t{84 * 84 * 3});
  bool varied = false;
  for (uint8_t v : image.rgb) varied |= v != image.rgb[0];
  EXPECT_TRUE(varied) << "Render(84, 84) is a flat image";
  EXPECT_TRUE(env->Render(84, 84).rgb == image.rgb) << "Render is not repeatable";
  const Image odd = env->Render(13, 7);
  EXPECT_EQ(odd.rgb.size(), size_t{13 * 7 * 3});
}

void RunConformance(const EnvFactory& make, const ConformanceOptions& options) {
  {
    SCOPED_TRACE("random play");
    CheckRandomPlay(make, options);
  }
  {
    SCOPED_TRACE("invalid actions");
    CheckInvalidActions(make, options);
  }
  {
    SCOPED_TRACE("determinism");
    CheckDeterminism(make, options);
  }
  {
    SCOPED_TRACE("state/restore");
    CheckStateRestore(make, options);
  }
  {
    SCOPED_TRACE("corrupt state");
    CheckCorruptState(make, options);
  }
  {
    SCOPED_TRACE("render");
    CheckRender(make, options);
  }
}

}  // namespace seer::testing
