add_library(seer_nn runtime.cc mlp.cc init.cc adam.cc adam_kernel.cc)
# The one-pass Adam loop: AVX2 + FMA, and no FMA but the explicit ones (adam_kernel.cc); it runs
# only where the CPU has both (checked at run time).
set_source_files_properties(adam_kernel.cc PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-ffp-contract=off;-fno-math-errno;-O3"
                            SKIP_PRECOMPILE_HEADERS ON)
target_link_libraries(seer_nn PUBLIC seer_core torch OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS})
target_precompile_headers(seer_nn REUSE_FROM seer_torch_pch)

seer_test(nn_test SOURCES mlp_test.cc adam_test.cc LIBS seer_nn)
if(TARGET nn_test)
  target_precompile_headers(nn_test REUSE_FROM seer_torch_pch)
endif()
