// Tests of the CraftEnv port (craft.h): conformance, building each blueprint to its maximum
// return, masks in known configurations, the reward of lifting a placed block, plan
// continuation, the observation encoding, and determinism under the random car order.
#include "seer/envs/craft/craft.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "seer/core/error.h"
#include "seer/envs/registry.h"
#include "seer/envs/testing/conformance.h"

namespace seer {
namespace {

using A = CraftAction;

CraftTask TaskNamed(const std::string& name) {
  for (const CraftTask& t : CraftTasks()) {
    if (t.name == name) return t;
  }
  throw Error("no task " + name);
}

// Plays `text` (env play notation) from a reset; returns the return. Stops at the episode end.
double Play(CraftEnv& env, const std::string& text, TimeStep* last = nullptr) {
  double ret = 0.0;
  TimeStep ts;
  for (int64_t a : ParseCraftActions(text, env)) {
    ts = env.Step(Action::Discrete(a));
    ret += ts.reward;
    if (ts.done()) break;
  }
  if (last != nullptr) *last = ts;
  return ret;
}

// Pads the episode with STOPs to its end; returns the return of those steps.
double PlayToEnd(CraftEnv& env, TimeStep* last) {
  const std::vector<A> stops(env.cars_per_action(), A::kStop);
  double ret = 0.0;
  TimeStep ts;
  do {
    ts = env.Step(Action::Discrete(env.EncodeAction(stops)));
    ret += ts.reward;
  } while (!ts.done());
  *last = ts;
  return ret;
}

// ---- Conformance ----------------------------------------------------------------------------

// Resets are deterministic (fixed blueprints); the seed only draws the car order, which random
// play rarely makes matter (CarOrderIsRandomButDeterminedByTheSeed tests it directly).
const testing::ConformanceOptions kConformance{.episodes = 6, .seed_varies_episodes = false};

TEST(CraftTest, ConformanceStrip) {
  testing::RunConformance([] { return MakeEnv("craft-strip"); }, kConformance);
}
TEST(CraftTest, ConformanceBlock) {
  testing::RunConformance([] { return MakeEnv("craft-block"); }, kConformance);
}
TEST(CraftTest, ConformanceTwoStory) {
  testing::RunConformance([] { return MakeEnv("craft-two-story"); }, kConformance);
}
TEST(CraftTest, ConformanceVariants) {
  for (const char* name :
       {"craft-two-story-continue", "craft-strip-alternate", "craft-block-single"}) {
    SCOPED_TRACE(name);
    testing::RunConformance([name] { return MakeEnv(name); }, kConformance);
  }
}

// ---- Spaces and the observation -------------------------------------------------------------

TEST(CraftTest, SpacesAndEpisodeLength) {
  struct Expect {
    const char* name;
    int64_t obs, actions;
  };
  for (const Expect& e : {Expect{"craft-strip", 117, 225}, Expect{"craft-block", 117, 225},
                          Expect{"craft-two-story", 130, 225},
                          Expect{"craft-two-story-alternate", 130, 15},
                          Expect{"craft-strip-single", 104, 15}}) {
    SCOPED_TRACE(e.name);
    auto env = MakeEnv(e.name);
    EXPECT_EQ(env->spec().observation.size(), e.obs);
    EXPECT_EQ(std::get<Discrete>(env->spec().action).n(), e.actions);
    // max_steps 48: done when the counter before the step exceeds it, i.e. 50 steps.
    EXPECT_EQ(env->spec().max_episode_steps, 50);
  }
}

TEST(CraftTest, InitialObservationOfStrip) {
  CraftEnv env(TaskNamed("craft-strip"));
  const TimeStep ts = env.Reset(1);
  ASSERT_EQ(ts.observation.size, 117);
  const float* o = ts.observation.f32;
  auto row = [&](int r) { return std::vector<float>(o + 13 * r, o + 13 * r + 13); };
  using V = std::vector<float>;
  EXPECT_EQ(row(0), (V{1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0}));  // own car (car 0), yaw 0
  EXPECT_EQ(row(1), row(0));
  EXPECT_EQ(row(2), (V{1, 3, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0}));
  // Blocks in scan order x, y, z: (1,0,1) (1,2,1) (2,1,1) (2,3,1).
  EXPECT_EQ(row(3), (V{1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0}));
  EXPECT_EQ(row(4), (V{1, 2, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0}));
  EXPECT_EQ(row(5), (V{2, 1, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0}));
  EXPECT_EQ(row(6), (V{2, 3, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0}));
  // The flag row and the goal row hold the goal vector.
  EXPECT_EQ(row(7), (V{-1, -2, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0}));
  EXPECT_EQ(row(8), row(7));
}

TEST(CraftTest, EncodingOfAHandSetState) {
  // Two-story with the slope unfolded at (2,2,1) towards -y, a block at (2,3,1), car 1 carrying
  // the other block at (2,3,2) facing -x, car 0 at (0,0,1) facing -y.
  CraftEnv env(TaskNamed("craft-two-story"));
  env.Reset(3);
  std::vector<CraftCell> cells = env.cells();
  auto set = [&](int x, int y, int z, CraftObject t, int yaw = 0) {
    CraftCell c;
    c.type = t;
    c.yaw = static_cast<int8_t>(yaw);
    cells[env.CellIndex(x, y, z)] = c;
  };
  for (int x = 0; x < 4; ++x) {
    for (int y = 0; y < 4; ++y) {
      for (int z = 1; z <= 3; ++z) set(x, y, z, CraftObject::kAir);
    }
  }
  set(2, 2, 1, CraftObject::kUnfoldedSlopeBody, 3);
  set(2, 1, 1, CraftObject::kUnfoldedSlopeFoot, 3);
  set(2, 3, 1, CraftObject::kBlock);
  std::vector<CraftCar> cars(2);
  cars[0].x = 0, cars[0].y = 0, cars[0].z = 1, cars[0].yaw = 3;
  cars[1].x = 2, cars[1].y = 3, cars[1].z = 2, cars[1].yaw = 2;
  cars[1].is_lift = true;
  cars[1].lift_obj.type = CraftObject::kBlock;
  env.SetScene(cells, cars);
  const TimeStep ts = env.Observe();
  ASSERT_EQ(ts.observation.size, 130);
  const std::vector<float> obs(ts.observation.f32, ts.observation.f32 + 130);
  const std::vector<float> expected = {
      0, 0, 1, 1, 0, 0, 0, 0, 0, 0, 1, 1, 0,   // own car: car 0, yaw 3 = (1, 1)
      0, 0, 1, 1, 0, 0, 0, 0, 0, 0, 1, 1, 0,   // car 0
      2, 3, 2, 1, 0, 0, 0, 0, 0, 0, 1, 0, 1,   // car 1, yaw 2 = (1, 0), lifting
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,   // no folded slope
      2, 2, 1, 0, 0, 1, 0, 0, 0, 0, 1, 1, 0,   // unfolded body, yaw 3
      2, 1, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 0,   // unfolded foot, yaw 3
      2, 3, 2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0,   // the carried block first, at its carrier
      2, 3, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0,   // the block on the grid
      -1, -2, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0,  // flag row (the goal vector)
      -1, -2, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0,  // goal row
  };
  EXPECT_EQ(obs, expected);
  // 3 of 4 targets (block (2,3,1), body, foot; the carried block is not in the grid) + 1 for the
  // design block on level 2.
  EXPECT_EQ(env.Diff(), 4);
}

// ---- Building the blueprints ----------------------------------------------------------------

// Joint control (car 0's action, then car 1's, per step), the whole plan per step, 50 steps.
struct Build {
  const char* task;
  const char* actions;
  int max_return;
};
const Build kBuilds[] = {
    // Each car carries the two blocks of its half to x = 3.
    {"craft-strip", "dd LL dd DD aa ss aa LL dd dd DD", 12},
    // Car 0 builds (2,1) and (3,1), car 1 (2,2) and (3,2); the helper adds the rotations.
    {"craft-block", "ws LL dd DD sw dd LL ws DD", 12},
    // Car 0 puts a block at (2,3), reverses into the slope and unfolds it, then waits inside the
    // block; car 1 turns inside its block, carries it up the slope and drops it on the first.
    {"craft-two-story", "da L< wL dd D. s. U. w. .w .w .w .D", 13},
};

TEST(CraftTest, HandWrittenSequencesBuildEachBlueprint) {
  for (const Build& b : kBuilds) {
    SCOPED_TRACE(b.task);
    CraftEnv env(TaskNamed(b.task));
    EXPECT_EQ(env.max_return(), b.max_return);
    env.Reset(11);
    TimeStep ts;
    double ret = Play(env, b.actions, &ts);
    EXPECT_TRUE(env.BlueprintComplete()) << env.ToText();
    EXPECT_FALSE(ts.done());
    EXPECT_FALSE(ts.info.success) << "success is reported at the episode end";
    ret += PlayToEnd(env, &ts);
    EXPECT_EQ(ret, b.max_return) << env.ToText();
    EXPECT_EQ(env.num_env_steps(), 50);
    EXPECT_TRUE(ts.truncated);
    EXPECT_FALSE(ts.terminated);
    EXPECT_TRUE(ts.info.success);
  }
}

TEST(CraftTest, BuildsDoNotDependOnTheCarOrder) {
  // The sequences keep the cars apart, so every seed (car order) gives the maximum return.
  for (const Build& b : kBuilds) {
    for (uint64_t seed = 0; seed < 8; ++seed) {
      CraftEnv env(TaskNamed(b.task));
      env.Reset(seed);
      TimeStep ts;
      const double ret = Play(env, b.actions, &ts) + PlayToEnd(env, &ts);
      EXPECT_EQ(ret, b.max_return) << b.task << " seed " << seed;
    }
  }
}

// The same builds with the cars driven in turns (the experiment's -alternate tasks): a joint step
// "xy" becomes car 0's x, then car 1's y, so each build takes twice its joint steps.
TEST(CraftTest, BuildsWithAlternatingControl) {
  for (const Build& b : kBuilds) {
    const std::string task = std::string(b.task) + "-alternate";
    SCOPED_TRACE(task);
    CraftEnv env(TaskNamed(task));
    env.Reset(3);
    TimeStep ts;
    double ret = Play(env, b.actions, &ts);
    EXPECT_TRUE(env.BlueprintComplete()) << env.ToText();
    ret += PlayToEnd(env, &ts);
    EXPECT_EQ(ret, b.max_return) << env.ToText();
    EXPECT_EQ(env.num_env_steps(), 50);
    EXPECT_TRUE(ts.info.success);
  }
}

// CraftEnv's shipped max_steps 18 (the -short variant): 20-step episodes still hold each build.
TEST(CraftTest, BuildsFitTheShippedEpisodeLength) {
  for (const Build& b : kBuilds) {
    const std::string task = std::string(b.task) + "-short";
    SCOPED_TRACE(task);
    CraftEnv env(TaskNamed(task));
    env.Reset(1);
    TimeStep ts;
    const double ret = Play(env, b.actions, &ts) + PlayToEnd(env, &ts);
    EXPECT_EQ(ret, b.max_return) << env.ToText();
    EXPECT_EQ(env.num_env_steps(), 20);
    EXPECT_TRUE(ts.truncated);
    EXPECT_TRUE(ts.info.success);
  }
}

TEST(CraftTest, LiftingAPlacedBlockCostsOne) {
  CraftEnv env(TaskNamed("craft-strip"));
  env.Reset(0);
  EXPECT_EQ(Play(env, "d. L. d."), 0.0);
  TimeStep ts;
  Play(env, "D.", &ts);
  EXPECT_EQ(ts.reward, 1.0);  // the block reaches (3,1,1)
  Play(env, "L.", &ts);
  EXPECT_TRUE(env.car(0).is_lift);
  EXPECT_EQ(ts.reward, -1.0);  // carried objects are not in the grid
  Play(env, "D.", &ts);
  EXPECT_EQ(ts.reward, 1.0);
}

TEST(CraftTest, CarryingAFoldedSlopeTakesItsGear) {
  CraftEnv env(TaskNamed("craft-two-story"));
  env.Reset(0);
  Play(env, "w. d. d. s. L.");  // car 0 reverses under the slope at (2,2) and lifts it
  ASSERT_TRUE(env.car(0).is_lift);
  EXPECT_EQ(env.car(0).lift_obj.type, CraftObject::kFoldedSlope);
  EXPECT_EQ(env.car(0).lift_obj.yaw, 3);
  EXPECT_EQ(env.cell(2, 2, 1).type, CraftObject::kAir);
  EXPECT_EQ(env.cell(2, 1, 1).type, CraftObject::kAir);  // the gear went with it
  // Carrying, it may not rotate with the block at (1,2,1) beside it.
  EXPECT_FALSE(env.PrimitiveValid(0, A::kRotateLeft));
  // The carried slope is the first folded-slope row, at the car's position.
  const float* o = env.Observe().observation.f32;
  EXPECT_EQ(std::vector<float>(o + 39, o + 52),
            (std::vector<float>{2, 2, 1, 0, 1, 0, 0, 0, 0, 0, 1, 1, 0}));
  // Forward to (2,3) (the gear follows into (2,2)) and drop: the gear reappears behind.
  Play(env, "w. D.");
  EXPECT_EQ(env.cell(2, 3, 1).type, CraftObject::kFoldedSlope);
  EXPECT_EQ(env.cell(2, 2, 1).type, CraftObject::kFoldedSlopeGear);
  EXPECT_EQ(env.cell(2, 2, 1).yaw, 3);
}

// ---- Masks ----------------------------------------------------------------------------------

TEST(CraftTest, NoRotatingUnderAFoldedSlope) {
  CraftEnv env(TaskNamed("craft-two-story"));
  env.Reset(0);
  EXPECT_TRUE(env.PrimitiveValid(0, A::kRotateLeft));
  // Car 0 goes round to (2,3) and reverses into the folded slope at (2,2).
  Play(env, "w. d. d. s.");
  ASSERT_EQ(env.car(0).x, 2);
  ASSERT_EQ(env.car(0).y, 2);
  ASSERT_EQ(env.cell(2, 2, 1).type, CraftObject::kFoldedSlope);
  EXPECT_FALSE(env.PrimitiveValid(0, A::kRotateLeft));
  EXPECT_FALSE(env.PrimitiveValid(0, A::kRotateRight));
  const auto mask = env.ActionMask(0);
  EXPECT_FALSE(mask[static_cast<int>(A::kRotateLeft)]);
  EXPECT_FALSE(mask[static_cast<int>(A::kRotateRight)]);
  EXPECT_TRUE(mask[static_cast<int>(A::kUnfold)]);
  EXPECT_TRUE(mask[static_cast<int>(A::kLift)]);
  // A rotation there is a no-op.
  Play(env, "<.");
  EXPECT_EQ(env.car(0).yaw, 1);
}

TEST(CraftTest, NoClimbingWithoutTheBlockBeyond) {
  CraftEnv env(TaskNamed("craft-two-story"));
  env.Reset(0);
  // Car 0 unfolds the slope and drives on to (3,3); car 1 turns to face the foot at (2,1).
  Play(env, "w< d. d. s. U. w. d.");
  ASSERT_EQ(env.cell(2, 1, 1).type, CraftObject::kUnfoldedSlopeFoot);
  ASSERT_EQ(env.cell(2, 3, 1).type, CraftObject::kAir);
  ASSERT_EQ(env.car(1).yaw, 1);
  EXPECT_FALSE(env.PrimitiveValid(1, A::kMoveForward));
  EXPECT_FALSE(env.ActionMask(1)[static_cast<int>(A::kMoveForward)]);
  Play(env, ".w");
  EXPECT_EQ(env.car(1).y, 0) << "the car climbed with nothing beyond the body";

  // With a block at (2,3,1) the same climb is allowed.
  CraftEnv built(TaskNamed("craft-two-story"));
  built.Reset(0);
  Play(built, "da L< wL dd D. s. U. w.");
  EXPECT_TRUE(built.PrimitiveValid(1, A::kMoveForward));
  Play(built, ".w");
  EXPECT_EQ(built.car(1).moving_over_slope, 1);
}

TEST(CraftTest, DiagonalMovesAreAlwaysMasked) {
  for (const char* name : {"craft-strip", "craft-block", "craft-two-story"}) {
    CraftEnv env(TaskNamed(name));
    env.Reset(5);
    Rng rng(7);
    const int64_t n = std::get<Discrete>(env.spec().action).n();
    for (int t = 0; t < 49; ++t) {
      for (int id = 0; id < env.num_cars(); ++id) {
        const auto mask = env.ActionMask(id);
        for (A d : {A::kMoveForwardLeft, A::kMoveForwardRight, A::kMoveBackLeft,
                    A::kMoveBackRight}) {
          EXPECT_FALSE(env.PrimitiveValid(id, d)) << name << " step " << t;
          EXPECT_FALSE(mask[static_cast<int>(d)]) << name << " step " << t;
        }
      }
      env.Step(Action::Discrete(static_cast<int64_t>(rng.Below(n))));
    }
  }
  // A diagonal move changes nothing.
  CraftEnv env(TaskNamed("craft-strip"));
  env.Reset(0);
  const auto before = env.cells();
  Play(env, "qe zc");
  EXPECT_EQ(env.cells(), before);
  EXPECT_EQ(env.car(0).x, 1);
  EXPECT_EQ(env.car(0).y, 1);
}

TEST(CraftTest, NoEnteringABlockSideways) {
  CraftEnv env(TaskNamed("craft-block"));
  env.Reset(0);
  // Car 0 at (1,0) faces +x; the block at (1,1) is to its side.
  EXPECT_FALSE(env.PrimitiveValid(0, A::kMoveForward));
  // The helper plans a rotation first, so the move itself is offered.
  EXPECT_TRUE(env.ActionMask(0)[static_cast<int>(A::kMoveForward)]);
  EXPECT_TRUE(env.PrimitiveValid(0, A::kMoveRight));
  EXPECT_FALSE(env.PrimitiveValid(0, A::kDrop));
  EXPECT_FALSE(env.PrimitiveValid(0, A::kLift));
}

TEST(CraftTest, TheHelperPlansOnlyWithinItsDepthLimit) {
  // Car 0 of craft-block at (1,0) faces +x: moving +y needs a rotation first (a plan of depth 2),
  // moving +x does not (depth 1).
  for (int depth : {0, 1, 20}) {
    SCOPED_TRACE("search_depth " + std::to_string(depth));
    CraftTask task = TaskNamed("craft-block");
    task.options.search_depth = depth;
    CraftEnv env(task);
    env.Reset(0);
    const auto mask = env.ActionMask(0);
    EXPECT_TRUE(mask[static_cast<int>(A::kMoveRight)]);
    EXPECT_EQ(mask[static_cast<int>(A::kMoveForward)], depth >= 1);
    Play(env, "w.");
    EXPECT_EQ(env.car(0).y, depth >= 1 ? 1 : 0) << env.ToText();
  }
}

TEST(CraftTest, TheLowSidesAreWalls) {
  CraftEnv env(TaskNamed("craft-strip"));
  env.Reset(0);
  const int L = env.blueprint().length, W = env.blueprint().width;
  // Python's negative indices wrap onto the wall row x = L and the wall column y = W.
  EXPECT_EQ(env.cell(-1, 1, 1).type, CraftObject::kWall);
  EXPECT_EQ(&env.cell(-1, 1, 1), &env.cell(L, 1, 1));
  EXPECT_EQ(env.cell(1, -1, 1).type, CraftObject::kWall);
  EXPECT_EQ(&env.cell(1, -1, 1), &env.cell(1, W, 1));
  // Car 0 at (1,1) drives to x = 0, then y = 0; beyond either edge it is stopped.
  Play(env, "a.");
  ASSERT_EQ(env.car(0).x, 0) << env.ToText();
  EXPECT_FALSE(env.ActionMask(0)[static_cast<int>(A::kMoveLeft)]);
  Play(env, "a.");
  EXPECT_EQ(env.car(0).x, 0) << env.ToText();
  Play(env, "s.");
  ASSERT_EQ(env.car(0).y, 0) << env.ToText();
  EXPECT_FALSE(env.ActionMask(0)[static_cast<int>(A::kMoveBack)]);
  Play(env, "s.");
  EXPECT_EQ(env.car(0).y, 0) << env.ToText();
  EXPECT_EQ(env.car(0).x, 0);
}

// ---- Plan continuation ----------------------------------------------------------------------

TEST(CraftTest, PlanContinuationIgnoresTheAgentsActions) {
  // Option (a): car 0 at (1,0) facing +x asks to move +y into the block at (1,1): the plan is a
  // rotation, then the move; the second step runs the move whatever the agent asks.
  CraftEnv env(TaskNamed("craft-block-continue"));
  env.Reset(0);
  Play(env, "w.");
  EXPECT_EQ(env.car(0).x, 1);
  EXPECT_EQ(env.car(0).y, 0);
  EXPECT_NE(env.car(0).yaw, 0);
  EXPECT_EQ(env.car(0).plan.size(), 1u);
  Play(env, "D.");  // ignored: the plan's move runs instead
  EXPECT_EQ(env.car(0).y, 1);
  EXPECT_FALSE(env.car(0).is_lift);
  EXPECT_TRUE(env.car(0).plan.empty());
  Play(env, "L.");  // the plan has ended: the agent's action runs
  EXPECT_TRUE(env.car(0).is_lift);

  // Option (b) runs the whole plan in the first step.
  CraftEnv whole(TaskNamed("craft-block"));
  whole.Reset(0);
  Play(whole, "w.");
  EXPECT_EQ(whole.car(0).y, 1);
  EXPECT_TRUE(whole.car(0).plan.empty());
}

TEST(CraftTest, PlanContinuationIsPartOfTheState) {
  CraftEnv env(TaskNamed("craft-block-continue"));
  env.Reset(0);
  Play(env, "w.");
  const EnvState state = env.State();
  CraftEnv other(TaskNamed("craft-block-continue"));
  other.Restore(state);
  EXPECT_EQ(other.car(0).plan, env.car(0).plan);
  Play(other, "..");
  EXPECT_EQ(other.car(0).y, 1);
}

// ---- Control variants -----------------------------------------------------------------------

TEST(CraftTest, AlternatingControlDrivesOneCarPerStep) {
  CraftEnv env(TaskNamed("craft-strip-alternate"));
  const TimeStep first = env.Reset(0);
  EXPECT_EQ(first.observation.f32[1], 1.0f);  // own row: car 0 at (1,1)
  Play(env, "d");                              // car 0 enters the block at (2,1)
  EXPECT_EQ(env.car(0).x, 2);
  EXPECT_EQ(env.turn(), 1);
  const TimeStep ts = env.Observe();
  EXPECT_EQ(ts.observation.f32[1], 3.0f);  // own row: car 1 at (1,3), whose turn it is
  Play(env, "d");
  EXPECT_EQ(env.car(1).x, 2);
  EXPECT_EQ(env.car(0).x, 2);
}

TEST(CraftTest, SingleCarBuildsTheStrip) {
  CraftEnv env(TaskNamed("craft-strip-single"));
  env.Reset(0);
  EXPECT_EQ(env.num_cars(), 1);
  TimeStep ts;
  double ret = Play(env, "dLdD asaLddD awwaLddD awLdD", &ts);
  EXPECT_TRUE(env.BlueprintComplete()) << env.ToText();
  ret += PlayToEnd(env, &ts);
  EXPECT_EQ(ret, 12.0);
}

// ---- Determinism under the random car order -------------------------------------------------

// Both cars of craft-strip try to reach (1,2): whoever acts first gets there, the other's plan
// finds no path and it stays.
int FirstToArrive(uint64_t seed, int episode) {
  CraftEnv env(TaskNamed("craft-strip"));
  env.Seed(seed);
  for (int e = 0; e <= episode; ++e) env.Reset();
  Play(env, "ws");
  if (env.car(0).y == 2) return 0;
  if (env.car(1).y == 2) return 1;
  return -1;
}

TEST(CraftTest, CarOrderIsRandomButDeterminedByTheSeed) {
  std::set<int> winners;
  for (int e = 0; e < 16; ++e) {
    const int w = FirstToArrive(42, e);
    EXPECT_GE(w, 0);
    EXPECT_EQ(FirstToArrive(42, e), w) << "same seed, different outcome";
    winners.insert(w);
  }
  EXPECT_EQ(winners.size(), 2u) << "the car order never changed over 16 episodes";

  // Same seed: the same orders step by step.
  CraftEnv a(TaskNamed("craft-two-story")), b(TaskNamed("craft-two-story"));
  a.Reset(9);
  b.Reset(9);
  std::set<std::vector<int>> orders;
  for (int t = 0; t < 30; ++t) {
    a.Step(Action::Discrete(t % 225));
    b.Step(Action::Discrete(t % 225));
    EXPECT_EQ(a.last_order(), b.last_order());
    orders.insert(a.last_order());
  }
  EXPECT_EQ(orders.size(), 2u);
}

// ---- Notation and blueprints ----------------------------------------------------------------

TEST(CraftTest, ActionNotation) {
  CraftEnv env(TaskNamed("craft-strip"));
  const auto actions = ParseCraftActions("wL >.", env);
  ASSERT_EQ(actions.size(), 2u);
  EXPECT_EQ(actions[0], 6 * 15 + 0);
  EXPECT_EQ(actions[1], 5 * 15 + 10);
  EXPECT_THROW(ParseCraftActions("w", env), Error);  // joint control needs pairs
  try {
    ParseCraftActions("wx", env);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'x' at position 2"), std::string::npos) << e.what();
  }
  CraftEnv single(TaskNamed("craft-strip-single"));
  EXPECT_EQ(ParseCraftActions("w a", single), (std::vector<int64_t>{6, 8}));
}

TEST(CraftTest, TextAndRender) {
  CraftEnv env(TaskNamed("craft-two-story"));
  env.Reset(0);
  const std::string text = env.ToText();
  EXPECT_NE(text.find("S.."), std::string::npos) << text;  // the folded slope at (2,2)
  EXPECT_NE(text.find("car 1 at (2, 0, 1) yaw 0"), std::string::npos) << text;
  EXPECT_NE(text.find("diff 1 of 13"), std::string::npos) << text;
  const Image image = env.Render(64, 64);
  EXPECT_EQ(image.rgb.size(), 64u * 64u * 3u);
}

// The top view shows heights, the cars' headings and what a car carries.
TEST(CraftTest, RenderShowsHeightsHeadingsAndLoads) {
  CraftEnv env(TaskNamed("craft-strip"));
  env.Reset(0);
  const int L = env.blueprint().length, W = env.blueprint().width;
  constexpr int kCell = 40;
  auto render = [&] { return env.Render(kCell * L, kCell * W); };
  // The pixel at offset (du, dv) cell units from the centre of cell (x, y), north up.
  auto pixel = [&](const Image& im, int x, int y, double du = 0.0, double dv = 0.0) {
    const int px = static_cast<int>((x + 0.5 + du) * kCell);
    const int py = static_cast<int>((W - (y + 0.5 + dv)) * kCell);
    const uint8_t* p = im.pixel(px, py);
    return std::vector<int>{p[0], p[1], p[2]};
  };
  const std::vector<CraftCell> cells = env.cells();
  std::vector<CraftCar> cars = {env.car(0), env.car(1)};
  // Heights: the block at (1,0) moved to (0,0), the one at (1,2) stacked on (2,1)'s; (2,2) bare.
  const CraftCell block = cells[env.CellIndex(1, 0, 1)];
  ASSERT_EQ(block.type, CraftObject::kBlock);
  std::vector<CraftCell> stacked = cells;
  std::swap(stacked[env.CellIndex(1, 0, 1)], stacked[env.CellIndex(0, 0, 1)]);
  std::swap(stacked[env.CellIndex(1, 2, 1)], stacked[env.CellIndex(2, 1, 2)]);
  env.SetScene(stacked, cars);
  const Image heights = render();
  EXPECT_NE(pixel(heights, 0, 0), pixel(heights, 2, 2)) << "a block looks like the ground";
  EXPECT_NE(pixel(heights, 0, 0), pixel(heights, 2, 1)) << "two levels look like one";

  // Headings: car 0 drawn in each of its four yaws gives four different pictures of its cell,
  // differing outside the car's disc (the heading bar), and the same elsewhere.
  std::set<std::vector<int>> bars;
  for (int yaw = 0; yaw < 4; ++yaw) {
    cars[0].yaw = yaw;
    env.SetScene(cells, cars);
    const Image im = render();
    std::vector<int> ring;
    for (double a : {0.0, 1.5707963, 3.1415927, 4.712389}) {
      const std::vector<int> p =
          pixel(im, cars[0].x, cars[0].y, 0.38 * std::cos(a), 0.38 * std::sin(a));
      ring.insert(ring.end(), p.begin(), p.end());
    }
    bars.insert(ring);
    EXPECT_EQ(pixel(im, 2, 2), pixel(heights, 2, 2));
  }
  EXPECT_EQ(bars.size(), 4u) << "the heading does not show";

  // A load: the block of (1,0), carried, shows at the car's centre.
  cars[0].yaw = 0;
  std::vector<CraftCell> lifted = cells;
  lifted[env.CellIndex(1, 0, 1)] = CraftCell{};
  env.SetScene(lifted, cars);
  const std::vector<int> empty = pixel(render(), cars[0].x, cars[0].y);
  cars[0].is_lift = true;
  cars[0].lift_obj = block;
  env.SetScene(lifted, cars);
  EXPECT_NE(pixel(render(), cars[0].x, cars[0].y), empty) << "the load does not show";
}

TEST(CraftTest, MalformedBlueprintsNameTheFileAndLine) {
  auto message = [](const std::string& text) {
    try {
      ParseCraftBlueprint("bad.txt", text);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("area 4 4 3\nblock 1 x 1\n").find("bad.txt line 2: 'x' is not an integer"),
            std::string::npos);
  EXPECT_NE(message("area 4 4 3\n\nblok 1 1 1\n").find("bad.txt line 3: unknown keyword 'blok'"),
            std::string::npos);
  EXPECT_NE(message("area 4 4 3\nblock 9 0 1\n").find("bad.txt line 2"), std::string::npos);
  EXPECT_NE(message("area 4 4 3\nblock_num 1\nslope_num 0\ngoal 0 0 1\ndesign block 1 1 1\n")
                .find("bad.txt: places 0 blocks"),
            std::string::npos);
  EXPECT_EQ(LoadCraftBlueprint("strip_shaped.txt").blocks.size(), 4u);
  EXPECT_THROW(LoadCraftBlueprint("nope.txt"), Error);
}

}  // namespace
}  // namespace seer
