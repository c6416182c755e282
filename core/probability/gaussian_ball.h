// The probability that a Gaussian vector lies in the unit ball,
// P(||y|| <= 1) for y ~ N(m, S) in 1..3 dimensions — the per-component PC of
// eq. 13 in the Lambda-scaled frame (y = Lambda (x_A - x_B), S = Lambda (P_A + P_B) Lambda) —
// as a rigorous bracket [lower, upper] that contains the true value.
//
// With S = V diag(l_j) V', ||y||^2 = c0 + sum_j l_j (z_j + b_j)^2 over the
// directions with l_j > 0 (z_j standard normal, b_j = (V'm)_j / sqrt(l_j));
// c0 collects the squared mean along directions of exactly zero variance (a
// horizontal encounter has no vertical variance: the 3-D problem is 2-D).
// The bracket comes from the cheapest of these that reaches the requested
// width, each rigorous on its own (docs/design.md#exact-pc):
//   1. Bounds that cost no series: the half-space {u'y <= 1}, u = m / ||m||,
//      contains the ball, so P <= Phi((1 - ||m||) / sqrt(u'Su)); for a mean
//      inside, P >= 1 - P(||y - m|| > 1 - ||m||) with the chi-square tail of
//      l_max chi^2_r (which dominates ||y - m||^2).
//   2. One dimension: the closed form Phi((1 - m)/s) - Phi((-1 - m)/s).
//   3. Ruben's series (Ruben 1962; Farebrother 1984, AS 204): with
//      beta = min_j l_j, P(Q <= t) = sum_k e_k F_{r+2k}(t / beta), F_nu the central
//      chi-square CDF; every e_k >= 0, sum_k e_k = 1 and F_nu decreases in nu,
//      so stopping after K terms leaves an error in
//      [0, (1 - sum_{k<=K} e_k) F_{r+2K+2}(t / beta)]. It needs about
//      t / (2 beta) terms: fine unless some direction is thin.
//   4. Near-point covariances (every variance below 1e-8 t): the ball is flat
//      on their scale; with s = u'y, u = m / ||m||, P <= P(s <= R) and the ball
//      contains {|s| <= R - h, ||y_perp||^2 <= 2Rh - h^2}, R = sqrt(t), so
//      P >= P(|s| <= R - h) - P(||y_perp||^2 > 2Rh - h^2).
//   5. A thin direction (the series would need too many terms): condition on
//      it. Given z_k the other principal coordinates are independent of it, and
//      the conditional probability is the lower-dimensional problem with
//      t - y_k^2 in place of t, which decreases in |y_k|. Over an interval of
//      z_k on which |y_k| is monotone, the contribution lies between the
//      interval's normal mass times the inner bracket at its far and at its near
//      end; intervals are bisected where the bracket is widest. The mass beyond
//      |z_k| = 8.5 (2e-17) counts in the upper bound only.
// Floating-point rounding is covered by a relative allowance of 64 eps.
#ifndef CDR_CORE_PROBABILITY_GAUSSIAN_BALL_H_
#define CDR_CORE_PROBABILITY_GAUSSIAN_BALL_H_

#include "core/common/linalg.h"

namespace cdr {

struct BallBracketOptions {
  // Refine until upper - lower <= max(abs_tolerance, rel_tolerance * estimate)
  // where a method allows (the cheap bounds of step 1 stop as soon as they do).
  double abs_tolerance = 1e-14;
  double rel_tolerance = 1e-6;
  // Ruben's series is used when it needs at most this many terms (predicted
  // from the smallest variance); otherwise the thinnest direction is
  // conditioned on (step 5).
  int max_terms = 30000;
  // Step 5: most intervals per conditioned direction (at least the 16 of its
  // initial grid). Its bracket narrows like 1 / intervals, so a thin
  // direction that matters is only as tight as this allows (a few per cent
  // at 64, a few per mille at 512).
  int max_intervals = 64;
};

// lower <= P <= upper, always; `estimate` is the method's best value in
// between (the midpoint for brackets built from bounds).
struct BallBracket {
  double lower = 0.0;
  double upper = 0.0;
  double estimate = 0.0;
  double width() const { return upper - lower; }
};

// The bracket of P(||y|| <= 1) for y ~ N(mean, cov) in the leading `dim`
// (1..3) coordinates; `cov` symmetric positive semi-definite. Pure function,
// no allocation.
BallBracket UnitBallBracket(const Vector3d& mean, const Matrix3d& cov, int dim,
                            const BallBracketOptions& options = {});

// The same problem on independent principal axes: P(sum_j (sqrt(l_j) z_j +
// p_j)^2 <= t) for r = 0..3 variances l_j > 0 and means p_j.
BallBracket AxesBracket(const double* variances, const double* means, int r, double t,
                        const BallBracketOptions& options = {});

// Only step 1's bounds (no series, no eigen-decomposition): the half-space
// upper bound and, for a mean inside the ball, the shell lower bound with
// l_max bounded by the trace. Used to rank components before any integration.
BallBracket UnitBallQuickBracket(const Vector3d& mean, const Matrix3d& cov);

// The half-space upper bound of step 1 alone: Phi((1 - ||mean||) /
// sqrt(u' cov u)); 1 when ||mean|| <= 1.
double UnitBallTailBound(const Vector3d& mean, const Matrix3d& cov);

// Phi(x), the standard normal CDF, computed from erfc so that the lower tail
// keeps its relative accuracy.
double NormalCdf(double x);

}  // namespace cdr

#endif  // CDR_CORE_PROBABILITY_GAUSSIAN_BALL_H_
