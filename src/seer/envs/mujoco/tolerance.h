// dm_control's rewards.tolerance: 1 inside [lower, upper], falling off outside with one of
// eight sigmoids so that the value is `value_at_margin` at distance `margin` from the bounds.
#pragma once

namespace seer {

enum class Sigmoid {
  kGaussian,
  kHyperbolic,
  kLongTail,
  kReciprocal,
  kCosine,
  kLinear,
  kQuadratic,
  kTanhSquared,
};

const char* SigmoidName(Sigmoid s);

// The sigmoid itself: sigma(0) = 1 and sigma(1) = value_at_margin; `d` is the distance from the
// bounds in units of the margin. Throws seer::Error when value_at_margin is out of the range
// the sigmoid allows ((0, 1), or [0, 1) for cosine, linear and quadratic).
double ApplySigmoid(double d, double value_at_margin, Sigmoid sigmoid);

// tolerance(x, bounds=(lower, upper), margin, sigmoid, value_at_margin). With margin 0 it is
// the indicator of the bounds. Throws seer::Error when lower > upper or margin < 0.
double Tolerance(double x, double lower, double upper, double margin = 0.0,
                 Sigmoid sigmoid = Sigmoid::kGaussian, double value_at_margin = 0.1);

}  // namespace seer
