# The person in the loop (DESIGN §1b): the durable label store (SQLite, WAL). Torch-free.
find_package(SQLite3 REQUIRED)
add_library(seer_human label_store.cc)
target_link_libraries(seer_human PUBLIC seer_core PRIVATE SQLite::SQLite3)

seer_test(human_test SOURCES label_store_test.cc LIBS seer_human)
