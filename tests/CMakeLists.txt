# Integration tests: the seer program itself.
seer_test(cli_test SOURCES cli_test.cc LIBS seer_core)
if(TARGET cli_test)
  target_compile_definitions(cli_test PRIVATE SEER_BINARY="$<TARGET_FILE:seer>")
  add_dependencies(cli_test seer)
endif()

# The installed program finds its presets without the source tree (tests/install_test.sh).
if(SEER_BUILD_TESTS)
  add_test(NAME install_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(install_test PROPERTIES TIMEOUT 600)
endif()
