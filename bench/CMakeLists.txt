add_executable(sokoban_bench sokoban_bench.cc)
target_link_libraries(sokoban_bench PRIVATE seer_envs benchmark::benchmark)

add_executable(threads_bench threads_bench.cc)
target_link_libraries(threads_bench PRIVATE seer_nn benchmark::benchmark)
target_precompile_headers(threads_bench REUSE_FROM seer_torch_pch)

add_executable(pref_bench pref_bench.cc)
target_link_libraries(pref_bench PRIVATE seer_pref benchmark::benchmark)
target_precompile_headers(pref_bench REUSE_FROM seer_torch_pch)

add_executable(mujoco_bench mujoco_bench.cc)
target_link_libraries(mujoco_bench PRIVATE seer_mujoco benchmark::benchmark)

add_executable(knn_bench knn_bench.cc)
target_link_libraries(knn_bench PRIVATE seer_entropy benchmark::benchmark)
target_precompile_headers(knn_bench REUSE_FROM seer_torch_pch)

add_executable(graph_bench graph_bench.cc)
target_link_libraries(graph_bench PRIVATE seer_qhat benchmark::benchmark)

add_executable(loop_bench loop_bench.cc)
target_link_libraries(loop_bench PRIVATE seer_train benchmark::benchmark)
target_compile_definitions(loop_bench PRIVATE SEER_CONFIG_DIR="${SEER_CONFIG_DIR}")
target_precompile_headers(loop_bench REUSE_FROM seer_torch_pch)

add_executable(sac_bench sac_bench.cc)
target_link_libraries(sac_bench PRIVATE seer_rl seer_qhat_continuous seer_replay_buffer benchmark::benchmark)
target_precompile_headers(sac_bench REUSE_FROM seer_torch_pch)

add_executable(offline_bench offline_bench.cc)
target_link_libraries(offline_bench PRIVATE seer_train benchmark::benchmark)
target_precompile_headers(offline_bench REUSE_FROM seer_torch_pch)

add_executable(discrete_bench discrete_bench.cc)
target_link_libraries(discrete_bench PRIVATE seer_rl seer_envs benchmark::benchmark)
target_precompile_headers(discrete_bench REUSE_FROM seer_torch_pch)

# Reading a 1M-row D4RL-layout dataset: libhdf5 in a child process against in process.
add_executable(data_bench data_bench.cc)
target_link_libraries(data_bench PRIVATE seer_data benchmark::benchmark)

add_executable(sequence_bench sequence_bench.cc)
target_link_libraries(sequence_bench PRIVATE seer_pref benchmark::benchmark)
target_precompile_headers(sequence_bench REUSE_FROM seer_torch_pch)
