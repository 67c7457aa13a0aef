add_library(seer_replay episode_store.cc)
target_link_libraries(seer_replay PUBLIC seer_core)

seer_test(replay_test SOURCES episode_store_test.cc LIBS seer_replay seer_envs)
