// The probability that a Gaussian vector lies in the unit ball,
// P(||y|| <= 1) for y ~ N(m, S) in 1..3 dimensions — the per-component PC of
// eq. 13 in the Lambda-scaled frame (y = Lambda (x_A - x_B), S = Lambda (P_A + P_B) Lambda).
//
// Method: with S = V diag(l_j) V', ||y||^2 = c0 + sum_j l_j (z_j + b_j)^2 over
// the directions with l_j > 0 (z_j standard normal, b_j = (V'm)_j / sqrt(l_j)),
// where c0 collects the squared mean along directions of zero variance
// (rank-deficient S: e.g. no vertical variance in a horizontal encounter turns
// the 3-D problem into a 2-D one). That is a noncentral generalized chi-square
// CDF at t = 1 - c0, evaluated by Ruben's series (Ruben 1962; Farebrother 1984,
// AS 204): with beta = min_j l_j,
//   P(Q <= t) = sum_k e_k F_{r+2k}(t / beta),
// F_nu the central chi-square CDF with nu degrees of freedom, r the rank. With
// beta <= min l_j every e_k >= 0 and sum_k e_k = 1, and F_nu decreases in nu,
// so stopping after K terms leaves an error in
//   [0, (1 - sum_{k<=K} e_k) F_{r+2K+2}(t / beta)]
// — a rigorous, computable bound (plus a floating-point allowance). This is why
// Ruben's series is used rather than Imhof/Davies inversion, whose quadrature
// error needs bounds on an oscillating integrand. The e_k come from an O(K r)
// recurrence with positive terms only (no cancellation). The cost grows with
// the eigenvalue ratio max l / min l (weights decay like (1 - min l / max l)^k)
// and with the noncentrality sum b_j^2 (weights peak near k = sum b_j^2 / 2);
// at `max_terms` the series stops and the bound says what is left.
#ifndef CDR_CORE_PROBABILITY_GAUSSIAN_BALL_H_
#define CDR_CORE_PROBABILITY_GAUSSIAN_BALL_H_

#include "core/common/linalg.h"

namespace cdr {

struct GaussianBallOptions {
  // Stop the series once the bound on the remaining terms is at most this.
  double tolerance = 1e-10;
  // Hard cap on series terms; past it the bound carries what is left.
  int max_terms = 20000;
  // Eigenvalues below this (Lambda-scaled variance, i.e. a standard deviation
  // under 1e-6 of the zone radius) are treated as exactly zero (rank deficiency).
  double zero_variance = 1e-12;
};

struct BallProbability {
  double probability = 0.0;  // the computed value
  // |truth - probability| <= error_bound: the series' remainder (one-sided,
  // truth above) plus a floating-point allowance of 4 eps per term.
  double error_bound = 0.0;
  int terms = 0;             // series terms used (0: closed form or t <= 0)
};

// P(||y|| <= 1) for y ~ N(mean, cov) in the leading `dim` (1..3) coordinates;
// `cov` symmetric positive semi-definite. Pure function, no allocation.
BallProbability UnitBallProbability(const Vector3d& mean, const Matrix3d& cov, int dim,
                                    const GaussianBallOptions& options = {});

// P(sum_j l_j (z_j + b_j)^2 <= t) for r = 1..3 positive weights l_j (Ruben's
// series as above); the building block of UnitBallProbability.
BallProbability QuadraticFormCdf(const double* weights, const double* offsets, int r, double t,
                                 const GaussianBallOptions& options = {});

// An upper bound of P(||y|| <= 1) that costs no eigen-decomposition: the ball
// lies in the half-space {u'y <= 1} with u = mean / ||mean||, so
// P <= Phi((1 - ||mean||) / sqrt(u' cov u)). Returns 1 when ||mean|| <= 1.
double UnitBallTailBound(const Vector3d& mean, const Matrix3d& cov);

}  // namespace cdr

#endif  // CDR_CORE_PROBABILITY_GAUSSIAN_BALL_H_
