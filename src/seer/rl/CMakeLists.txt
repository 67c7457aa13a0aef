# The Agent interface and the random agent (torch-free).
add_library(seer_agent agent.cc)
target_link_libraries(seer_agent PUBLIC seer_core)

# Backbones (torch).
# The fused KL's row loops are written for the vectoriser (OpenMP simd reductions; no OpenMP
# runtime): a fixed summation order per build, so runs stay deterministic.
set_source_files_properties(discrete_kl.cc PROPERTIES COMPILE_OPTIONS "-O3;-fopenmp-simd")
add_library(seer_rl q_network.cc discrete_kl.cc dqn.cc sac_discrete.cc sac.cc td3.cc mrn.cc
            iql.cc td3bc.cc ipl.cc)
target_link_libraries(seer_rl PUBLIC seer_agent seer_replay_buffer seer_nn)
target_precompile_headers(seer_rl REUSE_FROM seer_torch_pch)

seer_test(rl_test SOURCES discrete_kl_test.cc dqn_test.cc LIBS seer_rl)
if(TARGET rl_test)
  target_precompile_headers(rl_test REUSE_FROM seer_torch_pch)
endif()

# Continuous backbones (SAC, TD3) with SEER's continuous regularizer on Q_ξ.
seer_test(rl_continuous_test SOURCES sac_test.cc mrn_test.cc LIBS seer_rl seer_qhat_continuous)
if(TARGET rl_continuous_test)
  target_precompile_headers(rl_continuous_test REUSE_FROM seer_torch_pch)
endif()

# Offline learners (IQL, TD3+BC, IPL): losses on hand-computed values, updates, save/load.
seer_test(rl_offline_test SOURCES iql_test.cc td3bc_test.cc ipl_test.cc LIBS seer_rl)
if(TARGET rl_offline_test)
  target_precompile_headers(rl_offline_test REUSE_FROM seer_torch_pch)
endif()

# Offline SEER (Algorithm 2): the IQL backbone with Q_ξ, V_ξ and the η-weighted regularizer.
add_library(seer_offline_seer offline_seer.cc)
target_link_libraries(seer_offline_seer PUBLIC seer_rl seer_qhat_continuous)
target_precompile_headers(seer_offline_seer REUSE_FROM seer_torch_pch)

seer_test(rl_offline_seer_test SOURCES offline_seer_test.cc LIBS seer_offline_seer)
if(TARGET rl_offline_seer_test)
  target_precompile_headers(rl_offline_seer_test REUSE_FROM seer_torch_pch)
endif()
