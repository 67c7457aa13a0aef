// Tests for core/spaces: validation and containment.
#include "seer/core/spaces.h"

#include <gtest/gtest.h>

#include <cmath>

#include "seer/core/error.h"

namespace seer {
namespace {

TEST(Spaces, DiscreteValidates) {
  EXPECT_THROW(Discrete(0), Error);
  Discrete d(8);
  EXPECT_TRUE(d.Contains(0));
  EXPECT_TRUE(d.Contains(7));
  EXPECT_FALSE(d.Contains(8));
  EXPECT_FALSE(d.Contains(-1));
  EXPECT_EQ(d.ToString(), "Discrete(8)");
}

TEST(Spaces, BoxValidates) {
  EXPECT_THROW(Box(1.0f, 0.0f, {3}), Error);
  EXPECT_THROW(Box(0.0f, 1.0f, {0}), Error);
  EXPECT_THROW(Box(std::vector<float>{0, 0}, std::vector<float>{1, 1, 1}, {3}), Error);
  EXPECT_THROW(Box(-INFINITY, 1.0f, {2}, DType::kUint8), Error);
  Box b(-1.0f, 1.0f, {2, 3});
  EXPECT_EQ(b.size(), 6);
  EXPECT_EQ(b.ToString(), "Box(-1, 1, (2, 3), float32)");
}

TEST(Spaces, BoxContains) {
  Box b(std::vector<float>{-1, 0}, std::vector<float>{1, 2}, {2});
  const float in[] = {0.5f, 2.0f}, out[] = {0.5f, 2.5f}, nan[] = {NAN, 0.0f};
  EXPECT_TRUE(b.Contains(in));
  EXPECT_FALSE(b.Contains(out));
  EXPECT_FALSE(b.Contains(nan));
  const float short_[] = {0.0f};
  EXPECT_FALSE(b.Contains(short_));
}

TEST(Spaces, Uint8Decode) {
  Box img(0.0f, 1.0f, {2, 2, 3}, DType::kUint8);
  EXPECT_FLOAT_EQ(img.Decode(0, 255), 1.0f);
  EXPECT_FLOAT_EQ(img.Decode(0, 0), 0.0f);
  EXPECT_NEAR(img.Decode(0, 51), 0.2f, 1e-6);
}

}  // namespace
}  // namespace seer
