cmake_minimum_required(VERSION 3.20)
project(seer VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: every figure seer prints assumes an optimised build.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Programs, tests and benchmarks land in build/ itself: build/seer, build/sokoban_bench, ...
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

option(SEER_BUILD_TESTS "Build the test suite" ON)
option(SEER_BUILD_BENCH "Build the benchmarks (bench/)" ON)
# Reliability builds (docs/reliability.md). SEER_SANITIZE: everything with AddressSanitizer and
# UndefinedBehaviorSanitizer (scripts/test.sh --sanitize). SEER_FUZZ: the fuzz targets with
# libFuzzer, ASan and UBSan (clang; scripts/fuzz.sh).
option(SEER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SEER_FUZZ "Build the fuzz targets with libFuzzer (needs clang)" OFF)
if(SEER_SANITIZE OR SEER_FUZZ)
  # Any finding stops the process (a test fails) instead of being printed and passed over.
  set(SEER_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all
      -fno-omit-frame-pointer)
  add_compile_options(${SEER_SANITIZER_FLAGS})
  add_link_options(-fsanitize=address,undefined)
endif()
if(SEER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SEER_FUZZ needs clang (scripts/fuzz.sh sets clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Torch REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG QUIET)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)
find_package(OpenMP REQUIRED)
find_package(Threads REQUIRED)
# MuJoCo tasks (src/seer/envs/mujoco): the physics, OSMesa for offscreen rendering, libwebpmux for
# clips. find_package(mujoco) needs libqhull-dev installed (scripts/setup.sh).
find_package(mujoco REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMesa REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(WebPMux REQUIRED IMPORTED_TARGET libwebpmux)
if(SEER_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
endif()
if(SEER_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# Where the program finds configs/ when --config-dir is not given.
set(SEER_CONFIG_DIR "${CMAKE_CURRENT_SOURCE_DIR}/configs")
configure_file(src/seer/version.h.in ${PROJECT_BINARY_DIR}/generated/seer/version.h @ONLY)

# -Wno-restrict: GCC 12 reports false positives in std::string concatenation (GCC bug 105329).
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
endif()

# seer_test(NAME SOURCES... LIBS ...): a gtest binary registered with ctest.
function(seer_test name)
  if(NOT SEER_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} seer_test_main GTest::gtest)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "SEER_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

# One target carries the torch precompiled header; torch-using targets reuse it.
add_library(seer_torch_pch STATIC src/seer/nn/pch.cc)
target_link_libraries(seer_torch_pch PUBLIC torch OpenMP::OpenMP_CXX)
target_precompile_headers(seer_torch_pch PUBLIC <torch/torch.h>)

add_subdirectory(src/seer/core)
add_subdirectory(src/seer/envs)
add_subdirectory(src/seer/data)
add_subdirectory(src/seer/nn)
add_subdirectory(src/seer/replay)
add_subdirectory(src/seer/pref)
add_subdirectory(src/seer/qhat)
add_subdirectory(src/seer/rl)
add_subdirectory(src/seer/report)
add_subdirectory(src/seer/human)
add_subdirectory(src/seer/train)
add_subdirectory(src/seer/cli)
if(SEER_BUILD_TESTS)
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)
if(SEER_BUILD_BENCH)
  add_subdirectory(bench)
endif()
