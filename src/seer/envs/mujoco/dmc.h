// DeepMind Control Suite tasks on MuJoCo 2.2.2, as PEBBLE/SEER use them through dmc2gym:
// dmc-cheetah-run, dmc-walker-walk and dmc-quadruped-walk (docs/envs/dmc.md), and seer's own
// dmc-cheetah-hind-legs (the paper's human experiment: results/human/PLAN.md).
//
// The models are the project's own MJCF (models/*.xml) restating DMC's figures. A step writes
// the action, rescaled from [-1, 1] to each actuator's ctrlrange, into ctrl, runs n_sub_steps
// mj_step and one trailing mj_step1 (dm_control's step), then computes DMC's reward and the
// flat float observation in DMC's order. Episodes last 1000 steps and are truncated, never
// terminated, at the limit; a MuJoCo physics warning (e.g. bad qacc) terminates the episode with
// the warning as info.reason. Reset follows dm_control: mj_resetData, forward without actuation,
// the task's randomisation from an Rng seeded by the episode seed, forward without actuation.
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

enum class DmcDomain { kCheetah, kWalker, kQuadruped };

struct DmcTask {
  std::string name;  // "dmc-cheetah-run"
  std::string description;
  DmcDomain domain = DmcDomain::kCheetah;
  std::string model;    // built-in model file, "cheetah.xml"
  int n_sub_steps = 1;  // physics steps per agent step
  int observation_size = 0;
  int max_steps = 1000;
  std::string camera;  // default camera of Render
  std::string predicate;  // the behaviour predicate's name (EnvSpec::predicate); empty: none
};

// The registered tasks, in `seer env list` order.
const std::vector<DmcTask>& DmcTasks();

// The episode machinery, rendering and State / Restore come from MujocoEnv (mujoco_env.h);
// the state also holds the sensor readings, which the quadruped's IMU and toe loads need.
class DmcEnv : public MujocoEnv {
 public:
  static std::unique_ptr<DmcEnv> Make(const DmcTask& task);
  ~DmcEnv() override;

  TimeStep Step(const Action& action) override;

  const DmcTask& task() const { return task_; }

  // For tests: sets qpos and qvel (sizes nq and nv), recomputes everything with mj_forward and
  // returns the moment with the task's reward for that state. The episode (if any) goes on.
  TimeStep SetPhysicsState(std::span<const double> qpos, std::span<const double> qvel);
  // The task's reward for the current physics state.
  virtual double Reward() const = 0;
  // The task's behaviour predicate on the current physics state (StepInfo::predicate); tasks
  // without one (task().predicate empty) return false.
  virtual bool Predicate() const { return false; }

 protected:
  explicit DmcEnv(DmcTask task);

  TimeStep DoReset(uint64_t episode_seed) override;
  TimeStep DoRestore(std::span<const uint8_t> state) override;

  // The task's randomisation of the initial state (data already reset and forwarded).
  virtual void InitializeEpisode(Rng& rng) = 0;
  // Writes the observation (task_.observation_size floats) from the current state.
  virtual void WriteObservation(float* out) const = 0;

  // Helpers for the tasks.
  int BodyId(std::string_view name) const;
  int JointId(std::string_view name) const;
  int SensorAdr(std::string_view name, int dim) const;
  // mj_forward with actuation disabled (dm_control's reset context).
  void ForwardWithoutActuation();
  // Uniform in range for every limited hinge/slide joint; unlimited hinges uniform in [-pi, pi]
  // when `unlimited_hinges` (dm_control's randomize_limited_and_rotational_joints).
  void RandomizeJoints(Rng& rng, bool unlimited_hinges);
  // The moment of the current state: MujocoEnv's, with the behaviour predicate.
  TimeStep Moment(double reward) const;

 private:
  void UpdateObservation() final { WriteObservation(observation_buffer()); }

  DmcTask task_;
  std::vector<double> ctrl_low_, ctrl_high_;  // per actuator
};

}  // namespace seer
