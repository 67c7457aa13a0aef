// Rules of the Sokoban env on hand-drawn levels, text notation, observation, state.
#include "seer/envs/sokoban/sokoban.h"

#include <gtest/gtest.h>

#include <string>

#include "seer/core/error.h"

namespace seer {
namespace {

// The task `sokoban-push-{dim}x{dim}-{boxes}`.
SokobanTask Task(int dim, int boxes) {
  for (const SokobanTask& t : SokobanTasks()) {
    if (t.dim == dim && t.num_boxes == boxes) return t;
  }
  throw Error("no such task");
}

TimeStep Do(SokobanEnv& env, SokobanAction a) {
  return env.Step(Action::Discrete(static_cast<int64_t>(a)));
}

std::string ErrorMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SokobanTasks, NamesAndOrder) {
  const auto& tasks = SokobanTasks();
  ASSERT_EQ(tasks.size(), 6u);
  const char* names[] = {"sokoban-push-5x5-1", "sokoban-push-5x5-2", "sokoban-push-6x6-1",
                         "sokoban-push-6x6-2", "sokoban-push-7x7-1", "sokoban-push-7x7-2"};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(tasks[i].name, names[i]);
    EXPECT_EQ(tasks[i].max_steps, 120);
  }
  EXPECT_EQ(tasks[0].description, "Sokoban 5x5, 1 box, 120 steps (gym-sokoban Push-5x5-1)");
  EXPECT_EQ(tasks[5].description, "Sokoban 7x7, 2 boxes, 120 steps (gym-sokoban Push-7x7-2)");
}

TEST(SokobanEnv, Spec) {
  SokobanEnv env(Task(6, 2));
  EXPECT_EQ(env.spec().name, "sokoban-push-6x6-2");
  EXPECT_EQ(env.spec().observation.shape(), (std::vector<int64_t>{6, 6, 3}));
  EXPECT_EQ(env.spec().observation.dtype(), DType::kUint8);
  EXPECT_EQ(std::get<Discrete>(env.spec().action).n(), 8);
  EXPECT_EQ(env.spec().max_episode_steps, 120);
}

TEST(SokobanRules, PushBlockedByWall) {
  SokobanEnv env(Task(5, 1));
  const std::string level = "#####\n#@$##\n#  .#\n#   #\n#####\n";
  env.LoadLevel(level);
  const TimeStep ts = Do(env, SokobanAction::kPushRight);
  EXPECT_DOUBLE_EQ(ts.reward, -0.1);
  EXPECT_FALSE(ts.done());
  EXPECT_EQ(env.ToText(), level);
  EXPECT_EQ(env.num_env_steps(), 1);
}

TEST(SokobanRules, PushBlockedByBoxBehindBox) {
  SokobanEnv env(Task(5, 2));
  const std::string level = "#####\n#@$$#\n#  .#\n#  .#\n#####\n";
  env.LoadLevel(level);
  EXPECT_DOUBLE_EQ(Do(env, SokobanAction::kPushRight).reward, -0.1);
  EXPECT_EQ(env.ToText(), level);
}

TEST(SokobanRules, PushWithoutBoxActsAsMove) {
  SokobanEnv pushed(Task(5, 1)), moved(Task(5, 1));
  const std::string level = "#####\n#@ $#\n#  .#\n#   #\n#####\n";
  pushed.LoadLevel(level);
  moved.LoadLevel(level);
  const TimeStep a = Do(pushed, SokobanAction::kPushDown);
  const TimeStep b = Do(moved, SokobanAction::kMoveDown);
  EXPECT_EQ(pushed.ToText(), "#####\n#  $#\n#@ .#\n#   #\n#####\n");
  EXPECT_EQ(pushed.ToText(), moved.ToText());
  EXPECT_EQ(a.reward, b.reward);
  EXPECT_TRUE(
      std::equal(a.observation.u8, a.observation.u8 + a.observation.size, b.observation.u8));
  // A push into a wall with nothing in front does nothing.
  Do(pushed, SokobanAction::kPushLeft);
  EXPECT_EQ(pushed.ToText(), moved.ToText());
}

TEST(SokobanRules, MoveNeverPushes) {
  SokobanEnv env(Task(5, 1));
  const std::string level = "#####\n#@$ #\n#  .#\n#   #\n#####\n";
  env.LoadLevel(level);
  EXPECT_DOUBLE_EQ(Do(env, SokobanAction::kMoveRight).reward, -0.1);
  EXPECT_EQ(env.ToText(), level);
  Do(env, SokobanAction::kPushRight);
  EXPECT_EQ(env.ToText(), "#####\n# @$#\n#  .#\n#   #\n#####\n");
}

TEST(SokobanRules, PushOntoAndOffTarget) {
  SokobanEnv env(Task(7, 2));
  env.LoadLevel(
      "#######\n"
      "#@$. ##\n"
      "#     #\n"
      "#     #\n"
      "#  $. #\n"
      "#     #\n"
      "#######\n");
  TimeStep ts = Do(env, SokobanAction::kPushRight);
  EXPECT_NEAR(ts.reward, 0.9, 1e-12);
  EXPECT_FALSE(ts.done());
  EXPECT_EQ(env.boxes_on_target(), 1);
  ts = Do(env, SokobanAction::kPushRight);
  EXPECT_NEAR(ts.reward, -1.1, 1e-12);
  EXPECT_EQ(env.boxes_on_target(), 0);
  // The player now stands on the target.
  EXPECT_EQ(env.ToText().substr(8, 8), "#  +$##\n");
}

TEST(SokobanRules, SolveBonusAndTermination) {
  SokobanEnv env(Task(5, 1));
  env.LoadLevel("#####\n#@$.#\n#   #\n#   #\n#####\n");
  const TimeStep ts = Do(env, SokobanAction::kPushRight);
  EXPECT_NEAR(ts.reward, 10.9, 1e-12);
  EXPECT_TRUE(ts.terminated);
  EXPECT_FALSE(ts.truncated);
  EXPECT_TRUE(ts.info.success);
  EXPECT_EQ(env.ToText(), "#####\n# @*#\n#   #\n#   #\n#####\n");
  const std::string message = ErrorMessage([&] { Do(env, SokobanAction::kMoveLeft); });
  EXPECT_NE(message.find("after the episode ended (terminated at step 1)"), std::string::npos)
      << message;
}

TEST(SokobanRules, SolveTwoBoxesWithLurd) {
  SokobanEnv env(Task(7, 2));
  env.LoadLevel(
      "#######\n"
      "#@$. ##\n"
      "#     #\n"
      "#     #\n"
      "#  $. #\n"
      "#     #\n"
      "#######\n");
  double total = 0.0;
  TimeStep ts;
  for (int64_t a : SokobanEnv::ParseLurd("R ddd R")) {
    ts = env.Step(Action::Discrete(a));
    total += ts.reward;
  }
  EXPECT_TRUE(ts.terminated);
  EXPECT_NEAR(ts.reward, 10.9, 1e-12);
  EXPECT_NEAR(total, 0.9 - 0.1 * 3 + 10.9, 1e-9);
}

TEST(SokobanRules, TruncationAtMaxSteps) {
  SokobanEnv env(Task(5, 1));
  env.LoadLevel("#####\n#@$.#\n#   #\n#   #\n#####\n");
  for (int i = 1; i < 120; ++i) {
    const TimeStep ts = Do(env, SokobanAction::kMoveUp);
    ASSERT_FALSE(ts.done()) << "step " << i;
  }
  const TimeStep last = Do(env, SokobanAction::kMoveUp);
  EXPECT_TRUE(last.truncated);
  EXPECT_FALSE(last.terminated);
  EXPECT_FALSE(last.info.success);
  EXPECT_DOUBLE_EQ(last.reward, -0.1);
  EXPECT_EQ(env.num_env_steps(), 120);
  EXPECT_THROW(Do(env, SokobanAction::kMoveUp), Error);
}

TEST(SokobanEnv, InvalidActionAndStepBeforeReset) {
  SokobanEnv env(Task(5, 1));
  EXPECT_NE(ErrorMessage([&] { env.Step(Action::Discrete(0)); }).find("before Reset"),
            std::string::npos);
  env.Reset(3);
  const std::string message = ErrorMessage([&] { env.Step(Action::Discrete(8)); });
  EXPECT_NE(message.find("invalid action 8"), std::string::npos) << message;
  EXPECT_NE(message.find("0..7"), std::string::npos) << message;
  EXPECT_THROW(env.Step(Action::Discrete(-1)), Error);
  EXPECT_EQ(env.num_env_steps(), 0);
}

TEST(SokobanText, RoundTripWithLoadLevel) {
  for (const SokobanTask& task : SokobanTasks()) {
    SokobanEnv a(task), b(task);
    for (uint64_t seed = 0; seed < 20; ++seed) {
      const TimeStep ta = a.ResetToEpisode(seed);
      const std::string text = a.ToText();
      const TimeStep tb = b.LoadLevel(text);
      EXPECT_EQ(b.ToText(), text);
      EXPECT_EQ(a.room().fixed, b.room().fixed);
      EXPECT_EQ(a.room().state, b.room().state);
      EXPECT_TRUE(std::equal(ta.observation.u8, ta.observation.u8 + ta.observation.size,
                             tb.observation.u8));
    }
  }
}

TEST(SokobanText, LoadLevelErrors) {
  SokobanEnv env(Task(5, 1));
  std::string message = ErrorMessage([&] { env.LoadLevel("#####\n#@$x#\n#  .#\n#   #\n#####\n"); });
  EXPECT_NE(message.find("line 2, column 4: invalid character 'x'"), std::string::npos) << message;
  message = ErrorMessage([&] { env.LoadLevel("#####\n#@$.#\n#   #\n#####\n"); });
  EXPECT_NE(message.find("4 rows, the task needs 5"), std::string::npos) << message;
  message = ErrorMessage([&] { env.LoadLevel("#####\n#@$.#\n#  #\n#   #\n#####\n"); });
  EXPECT_NE(message.find("line 3 has 4 columns"), std::string::npos) << message;
  message = ErrorMessage([&] { env.LoadLevel("#####\n#@$.#\n#$ .#\n#   #\n#####\n"); });
  EXPECT_NE(message.find("2 boxes and 2 targets, the task needs 1"), std::string::npos) << message;
  message = ErrorMessage([&] { env.LoadLevel("#####\n#@$.#\n#@  #\n#   #\n#####\n"); });
  EXPECT_NE(message.find("exactly one player, it has 2"), std::string::npos) << message;
}

TEST(SokobanText, ParseLurd) {
  using A = SokobanAction;
  const auto actions = SokobanEnv::ParseLurd("uDl R\n\tdLrU");
  const std::vector<A> expected = {A::kMoveUp,   A::kPushDown, A::kMoveLeft,  A::kPushRight,
                                   A::kMoveDown, A::kPushLeft, A::kMoveRight, A::kPushUp};
  ASSERT_EQ(actions.size(), expected.size());
  for (size_t i = 0; i < actions.size(); ++i)
    EXPECT_EQ(actions[i], static_cast<int64_t>(expected[i]));
  EXPECT_TRUE(SokobanEnv::ParseLurd("").empty());
  EXPECT_EQ(ErrorMessage([] { SokobanEnv::ParseLurd("ul x"); }),
            "LURD moves: invalid character 'x' at position 4 (expected l, u, r, d to move, "
            "L, U, R, D to push)");
}

TEST(SokobanObservation, ColoursMatchReference) {
  struct Expected {
    int row, col;
    uint8_t rgb[3];
  };
  SokobanEnv env(Task(5, 2));
  const TimeStep ts = env.LoadLevel("#####\n#@$.#\n# * #\n#   #\n#####\n");
  const Expected cells[] = {{0, 0, {0, 0, 0}},      {1, 1, {160, 212, 56}},
                            {1, 2, {142, 121, 56}}, {1, 3, {254, 126, 125}},
                            {2, 2, {254, 95, 56}},  {2, 1, {243, 248, 238}}};
  for (const Expected& e : cells) {
    const uint8_t* px = ts.observation.u8 + (e.row * 5 + e.col) * 3;
    for (int c = 0; c < 3; ++c) EXPECT_EQ(px[c], e.rgb[c]) << e.row << "," << e.col;
  }
  // The observation decodes to byte / 255.
  EXPECT_FLOAT_EQ(ts.observation.At(env.spec().observation, (1 * 5 + 1) * 3), 160.0f / 255.0f);

  // Player on a target.
  const TimeStep on = env.LoadLevel("#####\n#+$ #\n# * #\n#   #\n#####\n");
  const uint8_t* px = on.observation.u8 + (1 * 5 + 1) * 3;
  EXPECT_EQ(px[0], 219);
  EXPECT_EQ(px[1], 212);
  EXPECT_EQ(px[2], 56);

  // Render scales by nearest neighbour: 10x10 shows each cell as 2x2 pixels.
  const Image image = env.Render(10, 10);
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 10; ++x) {
      const uint8_t* cell = on.observation.u8 + ((y / 2) * 5 + x / 2) * 3;
      ASSERT_TRUE(std::equal(cell, cell + 3, image.pixel(x, y))) << x << "," << y;
    }
  }
  EXPECT_THROW(env.Render(0, 5), Error);
}

TEST(SokobanGeneration, SameSeedSameRoom) {
  SokobanEnv a(Task(7, 2)), b(Task(7, 2));
  for (uint64_t seed : {uint64_t{0}, uint64_t{1}, uint64_t{99}, EvalEpisodeSeed(5)}) {
    a.ResetToEpisode(seed);
    b.ResetToEpisode(seed);
    EXPECT_EQ(a.ToText(), b.ToText());
    const SokobanRoom room = GenerateRoom(7, 7, 2, seed);
    EXPECT_EQ(room.state, a.room().state);
    EXPECT_EQ(room.fixed, a.room().fixed);
  }
  a.ResetToEpisode(1);
  b.ResetToEpisode(2);
  EXPECT_NE(a.ToText(), b.ToText());
}

TEST(SokobanState, RestoreRoundTripAndRejectsBadCells) {
  SokobanEnv env(Task(7, 2));
  env.LoadLevel(
      "#######\n"
      "#@$. ##\n"
      "#     #\n"
      "#     #\n"
      "#  $. #\n"
      "#     #\n"
      "#######\n");
  Do(env, SokobanAction::kPushRight);
  const EnvState saved = env.State();
  const std::string text = env.ToText();
  Do(env, SokobanAction::kPushRight);
  Do(env, SokobanAction::kMoveDown);
  EXPECT_NE(env.ToText(), text);

  const TimeStep ts = env.Restore(saved);
  EXPECT_EQ(env.ToText(), text);
  EXPECT_EQ(env.num_env_steps(), 1);
  EXPECT_EQ(env.boxes_on_target(), 1);
  EXPECT_EQ(ts.reward, 0.0);
  EXPECT_FALSE(ts.done());
  EXPECT_NEAR(Do(env, SokobanAction::kPushRight).reward, -1.1, 1e-12);

  // Overwrite the player's cell in the serialized state with a wall: rejected, env unchanged.
  env.Restore(saved);
  EnvState bad = saved;
  const size_t inner = 8 + env.spec().name.size() + sizeof(Rng::State) + 8 + 8;
  const size_t state_cells = inner + 12 + 8 + 49 + 8;
  const int player = 1 * 7 + 2;
  ASSERT_EQ(bad[state_cells + player], 5);
  bad[state_cells + player] = 0;
  EXPECT_THROW(env.Restore(bad), Error);
  EXPECT_EQ(env.ToText(), text);
  EXPECT_EQ(env.num_env_steps(), 1);
}

}  // namespace
}  // namespace seer
