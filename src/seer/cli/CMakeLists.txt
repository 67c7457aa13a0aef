# The source's git commit and dirty flag, regenerated at every build (cmake/source_info.cmake);
# only this small library and the program relink when they change.
set(SEER_SOURCE_COMMIT "" CACHE STRING "commit recorded when the source tree has no .git")
set(source_info_cc ${PROJECT_BINARY_DIR}/generated/source_info.cc)
add_custom_target(seer_source_info_gen
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${source_info_cc}
          -DCOMMIT_FALLBACK=${SEER_SOURCE_COMMIT} -P ${PROJECT_SOURCE_DIR}/cmake/source_info.cmake
  BYPRODUCTS ${source_info_cc}
  COMMENT "Recording the source commit")
add_library(seer_source_info STATIC ${source_info_cc})
add_dependencies(seer_source_info seer_source_info_gen)
target_include_directories(seer_source_info PUBLIC ${PROJECT_SOURCE_DIR}/src)

add_executable(seer main.cc)
target_link_libraries(seer PRIVATE seer_train seer_nn seer_report seer_data seer_human_server
                      seer_data_labels seer_data_make seer_label_dataset seer_source_info)
if(TARGET CLI11::CLI11)
  target_link_libraries(seer PRIVATE CLI11::CLI11)
endif()

# `cmake --install build --prefix P`: P/bin/seer and its presets in P/share/seer/configs, where
# the installed program looks first (main.cc, ConfigDir).
install(TARGETS seer RUNTIME DESTINATION bin)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs/ DESTINATION share/seer/configs)
