# The person in the loop (DESIGN §1b): the durable label store (SQLite, WAL), the label server
# (Debian's cpp-httplib) and its page (embedded from web/). Torch-free.
find_package(SQLite3 REQUIRED)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

add_library(seer_human label_store.cc clip.cc feedback_session.cc)
target_link_libraries(seer_human PUBLIC seer_core PRIVATE SQLite::SQLite3)

# The trainer's teacher when a person gives the feedback: renders, publishes, reads back.
add_library(seer_human_teacher human_teacher.cc)
target_link_libraries(seer_human_teacher PUBLIC seer_human seer_teacher seer_replay seer_envs)

# seer label dataset: a person labels an offline dataset's segment pairs (rendered from qpos/qvel).
add_library(seer_label_dataset label_dataset.cc)
target_link_libraries(seer_label_dataset PUBLIC seer_human seer_data_labels seer_envs)

# The page's files become byte arrays in the program (web_assets.h), regenerated when edited.
set(web_files ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html ${CMAKE_CURRENT_SOURCE_DIR}/web/app.js
              ${CMAKE_CURRENT_SOURCE_DIR}/web/app.css)
set(web_cc ${PROJECT_BINARY_DIR}/generated/web_assets.cc)
string(REPLACE ";" "|" web_list "${web_files}")
add_custom_command(OUTPUT ${web_cc}
  COMMAND ${CMAKE_COMMAND} -DOUT=${web_cc} "-DFILES=${web_list}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
  VERBATIM
  DEPENDS ${web_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
  COMMENT "Embedding the label page")
add_library(seer_human_server server.cc serve_command.cc ${web_cc})
target_link_libraries(seer_human_server PUBLIC seer_human PRIVATE PkgConfig::HTTPLIB
                      nlohmann_json::nlohmann_json)

# A demo store for the page and the browser test: synthetic pairs with numbered frames.
add_executable(seer_label_fixture label_fixture.cc)
target_link_libraries(seer_label_fixture PRIVATE seer_human_server seer_envs
                      nlohmann_json::nlohmann_json)

seer_test(human_test SOURCES label_store_test.cc LIBS seer_human)
seer_test(human_teacher_test SOURCES human_teacher_test.cc LIBS seer_human_teacher)
seer_test(label_dataset_test SOURCES label_dataset_test.cc LIBS seer_label_dataset)
seer_test(human_server_test SOURCES server_test.cc
          LIBS seer_human_server PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
if(TARGET human_server_test)
  # The crash test runs `label serve` in a child process (the fixture's copy of the command).
  target_compile_definitions(human_server_test PRIVATE
                             SEER_LABEL_FIXTURE="$<TARGET_FILE:seer_label_fixture>")
  add_dependencies(human_server_test seer_label_fixture)
endif()

# The scripted stand-in for a person (results/human): labels through the server's HTTP API.
add_executable(seer_standin_labeller standin_labeller.cc)
target_link_libraries(seer_standin_labeller PRIVATE seer_human_teacher PkgConfig::HTTPLIB
                      nlohmann_json::nlohmann_json)
