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
  RunConformance([&name] { return MakeEnv(name); }, ConformanceOptions{.episodes = 20});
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
