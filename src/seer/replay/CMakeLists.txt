add_library(seer_replay episode_store.cc)
target_link_libraries(seer_replay PUBLIC seer_core)

# The tensor replay buffer (torch).
add_library(seer_replay_buffer replay_buffer.cc)
target_link_libraries(seer_replay_buffer PUBLIC seer_replay seer_nn)
target_precompile_headers(seer_replay_buffer REUSE_FROM seer_torch_pch)

seer_test(replay_test SOURCES episode_store_test.cc LIBS seer_replay seer_envs)
seer_test(replay_buffer_test SOURCES replay_buffer_test.cc LIBS seer_replay_buffer)
if(TARGET replay_buffer_test)
  target_precompile_headers(replay_buffer_test REUSE_FROM seer_torch_pch)
endif()
