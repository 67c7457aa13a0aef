#include "seer/envs/mujoco/gym_mujoco.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "seer/core/bytes.h"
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

const GymMujocoTask& GymMujocoTaskByName(std::string_view name) {
  for (const GymMujocoTask& t : GymMujocoTasks()) {
    if (t.name == name) return t;
  }
  throw Error("no gym-MuJoCo task named '" + std::string(name) + "'");
}

double D4rlNormalizedScore(const GymMujocoTask& task, double episode_return) {
  return 100.0 * (episode_return - task.d4rl_ref_min) / (task.d4rl_ref_max - task.d4rl_ref_min);
}

// ---- Construction -----------------------------------------------------------------------------

std::unique_ptr<GymMujocoEnv> GymMujocoEnv::Make(const GymMujocoTask& task) {
  return std::unique_ptr<GymMujocoEnv>(new GymMujocoEnv(task));
}

GymMujocoEnv::GymMujocoEnv(GymMujocoTask task)
    : task_(std::move(task)),
      spec_{task_.name,
            Box(-std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity(),
                {task_.observation_size}),
            Box(-1.0f, 1.0f, {1}), task_.max_steps},
      model_(LoadBuiltinModel(task_.model)),
      data_(MakeData(model_.get())),
      obs_(task_.observation_size, 0.0f) {
  const mjModel* m = model_.get();
  // The layout the observation and the health test assume: a planar root of two slides and a
  // hinge first, one motor per leg hinge with control in [-1, 1].
  SEER_CHECK(task_.frame_skip >= 1 && task_.max_steps >= 1) << "bad task " << task_.name;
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
  spec_.action = Box(-1.0f, 1.0f, {m->nu});
  CameraId(task_.camera);  // the default camera must exist
}

GymMujocoEnv::~GymMujocoEnv() = default;

int GymMujocoEnv::CameraId(std::string_view name) const {
  const std::string camera(name.empty() ? std::string_view(task_.camera) : name);
  const int id = mj_name2id(model_.get(), mjOBJ_CAMERA, camera.c_str());
  if (id < 0) {
    std::string known;
    for (const auto& c : CameraNames()) known += (known.empty() ? "" : ", ") + c;
    throw Error(task_.name + ": no camera named '" + camera + "' (cameras: " + known + ")");
  }
  return id;
}

std::vector<std::string> GymMujocoEnv::CameraNames() const {
  std::vector<std::string> names;
  for (int i = 0; i < model_->ncam; ++i)
    names.emplace_back(mj_id2name(model_.get(), mjOBJ_CAMERA, i));
  return names;
}

// ---- Dynamics ---------------------------------------------------------------------------------

bool GymMujocoEnv::IsHealthy() const {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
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

void GymMujocoEnv::WriteObservation() {
  // qpos without rootx, then qvel clipped to ±10.
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  float* out = obs_.data();
  for (int i = 1; i < m->nq; ++i) *out++ = static_cast<float>(d->qpos[i]);
  for (int i = 0; i < m->nv; ++i) {
    *out++ = static_cast<float>(std::clamp(d->qvel[i], -kVelocityClip, kVelocityClip));
  }
}

TimeStep GymMujocoEnv::DoReset(uint64_t episode_seed) {
  // gym's reset_model: qpos0 and zero velocities, each plus U(−0.005, 0.005); then set_state's
  // forward.
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  Rng rng(episode_seed);
  mj_resetData(m, d);
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = m->qpos0[i] + rng.Uniform(-kResetNoise, kResetNoise);
  for (int i = 0; i < m->nv; ++i) d->qvel[i] = rng.Uniform(-kResetNoise, kResetNoise);
  mj_forward(m, d);
  num_env_steps_ = 0;
  started_ = true;
  terminated_ = truncated_ = false;
  reason_.clear();
  WriteObservation();
  return MakeTimeStep(0.0);
}

TimeStep GymMujocoEnv::Step(const Action& action) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  // Check everything before touching the state: a rejected action is not a step.
  if (static_cast<int>(action.values.size()) != m->nu) {
    throw Error(spec_.name + ": action has " + std::to_string(action.values.size()) +
                " values, the task needs " + std::to_string(m->nu));
  }
  for (size_t i = 0; i < action.values.size(); ++i) {
    if (!std::isfinite(action.values[i])) {
      throw Error(spec_.name + ": action value " + std::to_string(i) + " is not finite");
    }
  }
  if (!started_) throw Error(spec_.name + ": Step called before Reset");
  if (terminated_ || truncated_) {
    throw Error(spec_.name + ": Step called after the episode ended (" +
                (terminated_ ? "terminated" : "truncated") + " at step " +
                std::to_string(num_env_steps_) + "); call Reset first");
  }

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
  ++num_env_steps_;

  // Forward progress, the healthy bonus (paid on every step) and the control cost.
  const double x_velocity = (d->qpos[kRootX] - x_before) / control_timestep();
  const double reward = kForwardRewardWeight * x_velocity + kHealthyReward - ctrl_cost;

  const int warning = NewPhysicsWarning(d, before);
  if (warning >= 0) {
    terminated_ = true;
    reason_ = DescribeWarning(d, warning) + " at step " + std::to_string(num_env_steps_);
  } else {
    terminated_ = !IsHealthy();
  }
  truncated_ = !terminated_ && num_env_steps_ >= task_.max_steps;
  WriteObservation();
  return MakeTimeStep(reward);
}

TimeStep GymMujocoEnv::SetPhysicsState(std::span<const double> qpos,
                                       std::span<const double> qvel) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  SEER_CHECK(static_cast<int>(qpos.size()) == m->nq && static_cast<int>(qvel.size()) == m->nv)
      << spec_.name << ": SetPhysicsState needs " << m->nq << " qpos and " << m->nv << " qvel";
  std::copy(qpos.begin(), qpos.end(), d->qpos);
  std::copy(qvel.begin(), qvel.end(), d->qvel);
  mj_forward(m, d);
  WriteObservation();
  TimeStep ts = MakeTimeStep(0.0);
  ts.terminated = !IsHealthy();  // a report only: the episode's flags stay as they were
  return ts;
}

TimeStep GymMujocoEnv::MakeTimeStep(double reward) const {
  TimeStep ts;
  ts.observation.dtype = DType::kFloat32;
  ts.observation.f32 = obs_.data();
  ts.observation.size = static_cast<int64_t>(obs_.size());
  ts.reward = reward;
  ts.terminated = terminated_;
  ts.truncated = truncated_;
  ts.info.reason = reason_;
  return ts;
}

// ---- Rendering --------------------------------------------------------------------------------

Image GymMujocoEnv::Render(int width, int height) const { return Render(width, height, ""); }

Image GymMujocoEnv::Render(int width, int height, std::string_view camera, bool show_robot) const {
  RenderRequest request{width, height, CameraId(camera), show_robot};
  if (width < 1 || height < 1) {
    throw Error(spec_.name + ": Render needs a positive size, got " + std::to_string(width) + "x" +
                std::to_string(height));
  }
  if (!renderer_) renderer_ = std::make_unique<MjRenderer>(model_.get());
  return renderer_->Render(data_.get(), request);
}

// ---- State ------------------------------------------------------------------------------------

std::vector<uint8_t> GymMujocoEnv::DoState() const {
  // Everything the next step depends on: qpos, qvel, act, ctrl, qacc_warmstart, time.
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  auto vec = [](const mjtNum* p, int n) { return std::vector<double>(p, p + n); };
  ByteWriter w;
  w.Put<uint32_t>(kStateVersion);
  w.Put<uint8_t>(started_);
  w.Put<uint8_t>(terminated_);
  w.Put<uint8_t>(truncated_);
  w.Put<int32_t>(num_env_steps_);
  w.PutString(reason_);
  w.Put<double>(d->time);
  w.PutVector(vec(d->qpos, m->nq));
  w.PutVector(vec(d->qvel, m->nv));
  w.PutVector(vec(d->act, m->na));
  w.PutVector(vec(d->ctrl, m->nu));
  w.PutVector(vec(d->qacc_warmstart, m->nv));
  return w.Take();
}

TimeStep GymMujocoEnv::DoRestore(std::span<const uint8_t> state) {
  // Read and check everything into locals first, so bad data leaves the env unchanged.
  const mjModel* m = model_.get();
  ByteReader r(state, spec_.name + " state");
  const uint32_t version = r.Get<uint32_t>();
  const uint8_t started = r.Get<uint8_t>();
  const uint8_t terminated = r.Get<uint8_t>();
  const uint8_t truncated = r.Get<uint8_t>();
  const int32_t steps = r.Get<int32_t>();
  std::string reason = r.GetString();
  const double time = r.Get<double>();
  const auto qpos = r.GetVector<double>();
  const auto qvel = r.GetVector<double>();
  const auto act = r.GetVector<double>();
  const auto ctrl = r.GetVector<double>();
  const auto warmstart = r.GetVector<double>();
  r.ExpectEnd();

  const std::string bad = spec_.name + " state: ";
  if (version != kStateVersion) throw Error(bad + "unknown layout version");
  if (started > 1 || terminated > 1 || truncated > 1 || (terminated && truncated) || steps < 0 ||
      steps > task_.max_steps || (truncated && steps != task_.max_steps) ||
      (!started && (terminated || truncated || steps != 0))) {
    throw Error(bad + "invalid episode flags or step count");
  }
  if (static_cast<int>(qpos.size()) != m->nq || static_cast<int>(qvel.size()) != m->nv ||
      static_cast<int>(act.size()) != m->na || static_cast<int>(ctrl.size()) != m->nu ||
      static_cast<int>(warmstart.size()) != m->nv) {
    throw Error(bad + "array sizes do not match " + task_.model);
  }
  auto finite = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };
  if (!std::isfinite(time) || !finite(qpos) || !finite(qvel) || !finite(act) || !finite(ctrl) ||
      !finite(warmstart)) {
    throw Error(bad + "non-finite physics values");
  }

  // Rebuild the data: the state, positions and velocities (mj_step1), the solver's warm start.
  mjData* d = data_.get();
  mj_resetData(m, d);
  d->time = time;
  std::copy(qpos.begin(), qpos.end(), d->qpos);
  std::copy(qvel.begin(), qvel.end(), d->qvel);
  std::copy(act.begin(), act.end(), d->act);
  std::copy(ctrl.begin(), ctrl.end(), d->ctrl);
  mj_step1(m, d);
  std::copy(warmstart.begin(), warmstart.end(), d->qacc_warmstart);

  started_ = started;
  terminated_ = terminated;
  truncated_ = truncated;
  num_env_steps_ = steps;
  reason_ = std::move(reason);
  if (started_) {
    WriteObservation();
  } else {
    std::fill(obs_.begin(), obs_.end(), 0.0f);
  }
  return MakeTimeStep(0.0);
}

}  // namespace seer
