// gym-MuJoCo Hopper-v3 and Walker2d-v3, the evaluation environments of D4RL's locomotion data,
// as tasks gym-hopper and gym-walker2d on MuJoCo 2.2.2 (docs/envs/gym_mujoco.md).
//
// Sources of the facts: ../shared/reference/environments.md §7.3 and gym's hopper_v3.py /
// walker2d_v3.py and their models (openai/gym). The models are the project's own MJCF
// (models/hopper.xml, models/walker2d.xml), primitives only, restating gym's figures.
//
// A step writes the action into ctrl (MuJoCo clamps it to the ctrlrange [-1, 1], as gym's
// mujoco-py does), runs frame_skip = 4 mj_step of 0.002 s, then one mj_step1 so that positions
// are current for rendering (mj_step1 recomputes positions and velocities from qpos and qvel and
// changes nothing the next step uses). Then
//   reward      = (x_after − x_before) / dt + 1 − 1e-3 · ‖action‖²   (dt = 0.008 s; the healthy
//                 bonus is paid on every step, the falling one too, as gym does when
//                 terminate_when_unhealthy is set; the control cost uses the unclipped action)
//   observation = qpos[1:] ‖ clip(qvel, −10, 10)                      (hopper 11, walker2d 17)
//   terminated  = not healthy:
//                 hopper:   unhealthy unless every |(qpos ‖ qvel)[2:]| < 100, z > 0.7 and
//                           |angle| < 0.2 (z = qpos[1], angle = qpos[2]; strict inequalities);
//                 walker2d: unhealthy unless 0.8 < z < 2.0 and −1 < angle < 1.
//   truncated   = 1000 steps reached without termination.
// A MuJoCo physics warning also terminates the episode, with the warning as info.reason.
// Reset: mj_resetData, then qpos = qpos0 + U(−0.005, 0.005) and qvel = U(−0.005, 0.005), drawn
// from an Rng seeded by the episode seed (all qpos noise first, then qvel), then mj_forward.
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "seer/core/env.h"
#include "seer/envs/mujoco/mujoco_env.h"

namespace seer {

enum class GymDomain { kHopper, kWalker2d };

struct GymMujocoTask {
  std::string name;  // "gym-hopper"
  std::string description;
  GymDomain domain = GymDomain::kHopper;
  std::string model;   // built-in model file, "hopper.xml"
  int frame_skip = 4;  // physics steps per agent step
  int observation_size = 0;
  int max_steps = 1000;
  std::string camera = "track";  // default camera of Render
  // D4RL's reference returns of the family (environments.md §7.2): gym's random and expert.
  double d4rl_ref_min = 0.0;
  double d4rl_ref_max = 1.0;
};

// The registered tasks, in `seer env list` order.
const std::vector<GymMujocoTask>& GymMujocoTasks();
// The task named `name`; throws seer::Error when there is none.
const GymMujocoTask& GymMujocoTaskByName(std::string_view name);

// D4RL's normalised score, 100 · (return − ref_min) / (ref_max − ref_min).
double D4rlNormalizedScore(const GymMujocoTask& task, double episode_return);
// The same for a task name: NaN where the task has no D4RL references (not a gym-MuJoCo task).
double D4rlNormalizedScore(std::string_view task, double episode_return);
// Whether the task has D4RL's references (a gym-MuJoCo task).
bool HasD4rlScore(std::string_view task);

// The episode machinery, rendering and State / Restore come from MujocoEnv (mujoco_env.h).
class GymMujocoEnv : public MujocoEnv {
 public:
  static std::unique_ptr<GymMujocoEnv> Make(const GymMujocoTask& task);
  ~GymMujocoEnv() override;

  TimeStep Step(const Action& action) override;

  const GymMujocoTask& task() const { return task_; }

  // The task's health test on the current physics state.
  bool IsHealthy() const;

  // For tests: sets qpos and qvel (sizes nq and nv), recomputes with mj_forward and returns
  // that moment (reward 0; terminated reports whether the state is unhealthy). The episode's
  // flags do not change, so Step goes on from the state as gym's set_state would.
  TimeStep SetPhysicsState(std::span<const double> qpos, std::span<const double> qvel);

 private:
  explicit GymMujocoEnv(GymMujocoTask task);

  TimeStep DoReset(uint64_t episode_seed) override;
  void UpdateObservation() override;

  GymMujocoTask task_;
};

}  // namespace seer
