// Runs the conformance suite over every registered task.
#include "seer/envs/testing/conformance.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "seer/envs/registry.h"

namespace seer::testing {
namespace {

class ConformanceTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ConformanceTest, PassesSuite) {
  const std::string name = GetParam();
  // CraftEnv's resets are fixed blueprints: the seed only draws the car order, which random play
  // rarely makes visible (craft_test.cc checks the order's determinism directly).
  const bool seeded = !name.starts_with("craft-");
  RunConformance([&name] { return MakeEnv(name); },
                 ConformanceOptions{.episodes = 20, .seed_varies_episodes = seeded});
}

TEST_P(ConformanceTest, SpecNameMatchesTask) {
  EXPECT_EQ(MakeEnv(GetParam())->spec().name, GetParam());
}

INSTANTIATE_TEST_SUITE_P(AllTasks, ConformanceTest, ::testing::ValuesIn(TaskNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string s = info.param;
                           std::replace(s.begin(), s.end(), '-', '_');
                           return s;
                         });

}  // namespace
}  // namespace seer::testing
