#include "seer/envs/mujoco/tolerance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "seer/core/error.h"

namespace seer {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr Sigmoid kAll[] = {Sigmoid::kGaussian,   Sigmoid::kHyperbolic, Sigmoid::kLongTail,
                            Sigmoid::kReciprocal, Sigmoid::kCosine,     Sigmoid::kLinear,
                            Sigmoid::kQuadratic,  Sigmoid::kTanhSquared};

TEST(ToleranceTest, OneInsideTheBoundsForEverySigmoid) {
  for (Sigmoid s : kAll) {
    EXPECT_EQ(Tolerance(0.5, 0.0, 1.0, 1.0, s, 0.1), 1.0) << SigmoidName(s);
    EXPECT_EQ(Tolerance(0.0, 0.0, 1.0, 1.0, s, 0.1), 1.0) << SigmoidName(s);
    EXPECT_EQ(Tolerance(1.0, 0.0, 1.0, 1.0, s, 0.1), 1.0) << SigmoidName(s);
  }
}

TEST(ToleranceTest, ZeroMarginIsAnIndicator) {
  EXPECT_EQ(Tolerance(0.3, 0.0, 1.0), 1.0);
  EXPECT_EQ(Tolerance(1.0001, 0.0, 1.0), 0.0);
  EXPECT_EQ(Tolerance(-5.0, 0.0, 1.0), 0.0);
}

TEST(ToleranceTest, ValueAtMarginForEverySigmoid) {
  // One margin outside either bound, every sigmoid gives value_at_margin.
  for (Sigmoid s : kAll) {
    EXPECT_NEAR(Tolerance(3.0, 0.0, 1.0, 2.0, s, 0.1), 0.1, 1e-12) << SigmoidName(s);
    EXPECT_NEAR(Tolerance(-2.0, 0.0, 1.0, 2.0, s, 0.1), 0.1, 1e-12) << SigmoidName(s);
  }
}

TEST(ToleranceTest, HalfAMarginOutMatchesHandComputedValues) {
  // x = 1.5 with bounds (0, 1) and margin 1: d = 0.5, value_at_margin v = 0.1.
  struct Case {
    Sigmoid sigmoid;
    double expected;
  };
  const Case cases[] = {
      {Sigmoid::kGaussian, 0.5623413251903491},          // v^(d^2) = 0.1^0.25
      {Sigmoid::kHyperbolic, 0.42640143271122083},       // 1 / cosh(d acosh(1/v))
      {Sigmoid::kLongTail, 1.0 / 3.25},                  // 1 / ((d * 3)^2 + 1)
      {Sigmoid::kReciprocal, 1.0 / 5.5},                 // 1 / (d * 9 + 1)
      {Sigmoid::kCosine, (1.0 + std::sqrt(0.1)) / 2.0},  // (1 + cos(pi d s)) / 2
      {Sigmoid::kLinear, 0.55},                          // 1 - d * 0.9
      {Sigmoid::kQuadratic, 0.775},                      // 1 - (d sqrt(0.9))^2
      {Sigmoid::kTanhSquared, 0.4805061467040842},       // 1 - tanh(d atanh(sqrt(0.9)))^2
  };
  for (const Case& c : cases) {
    EXPECT_NEAR(Tolerance(1.5, 0.0, 1.0, 1.0, c.sigmoid, 0.1), c.expected, 1e-12)
        << SigmoidName(c.sigmoid);
    // Symmetric below the lower bound.
    EXPECT_NEAR(Tolerance(-0.5, 0.0, 1.0, 1.0, c.sigmoid, 0.1), c.expected, 1e-12)
        << SigmoidName(c.sigmoid);
  }
}

TEST(ToleranceTest, FiniteSupportSigmoidsReachZero) {
  // Beyond d * s = 1, cosine, linear and quadratic are exactly 0.
  for (Sigmoid s : {Sigmoid::kCosine, Sigmoid::kLinear, Sigmoid::kQuadratic}) {
    EXPECT_EQ(Tolerance(3.0, 0.0, 1.0, 1.0, s, 0.0), 0.0) << SigmoidName(s);
    EXPECT_EQ(Tolerance(2.0, 0.0, 1.0, 1.0, s, 0.0), 0.0) << SigmoidName(s);
  }
  // Quadratic with v = 0: 1 - d^2.
  EXPECT_NEAR(Tolerance(1.5, 0.0, 1.0, 1.0, Sigmoid::kQuadratic, 0.0), 0.75, 1e-12);
}

TEST(ToleranceTest, DmcRewardShapes) {
  // Cheetah run: clip(speed / 10, 0, 1).
  EXPECT_NEAR(Tolerance(5.0, 10.0, kInf, 10.0, Sigmoid::kLinear, 0.0), 0.5, 1e-12);
  EXPECT_EQ(Tolerance(-3.0, 10.0, kInf, 10.0, Sigmoid::kLinear, 0.0), 0.0);
  EXPECT_EQ(Tolerance(12.0, 10.0, kInf, 10.0, Sigmoid::kLinear, 0.0), 1.0);
  // Walker move: clip(vx, 0, 1); quadruped move: clip(0.5 + vx, 0, 1).
  EXPECT_NEAR(Tolerance(0.3, 1.0, kInf, 0.5, Sigmoid::kLinear, 0.5), 0.3, 1e-12);
  EXPECT_NEAR(Tolerance(0.1, 0.5, kInf, 0.5, Sigmoid::kLinear, 0.5), 0.6, 1e-12);
  EXPECT_EQ(Tolerance(-0.6, 0.5, kInf, 0.5, Sigmoid::kLinear, 0.5), 0.0);
  // Walker standing: gaussian with v = 0.1 at 0.6 m below 1.2 m.
  EXPECT_NEAR(Tolerance(0.6, 1.2, kInf, 0.6), 0.1, 1e-12);
  EXPECT_NEAR(Tolerance(0.9, 1.2, kInf, 0.6), std::pow(0.1, 0.25), 1e-12);
  // Quadruped upright: (1 + zz) / 2.
  EXPECT_NEAR(Tolerance(0.2, 1.0, kInf, 2.0, Sigmoid::kLinear, 0.0), 0.6, 1e-12);
}

TEST(ToleranceTest, RejectsInvalidArguments) {
  EXPECT_THROW(Tolerance(0.0, 1.0, 0.0), Error);
  EXPECT_THROW(Tolerance(0.0, 0.0, 1.0, -1.0), Error);
  // v = 0 is only allowed for the finite-support sigmoids; v = 1 never.
  for (Sigmoid s : {Sigmoid::kGaussian, Sigmoid::kHyperbolic, Sigmoid::kLongTail,
                    Sigmoid::kReciprocal, Sigmoid::kTanhSquared}) {
    EXPECT_THROW(Tolerance(2.0, 0.0, 1.0, 1.0, s, 0.0), Error) << SigmoidName(s);
  }
  for (Sigmoid s : kAll) {
    EXPECT_THROW(Tolerance(2.0, 0.0, 1.0, 1.0, s, 1.0), Error) << SigmoidName(s);
    // Checked in bounds too, as dm_control does.
    EXPECT_THROW(Tolerance(0.5, 0.0, 1.0, 1.0, s, 1.5), Error) << SigmoidName(s);
  }
}

}  // namespace
}  // namespace seer
