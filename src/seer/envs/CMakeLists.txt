# Environment code never includes torch.
add_library(seer_envs
  registry.cc
  sokoban/generator.cc
  sokoban/sokoban.cc
)
target_link_libraries(seer_envs PUBLIC seer_core)

# The env conformance suite (gtest assertions), for the tests of every task.
if(SEER_BUILD_TESTS)
  add_library(seer_env_testing testing/conformance.cc)
  target_link_libraries(seer_env_testing PUBLIC seer_envs GTest::gtest)
endif()

seer_test(envs_test
  SOURCES testing/conformance_test.cc sokoban/sokoban_test.cc sokoban/generator_test.cc
  LIBS seer_env_testing seer_envs GTest::gtest)
