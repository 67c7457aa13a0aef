# Offline datasets (D4RL's HDF5 layout, the qlearning view, trajectories). Torch-free.
find_package(HDF5 REQUIRED COMPONENTS C)

add_library(seer_data d4rl.cc)
target_link_libraries(seer_data PUBLIC seer_core PRIVATE HDF5::HDF5 ${XXHASH_LIBRARY})

seer_test(data_test
  SOURCES d4rl_test.cc
  LIBS seer_data)

# Offline preference labels: segment pairs of a dataset, B-Pref's scripted teachers (pref's
# torch-free seer_teacher), PT's human labels through scripts/pt_labels.py. Torch-free.
add_library(seer_data_labels labels.cc)
target_link_libraries(seer_data_labels PUBLIC seer_data seer_teacher PRIVATE ${XXHASH_LIBRARY})

seer_test(data_labels_test
  SOURCES labels_test.cc
  LIBS seer_data_labels)

# seer dataset make: D4RL-kind datasets from a SAC run's actor saves (torch, above train/; the
# layers above stay torch-free).
add_library(seer_data_make make.cc dataset_command.cc)
target_link_libraries(seer_data_make PUBLIC seer_data PRIVATE seer_data_labels seer_train)
target_precompile_headers(seer_data_make REUSE_FROM seer_torch_pch)

seer_test(data_make_test
  SOURCES make_test.cc
  LIBS seer_data_make seer_data_labels seer_train)
if(TARGET data_make_test)
  target_precompile_headers(data_make_test REUSE_FROM seer_torch_pch)
endif()
