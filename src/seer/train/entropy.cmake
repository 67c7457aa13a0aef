# kNN state entropy (PEBBLE's unsupervised reward): its own library, so that seer_train itself
# stays torch-free. Included from this folder's CMakeLists.txt.
add_library(seer_entropy state_entropy.cc)
target_link_libraries(seer_entropy PUBLIC seer_nn)
target_precompile_headers(seer_entropy REUSE_FROM seer_torch_pch)

seer_test(entropy_test SOURCES state_entropy_test.cc LIBS seer_entropy)
if(TARGET entropy_test)
  target_precompile_headers(entropy_test REUSE_FROM seer_torch_pch)
endif()
