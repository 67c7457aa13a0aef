# The run's configuration (presets, overrides, the resolved config.yaml): torch-free, so the
# config fuzz target (fuzz/) builds without torch.
add_library(seer_run_config run_config.cc)
target_link_libraries(seer_run_config PUBLIC seer_envs seer_teacher seer_core)

add_library(seer_train trainer.cc offline_data.cc offline_reward.cc offline_trainer.cc
            preference_pairs.cc)
target_link_libraries(seer_train PUBLIC seer_run_config seer_data seer_data_labels seer_rl seer_offline_seer seer_pref seer_qhat seer_qhat_continuous seer_entropy seer_report seer_agent seer_human_teacher seer_envs seer_core)
target_precompile_headers(seer_train REUSE_FROM seer_torch_pch)

seer_test(train_test SOURCES trainer_test.cc run_config_test.cc LIBS seer_train)
if(TARGET train_test)
  target_precompile_headers(train_test REUSE_FROM seer_torch_pch)
endif()
# The trainer with a person as its teacher: a labeller thread answers through the label store.
# Its sessions wait on wall-clock timeouts, so it runs alone (RUN_SERIAL), as the browser test.
if(SEER_BUILD_TESTS)
  add_executable(human_trainer_test human_trainer_test.cc)
  target_link_libraries(human_trainer_test PRIVATE seer_train seer_human seer_test_main
                        GTest::gtest)
  target_precompile_headers(human_trainer_test REUSE_FROM seer_torch_pch)
  gtest_discover_tests(human_trainer_test DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "SEER_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
                                  RUN_SERIAL TRUE)
endif()
# Committed experiment runs reproduced by today's code, on the runs' BLAS kernel.
if(SEER_BUILD_TESTS)
  add_executable(reproduce_test reproduce_test.cc)
  target_link_libraries(reproduce_test PRIVATE seer_train seer_test_main GTest::gtest)
  target_precompile_headers(reproduce_test REUSE_FROM seer_torch_pch)
  # One ctest test per replayed run, added by name: gtest_discover_tests passes each element of
  # an ENVIRONMENT list as a separate property argument, so only the first variable was set.
  # OPENBLAS_CORETYPE is read when OpenBLAS loads and ONEDNN_MAX_CPU_ISA at the first
  # convolution, so both must come from the environment, not from the test's own code.
  foreach(case MainJobSeerRunToThirtyThousandSteps MainJobWithFiftyRoomsToThirtyThousandSteps
               PebbleCheetahToTwentyThousandSteps)
    add_test(NAME Reproduce.${case} COMMAND reproduce_test --gtest_filter=Reproduce.${case})
    set_tests_properties(Reproduce.${case} PROPERTIES ENVIRONMENT
      "SEER_SOURCE_DIR=${PROJECT_SOURCE_DIR};OPENBLAS_CORETYPE=Haswell;ONEDNN_MAX_CPU_ISA=AVX2")
  endforeach()
endif()
include(entropy.cmake)

# The offline trainer (IQL, TD3+BC on D4RL-layout datasets): sampler, resume, bad input, learning.
seer_test(offline_test SOURCES offline_trainer_test.cc LIBS seer_train)
if(TARGET offline_test)
  target_precompile_headers(offline_test REUSE_FROM seer_torch_pch)
endif()
