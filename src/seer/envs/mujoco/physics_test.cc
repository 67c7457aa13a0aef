// The compiled models against the DMC figures of docs/envs/dmc.md (masses measured with
// MuJoCo 2.2.2 on DeepMind's own XML), and loading errors.
#include "seer/envs/mujoco/physics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "seer/core/error.h"

namespace seer {
namespace {

constexpr double kMassRelTol = 1e-3;
constexpr double kDeg = std::numbers::pi / 180.0;

struct BodyMass {
  const char* body;
  double mass;
};
struct JointFigure {
  const char* joint;
  double lo_deg, hi_deg;
};
struct ActuatorFigure {
  const char* actuator;
  double gear, ctrl_lo, ctrl_hi;
};

void ExpectMasses(const mjModel* m, std::initializer_list<BodyMass> masses, double total) {
  for (const BodyMass& b : masses) {
    const int id = mj_name2id(m, mjOBJ_BODY, b.body);
    ASSERT_GE(id, 0) << b.body;
    EXPECT_NEAR(m->body_mass[id], b.mass, kMassRelTol * b.mass) << b.body;
  }
  EXPECT_NEAR(mj_getTotalmass(m), total, kMassRelTol * total);
}

void ExpectJoints(const mjModel* m, std::initializer_list<JointFigure> joints) {
  for (const JointFigure& j : joints) {
    const int id = mj_name2id(m, mjOBJ_JOINT, j.joint);
    ASSERT_GE(id, 0) << j.joint;
    EXPECT_TRUE(m->jnt_limited[id]) << j.joint;
    EXPECT_NEAR(m->jnt_range[2 * id], j.lo_deg * kDeg, 1e-9) << j.joint;
    EXPECT_NEAR(m->jnt_range[2 * id + 1], j.hi_deg * kDeg, 1e-9) << j.joint;
  }
}

void ExpectActuators(const mjModel* m, std::initializer_list<ActuatorFigure> actuators) {
  int i = 0;
  for (const ActuatorFigure& a : actuators) {
    EXPECT_STREQ(mj_id2name(m, mjOBJ_ACTUATOR, i), a.actuator) << "actuator " << i;
    EXPECT_EQ(m->actuator_gear[6 * i], a.gear) << a.actuator;
    EXPECT_TRUE(m->actuator_ctrllimited[i]) << a.actuator;
    EXPECT_EQ(m->actuator_ctrlrange[2 * i], a.ctrl_lo) << a.actuator;
    EXPECT_EQ(m->actuator_ctrlrange[2 * i + 1], a.ctrl_hi) << a.actuator;
    ++i;
  }
  EXPECT_EQ(i, m->nu);
}

int Joint(const mjModel* m, const char* name) { return mj_name2id(m, mjOBJ_JOINT, name); }

TEST(MujocoModelTest, CheetahFigures) {
  const MjModelPtr m = LoadBuiltinModel("cheetah.xml");
  EXPECT_EQ(m->nq, 9);
  EXPECT_EQ(m->nv, 9);
  EXPECT_EQ(m->nu, 6);
  EXPECT_EQ(m->opt.timestep, 0.01);
  EXPECT_EQ(m->opt.integrator, mjINT_EULER);
  ExpectMasses(m.get(),
               {{"torso", 6.250},
                {"bthigh", 1.544},
                {"bshin", 1.587},
                {"bfoot", 1.095},
                {"fthigh", 1.438},
                {"fshin", 1.201},
                {"ffoot", 0.885}},
               14.0);
  ExpectJoints(m.get(), {{"bthigh", -30, 60},
                         {"bshin", -50, 50},
                         {"bfoot", -230, 50},
                         {"fthigh", -57, 0.4},
                         {"fshin", -70, 50},
                         {"ffoot", -28, 28}});
  ExpectActuators(m.get(), {{"bthigh", 120, -1, 1},
                            {"bshin", 90, -1, 1},
                            {"bfoot", 60, -1, 1},
                            {"fthigh", 90, -1, 1},
                            {"fshin", 60, -1, 1},
                            {"ffoot", 30, -1, 1}});
  // Stiffness and damping per joint; armature 0.1 on the legs, nothing on the root.
  const struct {
    const char* joint;
    double stiffness, damping;
  } springs[] = {{"bthigh", 240, 6},   {"bshin", 180, 4.5}, {"bfoot", 120, 3},
                 {"fthigh", 180, 4.5}, {"fshin", 120, 3},   {"ffoot", 60, 1.5}};
  for (const auto& s : springs) {
    const int j = Joint(m.get(), s.joint);
    EXPECT_EQ(m->jnt_stiffness[j], s.stiffness) << s.joint;
    EXPECT_EQ(m->dof_damping[m->jnt_dofadr[j]], s.damping) << s.joint;
    EXPECT_EQ(m->dof_armature[m->jnt_dofadr[j]], 0.1) << s.joint;
  }
  for (const char* root : {"rootx", "rootz", "rooty"}) {
    const int j = Joint(m.get(), root);
    EXPECT_FALSE(m->jnt_limited[j]) << root;
    EXPECT_EQ(m->jnt_stiffness[j], 0.0) << root;
    EXPECT_EQ(m->dof_damping[m->jnt_dofadr[j]], 0.0) << root;
    EXPECT_EQ(m->dof_armature[m->jnt_dofadr[j]], 0.0) << root;
  }
  // Every robot geom is a capsule of radius 0.046 with the cheetah's friction.
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] == 0) continue;
    EXPECT_EQ(m->geom_type[g], mjGEOM_CAPSULE);
    EXPECT_EQ(m->geom_size[3 * g], 0.046);
    EXPECT_EQ(m->geom_friction[3 * g], 0.4);
  }
  EXPECT_EQ(m->nsensordata, 3);
}

TEST(MujocoModelTest, WalkerFigures) {
  const MjModelPtr m = LoadBuiltinModel("walker.xml");
  EXPECT_EQ(m->nq, 9);
  EXPECT_EQ(m->nv, 9);
  EXPECT_EQ(m->nu, 6);
  EXPECT_EQ(m->nbody, 8);
  EXPECT_EQ(m->opt.timestep, 0.0025);
  ExpectMasses(m.get(),
               {{"torso", 10.673},
                {"right_thigh", 4.058},
                {"right_leg", 2.781},
                {"right_foot", 2.094},
                {"left_thigh", 4.058},
                {"left_leg", 2.781},
                {"left_foot", 2.094}},
               28.54);
  // Joint order: the root (z, x, pitch), then the right and left legs.
  const char* order[] = {"rootz",       "rootx",    "rooty",     "right_hip", "right_knee",
                         "right_ankle", "left_hip", "left_knee", "left_ankle"};
  for (int j = 0; j < 9; ++j) EXPECT_STREQ(mj_id2name(m.get(), mjOBJ_JOINT, j), order[j]);
  ExpectJoints(m.get(), {{"right_hip", -20, 100},
                         {"right_knee", -150, 0},
                         {"right_ankle", -45, 45},
                         {"left_hip", -20, 100},
                         {"left_knee", -150, 0},
                         {"left_ankle", -45, 45}});
  ExpectActuators(m.get(), {{"right_hip", 100, -1, 1},
                            {"right_knee", 50, -1, 1},
                            {"right_ankle", 20, -1, 1},
                            {"left_hip", 100, -1, 1},
                            {"left_knee", 50, -1, 1},
                            {"left_ankle", 20, -1, 1}});
  for (int j = 3; j < 9; ++j) {
    EXPECT_EQ(m->dof_damping[j], 0.1);
    EXPECT_EQ(m->dof_armature[j], 0.01);
    EXPECT_EQ(m->jnt_solimp[mjNIMP * j + 0], 0.0);
    EXPECT_EQ(m->jnt_solimp[mjNIMP * j + 1], 0.99);
    EXPECT_EQ(m->jnt_solimp[mjNIMP * j + 2], 0.01);
  }
  for (int j = 0; j < 3; ++j) {
    EXPECT_FALSE(m->jnt_limited[j]);
    EXPECT_EQ(m->dof_damping[j], 0.0);
    EXPECT_EQ(m->dof_armature[j], 0.0);
  }
}

TEST(MujocoModelTest, QuadrupedFigures) {
  const MjModelPtr m = LoadBuiltinModel("quadruped.xml");
  EXPECT_EQ(m->nq, 23);
  EXPECT_EQ(m->nv, 22);
  EXPECT_EQ(m->nu, 12);
  EXPECT_EQ(m->na, 12);
  EXPECT_EQ(m->opt.timestep, 0.005);
  EXPECT_EQ(m->nsensordata, 36);
  EXPECT_EQ(m->ntendon, 12);
  EXPECT_EQ(m->neq, 4);
  int hinges = 0;
  for (int j = 0; j < m->njnt; ++j) hinges += m->jnt_type[j] == mjJNT_HINGE;
  EXPECT_EQ(hinges, 16);
  EXPECT_EQ(m->jnt_type[0], mjJNT_FREE);
  EXPECT_EQ(m->dof_damping[0], 0.0);

  const char* legs[] = {"front_left", "front_right", "back_right", "back_left"};
  std::initializer_list<BodyMass> torso = {{"torso", 67.858}};
  ExpectMasses(m.get(), torso, 107.12);
  for (const char* leg : legs) {
    const std::string l = leg;
    for (const auto& [part, mass] :
         {std::pair{"hip_", 4.285}, {"knee_", 2.922}, {"ankle_", 1.536}, {"toe_", 1.072}}) {
      const int id = mj_name2id(m.get(), mjOBJ_BODY, (part + l).c_str());
      ASSERT_GE(id, 0) << part << l;
      EXPECT_NEAR(m->body_mass[id], mass, kMassRelTol * mass) << part << l;
    }
    for (const auto& [joint, lo, hi] : {std::tuple{"yaw_", -50.0, 50.0},
                                        {"pitch_", -20.0, 60.0},
                                        {"knee_", -60.0, 50.0},
                                        {"ankle_", -45.0, 55.0}}) {
      const int j = Joint(m.get(), (joint + l).c_str());
      ASSERT_GE(j, 0) << joint << l;
      EXPECT_NEAR(m->jnt_range[2 * j], lo * kDeg, 1e-9) << joint << l;
      EXPECT_NEAR(m->jnt_range[2 * j + 1], hi * kDeg, 1e-9) << joint << l;
      EXPECT_EQ(m->dof_damping[m->jnt_dofadr[j]], 30.0);
      EXPECT_EQ(m->dof_armature[m->jnt_dofadr[j]], 0.01);
    }
  }
  // Per leg: yaw on its joint, lift and extend on tendons; servo kp 1000 behind a 0.1 s filter.
  std::vector<ActuatorFigure> figures;
  for (int i = 0; i < m->nu; ++i) {
    EXPECT_EQ(m->actuator_dyntype[i], mjDYN_FILTER);
    EXPECT_EQ(m->actuator_dynprm[mjNDYN * i], 0.1);
    EXPECT_EQ(m->actuator_gainprm[mjNGAIN * i], 1000.0);
    EXPECT_EQ(m->actuator_biastype[i], mjBIAS_AFFINE);
    EXPECT_EQ(m->actuator_biasprm[mjNBIAS * i + 1], -1000.0);
    EXPECT_EQ(m->actuator_trntype[i], i % 3 == 0 ? mjTRN_JOINT : mjTRN_TENDON);
  }
  for (int k = 0; k < 4; ++k) {
    const std::string l = legs[k];
    EXPECT_EQ(mj_id2name(m.get(), mjOBJ_ACTUATOR, 3 * k), "yaw_" + l);
    EXPECT_EQ(mj_id2name(m.get(), mjOBJ_ACTUATOR, 3 * k + 1), "lift_" + l);
    EXPECT_EQ(mj_id2name(m.get(), mjOBJ_ACTUATOR, 3 * k + 2), "extend_" + l);
    EXPECT_EQ(m->actuator_ctrlrange[6 * k + 0], -1.0);
    EXPECT_EQ(m->actuator_ctrlrange[6 * k + 1], 1.0);
    EXPECT_EQ(m->actuator_ctrlrange[6 * k + 2], -1.0);
    EXPECT_EQ(m->actuator_ctrlrange[6 * k + 3], 1.1);
    EXPECT_EQ(m->actuator_ctrlrange[6 * k + 4], -0.8);
    EXPECT_EQ(m->actuator_ctrlrange[6 * k + 5], 0.8);
  }
}

TEST(MujocoModelTest, LoadErrorsNameTheFile) {
  try {
    LoadModelFromXml("broken.xml", "<mujoco><worldbody><body></mujoco>");
    FAIL() << "broken XML loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.xml"), std::string::npos) << e.what();
  }
  try {
    LoadModelFromFile("/nonexistent/dir/model.xml");
    FAIL() << "missing file loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/model.xml"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(LoadBuiltinModel("humanoid.xml"), Error);
}

TEST(MujocoModelTest, MujocoErrorsBecomeExceptions) {
  InstallMujocoHandlers();
  EXPECT_THROW(mju_error("test error"), Error);
  mju_warning("test warning");
  EXPECT_EQ(LastMujocoWarning(), "test warning");
}

}  // namespace
}  // namespace seer
