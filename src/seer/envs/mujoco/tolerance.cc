#include "seer/envs/mujoco/tolerance.h"

#include <cmath>
#include <numbers>
#include <string>

#include "seer/core/error.h"

namespace seer {
namespace {

// Sigmoids whose value at the margin may be 0 (they reach 0 at a finite distance).
bool AllowsZero(Sigmoid s) {
  return s == Sigmoid::kCosine || s == Sigmoid::kLinear || s == Sigmoid::kQuadratic;
}

}  // namespace

const char* SigmoidName(Sigmoid s) {
  switch (s) {
    case Sigmoid::kGaussian:
      return "gaussian";
    case Sigmoid::kHyperbolic:
      return "hyperbolic";
    case Sigmoid::kLongTail:
      return "long_tail";
    case Sigmoid::kReciprocal:
      return "reciprocal";
    case Sigmoid::kCosine:
      return "cosine";
    case Sigmoid::kLinear:
      return "linear";
    case Sigmoid::kQuadratic:
      return "quadratic";
    case Sigmoid::kTanhSquared:
      return "tanh_squared";
  }
  return "unknown";
}

double ApplySigmoid(double d, double v, Sigmoid sigmoid) {
  const bool ok = AllowsZero(sigmoid) ? (v >= 0.0 && v < 1.0) : (v > 0.0 && v < 1.0);
  if (!ok) {
    throw Error(std::string("tolerance: value_at_margin ") + std::to_string(v) + " is outside " +
                (AllowsZero(sigmoid) ? "[0, 1)" : "(0, 1)") + " for the " + SigmoidName(sigmoid) +
                " sigmoid");
  }
  // Each sigmoid is scaled by s so that sigma(1) = v.
  switch (sigmoid) {
    case Sigmoid::kGaussian: {
      const double s = std::sqrt(-2.0 * std::log(v));
      return std::exp(-0.5 * (d * s) * (d * s));
    }
    case Sigmoid::kHyperbolic: {
      const double s = std::acosh(1.0 / v);
      return 1.0 / std::cosh(d * s);
    }
    case Sigmoid::kLongTail: {
      const double s = std::sqrt(1.0 / v - 1.0);
      return 1.0 / ((d * s) * (d * s) + 1.0);
    }
    case Sigmoid::kReciprocal: {
      const double s = 1.0 / v - 1.0;
      return 1.0 / (std::abs(d) * s + 1.0);
    }
    case Sigmoid::kCosine: {
      const double s = std::acos(2.0 * v - 1.0) / std::numbers::pi;
      const double ds = d * s;
      return std::abs(ds) < 1.0 ? (1.0 + std::cos(std::numbers::pi * ds)) / 2.0 : 0.0;
    }
    case Sigmoid::kLinear: {
      const double ds = d * (1.0 - v);
      return std::abs(ds) < 1.0 ? 1.0 - ds : 0.0;
    }
    case Sigmoid::kQuadratic: {
      const double ds = d * std::sqrt(1.0 - v);
      return std::abs(ds) < 1.0 ? 1.0 - ds * ds : 0.0;
    }
    case Sigmoid::kTanhSquared: {
      const double s = std::atanh(std::sqrt(1.0 - v));
      const double t = std::tanh(d * s);
      return 1.0 - t * t;
    }
  }
  throw Error("tolerance: unknown sigmoid");
}

double Tolerance(double x, double lower, double upper, double margin, Sigmoid sigmoid,
                 double value_at_margin) {
  if (lower > upper) {
    throw Error("tolerance: lower bound " + std::to_string(lower) + " exceeds upper bound " +
                std::to_string(upper));
  }
  if (margin < 0.0) throw Error("tolerance: negative margin " + std::to_string(margin));
  const bool in_bounds = lower <= x && x <= upper;
  if (margin == 0.0) return in_bounds ? 1.0 : 0.0;
  // As dm_control, the sigmoid (and its value_at_margin check) is evaluated even in bounds.
  const double d = in_bounds ? 0.0 : (x < lower ? lower - x : x - upper) / margin;
  const double value = ApplySigmoid(d, value_at_margin, sigmoid);
  return in_bounds ? 1.0 : value;
}

}  // namespace seer
