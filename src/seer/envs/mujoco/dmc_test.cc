#include "seer/envs/mujoco/dmc.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "seer/core/error.h"
#include "seer/envs/registry.h"
#include "seer/envs/testing/conformance.h"

namespace seer {
namespace {

const DmcTask& Task(std::string_view name) {
  for (const DmcTask& t : DmcTasks()) {
    if (t.name == name) return t;
  }
  throw Error("no task " + std::string(name));
}

std::unique_ptr<DmcEnv> Make(std::string_view name) { return DmcEnv::Make(Task(name)); }

std::vector<float> Obs(const TimeStep& ts) {
  return std::vector<float>(ts.observation.f32, ts.observation.f32 + ts.observation.size);
}

std::vector<double> Qpos0(const DmcEnv& env) {
  return std::vector<double>(env.model()->qpos0, env.model()->qpos0 + env.model()->nq);
}

// Uniform random actions in [-1, 1].
class RandomActions {
 public:
  RandomActions(int n, uint64_t seed) : values_(n), rng_(seed) {}
  Action Next() {
    for (float& v : values_) v = static_cast<float>(rng_.Uniform(-1.0, 1.0));
    return Action::Continuous(values_);
  }

 private:
  std::vector<float> values_;
  Rng rng_;
};

class DmcTaskTest : public ::testing::TestWithParam<std::string> {};

INSTANTIATE_TEST_SUITE_P(Tasks, DmcTaskTest,
                         ::testing::Values("dmc-cheetah-run", "dmc-cheetah-hind-legs",
                                           "dmc-walker-walk", "dmc-quadruped-walk"),
                         [](const auto& info) {
                           std::string n = info.param.substr(4);
                           for (char& c : n) c = c == '-' ? '_' : c;
                           return n;
                         });

TEST_P(DmcTaskTest, Conformance) {
  testing::RunConformance([&] { return MakeEnv(GetParam()); }, 4);
}

TEST_P(DmcTaskTest, SpecMatchesDmc) {
  auto env = Make(GetParam());
  const EnvSpec& spec = env->spec();
  EXPECT_EQ(spec.name, GetParam());
  EXPECT_EQ(spec.max_episode_steps, 1000);
  EXPECT_EQ(spec.observation.size(), env->task().observation_size);
  const Box& action = std::get<Box>(spec.action);
  EXPECT_EQ(action.size(), env->model()->nu);
  for (int64_t i = 0; i < action.size(); ++i) {
    EXPECT_EQ(action.low(i), -1.0f);
    EXPECT_EQ(action.high(i), 1.0f);
  }
}

TEST(DmcTest, ObservationSizesAndControlTimesteps) {
  EXPECT_EQ(Make("dmc-cheetah-run")->spec().observation.size(), 17);
  EXPECT_EQ(Make("dmc-walker-walk")->spec().observation.size(), 24);
  EXPECT_EQ(Make("dmc-quadruped-walk")->spec().observation.size(), 78);
  EXPECT_DOUBLE_EQ(Make("dmc-cheetah-run")->control_timestep(), 0.01);
  EXPECT_DOUBLE_EQ(Make("dmc-walker-walk")->control_timestep(), 0.025);
  EXPECT_DOUBLE_EQ(Make("dmc-quadruped-walk")->control_timestep(), 0.02);
}

TEST_P(DmcTaskTest, NoPhysicsWarningsOverTwentyRandomEpisodes) {
  auto env = Make(GetParam());
  RandomActions policy(env->model()->nu, 99);
  env->Seed(2024);
  for (int e = 0; e < 20; ++e) {
    TimeStep ts = env->Reset();
    int steps = 0;
    while (!ts.done()) {
      ts = env->Step(policy.Next());
      ++steps;
    }
    EXPECT_FALSE(ts.terminated) << "episode " << e << ": " << ts.info.reason;
    EXPECT_EQ(steps, 1000);
    for (int w = 0; w < mjNWARNING; ++w) {
      EXPECT_EQ(env->data()->warning[w].number, 0) << "episode " << e << ": " << WarningName(w);
    }
  }
}

TEST_P(DmcTaskTest, TruncatedNotTerminatedAtThousandSteps) {
  auto env = Make(GetParam());
  env->Reset(5);
  const std::vector<float> zero(env->model()->nu, 0.0f);
  TimeStep ts;
  for (int i = 0; i < 999; ++i) {
    ts = env->Step(Action::Continuous(zero));
    ASSERT_FALSE(ts.done()) << "step " << i + 1;
  }
  ts = env->Step(Action::Continuous(zero));
  EXPECT_TRUE(ts.truncated);
  EXPECT_FALSE(ts.terminated);
  EXPECT_TRUE(ts.info.reason.empty());
  EXPECT_THROW(env->Step(Action::Continuous(zero)), Error);
}

TEST_P(DmcTaskTest, DeterministicBySeed) {
  auto a = Make(GetParam()), b = Make(GetParam()), c = Make(GetParam());
  EXPECT_EQ(Obs(a->Reset(7)), Obs(b->Reset(7)));
  EXPECT_NE(Obs(a->Reset(7)), Obs(c->Reset(8)));
  b->Reset(7);
  RandomActions pa(a->model()->nu, 3), pb(b->model()->nu, 3);
  for (int i = 0; i < 200; ++i) {
    const auto oa = Obs(a->Step(pa.Next()));
    ASSERT_EQ(oa, Obs(b->Step(pb.Next()))) << "step " << i;
  }
  EXPECT_EQ(a->data()->time, b->data()->time);
}

TEST_P(DmcTaskTest, RejectsBadActionsWithoutStepping) {
  auto env = Make(GetParam());
  env->Reset(1);
  std::vector<float> wrong(env->model()->nu + 1, 0.0f);
  EXPECT_THROW(env->Step(Action::Continuous(wrong)), Error);
  std::vector<float> nan(env->model()->nu, 0.0f);
  nan[0] = std::nanf("");
  EXPECT_THROW(env->Step(Action::Continuous(nan)), Error);
  EXPECT_EQ(env->num_env_steps(), 0);
}

TEST_P(DmcTaskTest, ActionsRescaleToCtrlRange) {
  auto env = Make(GetParam());
  env->Reset(1);
  const mjModel* m = env->model();
  for (float a : {-1.0f, 0.0f, 1.0f}) {
    const std::vector<float> action(m->nu, a);
    env->Step(Action::Continuous(action));
    for (int i = 0; i < m->nu; ++i) {
      const double lo = m->actuator_ctrlrange[2 * i], hi = m->actuator_ctrlrange[2 * i + 1];
      EXPECT_NEAR(env->data()->ctrl[i], lo + (a + 1.0) / 2.0 * (hi - lo), 1e-12);
    }
  }
}

TEST_P(DmcTaskTest, PhysicsWarningTerminatesWithReason) {
  auto env = Make(GetParam());
  env->Reset(1);
  // A velocity beyond MuJoCo's limit: mj_step flags bad qvel and resets the data.
  std::vector<double> qvel(env->model()->nv, 0.0);
  qvel[0] = 1e12;
  env->SetPhysicsState(Qpos0(*env), qvel);
  const std::vector<float> zero(env->model()->nu, 0.0f);
  const TimeStep ts = env->Step(Action::Continuous(zero));
  EXPECT_TRUE(ts.terminated);
  EXPECT_FALSE(ts.truncated);
  EXPECT_NE(std::string(ts.info.reason).find("bad qvel"), std::string::npos) << ts.info.reason;
  EXPECT_THROW(env->Step(Action::Continuous(zero)), Error);
  // A new episode starts clean.
  EXPECT_FALSE(env->Reset(2).done());
}

TEST_P(DmcTaskTest, RestoreRerendersAndResumesExactly) {
  auto env = Make(GetParam());
  RandomActions policy(env->model()->nu, 11);
  env->Reset(3);
  for (int i = 0; i < 50; ++i) env->Step(policy.Next());
  const EnvState saved = env->State();
  const Image frame = env->Render(64, 48);
  std::vector<std::vector<float>> rest;
  RandomActions p1(env->model()->nu, 12);
  for (int i = 0; i < 30; ++i) rest.push_back(Obs(env->Step(p1.Next())));

  auto other = Make(GetParam());
  other->Restore(saved);
  EXPECT_EQ(other->Render(64, 48).rgb, frame.rgb);
  RandomActions p2(env->model()->nu, 12);
  for (int i = 0; i < 30; ++i) ASSERT_EQ(Obs(other->Step(p2.Next())), rest[i]) << "step " << i;
}

TEST(DmcTest, QuadrupedStateKeepsActivations) {
  auto env = Make("dmc-quadruped-walk");
  env->Reset(4);
  const std::vector<float> push(12, 0.8f);
  for (int i = 0; i < 10; ++i) env->Step(Action::Continuous(push));
  ASSERT_NE(env->data()->act[0], 0.0);
  auto other = Make("dmc-quadruped-walk");
  const TimeStep ts = other->Restore(env->State());
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(other->data()->act[i], env->data()->act[i]);
    EXPECT_EQ(ts.observation.f32[32 + i], static_cast<float>(env->data()->act[i]));
  }
  for (int i = 0; i < env->model()->nv; ++i) {
    EXPECT_EQ(other->data()->qacc_warmstart[i], env->data()->qacc_warmstart[i]);
  }
}

// ---- Rewards on constructed states ------------------------------------------------------------

TEST(DmcRewardTest, Cheetah) {
  auto env = Make("dmc-cheetah-run");
  env->Reset(0);
  std::vector<double> qvel(9, 0.0);
  auto reward_at = [&](double speed) {
    qvel[0] = speed;  // rootx: the whole cheetah moves forward
    return env->SetPhysicsState(Qpos0(*env), qvel).reward;
  };
  EXPECT_NEAR(reward_at(5.0), 0.5, 1e-9);
  EXPECT_NEAR(reward_at(2.5), 0.25, 1e-9);
  EXPECT_NEAR(reward_at(10.0), 1.0, 1e-9);
  EXPECT_NEAR(reward_at(14.0), 1.0, 1e-9);
  EXPECT_NEAR(reward_at(-3.0), 0.0, 1e-9);
  // Observation: qpos without rootx, then qvel.
  std::vector<double> qpos = Qpos0(*env);
  for (int i = 0; i < 9; ++i) qpos[i] = 0.01 * (i + 1);
  const TimeStep ts = env->SetPhysicsState(qpos, qvel);
  for (int i = 0; i < 8; ++i) EXPECT_FLOAT_EQ(ts.observation.f32[i], 0.01f * (i + 2));
  EXPECT_FLOAT_EQ(ts.observation.f32[8], -3.0f);
}

// seer's hind-legs reward and predicate (dmc.cc): r = up · lift · (1 + 4 · move) / 5.
TEST(DmcRewardTest, CheetahHindLegs) {
  auto env = Make("dmc-cheetah-hind-legs");
  EXPECT_EQ(env->spec().predicate, "on_hind_legs");
  EXPECT_EQ(Make("dmc-cheetah-run")->spec().predicate, "on_hind_legs");  // measured only
  EXPECT_TRUE(Make("dmc-walker-walk")->spec().predicate.empty());
  const int ffoot = mj_name2id(env->model(), mjOBJ_BODY, "ffoot");
  const int bfoot = mj_name2id(env->model(), mjOBJ_BODY, "bfoot");
  const double kDeg = std::numbers::pi / 180;

  // After the reset the cheetah stands on four legs: pitch near 0, front foot low, not on its
  // hind legs, and the reward is (almost) nothing.
  for (uint64_t seed = 0; seed < 5; ++seed) {
    const TimeStep ts = env->Reset(seed);
    EXPECT_FALSE(ts.info.predicate) << seed;
    EXPECT_LT(env->data()->xpos[3 * ffoot + 2], 0.3) << seed;
    EXPECT_LT(ts.reward, 1e-3) << seed;
  }

  // Nose up by 60° (rooty = −60°: rotating about +y lowers +x), raised so that the back foot
  // is near the ground: on its hind legs; up = 1 and lift = 1.
  std::vector<double> qpos = Qpos0(*env), qvel(9, 0.0);
  qpos[2] = -60 * kDeg;
  qpos[1] = 0.1;  // rootz, from the model's 0.7 m
  TimeStep ts = env->SetPhysicsState(qpos, qvel);
  const double ffoot_z = env->data()->xpos[3 * ffoot + 2];
  EXPECT_GT(ffoot_z, 0.6);
  EXPECT_LT(env->data()->xpos[3 * bfoot + 2], 0.3);
  EXPECT_TRUE(ts.info.predicate);
  EXPECT_NEAR(ts.reward, 0.2, 1e-9);  // standing still on the hind legs
  auto run = Make("dmc-cheetah-run");  // the same predicate, cheetah run's own reward
  run->Reset(0);
  const TimeStep run_ts = run->SetPhysicsState(qpos, qvel);
  EXPECT_TRUE(run_ts.info.predicate);
  EXPECT_NEAR(run_ts.reward, 0.0, 1e-9);
  qvel[0] = 1.5;                      // half the 3 m/s: move 0.5
  EXPECT_NEAR(env->SetPhysicsState(qpos, qvel).reward, (1.0 + 4.0 * 0.5) / 5.0, 1e-6);
  qvel[0] = 4.0;
  EXPECT_NEAR(env->SetPhysicsState(qpos, qvel).reward, 1.0, 1e-9);

  // Nose up by 20° only: pitch 25° below the 45° bound, up = 0.1^((25/45)²); and it is below
  // the predicate's 30°.
  qvel[0] = 0.0;
  qpos[2] = -20 * kDeg;
  ts = env->SetPhysicsState(qpos, qvel);
  EXPECT_FALSE(ts.info.predicate);
  const double lift20 = std::min(1.0, std::pow(0.1, std::pow(
      std::max(0.0, 0.6 - env->data()->xpos[3 * ffoot + 2]) / 0.4, 2)));
  EXPECT_NEAR(ts.reward, std::pow(0.1, std::pow(25.0 / 45.0, 2)) * lift20 / 5.0, 1e-6);

  // Flipped past 120° (on its back): not on its hind legs.
  qpos[2] = -130 * kDeg;
  qpos[1] = 0.3;
  EXPECT_FALSE(env->SetPhysicsState(qpos, qvel).info.predicate);

  // The predicate survives State / Restore.
  qpos[2] = -60 * kDeg;
  qpos[1] = 0.1;
  env->Reset(3);
  env->SetPhysicsState(qpos, qvel);
  auto other = Make("dmc-cheetah-hind-legs");
  EXPECT_TRUE(other->Restore(env->State()).info.predicate);
}

TEST(DmcRewardTest, Walker) {
  auto env = Make("dmc-walker-walk");
  env->Reset(0);
  std::vector<double> qpos = Qpos0(*env), qvel(9, 0.0);
  // Standing upright (torso at 1.3 m), walking at 0.5 m/s: stand 1, move 0.5.
  qvel[1] = 0.5;
  TimeStep ts = env->SetPhysicsState(qpos, qvel);
  EXPECT_NEAR(ts.reward, (5.0 * 0.5 + 1.0) / 6.0, 1e-9);
  // Observation: xx, xz of the 7 bodies (upright: 1, 0), torso height, qvel.
  for (int b = 0; b < 7; ++b) {
    EXPECT_NEAR(ts.observation.f32[2 * b], 1.0f, 1e-6);
    EXPECT_NEAR(ts.observation.f32[2 * b + 1], 0.0f, 1e-6);
  }
  EXPECT_FLOAT_EQ(ts.observation.f32[14], 1.3f);
  EXPECT_FLOAT_EQ(ts.observation.f32[16], 0.5f);
  // Crouched 0.3 m below 1.2 m, fast: standing = 0.1^(0.5^2), move 1.
  qpos[0] = -0.4;
  qvel[1] = 2.0;
  const double standing = std::pow(0.1, 0.25);
  EXPECT_NEAR(env->SetPhysicsState(qpos, qvel).reward, (3.0 * standing + 1.0) / 4.0, 1e-9);
  // Lying on its side (pitch 90 degrees) at 1.3 m, still: upright 0.5, move 0.
  qpos[0] = 0.0;
  qpos[2] = std::numbers::pi / 2;
  qvel[1] = 0.0;
  ts = env->SetPhysicsState(qpos, qvel);
  EXPECT_NEAR(ts.reward, (3.0 * 1.0 + 0.5) / 4.0 / 6.0, 1e-9);
}

TEST(DmcRewardTest, Quadruped) {
  auto env = Make("dmc-quadruped-walk");
  env->Reset(0);
  std::vector<double> qpos = Qpos0(*env), qvel(22, 0.0);
  // Upright, moving forward at 0.25 m/s: move = 0.5 + 0.25.
  qvel[0] = 0.25;
  TimeStep ts = env->SetPhysicsState(qpos, qvel);
  EXPECT_NEAR(ts.reward, 0.75, 1e-9);
  EXPECT_NEAR(ts.observation.f32[44], 0.25f, 1e-6);  // torso_velocity x
  EXPECT_NEAR(ts.observation.f32[47], 1.0f, 1e-6);   // torso_upright
  // Heading backwards after a yaw of 180 degrees: torso-frame vx = -0.25, move 0.25.
  qpos[3] = 0.0;
  qpos[6] = 1.0;
  EXPECT_NEAR(env->SetPhysicsState(qpos, qvel).reward, 0.25, 1e-9);
  // Upside down: upright 0.
  qpos[3] = 0.0;
  qpos[4] = 1.0;
  qpos[6] = 0.0;
  ts = env->SetPhysicsState(qpos, qvel);
  EXPECT_NEAR(ts.reward, 0.0, 1e-9);
  EXPECT_NEAR(ts.observation.f32[47], -1.0f, 1e-6);
  // Tilted 90 degrees about x: zz = 0, upright 0.5; fast: move 1.
  qpos[3] = qpos[4] = std::sqrt(0.5);
  qvel[0] = 3.0;
  EXPECT_NEAR(env->SetPhysicsState(qpos, qvel).reward, 0.5, 1e-9);
}

// ---- Resets -----------------------------------------------------------------------------------

TEST(DmcResetTest, CheetahJointsInRangeAfterSettling) {
  auto env = Make("dmc-cheetah-run");
  env->Reset(1);
  const mjModel* m = env->model();
  const mjData* d = env->data();
  EXPECT_EQ(d->time, 0.0);
  for (int j = 3; j < m->njnt; ++j) {
    // Settled, so within the range (soft limits allow a little beyond).
    EXPECT_GE(d->qpos[j], m->jnt_range[2 * j] - 0.05) << j;
    EXPECT_LE(d->qpos[j], m->jnt_range[2 * j + 1] + 0.05) << j;
  }
  for (int i = 0; i < m->nu; ++i) EXPECT_EQ(d->ctrl[i], 0.0);
}

TEST(DmcResetTest, WalkerRootSlidesStayAndPitchIsRandom) {
  auto env = Make("dmc-walker-walk");
  bool any_large_pitch = false;
  for (uint64_t seed = 0; seed < 20; ++seed) {
    env->ResetToEpisode(seed);
    EXPECT_EQ(env->data()->qpos[0], 0.0);
    EXPECT_EQ(env->data()->qpos[1], 0.0);
    EXPECT_LE(std::abs(env->data()->qpos[2]), std::numbers::pi);
    any_large_pitch |= std::abs(env->data()->qpos[2]) > 1.0;
    for (int j = 3; j < 9; ++j) {
      EXPECT_GE(env->data()->qpos[j], env->model()->jnt_range[2 * j]);
      EXPECT_LE(env->data()->qpos[j], env->model()->jnt_range[2 * j + 1]);
    }
  }
  EXPECT_TRUE(any_large_pitch);
}

TEST(DmcResetTest, QuadrupedStartsFreeOfContactsAtRandomOrientation) {
  auto env = Make("dmc-quadruped-walk");
  for (uint64_t seed = 0; seed < 10; ++seed) {
    env->ResetToEpisode(seed);
    const mjData* d = env->data();
    EXPECT_EQ(d->ncon, 0);
    EXPECT_EQ(d->qpos[0], 0.0);
    EXPECT_EQ(d->qpos[1], 0.0);
    EXPECT_GT(d->qpos[2], 0.0);
    const double norm = std::sqrt(d->qpos[3] * d->qpos[3] + d->qpos[4] * d->qpos[4] +
                                  d->qpos[5] * d->qpos[5] + d->qpos[6] * d->qpos[6]);
    EXPECT_NEAR(norm, 1.0, 1e-12);
    for (int i = 7; i < env->model()->nq; ++i) EXPECT_EQ(d->qpos[i], 0.0);
    for (int i = 0; i < env->model()->na; ++i) EXPECT_EQ(d->act[i], 0.0);
  }
}

// ---- Rendering --------------------------------------------------------------------------------

// Fraction of pixels that differ between two images of one size.
double DifferentPixels(const Image& a, const Image& b) {
  int64_t n = 0;
  for (size_t i = 0; i < a.rgb.size(); i += 3) {
    n += a.rgb[i] != b.rgb[i] || a.rgb[i + 1] != b.rgb[i + 1] || a.rgb[i + 2] != b.rgb[i + 2];
  }
  return static_cast<double>(n) / (a.width * a.height);
}

TEST_P(DmcTaskTest, RenderShowsTheRobotAtBothSizes) {
  auto env = Make(GetParam());
  env->Reset(0);
  for (int size : {84, 480}) {
    const Image with = env->Render(size, size);
    const Image without = env->Render(size, size, "", /*show_robot=*/false);
    ASSERT_EQ(with.width, size);
    ASSERT_EQ(with.height, size);
    // The robot covers a visible part of the frame (and the background is not flat).
    EXPECT_GT(DifferentPixels(with, without), 0.01) << size;
    bool varied = false;
    for (uint8_t v : without.rgb) varied |= v != without.rgb[0];
    EXPECT_TRUE(varied) << size;
  }
  for (const std::string& camera : env->CameraNames()) {
    EXPECT_EQ(env->Render(32, 24, camera).rgb.size(), size_t{32 * 24 * 3}) << camera;
  }
  EXPECT_THROW(env->Render(32, 32, "no-such-camera"), Error);
  EXPECT_THROW(env->Render(0, 32), Error);
  // A size larger than the default offscreen buffer grows it.
  EXPECT_EQ(env->Render(800, 600).rgb.size(), size_t{800 * 600 * 3});
}

}  // namespace
}  // namespace seer
