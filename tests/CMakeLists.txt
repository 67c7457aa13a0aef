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

# The scripted stand-in labels through the label server: the run equals the scripted oracle's.
if(SEER_BUILD_TESTS)
  add_test(NAME human_standin_test
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/human_standin_test.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(human_standin_test PROPERTIES TIMEOUT 300)
endif()

# The experiment drivers record the CPU of a process killed with its session (lib_runs.sh).
if(SEER_BUILD_TESTS)
  add_test(NAME lib_runs_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lib_runs_test.sh ${PROJECT_SOURCE_DIR})
  set_tests_properties(lib_runs_test PROPERTIES TIMEOUT 120)
endif()

# The experiments' report scripts on hand-made run folders (tests/report_scripts_test.py).
if(SEER_BUILD_TESTS)
  add_test(NAME report_scripts_test
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_scripts_test.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(report_scripts_test PROPERTIES TIMEOUT 120)
endif()

# kill -9 of the trainer with a person in the loop, 20 times under labelling: every answer is
# applied exactly once, and the trainer's dataset is the store's answers pair by pair
# (scripts/human_kill_campaign.sh; docs/human.md).
if(SEER_BUILD_TESTS)
  add_test(NAME human_kill_campaign_test
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/human_kill_campaign.sh ${PROJECT_BINARY_DIR} 20
                   ${PROJECT_BINARY_DIR}/human_kill_campaign)
  set_tests_properties(human_kill_campaign_test PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
endif()

# `seer label dataset` → a scripted person at the store → the offline label file → `seer offline`
# trains on exactly the store's decisive answers (tests/label_dataset_cli_test.sh; docs/human.md).
if(SEER_BUILD_TESTS)
  add_test(NAME label_dataset_cli_test
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/label_dataset_cli_test.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/label_dataset_cli)
  set_tests_properties(label_dataset_cli_test PROPERTIES TIMEOUT 300)
endif()

# The label page in Debian's headless chromium (tests/browser; scripts/setup.sh runs npm ci).
find_program(SEER_NODE node)
if(SEER_BUILD_TESTS AND SEER_NODE)
  add_test(NAME label_browser_test
           COMMAND ${SEER_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/label_page.test.js
                   --seer $<TARGET_FILE:seer> --fixture $<TARGET_FILE:seer_label_fixture>
                   --out ${PROJECT_BINARY_DIR}/label-page.png)
  set_tests_properties(label_browser_test PROPERTIES RUN_SERIAL TRUE TIMEOUT 300)
  # A person labelling for a running trainer, through the page.
  add_test(NAME label_trainer_browser_test
           COMMAND ${SEER_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/label_trainer.test.js
                   --seer $<TARGET_FILE:seer> --fixture $<TARGET_FILE:seer_label_fixture>)
  set_tests_properties(label_trainer_browser_test PROPERTIES RUN_SERIAL TRUE TIMEOUT 300)
elseif(SEER_BUILD_TESTS)
  message(WARNING "node not found: label_browser_test is not registered (run scripts/setup.sh)")
endif()
