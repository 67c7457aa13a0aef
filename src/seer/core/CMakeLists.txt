add_library(seer_core
  config.cc
  env.cc
  image.cc
  archive.cc
  fs.cc
  progress.cc
  rng.cc
  run_dir.cc
  spaces.cc
  strings.cc
  csv.cc
  process.cc
)
target_include_directories(seer_core PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_BINARY_DIR}/generated)
find_library(XXHASH_LIBRARY xxhash REQUIRED)
target_link_libraries(seer_core PUBLIC yaml-cpp PNG::PNG PRIVATE ${XXHASH_LIBRARY})

# The main() of the test binaries (seer_test in the top-level CMakeLists.txt).
if(SEER_BUILD_TESTS)
  add_library(seer_test_main STATIC test_main.cc)
  target_link_libraries(seer_test_main PUBLIC seer_core GTest::gtest)
endif()

seer_test(core_test
  SOURCES config_test.cc rng_test.cc spaces_test.cc archive_test.cc strings_test.cc
          run_dir_test.cc image_test.cc
  LIBS seer_core)
