// Pieces shared by the ball-probability brackets (gaussian_ball.cc,
// ball_batch.cc): rounding allowances, bracket construction and the table of
// reciprocals the series use. Internal to core/probability.
#ifndef CDR_CORE_PROBABILITY_INTERNAL_BALL_COMMON_H_
#define CDR_CORE_PROBABILITY_INTERNAL_BALL_COMMON_H_

#include <algorithm>
#include <limits>

#include "core/probability/gaussian_ball.h"

namespace cdr::internal {

inline constexpr double kEps = std::numeric_limits<double>::epsilon();
// Relative allowance for floating-point rounding in every bracket.
inline constexpr double kRounding = 64.0 * kEps;
// exp() of anything below this underflows to a subnormal or zero.
inline constexpr double kLogTiny = -700.0;

inline double Clamp01(double x) { return std::clamp(x, 0.0, 1.0); }

// The bracket [lower, upper] clamped to [0, 1], estimate at the midpoint.
inline BallBracket Make(double lower, double upper) {
  BallBracket b;
  b.lower = Clamp01(lower);
  b.upper = std::max(b.lower, Clamp01(upper));
  b.estimate = 0.5 * (b.lower + b.upper);
  return b;
}

// `b` widened by the relative rounding allowance and `absolute`.
inline BallBracket Widen(BallBracket b, double absolute) {
  b.lower = std::max(0.0, b.lower * (1.0 - kRounding) - absolute);
  b.upper = std::min(1.0, b.upper * (1.0 + kRounding) + absolute);
  return b;
}

// The end of Ruben's series: partial sum `prob` (a lower bound), remainder
// bound `bound`, the series' rounding allowance.
inline BallBracket SeriesBracket(double prob, double bound, double rounding) {
  BallBracket out = Make(prob, prob + bound);
  out.estimate = std::min(prob + 0.5 * bound, out.upper);
  return Widen(out, rounding);
}

// 1 / k for k = 0..kReciprocals (entry 0 is 0): the series' divisions
// become products.
inline constexpr int kReciprocals = 65536;
const double* Reciprocals();

}  // namespace cdr::internal

#endif  // CDR_CORE_PROBABILITY_INTERNAL_BALL_COMMON_H_
