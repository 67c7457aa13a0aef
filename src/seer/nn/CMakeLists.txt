add_library(seer_nn runtime.cc mlp.cc init.cc)
target_link_libraries(seer_nn PUBLIC seer_core torch OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS})
target_precompile_headers(seer_nn REUSE_FROM seer_torch_pch)

seer_test(nn_test SOURCES mlp_test.cc LIBS seer_nn)
if(TARGET nn_test)
  target_precompile_headers(nn_test REUSE_FROM seer_torch_pch)
endif()
