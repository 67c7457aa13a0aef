// Generated rooms: well-formed and solvable within the step limit, for every task.
#include "seer/envs/sokoban/generator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <deque>
#include <map>
#include <unordered_map>

#include "seer/core/error.h"
#include "seer/envs/sokoban/sokoban.h"
#include "seer/envs/sokoban/solver.h"

namespace seer {
namespace {

constexpr uint8_t kWall = Code(SokobanCell::kWall);
constexpr uint8_t kTarget = Code(SokobanCell::kTarget);
constexpr uint8_t kBoxOnTarget = Code(SokobanCell::kBoxOnTarget);
constexpr uint8_t kBox = Code(SokobanCell::kBox);
constexpr uint8_t kPlayer = Code(SokobanCell::kPlayer);

class GeneratorTest : public ::testing::TestWithParam<SokobanTask> {};

TEST_P(GeneratorTest, RoomsAreWellFormedAndSolvable) {
  const SokobanTask& task = GetParam();
  const int dim = task.dim, k = task.num_boxes, seeds = 500;
  SokobanEnv env(task);
  std::map<int, int> lengths;
  double floor_cells = 0, tries = 0, zero_score = 0, explored = 0;
  for (uint64_t seed = 0; seed < static_cast<uint64_t>(seeds); ++seed) {
    SokobanGenerationStats stats;
    const SokobanRoom room = GenerateRoom(dim, dim, k, seed, &stats);
    floor_cells += stats.floor_cells;
    tries += stats.tries;
    zero_score += stats.zero_score_tries;
    explored += stats.explored_states;
    ASSERT_EQ(room.height, dim);
    ASSERT_EQ(room.width, dim);
    ASSERT_EQ(room.fixed.size(), size_t(dim * dim));
    ASSERT_EQ(room.state.size(), size_t(dim * dim));
    const auto count = [](const std::vector<uint8_t>& v, uint8_t c) {
      return std::count(v.begin(), v.end(), c);
    };
    EXPECT_EQ(count(room.state, kBox), k) << "seed " << seed;
    EXPECT_EQ(count(room.state, kBoxOnTarget), 0) << "seed " << seed;
    EXPECT_EQ(count(room.state, kTarget), k) << "seed " << seed;
    EXPECT_EQ(count(room.fixed, kTarget), k) << "seed " << seed;
    EXPECT_EQ(count(room.state, kPlayer), 1) << "seed " << seed;
    for (int i = 0; i < dim * dim; ++i) {
      const int r = i / dim, c = i % dim;
      if (r == 0 || c == 0 || r == dim - 1 || c == dim - 1) {
        ASSERT_EQ(room.fixed[i], kWall) << "seed " << seed;
        ASSERT_EQ(room.state[i], kWall) << "seed " << seed;
      }
      ASSERT_EQ(room.fixed[i] == kWall, room.state[i] == kWall) << "seed " << seed;
    }

    const auto solved = SolveSokoban(room, task.max_steps);
    ASSERT_TRUE(solved.has_value())
        << "seed " << seed << " not solvable in " << task.max_steps << " steps";
    const std::vector<int64_t>& solution = *solved;
    ++lengths[static_cast<int>(solution.size())];

    // The env starts that episode on the same room, and the solution solves it there.
    env.ResetToEpisode(seed);
    ASSERT_EQ(env.room().state, room.state);
    TimeStep ts;
    for (int64_t a : solution) {
      ASSERT_FALSE(ts.done());
      ts = env.Step(Action::Discrete(a));
    }
    EXPECT_TRUE(ts.terminated && ts.info.success) << "seed " << seed;
  }

  int total = 0, max_len = 0;
  double mean = 0;
  for (auto [len, n] : lengths) {
    total += n;
    mean += double(len) * n;
    max_len = std::max(max_len, len);
  }
  mean /= total;
  std::printf(
      "%s: %d rooms, solution length mean %.2f, min %d, max %d; floor cells mean %.2f; "
      "tries mean %.3f (zero-score %.3f); explored states mean %.0f\n",
      task.name.c_str(), total, mean, lengths.begin()->first, max_len, floor_cells / seeds,
      tries / seeds, zero_score / seeds, explored / seeds);
  std::printf("  length histogram:");
  for (auto [len, n] : lengths) std::printf(" %d:%d", len, n);
  std::printf("\n");
}

TEST_P(GeneratorTest, FixedSeedGivesSameRoomTwice) {
  const SokobanTask& task = GetParam();
  for (uint64_t seed : {uint64_t{7}, uint64_t{123456789}, EvalEpisodeSeed(3)}) {
    const SokobanRoom a = GenerateRoom(task.dim, task.dim, task.num_boxes, seed);
    SokobanGenerator generator;  // buffers of its own: the result must not depend on them
    const SokobanRoom b = generator.Generate(task.dim, task.dim, task.num_boxes, seed);
    EXPECT_EQ(a.fixed, b.fixed);
    EXPECT_EQ(a.state, b.state);
  }
}

INSTANTIATE_TEST_SUITE_P(AllTasks, GeneratorTest, ::testing::ValuesIn(SokobanTasks()),
                         [](const ::testing::TestParamInfo<SokobanTask>& info) {
                           std::string s = info.param.name;
                           std::replace(s.begin(), s.end(), '-', '_');
                           return s;
                         });

TEST(Generator, RejectsImpossibleParameters) {
  EXPECT_THROW(GenerateRoom(2, 5, 1, 0), Error);
  EXPECT_THROW(GenerateRoom(3, 3, 1, 0), Error);
  EXPECT_THROW(GenerateRoom(5, 5, 0, 0), Error);
}

}  // namespace
}  // namespace seer
