#include "seer/envs/mujoco/gym_mujoco.h"

#include <algorithm>
#include <cmath>

#include "seer/core/error.h"

namespace seer {
namespace {

constexpr int kEpisodeSteps = 1000;
constexpr int kFrameSkip = 4;
// Tag of the state layout below (bump when it changes).
constexpr uint32_t kStateVersion = 0x47594d01;  // "GYM" 1

// gym's v3 constants (hopper_v3.py / walker2d_v3.py defaults).
constexpr double kForwardRewardWeight = 1.0;
constexpr double kCtrlCostWeight = 1e-3;
constexpr double kHealthyReward = 1.0;
constexpr double kResetNoise = 5e-3;
constexpr double kVelocityClip = 10.0;
// Hopper: every entry of (qpos ‖ qvel)[2:] inside (−100, 100), z > 0.7, |angle| < 0.2.
constexpr double kHopperStateBound = 100.0;
constexpr double kHopperMinZ = 0.7;
constexpr double kHopperAngleBound = 0.2;
// Walker2d: 0.8 < z < 2.0, |angle| < 1.
constexpr double kWalkerMinZ = 0.8;
constexpr double kWalkerMaxZ = 2.0;
constexpr double kWalkerAngleBound = 1.0;

// The planar root's coordinates in qpos (rootx, rootz, rooty).
constexpr int kRootX = 0;
constexpr int kRootZ = 1;
constexpr int kRootAngle = 2;

GymMujocoTask MakeTask(std::string name, std::string description, GymDomain domain,
                       std::string model, int observation_size, double ref_min, double ref_max) {
  GymMujocoTask t;
  t.name = std::move(name);
  t.description = std::move(description);
  t.domain = domain;
  t.model = std::move(model);
  t.frame_skip = kFrameSkip;
  t.observation_size = observation_size;
  t.max_steps = kEpisodeSteps;
  t.camera = "track";
  t.d4rl_ref_min = ref_min;
  t.d4rl_ref_max = ref_max;
  return t;
}

}  // namespace

// ---- Task list --------------------------------------------------------------------------------

const std::vector<GymMujocoTask>& GymMujocoTasks() {
  // Reference returns: D4RL's REF_MIN_SCORE / REF_MAX_SCORE (environments.md §7.2).
  static const std::vector<GymMujocoTask> tasks = {
      MakeTask("gym-hopper",
               "gym Hopper-v3 (D4RL hopper): planar hopper, 3 motors, 11-d state, up to 1000 "
               "steps of 0.008 s, ends when it falls",
               GymDomain::kHopper, "hopper.xml", 11, -20.272305, 3234.3),
      MakeTask("gym-walker2d",
               "gym Walker2d-v3 (D4RL walker2d): planar biped, 6 motors, 17-d state, up to 1000 "
               "steps of 0.008 s, ends when it falls",
               GymDomain::kWalker2d, "walker2d.xml", 17, 1.629008, 4592.3),
  };
  return tasks;
}

namespace {
// The task named `name`, or nullptr.
const GymMujocoTask* FindGymMujocoTask(std::string_view name) {
  for (const GymMujocoTask& t : GymMujocoTasks()) {
    if (t.name == name) return &t;
  }
  return nullptr;
}
}  // namespace

const GymMujocoTask& GymMujocoTaskByName(std::string_view name) {
  if (const GymMujocoTask* t = FindGymMujocoTask(name)) return *t;
  throw Error("no gym-MuJoCo task named '" + std::string(name) + "'");
}

double D4rlNormalizedScore(const GymMujocoTask& task, double episode_return) {
  return 100.0 * (episode_return - task.d4rl_ref_min) / (task.d4rl_ref_max - task.d4rl_ref_min);
}

double D4rlNormalizedScore(std::string_view task, double episode_return) {
  const GymMujocoTask* t = FindGymMujocoTask(task);
  return t != nullptr ? D4rlNormalizedScore(*t, episode_return) : NAN;
}

bool HasD4rlScore(std::string_view task) { return FindGymMujocoTask(task) != nullptr; }

// ---- Construction -----------------------------------------------------------------------------

std::unique_ptr<GymMujocoEnv> GymMujocoEnv::Make(const GymMujocoTask& task) {
  return std::unique_ptr<GymMujocoEnv>(new GymMujocoEnv(task));
}

GymMujocoEnv::GymMujocoEnv(GymMujocoTask task)
    : MujocoEnv({.name = task.name,
                 .model_file = task.model,
                 .camera = task.camera,
                 .observation_size = task.observation_size,
                 .max_steps = task.max_steps,
                 .sub_steps = task.frame_skip,
                 .state_version = kStateVersion,
                 .state_has_sensordata = false}),
      task_(std::move(task)) {
  const mjModel* m = model();
  // The layout the observation and the health test assume: a planar root of two slides and a
  // hinge first, one motor per leg hinge with control in [-1, 1].
  if (m->njnt < 3 || m->jnt_type[0] != mjJNT_SLIDE || m->jnt_type[1] != mjJNT_SLIDE ||
      m->jnt_type[2] != mjJNT_HINGE || m->nq != m->nv ||
      (m->nq - 1) + m->nv != task_.observation_size) {
    throw Error(task_.model + ": expected a planar root (rootx, rootz, rooty) and " +
                std::to_string(task_.observation_size) + " observed values");
  }
  for (int i = 0; i < m->nu; ++i) {
    if (!m->actuator_ctrllimited[i] || m->actuator_ctrlrange[2 * i] != -1.0 ||
        m->actuator_ctrlrange[2 * i + 1] != 1.0) {
      throw Error(task_.model + ": actuator " + std::to_string(i) + " needs ctrlrange [-1, 1]");
    }
  }
}

GymMujocoEnv::~GymMujocoEnv() = default;

// ---- Dynamics ---------------------------------------------------------------------------------

bool GymMujocoEnv::IsHealthy() const {
  const mjModel* m = model();
  const mjData* d = data();
  const double z = d->qpos[kRootZ];
  const double angle = d->qpos[kRootAngle];
  switch (task_.domain) {
    case GymDomain::kHopper: {
      // state_vector()[2:] = qpos[2:] ‖ qvel, each strictly inside (−100, 100).
      for (int i = 2; i < m->nq; ++i) {
        if (!(std::abs(d->qpos[i]) < kHopperStateBound)) return false;
      }
      for (int i = 0; i < m->nv; ++i) {
        if (!(std::abs(d->qvel[i]) < kHopperStateBound)) return false;
      }
      return z > kHopperMinZ && std::abs(angle) < kHopperAngleBound;
    }
    case GymDomain::kWalker2d:
      return z > kWalkerMinZ && z < kWalkerMaxZ && std::abs(angle) < kWalkerAngleBound;
  }
  return false;
}

void GymMujocoEnv::UpdateObservation() {
  // qpos without rootx, then qvel clipped to ±10.
  const mjModel* m = model();
  const mjData* d = data();
  float* out = observation_buffer();
  for (int i = 1; i < m->nq; ++i) *out++ = static_cast<float>(d->qpos[i]);
  for (int i = 0; i < m->nv; ++i) {
    *out++ = static_cast<float>(std::clamp(d->qvel[i], -kVelocityClip, kVelocityClip));
  }
}

TimeStep GymMujocoEnv::DoReset(uint64_t episode_seed) {
  // gym's reset_model: qpos0 and zero velocities, each plus U(−0.005, 0.005); then set_state's
  // forward.
  const mjModel* m = model();
  mjData* d = mutable_data();
  Rng rng(episode_seed);
  mj_resetData(m, d);
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = m->qpos0[i] + rng.Uniform(-kResetNoise, kResetNoise);
  for (int i = 0; i < m->nv; ++i) d->qvel[i] = rng.Uniform(-kResetNoise, kResetNoise);
  mj_forward(m, d);
  BeginEpisode();
  UpdateObservation();
  return MakeTimeStep(0.0);
}

TimeStep GymMujocoEnv::Step(const Action& action) {
  CheckStep(action);  // a rejected action is not a step
  const mjModel* m = model();
  mjData* d = mutable_data();

  // gym's do_simulation: ctrl = action, frame_skip physics steps (then mj_step1 for rendering).
  double ctrl_cost = 0.0;
  for (int i = 0; i < m->nu; ++i) {
    const double a = action.values[i];
    d->ctrl[i] = a;
    ctrl_cost += a * a;
  }
  ctrl_cost *= kCtrlCostWeight;
  const double x_before = d->qpos[kRootX];
  const MjWarningCounts before = WarningCounts(d);
  for (int i = 0; i < task_.frame_skip; ++i) mj_step(m, d);
  mj_step1(m, d);

  // Forward progress, the healthy bonus (paid on every step) and the control cost; the episode
  // ends when the hopper or walker falls (or on a physics warning). After a warning MuJoCo has
  // reset the data to qpos0, so x moved nowhere: no forward term (mujoco-py raises there, gym
  // has no such step).
  const bool warned = EndStep(before, !IsHealthy());
  const double x_velocity = warned ? 0.0 : (d->qpos[kRootX] - x_before) / control_timestep();
  const double reward = kForwardRewardWeight * x_velocity + kHealthyReward - ctrl_cost;
  UpdateObservation();
  return MakeTimeStep(reward);
}

TimeStep GymMujocoEnv::SetPhysicsState(std::span<const double> qpos,
                                       std::span<const double> qvel) {
  const mjModel* m = model();
  mjData* d = mutable_data();
  SEER_CHECK(static_cast<int>(qpos.size()) == m->nq && static_cast<int>(qvel.size()) == m->nv)
      << spec().name << ": SetPhysicsState needs " << m->nq << " qpos and " << m->nv << " qvel";
  std::copy(qpos.begin(), qpos.end(), d->qpos);
  std::copy(qvel.begin(), qvel.end(), d->qvel);
  mj_forward(m, d);
  UpdateObservation();
  TimeStep ts = MakeTimeStep(0.0);
  ts.terminated = !IsHealthy();  // a report only: the episode's flags stay as they were
  return ts;
}

}  // namespace seer
