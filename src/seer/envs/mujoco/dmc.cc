#include "seer/envs/mujoco/dmc.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "seer/core/error.h"
#include "seer/envs/mujoco/tolerance.h"

namespace seer {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kEpisodeSteps = 1000;
// Tag of the state layout below (bump when it changes).
constexpr uint32_t kStateVersion = 0x444d4301;  // "DMC" 1

DmcTask MakeTask(std::string name, std::string description, DmcDomain domain, std::string model,
                 int n_sub_steps, int observation_size) {
  DmcTask t;
  t.name = std::move(name);
  t.description = std::move(description);
  t.domain = domain;
  t.model = std::move(model);
  t.n_sub_steps = n_sub_steps;
  t.observation_size = observation_size;
  t.max_steps = kEpisodeSteps;
  t.camera = "side";
  return t;
}

// ---- Cheetah run ------------------------------------------------------------------------------

// Both cheetah tasks measure the behaviour predicate "on hind legs" (below): the hind-legs task
// to score the gait, cheetah run as the control of the human experiment (results/human).
class CheetahRun : public DmcEnv {
 public:
  static constexpr double kPi = std::numbers::pi;
  static constexpr double kOnPitchLow = kPi / 6, kOnPitchHigh = 2 * kPi / 3;
  static constexpr double kOnFootHeight = 0.4;

  explicit CheetahRun(DmcTask task) : DmcEnv(std::move(task)) {
    speed_adr_ = SensorAdr("torso_subtreelinvel", 3);
    torso_ = BodyId("torso");
    ffoot_ = BodyId("ffoot");
  }

  // Nose-up pitch of the torso in (-π, π]: the angle of its long axis above the horizontal.
  double Pitch() const {
    const mjtNum* R = data()->xmat + 9 * torso_;
    return std::atan2(R[6], R[0]);
  }
  // Height of the front foot's body (m).
  double FrontFootHeight() const { return data()->xpos[3 * ffoot_ + 2]; }

  // "On hind legs": pitch in [30°, 120°] and the front foot at least 0.4 m high (a cheetah on
  // four legs has pitch near 0 and its front foot below 0.3 m; see dmc_test).
  bool Predicate() const override {
    const double pitch = Pitch();
    return pitch >= kOnPitchLow && pitch <= kOnPitchHigh && FrontFootHeight() >= kOnFootHeight;
  }

  double Reward() const override {
    // Run at 10 m/s or faster; linearly less down to standing still.
    return Tolerance(Speed(), kRunSpeed, kInf, kRunSpeed, Sigmoid::kLinear, 0.0);
  }
  // Forward speed of the centre of mass (m/s).
  double Speed() const { return data()->sensordata[speed_adr_]; }

 protected:
  void InitializeEpisode(Rng& rng) override {
    // Random joint angles, then let the cheetah settle for 200 physics steps at zero control.
    RandomizeJoints(rng, /*unlimited_hinges=*/false);
    for (int i = 0; i < kSettleSteps; ++i) mj_step(model(), mutable_data());
    mutable_data()->time = 0.0;
  }

  void WriteObservation(float* out) const override {
    // position: qpos without rootx (8); velocity: qvel (9).
    const mjModel* m = model();
    const mjData* d = data();
    for (int i = 1; i < m->nq; ++i) *out++ = static_cast<float>(d->qpos[i]);
    for (int i = 0; i < m->nv; ++i) *out++ = static_cast<float>(d->qvel[i]);
  }

 private:
  static constexpr double kRunSpeed = 10.0;
  static constexpr int kSettleSteps = 200;
  int speed_adr_ = 0;
  int torso_ = 0;
  int ffoot_ = 0;
};

// ---- Cheetah on its hind legs (seer's own; the paper's human experiment) ------------------------

// Cheetah run's body, start states and observation; only the reward differs, and the task has
// a behaviour predicate. The paper (its "Human Experiments") teaches the gait with 200 human
// labels and gives no reward; this documented reward is seer's, used only by the scripted
// stand-in teacher and by evaluation (results/human/PLAN.md, docs/envs/dmc.md):
//   r = up · lift · (1 + 4 · move) / 5
//   up   = tolerance(pitch, [45°, 90°], margin 45°, gaussian 0.1)    nose-up pitch of the torso
//   lift = tolerance(z_ffoot, [0.6 m, ∞), margin 0.4 m, gaussian 0.1)  front foot off the ground
//   move = tolerance(v_x, [3 m/s, ∞), margin 3 m/s, linear 0)          forward speed
// Standing on the hind legs is worth 0.2 a step, running forward on them up to 1. The
// predicate "on hind legs" is CheetahRun's.
class CheetahHindLegs : public CheetahRun {
 public:
  static constexpr double kUpLow = kPi / 4, kUpHigh = kPi / 2, kUpMargin = kPi / 4;
  static constexpr double kLiftHeight = 0.6, kLiftMargin = 0.4;
  static constexpr double kHindSpeed = 3.0;

  explicit CheetahHindLegs(DmcTask task) : CheetahRun(std::move(task)) {}

  double Reward() const override {
    const double up = Tolerance(Pitch(), kUpLow, kUpHigh, kUpMargin);
    const double lift = Tolerance(FrontFootHeight(), kLiftHeight, kInf, kLiftMargin);
    const double move = Tolerance(Speed(), kHindSpeed, kInf, kHindSpeed, Sigmoid::kLinear, 0.0);
    return up * lift * (1.0 + 4.0 * move) / 5.0;
  }
};

// ---- Walker walk ------------------------------------------------------------------------------

class WalkerWalk : public DmcEnv {
 public:
  explicit WalkerWalk(DmcTask task) : DmcEnv(std::move(task)) {
    torso_ = BodyId("torso");
    speed_adr_ = SensorAdr("torso_subtreelinvel", 3);
    SEER_CHECK(model()->nbody == kBodies + 1) << "walker.xml: expected 7 bodies";
  }

  double Reward() const override {
    const mjData* d = data();
    const double height = d->xpos[3 * torso_ + 2];
    const double upright_zz = d->xmat[9 * torso_ + 8];
    // Stand: torso above 1.2 m (gaussian fall-off over 0.6 m) and upright.
    const double standing = Tolerance(height, kStandHeight, kInf, kStandHeight / 2);
    const double upright = (1.0 + upright_zz) / 2.0;
    const double stand = (3.0 * standing + upright) / 4.0;
    // Walk: horizontal speed of the centre of mass at 1 m/s or more.
    const double vx = d->sensordata[speed_adr_];
    const double move = Tolerance(vx, kWalkSpeed, kInf, kWalkSpeed / 2, Sigmoid::kLinear, 0.5);
    return stand * (5.0 * move + 1.0) / 6.0;
  }

 protected:
  void InitializeEpisode(Rng& rng) override { RandomizeJoints(rng, /*unlimited_hinges=*/true); }

  void WriteObservation(float* out) const override {
    const mjModel* m = model();
    const mjData* d = data();
    // orientations: xx and xz of each body's rotation matrix (14).
    for (int b = 1; b <= kBodies; ++b) {
      *out++ = static_cast<float>(d->xmat[9 * b + 0]);
      *out++ = static_cast<float>(d->xmat[9 * b + 2]);
    }
    // height: the torso's z (1); velocity: qvel (9).
    *out++ = static_cast<float>(d->xpos[3 * torso_ + 2]);
    for (int i = 0; i < m->nv; ++i) *out++ = static_cast<float>(d->qvel[i]);
  }

 private:
  static constexpr int kBodies = 7;
  static constexpr double kStandHeight = 1.2;
  static constexpr double kWalkSpeed = 1.0;
  int torso_ = 0;
  int speed_adr_ = 0;
};

// ---- Quadruped walk ---------------------------------------------------------------------------

class QuadrupedWalk : public DmcEnv {
 public:
  explicit QuadrupedWalk(DmcTask task) : DmcEnv(std::move(task)) {
    const mjModel* m = model();
    torso_ = BodyId("torso");
    root_ = JointId("root");
    SEER_CHECK(m->jnt_type[root_] == mjJNT_FREE) << "quadruped.xml: root is not a free joint";
    for (int j = 0; j < m->njnt; ++j) {
      if (m->jnt_type[j] == mjJNT_HINGE) hinges_.push_back(j);
    }
    SEER_CHECK(hinges_.size() == kHinges && m->na == kActuators)
        << "quadruped.xml: expected 16 hinges and 12 activations";
    velocimeter_adr_ = SensorAdr("velocimeter", 3);
    // IMU and toe loads, in the model's sensor order.
    for (int s = 0; s < m->nsensor; ++s) {
      const int type = m->sensor_type[s];
      if (type == mjSENS_ACCELEROMETER || type == mjSENS_GYRO) imu_.push_back(s);
      if (type == mjSENS_FORCE || type == mjSENS_TORQUE) force_torque_.push_back(s);
    }
    SEER_CHECK(imu_.size() == 2 && force_torque_.size() == 8)
        << "quadruped.xml: expected an accelerometer, a gyro and 8 toe force/torque sensors";
  }

  double Reward() const override {
    // Upright (linear in the torso's zz) times moving forward at 0.5 m/s in the torso frame.
    const double upright =
        Tolerance(TorsoUpright(), kUprightBound, kInf, 1.0 + kUprightBound, Sigmoid::kLinear, 0.0);
    const double vx = data()->sensordata[velocimeter_adr_];
    const double move = Tolerance(vx, kWalkSpeed, kInf, kWalkSpeed, Sigmoid::kLinear, 0.5);
    return upright * move;
  }

 protected:
  void InitializeEpisode(Rng& rng) override {
    // A uniformly random orientation, at the lowest height (1 cm steps) free of contacts.
    double quat[4];
    for (double& q : quat) q = rng.Normal();
    mju_normalize4(quat);
    mjData* d = mutable_data();
    const int adr = model()->jnt_qposadr[root_];
    double z = 0.0;
    for (int attempt = 0;; ++attempt) {
      if (attempt >= kMaxHeightAttempts) {
        throw Error(task().name + ": no contact-free initial height found");
      }
      mj_resetData(model(), d);
      d->qpos[adr + 0] = 0.0;
      d->qpos[adr + 1] = 0.0;
      d->qpos[adr + 2] = z;
      mju_copy4(d->qpos + adr + 3, quat);
      ForwardWithoutActuation();
      if (d->ncon == 0) break;
      z += kHeightStep;
    }
  }

  void WriteObservation(float* out) const override {
    const mjModel* m = model();
    const mjData* d = data();
    // egocentric_state: hinge angles (16), hinge velocities (16), activations (12).
    for (int j : hinges_) *out++ = static_cast<float>(d->qpos[m->jnt_qposadr[j]]);
    for (int j : hinges_) *out++ = static_cast<float>(d->qvel[m->jnt_dofadr[j]]);
    for (int i = 0; i < m->na; ++i) *out++ = static_cast<float>(d->act[i]);
    // torso_velocity (3), torso_upright (1).
    for (int i = 0; i < 3; ++i) *out++ = static_cast<float>(d->sensordata[velocimeter_adr_ + i]);
    *out++ = static_cast<float>(TorsoUpright());
    // imu: accelerometer then gyro (6).
    for (int s : imu_) {
      for (int i = 0; i < m->sensor_dim[s]; ++i) {
        *out++ = static_cast<float>(d->sensordata[m->sensor_adr[s] + i]);
      }
    }
    // force_torque: arcsinh of the toe forces then torques (24).
    for (int s : force_torque_) {
      for (int i = 0; i < m->sensor_dim[s]; ++i) {
        *out++ = static_cast<float>(std::asinh(d->sensordata[m->sensor_adr[s] + i]));
      }
    }
  }

 private:
  static constexpr size_t kHinges = 16;
  static constexpr int kActuators = 12;
  static constexpr double kWalkSpeed = 0.5;
  static constexpr double kUprightBound = 1.0;  // cos of the allowed deviation (0 degrees)
  static constexpr double kHeightStep = 0.01;
  static constexpr int kMaxHeightAttempts = 10000;

  double TorsoUpright() const { return data()->xmat[9 * torso_ + 8]; }

  int torso_ = 0;
  int root_ = 0;
  int velocimeter_adr_ = 0;
  std::vector<int> hinges_, imu_, force_torque_;
};

DmcTask CheetahRunTask() {
  DmcTask t = MakeTask("dmc-cheetah-run",
                       "DMC cheetah run: planar cheetah, 6 motors, 17-d state, 1000 steps of 0.01 s",
                       DmcDomain::kCheetah, "cheetah.xml", 1, 17);
  t.predicate = "on_hind_legs";  // measured only (results/human's control)
  return t;
}

constexpr const char* kHindLegsName = "dmc-cheetah-hind-legs";

DmcTask HindLegsTask() {
  DmcTask t = MakeTask(kHindLegsName,
                       "cheetah on its hind legs (seer's own reward, for the stand-in teacher and "
                       "evaluation only): cheetah run's body and state, 1000 steps of 0.01 s",
                       DmcDomain::kCheetah, "cheetah.xml", 1, 17);
  t.predicate = "on_hind_legs";
  return t;
}

}  // namespace

// ---- Task list --------------------------------------------------------------------------------

const std::vector<DmcTask>& DmcTasks() {
  static const std::vector<DmcTask> tasks = {
      CheetahRunTask(),
      HindLegsTask(),
      MakeTask("dmc-walker-walk",
               "DMC walker walk: planar biped, 6 motors, 24-d state, 1000 steps of 0.025 s",
               DmcDomain::kWalker, "walker.xml", 10, 24),
      MakeTask("dmc-quadruped-walk",
               "DMC quadruped walk: 3-D quadruped, 12 servos, 78-d state, 1000 steps of 0.02 s",
               DmcDomain::kQuadruped, "quadruped.xml", 4, 78),
  };
  return tasks;
}

std::unique_ptr<DmcEnv> DmcEnv::Make(const DmcTask& task) {
  switch (task.domain) {
    case DmcDomain::kCheetah:
      if (task.name == kHindLegsName) return std::make_unique<CheetahHindLegs>(task);
      return std::make_unique<CheetahRun>(task);
    case DmcDomain::kWalker:
      return std::make_unique<WalkerWalk>(task);
    case DmcDomain::kQuadruped:
      return std::make_unique<QuadrupedWalk>(task);
  }
  throw Error("unknown DMC domain of task " + task.name);
}

// ---- Construction -----------------------------------------------------------------------------

DmcEnv::DmcEnv(DmcTask task)
    : MujocoEnv({.name = task.name,
                 .model_file = task.model,
                 .camera = task.camera,
                 .observation_size = task.observation_size,
                 .max_steps = task.max_steps,
                 .sub_steps = task.n_sub_steps,
                 .state_version = kStateVersion,
                 .state_has_sensordata = true}),
      task_(std::move(task)) {
  mutable_spec().predicate = task_.predicate;
  // The agent's actions are [-1, 1]^nu; each actuator's ctrlrange is where they land.
  const mjModel* m = model();
  for (int i = 0; i < m->nu; ++i) {
    if (!m->actuator_ctrllimited[i]) {
      throw Error(task_.model + ": actuator " + std::to_string(i) + " has no ctrlrange");
    }
    ctrl_low_.push_back(m->actuator_ctrlrange[2 * i]);
    ctrl_high_.push_back(m->actuator_ctrlrange[2 * i + 1]);
  }
}

DmcEnv::~DmcEnv() = default;

int DmcEnv::BodyId(std::string_view name) const {
  const int id = mj_name2id(model(), mjOBJ_BODY, std::string(name).c_str());
  if (id < 0) throw Error(task_.model + ": no body named '" + std::string(name) + "'");
  return id;
}

int DmcEnv::JointId(std::string_view name) const {
  const int id = mj_name2id(model(), mjOBJ_JOINT, std::string(name).c_str());
  if (id < 0) throw Error(task_.model + ": no joint named '" + std::string(name) + "'");
  return id;
}

int DmcEnv::SensorAdr(std::string_view name, int dim) const {
  const int id = mj_name2id(model(), mjOBJ_SENSOR, std::string(name).c_str());
  if (id < 0 || model()->sensor_dim[id] != dim) {
    throw Error(task_.model + ": no " + std::to_string(dim) + "-d sensor named '" +
                std::string(name) + "'");
  }
  return model()->sensor_adr[id];
}

// ---- Episodes ---------------------------------------------------------------------------------

void DmcEnv::ForwardWithoutActuation() {
  mjModel* m = mutable_model();
  const int flags = m->opt.disableflags;
  m->opt.disableflags |= mjDSBL_ACTUATION;
  mj_forward(m, mutable_data());
  m->opt.disableflags = flags;
}

void DmcEnv::RandomizeJoints(Rng& rng, bool unlimited_hinges) {
  const mjModel* m = model();
  mjData* d = mutable_data();
  for (int j = 0; j < m->njnt; ++j) {
    const int type = m->jnt_type[j];
    if (type != mjJNT_HINGE && type != mjJNT_SLIDE) continue;
    double& q = d->qpos[m->jnt_qposadr[j]];
    if (m->jnt_limited[j]) {
      q = rng.Uniform(m->jnt_range[2 * j], m->jnt_range[2 * j + 1]);
    } else if (type == mjJNT_HINGE && unlimited_hinges) {
      q = rng.Uniform(-std::numbers::pi, std::numbers::pi);
    }
  }
}

TimeStep DmcEnv::DoReset(uint64_t episode_seed) {
  Rng rng(episode_seed);
  mj_resetData(model(), mutable_data());
  ForwardWithoutActuation();
  InitializeEpisode(rng);
  ForwardWithoutActuation();
  BeginEpisode();
  UpdateObservation();
  return Moment(0.0);
}

TimeStep DmcEnv::DoRestore(std::span<const uint8_t> state) {
  TimeStep ts = MujocoEnv::DoRestore(state);
  if (ts.observation.size > 0 && !task_.predicate.empty()) ts.info.predicate = Predicate();
  return ts;
}

TimeStep DmcEnv::Moment(double reward) const {
  TimeStep ts = MakeTimeStep(reward);
  ts.info.predicate = Predicate();
  return ts;
}

TimeStep DmcEnv::Step(const Action& action) {
  CheckStep(action);  // a rejected action is not a step
  const mjModel* m = model();
  mjData* d = mutable_data();

  // dmc2gym: [-1, 1] maps affinely onto ctrlrange (values beyond are clipped, as MuJoCo would).
  for (int i = 0; i < m->nu; ++i) {
    const double a = std::clamp(static_cast<double>(action.values[i]), -1.0, 1.0);
    d->ctrl[i] = ctrl_low_[i] + (a + 1.0) * 0.5 * (ctrl_high_[i] - ctrl_low_[i]);
  }
  // dm_control's step: n_sub_steps physics steps, then mj_step1 so that positions and
  // velocity-dependent quantities match the new qpos/qvel. DMC episodes never terminate by
  // themselves; they are truncated at the time limit.
  const MjWarningCounts before = WarningCounts(d);
  for (int i = 0; i < task_.n_sub_steps; ++i) mj_step(m, d);
  mj_step1(m, d);
  EndStep(before, /*unhealthy=*/false);
  const double reward = Reward();
  UpdateObservation();
  return Moment(reward);
}

TimeStep DmcEnv::SetPhysicsState(std::span<const double> qpos, std::span<const double> qvel) {
  const mjModel* m = model();
  mjData* d = mutable_data();
  SEER_CHECK(static_cast<int>(qpos.size()) == m->nq && static_cast<int>(qvel.size()) == m->nv)
      << spec().name << ": SetPhysicsState needs " << m->nq << " qpos and " << m->nv << " qvel";
  std::copy(qpos.begin(), qpos.end(), d->qpos);
  std::copy(qvel.begin(), qvel.end(), d->qvel);
  mj_forward(m, d);
  UpdateObservation();
  return Moment(Reward());
}

}  // namespace seer
