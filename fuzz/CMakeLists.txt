# Fuzz targets (docs/reliability.md): one per parser of untrusted bytes. With SEER_FUZZ (clang,
# scripts/fuzz.sh) each links libFuzzer; otherwise each links replay_main.cc, and the test suite
# replays its seed corpus (fuzz/corpus/NAME) and every input that once failed
# (fuzz/regressions/NAME) as the test fuzz_corpus.NAME, under the sanitizers in a SEER_SANITIZE
# build. All are torch-free.
if(NOT SEER_FUZZ)
  add_library(seer_fuzz_replay_main STATIC replay_main.cc)
endif()
add_custom_target(seer_fuzz_targets)

function(seer_fuzz_target name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  add_executable(fuzz_${name} ${name}_fuzz.cc)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
  target_compile_definitions(fuzz_${name} PRIVATE
                             SEER_FUZZ_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs")
  if(SEER_FUZZ)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    target_link_libraries(fuzz_${name} PRIVATE seer_fuzz_replay_main)
  endif()
  add_dependencies(seer_fuzz_targets fuzz_${name})
  if(SEER_BUILD_TESTS AND NOT SEER_FUZZ)
    set(dirs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
      list(APPEND dirs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    endif()
    add_test(NAME fuzz_corpus.${name} COMMAND fuzz_${name} ${dirs})
    set_tests_properties(fuzz_corpus.${name} PROPERTIES TIMEOUT 600)
  endif()
endfunction()

seer_fuzz_target(config LIBS seer_run_config)
seer_fuzz_target(checkpoint LIBS seer_pref_dataset seer_qhat seer_human_teacher seer_envs seer_core)
seer_fuzz_target(labels LIBS seer_data_labels)
seer_fuzz_target(pt_labels LIBS seer_data_labels)
seer_fuzz_target(hdf5 LIBS seer_data)
seer_fuzz_target(server LIBS seer_human_server seer_human)

# The damaged-files campaign (scripts/damage_campaign.sh): not a fuzz target, a program.
if(NOT SEER_FUZZ)
  add_executable(damage_campaign damage_campaign.cc)
  target_include_directories(damage_campaign PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(damage_campaign PRIVATE seer_data_labels seer_data seer_core)
endif()
