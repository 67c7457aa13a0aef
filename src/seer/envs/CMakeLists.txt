# Environment code never includes torch.

# MuJoCo tasks (DMC). The MJCF files are compiled into the library, so programs need no data.
set(mjcf_models
  ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/models/cheetah.xml
  ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/models/walker.xml
  ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/models/quadruped.xml
  ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/models/hopper.xml
  ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/models/walker2d.xml
)
set(mjcf_models_cc ${CMAKE_CURRENT_BINARY_DIR}/mujoco/models.cc)
add_custom_command(
  OUTPUT ${mjcf_models_cc}
  COMMAND ${CMAKE_COMMAND} -DOUT=${mjcf_models_cc} "-DMODELS=${mjcf_models}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/embed_models.cmake
  DEPENDS ${mjcf_models} ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/embed_models.cmake
  COMMENT "Embedding the MJCF models"
  VERBATIM)
add_library(seer_mujoco
  mujoco/dmc.cc
  mujoco/gym_mujoco.cc
  mujoco/mujoco_env.cc
  mujoco/physics.cc
  mujoco/renderer.cc
  mujoco/tolerance.cc
  mujoco/video.cc
  ${mjcf_models_cc}
)
target_link_libraries(seer_mujoco PUBLIC seer_core mujoco::mujoco
                      PRIVATE PkgConfig::OSMesa PkgConfig::WebPMux)

# CraftEnv blueprints, compiled into the library like the MJCF models.
set(craft_blueprints
  ${CMAKE_CURRENT_SOURCE_DIR}/craft/blueprints/strip_shaped.txt
  ${CMAKE_CURRENT_SOURCE_DIR}/craft/blueprints/block_shaped.txt
  ${CMAKE_CURRENT_SOURCE_DIR}/craft/blueprints/simple_two_story.txt
)
set(craft_blueprints_cc ${CMAKE_CURRENT_BINARY_DIR}/craft/blueprints.cc)
add_custom_command(
  OUTPUT ${craft_blueprints_cc}
  COMMAND ${CMAKE_COMMAND} -DOUT=${craft_blueprints_cc} "-DFILES=${craft_blueprints}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/craft/embed_blueprints.cmake
  DEPENDS ${craft_blueprints} ${CMAKE_CURRENT_SOURCE_DIR}/craft/embed_blueprints.cmake
  COMMENT "Embedding the CraftEnv blueprints"
  VERBATIM)

add_library(seer_envs
  registry.cc
  craft/blueprint.cc
  craft/craft.cc
  ${craft_blueprints_cc}
  sokoban/generator.cc
  sokoban/sokoban.cc
  sokoban/solver.cc
  debug/chain.cc
  debug/pointmass.cc
)
target_link_libraries(seer_envs PUBLIC seer_core seer_mujoco)

# The env conformance suite (gtest assertions), for the tests of every task.
if(SEER_BUILD_TESTS)
  add_library(seer_env_testing testing/conformance.cc)
  target_link_libraries(seer_env_testing PUBLIC seer_envs GTest::gtest)
endif()

seer_test(envs_test
  SOURCES testing/conformance_test.cc sokoban/sokoban_test.cc sokoban/generator_test.cc
  LIBS seer_env_testing seer_envs GTest::gtest)

seer_test(craft_test
  SOURCES craft/craft_test.cc
  LIBS seer_env_testing seer_envs GTest::gtest)

seer_test(mujoco_test
  SOURCES mujoco/tolerance_test.cc mujoco/physics_test.cc mujoco/dmc_test.cc
          mujoco/video_test.cc mujoco/gym_mujoco_test.cc
  LIBS seer_env_testing seer_mujoco seer_envs GTest::gtest)
