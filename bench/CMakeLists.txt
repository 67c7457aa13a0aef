add_executable(sokoban_bench sokoban_bench.cc)
target_link_libraries(sokoban_bench PRIVATE seer_envs benchmark::benchmark)

add_executable(threads_bench threads_bench.cc)
target_link_libraries(threads_bench PRIVATE seer_nn benchmark::benchmark)
target_precompile_headers(threads_bench REUSE_FROM seer_torch_pch)
