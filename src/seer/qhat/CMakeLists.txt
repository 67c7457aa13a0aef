# SEER's discrete conservative estimate Q̂: the graph memory (torch-free).
add_library(seer_qhat graph_memory.cc)
find_library(XXHASH_LIBRARY xxhash REQUIRED)
target_link_libraries(seer_qhat PUBLIC seer_core PRIVATE ${XXHASH_LIBRARY})

seer_test(qhat_test SOURCES graph_memory_test.cc LIBS seer_qhat ${XXHASH_LIBRARY})

# SEER's continuous conservative estimate: Q_ξ and V_ξ by Gumbel regression (torch).
add_library(seer_qhat_continuous conservative_critic.cc)
target_link_libraries(seer_qhat_continuous PUBLIC seer_nn seer_replay_buffer)
target_precompile_headers(seer_qhat_continuous REUSE_FROM seer_torch_pch)

seer_test(qhat_continuous_test SOURCES conservative_critic_test.cc LIBS seer_qhat_continuous)
if(TARGET qhat_continuous_test)
  target_precompile_headers(qhat_continuous_test REUSE_FROM seer_torch_pch)
endif()
