#include "seer/core/strings.h"

#include <gtest/gtest.h>

namespace seer {
namespace {

TEST(Strings, EditDistance) {
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);
  EXPECT_EQ(EditDistance("", "abc"), 3);
  EXPECT_EQ(EditDistance("same", "same"), 0);
}

TEST(Strings, NearestMatch) {
  EXPECT_EQ(NearestMatch("train.stesp", {"seed", "train.steps", "threads"}), "train.steps");
  EXPECT_EQ(NearestMatch("x", {}), "");
}

}  // namespace
}  // namespace seer
