# SEER's discrete conservative estimate Q̂: the graph memory (torch-free).
add_library(seer_qhat graph_memory.cc)
find_library(XXHASH_LIBRARY xxhash REQUIRED)
target_link_libraries(seer_qhat PUBLIC seer_core PRIVATE ${XXHASH_LIBRARY})

seer_test(qhat_test SOURCES graph_memory_test.cc LIBS seer_qhat ${XXHASH_LIBRARY})
