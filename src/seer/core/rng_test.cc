// Tests for core/rng: reproducibility, independence of derived streams, distribution sanity.
#include "seer/core/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace seer {
namespace {

TEST(Rng, SameSeedSameStream) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const uint64_t x = a.Next();
    EXPECT_EQ(x, b.Next());
    differs |= x != c.Next();
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, StateRoundTrip) {
  Rng a(7);
  a.Next();
  const auto s = a.state();
  std::vector<double> first;
  for (int i = 0; i < 10; ++i) first.push_back(a.Normal());
  Rng b(0);
  b.set_state(s);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(first[i], b.Normal());
}

TEST(Rng, DeriveIsIndependentOfDrawsElsewhere) {
  Rng root(1);
  Rng x = root.Derive("env");
  Rng y = root.Derive("act");
  EXPECT_NE(x.Next(), y.Next());
  // Deriving does not advance the parent.
  Rng root2(1);
  root.Derive("something");
  EXPECT_EQ(root.Next(), root2.Next());
}

TEST(Rng, BelowIsUniform) {
  Rng r(3);
  std::vector<int> counts(7, 0);
  const int n = 70000;
  for (int i = 0; i < n; ++i) counts[r.Below(7)]++;
  // Each count ~ Binomial(70000, 1/7): sd ≈ 92.6; 5 sd bounds.
  for (int c : counts) EXPECT_NEAR(c, 10000, 463);
}

TEST(Rng, IntInclusiveCoversBothEnds) {
  Rng r(5);
  bool lo = false, hi = false;
  for (int i = 0; i < 1000; ++i) {
    const int64_t v = r.IntInclusive(1, 4);
    ASSERT_GE(v, 1);
    ASSERT_LE(v, 4);
    lo |= v == 1;
    hi |= v == 4;
  }
  EXPECT_TRUE(lo && hi);
}

TEST(Rng, NormalMoments) {
  Rng r(11);
  double s = 0, s2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = r.Normal();
    s += x;
    s2 += x * x;
  }
  EXPECT_NEAR(s / n, 0.0, 0.015);
  EXPECT_NEAR(s2 / n, 1.0, 0.02);
}

TEST(Rng, UniformInUnitInterval) {
  Rng r(9);
  for (int i = 0; i < 10000; ++i) {
    const double u = r.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

}  // namespace
}  // namespace seer
