// CraftEnv's goal-conditioned building tasks (Tencent-RoboticsX/CraftEnv, GoalEnv): strip-shaped,
// block-shaped and simple two-story, on a 4x4x3 area with 2 smartcars.
//
// A port of CraftEnv's discrete grid logic from the facts in
// ../shared/reference/environments.md §5 and CraftEnv's public code (facts only):
//  * the grid of (L+1)x(W+1)x(H+1) cells, ground at z = 0, wall on the high row/column at every
//    level; negative indices wrap onto that wall as Python's do (§5.1);
//  * the 15 actions with their masks and effects (§5.2-5.3), diagonal moves always masked;
//  * the action helper: a move becomes an A* plan (moves + rotations, depth 20) to the adjacent
//    cell (§5.3), with Python heapq's tie-breaking;
//  * the cars run in a random order every step, drawn from the episode seed (§5.3);
//  * the observation of 13-vectors per object, 117 (strip, block) or 130 (two-story) (§5.5);
//  * GoalEnv's difference reward, maximum return 12 / 12 / 13 (§5.6); no success termination;
//    an episode lasts max_steps + 2 steps (§5.7).
// What seer adds (docs/envs/craftenv.md): how one agent controls the two cars (CraftControl), and
// whether a plan continues over later steps (CraftPlan).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "seer/core/env.h"
#include "seer/envs/craft/blueprint.h"

namespace seer {

// CraftEnv's ActionEnum. Moves are in world axes: forward +y, back -y, left -x, right +x.
enum class CraftAction : int8_t {
  kLift = 0,
  kDrop,
  kFold,
  kUnfold,
  kRotateLeft,   // yaw + 1
  kRotateRight,  // yaw - 1
  kMoveForward,
  kMoveBack,
  kMoveLeft,
  kMoveRight,
  kStop,
  kMoveForwardLeft,
  kMoveForwardRight,
  kMoveBackLeft,
  kMoveBackRight,
};
inline constexpr int kCraftNumActions = 15;

// CraftEnv's ObjType (without Undefined).
enum class CraftObject : uint8_t {
  kAir = 0,
  kGround,
  kWall,
  kBlock,
  kFlag,
  kFoldedSlope,
  kFoldedSlopeGear,
  kUnfoldedSlopeBody,
  kUnfoldedSlopeFoot,
};

// How the agent's single Discrete action drives the cars (docs/envs/craftenv.md).
enum class CraftControl : uint8_t {
  kJoint,      // one action per step for every car: a = 15 * a_car0 + a_car1 (225 actions)
  kAlternate,  // 15 actions; step t drives car t mod 2, the other car STOPs
  kSingle,     // 15 actions, the blueprint's first car only (the others removed)
};

// What happens to the rest of an A* plan (docs/envs/craftenv.md).
enum class CraftPlan : uint8_t {
  kWholePlan,  // (b) the whole plan runs within the env step (Markov; seer's default)
  kContinue,   // (a) CraftEnv's: one primitive per step, the agent's actions ignored meanwhile
};

struct CraftOptions {
  CraftControl control = CraftControl::kJoint;
  CraftPlan plan = CraftPlan::kWholePlan;
  int max_steps = 48;     // CraftEnv's max_steps; episodes last max_steps + 2 steps
  int search_depth = 20;  // A* depth limit (the task config's search_depth)
};

struct CraftTask {
  std::string name;
  std::string description;
  std::string blueprint;  // embedded file name
  CraftOptions options;
};

// The registered tasks, in `seer env list` order: craft-strip, craft-block, craft-two-story with
// seer's defaults, then their variants (-continue, -alternate, -single).
const std::vector<CraftTask>& CraftTasks();

// One grid cell: the object in it and CraftEnv's per-object attributes.
struct CraftCell {
  CraftObject type = CraftObject::kAir;
  int8_t yaw = 0;          // slopes, gears
  int8_t obj_on_it = -1;   // -1 nothing, -2 something, >= 0 the id of a smartcar on it
  bool near_unfold_slope_body = false;
  bool near_below_unfold_slope_foot = false;
  bool operator==(const CraftCell&) const = default;
};

struct CraftCar {
  int x = 0, y = 0, z = 1, yaw = 0;
  bool is_lift = false;
  CraftCell lift_obj;           // the carried object, when is_lift
  int moving_over_slope = 0;    // 0 free, 1 on a foot, 2 on a body
  std::vector<CraftAction> plan;  // primitives still to run (front first), option (a)
  bool operator==(const CraftCar&) const = default;
};

class CraftEnv : public Env {
 public:
  explicit CraftEnv(CraftTask task);

  const EnvSpec& spec() const override { return spec_; }
  TimeStep Step(const Action& action) override;
  Image Render(int width, int height) const override;

  // A top view as text, then one line per car and the design targets (docs/envs/craftenv.md).
  std::string ToText() const;

  // CraftEnv's exposed mask of car `id` (get_action_mask): the primitive mask with moves 6..9
  // true whenever the planner finds a path there. Not part of the observation.
  std::array<bool, kCraftNumActions> ActionMask(int id) const;
  // Whether primitive `a` is valid for car `id` now (calc_mask).
  bool PrimitiveValid(int id, CraftAction a) const;

  // The cars' order in the last step (ids, first to act first).
  const std::vector<int>& last_order() const { return order_; }
  int num_cars() const { return static_cast<int>(cars_.size()); }
  const CraftCar& car(int id) const { return cars_[id]; }
  // The cell at (x, y, z), negative indices wrapping as in Python.
  const CraftCell& cell(int x, int y, int z) const;
  // GoalEnv's diff of the current grid; the return so far equals it.
  int Diff() const;
  bool BlueprintComplete() const;
  int max_return() const;
  int num_env_steps() const { return steps_; }
  const CraftTask& task() const { return task_; }
  const CraftBlueprint& blueprint() const { return blueprint_; }
  // The car whose action the next step applies (kAlternate), else 0.
  int turn() const { return turn_; }

  // Tests: replace the scene by a hand-set one (episode restarted at step 0, plans dropped).
  void SetScene(const std::vector<CraftCell>& cells, const std::vector<CraftCar>& cars);
  const std::vector<CraftCell>& cells() const { return grid_; }
  // Index of cell (x, y, z), 0 <= x <= L, 0 <= y <= W, 0 <= z <= H, in cells().
  size_t CellIndex(int x, int y, int z) const {
    return (static_cast<size_t>(x) * ny_ + y) * nz_ + z;
  }
  // Encodes the current state into the observation buffer again (after SetScene).
  TimeStep Observe() const { return MakeTimeStep(0.0); }

  // The env action of per-car actions under this task's control (joint: one per car).
  int64_t EncodeAction(std::span<const CraftAction> per_car) const;
  int cars_per_action() const;

 protected:
  TimeStep DoReset(uint64_t episode_seed) override;
  std::vector<uint8_t> DoState() const override;
  TimeStep DoRestore(std::span<const uint8_t> state) override;

 private:
  struct Pose;  // a car's pose as the mask and the planner see it
  Pose PoseOf(int id) const;
  CraftCell& At(int x, int y, int z);
  bool MoveMask(const Pose& p, int id, int dx, int dy) const;
  bool RotateMask(const Pose& p, int id, int dir) const;
  bool Valid(const Pose& p, int id, CraftAction a) const;
  // The A* plan from the car's pose to (gx, gy, gz); empty when none within the depth.
  std::vector<CraftAction> PlanTo(int id, int gx, int gy, int gz) const;
  std::array<int, 3> GoalOf(int id, CraftAction a) const;
  void Apply(int id, CraftAction a);
  void SetObjConfig(const CraftCar& car, bool state);
  void CarStep(int id, CraftAction a);
  void ContinuePlan(int id);
  void BuildScene();
  void Encode();
  TimeStep MakeTimeStep(double reward) const;

  CraftTask task_;
  CraftBlueprint blueprint_;
  EnvSpec spec_;
  int nx_ = 0, ny_ = 0, nz_ = 0;  // grid sizes (L+1, W+1, H+1)
  std::vector<CraftCell> grid_;
  std::vector<CraftCar> cars_;
  std::vector<int> order_;
  Rng order_rng_{0};  // the car order, seeded by the episode seed
  int steps_ = 0;
  int last_diff_ = 0;
  int turn_ = 0;
  bool started_ = false;
  bool truncated_ = false;
  std::vector<float> obs_;
};

// `seer env play` notation: one character per car action, whitespace ignored; under the joint
// control each step takes one character per car (car 0 first). w s a d: move forward (+y) / back
// (-y) / left (-x) / right (+x); q e z c: the diagonals forward-left, forward-right, back-left,
// back-right; L lift, D drop, F fold, U unfold, < rotate left (yaw + 1), > rotate right, . stop.
// Returns env actions for `env`'s control; throws seer::Error naming the bad character.
std::vector<int64_t> ParseCraftActions(std::string_view text, const CraftEnv& env);
// The per-car actions of the notation (one per character).
std::vector<CraftAction> ParseCraftCarActions(std::string_view text);

}  // namespace seer
