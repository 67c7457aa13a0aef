// Tests of gym-hopper and gym-walker2d: gym's Hopper-v3 / Walker2d-v3 rules (reward, health,
// observation, reset noise, time limit) on hand-set states, the models' figures, D4RL's
// normalised score and the conformance suite.
#include "seer/envs/mujoco/gym_mujoco.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "seer/core/error.h"
#include "seer/envs/mujoco/video.h"
#include "seer/envs/registry.h"
#include "seer/envs/testing/conformance.h"

namespace seer {
namespace {

std::unique_ptr<GymMujocoEnv> Make(std::string_view name) {
  return GymMujocoEnv::Make(GymMujocoTaskByName(name));
}

std::vector<double> Qpos0(const GymMujocoEnv& env) {
  return std::vector<double>(env.model()->qpos0, env.model()->qpos0 + env.model()->nq);
}
std::vector<double> Zeros(int n) { return std::vector<double>(n, 0.0); }

// Health of a hand-set state: qpos0 with some entries replaced, qvel zero unless given.
bool Healthy(GymMujocoEnv& env, std::vector<std::pair<int, double>> qpos_set,
             std::vector<std::pair<int, double>> qvel_set = {}) {
  std::vector<double> qpos = Qpos0(env);
  std::vector<double> qvel = Zeros(env.model()->nv);
  for (auto [i, v] : qpos_set) qpos[i] = v;
  for (auto [i, v] : qvel_set) qvel[i] = v;
  env.SetPhysicsState(qpos, qvel);
  return env.IsHealthy();
}

class GymTaskTest : public ::testing::TestWithParam<std::string> {};

INSTANTIATE_TEST_SUITE_P(Tasks, GymTaskTest, ::testing::Values("gym-hopper", "gym-walker2d"),
                         [](const auto& info) { return info.param.substr(4); });

TEST_P(GymTaskTest, Conformance) {
  testing::RunConformance([&] { return MakeEnv(GetParam()); }, 4);
}

TEST_P(GymTaskTest, SpecAndPhysicsMatchGym) {
  auto env = Make(GetParam());
  const bool hopper = GetParam() == "gym-hopper";
  const EnvSpec& spec = env->spec();
  EXPECT_EQ(spec.max_episode_steps, 1000);
  EXPECT_EQ(spec.observation.size(), hopper ? 11 : 17);
  EXPECT_EQ(std::get<Box>(spec.action).size(), hopper ? 3 : 6);
  // RK4 at 0.002 s, 4 substeps: gym's dt = 0.008 s.
  EXPECT_EQ(env->model()->opt.integrator, mjINT_RK4);
  EXPECT_DOUBLE_EQ(env->model()->opt.timestep, 0.002);
  EXPECT_DOUBLE_EQ(env->control_timestep(), 0.008);
  EXPECT_EQ(env->model()->nq, hopper ? 6 : 9);
  // qpos0 = (x 0, z 1.25, pitch 0, joints 0).
  const std::vector<double> q0 = Qpos0(*env);
  EXPECT_DOUBLE_EQ(q0[1], 1.25);
  for (size_t i = 0; i < q0.size(); ++i) {
    if (i != 1) {
      EXPECT_EQ(q0[i], 0.0) << i;
    }
  }
  // Motors: gear 200 (hopper) / 100 (walker2d), ctrlrange [-1, 1].
  for (int i = 0; i < env->model()->nu; ++i) {
    EXPECT_EQ(env->model()->actuator_gear[6 * i], hopper ? 200.0 : 100.0);
  }
  // Leg hinges: damping 1, armature 1 (hopper) / 0.1, 0.01 (walker2d); root joints free of both.
  for (int j = 0; j < env->model()->njnt; ++j) {
    const int dof = env->model()->jnt_dofadr[j];
    EXPECT_EQ(env->model()->dof_damping[dof], j < 3 ? 0.0 : (hopper ? 1.0 : 0.1)) << j;
    EXPECT_EQ(env->model()->dof_armature[dof], j < 3 ? 0.0 : (hopper ? 1.0 : 0.01)) << j;
  }
}

TEST_P(GymTaskTest, ResetAddsUniformNoiseOfHalfAPercentAndObservesQposQvel) {
  auto env = Make(GetParam());
  const std::vector<double> q0 = Qpos0(*env);
  const int nq = env->model()->nq, nv = env->model()->nv;
  const TimeStep ts = env->Reset(7);
  bool any_noise = false;
  for (int i = 0; i < nq; ++i) {
    EXPECT_LE(std::abs(env->data()->qpos[i] - q0[i]), 0.005);
    any_noise |= env->data()->qpos[i] != q0[i];
  }
  for (int i = 0; i < nv; ++i) EXPECT_LE(std::abs(env->data()->qvel[i]), 0.005);
  EXPECT_TRUE(any_noise);
  // observation = qpos[1:] ‖ qvel.
  ASSERT_EQ(ts.observation.size, nq - 1 + nv);
  for (int i = 1; i < nq; ++i) {
    EXPECT_EQ(ts.observation.f32[i - 1], static_cast<float>(env->data()->qpos[i]));
  }
  for (int i = 0; i < nv; ++i) {
    EXPECT_EQ(ts.observation.f32[nq - 1 + i], static_cast<float>(env->data()->qvel[i]));
  }
  EXPECT_FALSE(ts.terminated);
}

TEST_P(GymTaskTest, ObservationClipsVelocitiesAtTen) {
  auto env = Make(GetParam());
  env->Reset(1);
  const int nq = env->model()->nq, nv = env->model()->nv;
  std::vector<double> qvel = Zeros(nv);
  qvel[3] = 25.0;
  qvel[4] = -30.0;
  qvel[5] = 9.5;
  const TimeStep ts = env->SetPhysicsState(Qpos0(*env), qvel);
  EXPECT_EQ(ts.observation.f32[nq - 1 + 3], 10.0f);
  EXPECT_EQ(ts.observation.f32[nq - 1 + 4], -10.0f);
  EXPECT_EQ(ts.observation.f32[nq - 1 + 5], 9.5f);
}

// Flying high above the floor at 2 m/s with zero torques nothing touches the robot horizontally:
// Δx/dt = 2 exactly, so the reward is 2 + 1 (healthy bonus) − 0 (no control).
TEST_P(GymTaskTest, RewardInFreeFlightIsSpeedPlusOne) {
  auto env = Make(GetParam());
  env->Reset(3);
  std::vector<double> qpos = Qpos0(*env), qvel = Zeros(env->model()->nv);
  qpos[1] = 10.0;
  qvel[0] = 2.0;
  env->SetPhysicsState(qpos, qvel);
  const std::vector<float> zero(env->model()->nu, 0.0f);
  const TimeStep ts = env->Step(Action::Continuous(zero));
  EXPECT_NEAR(ts.reward, 3.0, 1e-9);
  EXPECT_NEAR(env->data()->qpos[0], 2.0 * 0.008, 1e-12);
  // The walker is "unhealthy" above 2 m and ends the episode, with the bonus still paid.
  EXPECT_EQ(ts.terminated, GetParam() == "gym-walker2d");
}

// With torques, reward = Δx/dt + 1 − 1e-3 ‖a‖² (the cost on the unclipped action).
TEST_P(GymTaskTest, RewardChargesTheSquaredAction) {
  auto env = Make(GetParam());
  env->Reset(5);
  std::vector<float> action(env->model()->nu, 0.0f);
  action[0] = 1.0f;
  action[1] = -1.0f;
  action[2] = 1.5f;  // beyond the range: MuJoCo clamps the torque, gym charges 2.25
  const double x_before = env->data()->qpos[0];
  const TimeStep ts = env->Step(Action::Continuous(action));
  const double dx = env->data()->qpos[0] - x_before;
  EXPECT_NEAR(ts.reward, dx / 0.008 + 1.0 - 1e-3 * (1.0 + 1.0 + 2.25), 1e-12);
  EXPECT_EQ(env->data()->ctrl[2], 1.5);  // gym writes the action as it is
}

// Body masses as gym's mujoco-py models had them: 1000·π·r²·(length + r) per capsule.
TEST(GymMujocoTest, BodyMassesAreGymsMujocoPyMasses) {
  auto hopper = Make("gym-hopper");
  const std::vector<double> expected = {3.53429174, 3.92699082, 2.71433605, 5.0893801};
  ASSERT_EQ(hopper->model()->nbody, 5);
  for (int b = 1; b < 5; ++b) EXPECT_NEAR(hopper->model()->body_mass[b], expected[b - 1], 1e-7);
  auto walker = Make("gym-walker2d");
  const double foot = 1000 * M_PI * 0.06 * 0.06 * (0.2 + 0.06);
  const std::vector<double> walker_expected = {3.53429174, 3.92699082, 2.71433605, foot,
                                               3.92699082, 2.71433605, foot};
  ASSERT_EQ(walker->model()->nbody, 8);
  for (int b = 1; b < 8; ++b) {
    EXPECT_NEAR(walker->model()->body_mass[b], walker_expected[b - 1], 1e-7) << b;
  }
}

// Body inertias as the mujoco-py era's MuJoCo computed them (MuJoCo 2.1.2's changelog: a capsule
// was a solid cylinder of its middle section extended by r/2 at each end): m·r²/2 about the
// capsule's axis, m·(3r² + (length + r)²)/12 across it, about the capsule's centre.
TEST(GymMujocoTest, BodyInertiasAreTheOldEnginesCylinders) {
  struct Capsule {
    double r, length;
    bool along_x;  // the foot; the others are vertical
    double centre_x, centre_z;
  };
  auto check = [](const mjModel* m, const std::vector<Capsule>& capsules) {
    ASSERT_EQ(m->nbody, static_cast<int>(capsules.size()) + 1);
    for (int b = 1; b < m->nbody; ++b) {
      const Capsule& c = capsules[b - 1];
      const double mass = 1000 * M_PI * c.r * c.r * (c.length + c.r);
      const double axial = mass * c.r * c.r / 2;
      const double across = mass * (3 * c.r * c.r + (c.length + c.r) * (c.length + c.r)) / 12;
      const double expected[3] = {c.along_x ? axial : across, across, c.along_x ? across : axial};
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(m->body_inertia[3 * b + k], expected[k], 1e-9) << "body " << b << " axis " << k;
      }
      EXPECT_NEAR(m->body_ipos[3 * b + 0], c.centre_x, 1e-12) << b;
      EXPECT_NEAR(m->body_ipos[3 * b + 2], c.centre_z, 1e-12) << b;
    }
  };
  const Capsule torso{0.05, 0.4, false, 0, 0}, thigh{0.05, 0.45, false, 0, -0.225},
      leg{0.04, 0.5, false, 0, -0.25};
  check(Make("gym-hopper")->model(), {torso, thigh, leg, {0.06, 0.39, true, 0.065, 0}});
  const Capsule foot{0.06, 0.2, true, 0.1, 0};
  check(Make("gym-walker2d")->model(), {torso, thigh, leg, foot, thigh, leg, foot});
}

TEST(GymMujocoTest, HopperHealthRules) {
  auto env = Make("gym-hopper");
  env->Reset(0);
  // z = qpos[1] > 0.7 (no upper bound), |angle = qpos[2]| < 0.2, |(qpos ‖ qvel)[2:]| < 100.
  EXPECT_TRUE(Healthy(*env, {}));
  EXPECT_FALSE(Healthy(*env, {{1, 0.7}}));
  EXPECT_TRUE(Healthy(*env, {{1, 0.71}}));
  EXPECT_TRUE(Healthy(*env, {{1, 150.0}}));  // z is not among state[2:]
  EXPECT_FALSE(Healthy(*env, {{2, 0.2}}));
  EXPECT_FALSE(Healthy(*env, {{2, -0.2}}));
  EXPECT_TRUE(Healthy(*env, {{2, 0.19}}));
  EXPECT_TRUE(Healthy(*env, {{0, 500.0}}));  // nor is x
  EXPECT_FALSE(Healthy(*env, {}, {{0, 100.0}}));  // but every velocity is
  EXPECT_TRUE(Healthy(*env, {}, {{0, 99.0}}));
  EXPECT_FALSE(Healthy(*env, {}, {{5, -100.5}}));
  EXPECT_FALSE(Healthy(*env, {{4, 100.0}}));  // a joint angle beyond 100 rad
}

TEST(GymMujocoTest, Walker2dHealthRules) {
  auto env = Make("gym-walker2d");
  env->Reset(0);
  // 0.8 < z < 2.0 and −1 < angle < 1; velocities do not matter.
  EXPECT_TRUE(Healthy(*env, {}));
  EXPECT_FALSE(Healthy(*env, {{1, 0.8}}));
  EXPECT_TRUE(Healthy(*env, {{1, 0.81}}));
  EXPECT_TRUE(Healthy(*env, {{1, 1.99}}));
  EXPECT_FALSE(Healthy(*env, {{1, 2.0}}));
  EXPECT_FALSE(Healthy(*env, {{2, 1.0}}));
  EXPECT_FALSE(Healthy(*env, {{2, -1.0}}));
  EXPECT_TRUE(Healthy(*env, {{2, 0.99}}));
  EXPECT_TRUE(Healthy(*env, {}, {{0, 1000.0}, {4, -500.0}}));
}

TEST(GymMujocoTest, FallingEndsTheEpisodeWithTheBonusPaid) {
  auto env = Make("gym-hopper");
  env->Reset(2);
  // A state tilted beyond 0.2 rad is reported as terminated.
  std::vector<double> qpos = Qpos0(*env);
  qpos[2] = 0.5;
  EXPECT_TRUE(env->SetPhysicsState(qpos, Zeros(env->model()->nv)).terminated);
  // From just inside the bound, pitching forward: the step that crosses 0.2 rad is the last.
  env->Reset(2);
  qpos[2] = 0.199;
  std::vector<double> qvel = Zeros(env->model()->nv);
  qvel[2] = 5.0;  // pitching forward at 5 rad/s crosses 0.2 within one step
  env->SetPhysicsState(qpos, qvel);
  const double x_before = env->data()->qpos[0];
  const std::vector<float> zero(3, 0.0f);
  const TimeStep ts = env->Step(Action::Continuous(zero));
  EXPECT_TRUE(ts.terminated);
  EXPECT_FALSE(ts.truncated);
  EXPECT_NEAR(ts.reward, (env->data()->qpos[0] - x_before) / 0.008 + 1.0, 1e-12);
  EXPECT_THROW(env->Step(Action::Continuous(zero)), Error);
}

// A physics warning (MuJoCo resets the data to qpos0 inside mj_step) ends the episode, and the
// step's reward has no forward term: x did not travel from 10 m back to 0 in 8 ms.
TEST(GymMujocoTest, PhysicsWarningStepEarnsNoForwardReward) {
  for (const char* task : {"gym-hopper", "gym-walker2d"}) {
    auto env = Make(task);
    env->Reset(1);
    std::vector<double> qpos = Qpos0(*env), qvel = Zeros(env->model()->nv);
    qpos[0] = 10.0;
    qvel[0] = 1e12;  // beyond MuJoCo's limit: bad qvel
    env->SetPhysicsState(qpos, qvel);
    const std::vector<float> zero(env->model()->nu, 0.0f);
    const TimeStep ts = env->Step(Action::Continuous(zero));
    EXPECT_TRUE(ts.terminated) << task;
    EXPECT_NE(std::string(ts.info.reason).find("bad qvel"), std::string::npos) << ts.info.reason;
    EXPECT_DOUBLE_EQ(ts.reward, 1.0) << task;  // the healthy bonus, no control cost at a = 0
  }
}

// The hopper has no height limit: dropped from 1000 m it falls 314 m in 8 s, stays healthy and
// is cut by the time limit after exactly 1000 steps of reward 1.
TEST(GymMujocoTest, TimeLimitTruncatesAfterAThousandSteps) {
  auto env = Make("gym-hopper");
  env->Reset(4);
  std::vector<double> qpos = Qpos0(*env);
  qpos[1] = 1000.0;
  env->SetPhysicsState(qpos, Zeros(env->model()->nv));
  const std::vector<float> zero(3, 0.0f);
  double total = 0.0;
  TimeStep ts;
  int steps = 0;
  do {
    ts = env->Step(Action::Continuous(zero));
    total += ts.reward;
    ++steps;
  } while (!ts.done());
  EXPECT_EQ(steps, 1000);
  EXPECT_TRUE(ts.truncated);
  EXPECT_FALSE(ts.terminated);
  EXPECT_NEAR(total, 1000.0, 1e-6);
  EXPECT_NEAR(env->data()->qpos[1], 1000.0 - 0.5 * 9.81 * 8.0 * 8.0, 0.5);
}

TEST(GymMujocoTest, D4rlNormalisedScoreUsesD4rlsReferenceReturns) {
  const GymMujocoTask& hopper = GymMujocoTaskByName("gym-hopper");
  const GymMujocoTask& walker = GymMujocoTaskByName("gym-walker2d");
  EXPECT_NEAR(D4rlNormalizedScore(hopper, -20.272305), 0.0, 1e-12);
  EXPECT_NEAR(D4rlNormalizedScore(hopper, 3234.3), 100.0, 1e-12);
  EXPECT_NEAR(D4rlNormalizedScore(hopper, (3234.3 - 20.272305) / 2), 50.0, 1e-9);
  EXPECT_NEAR(D4rlNormalizedScore(walker, 1.629008), 0.0, 1e-12);
  EXPECT_NEAR(D4rlNormalizedScore(walker, 4592.3), 100.0, 1e-12);
  EXPECT_NEAR(D4rlNormalizedScore(walker, 1000.0), 100.0 * (1000.0 - 1.629008) / 4590.670992,
              1e-9);
  // By name: the gym tasks have it, the others do not.
  EXPECT_NEAR(D4rlNormalizedScore("gym-hopper", 3234.3), 100.0, 1e-12);
  EXPECT_TRUE(HasD4rlScore("gym-walker2d"));
  EXPECT_FALSE(HasD4rlScore("dmc-cheetah-run"));
  EXPECT_TRUE(std::isnan(D4rlNormalizedScore("dmc-cheetah-run", 100.0)));
}

TEST(GymMujocoTest, RegisteredAndRecordable) {
  const auto names = TaskNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "gym-hopper"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "gym-walker2d"), names.end());
  auto env = MakeEnv("gym-hopper");
  const std::string out = ::testing::TempDir() + "/gym_hopper_clip.webp";
  VideoOptions options;
  options.width = 64;
  options.height = 64;
  options.frames = 5;
  options.camera = "track";
  const VideoSummary v = RecordVideo(*env, options, out);
  EXPECT_EQ(v.frames, 5);
  // 125 steps per second at up to 50 fps: one frame every 3 steps, 41.7 fps.
  EXPECT_EQ(v.step_stride, 3);
  EXPECT_NEAR(v.fps, 125.0 / 3.0, 1e-9);
  std::remove(out.c_str());
}

}  // namespace
}  // namespace seer
