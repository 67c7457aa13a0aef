# Integration tests: the seer program itself.
seer_test(cli_test SOURCES cli_test.cc LIBS seer_core)
if(TARGET cli_test)
  target_compile_definitions(cli_test PRIVATE SEER_BINARY="$<TARGET_FILE:seer>")
  add_dependencies(cli_test seer)
endif()
