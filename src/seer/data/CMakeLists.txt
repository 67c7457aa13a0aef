# Offline datasets (D4RL's HDF5 layout, the qlearning view, trajectories). Torch-free.
find_package(HDF5 REQUIRED COMPONENTS C)

add_library(seer_data d4rl.cc)
target_link_libraries(seer_data PUBLIC seer_core PRIVATE HDF5::HDF5)

seer_test(data_test
  SOURCES d4rl_test.cc
  LIBS seer_data)
