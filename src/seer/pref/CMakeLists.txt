# B-Pref's scripted teachers (torch-free: the offline labels of data/ use them too).
add_library(seer_teacher teacher.cc)
target_link_libraries(seer_teacher PUBLIC seer_replay)

# The labelled pairs and their file (torch-free: the checkpoint fuzz target reads it).
add_library(seer_pref_dataset dataset.cc)
target_link_libraries(seer_pref_dataset PUBLIC seer_replay)

add_library(seer_pref query.cc preference_loss.cc reward_model.cc surf.cc surf_loss.cc
            sequence_reward.cc)
target_link_libraries(seer_pref PUBLIC seer_pref_dataset seer_teacher seer_replay seer_replay_buffer
                      seer_nn)
target_precompile_headers(seer_pref REUSE_FROM seer_torch_pch)

seer_test(pref_test
  SOURCES teacher_test.cc dataset_test.cc query_test.cc reward_model_test.cc surf_test.cc
  LIBS seer_pref seer_envs)
if(TARGET pref_test)
  target_precompile_headers(pref_test REUSE_FROM seer_torch_pch)
endif()

# The Preference Transformer and the LSTM reward model (issue 23).
seer_test(pref_seq_test SOURCES sequence_reward_test.cc LIBS seer_pref)
if(TARGET pref_seq_test)
  target_precompile_headers(pref_seq_test REUSE_FROM seer_torch_pch)
endif()
