// The main() of every seer test binary: process settings, then GoogleTest.
#include <gtest/gtest.h>

#include "seer/core/process.h"

int main(int argc, char** argv) {
  seer::ConfigureProcess();
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
