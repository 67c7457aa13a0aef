add_library(seer_train run_config.cc trainer.cc)
target_link_libraries(seer_train PUBLIC seer_agent seer_envs seer_core)

seer_test(train_test SOURCES trainer_test.cc run_config_test.cc LIBS seer_train)
