// The probability that a Gaussian vector lies in the unit cylinder,
// P(y_1^2 + y_2^2 <= 1, |y_3| <= 1) for y ~ N(m, S) in three dimensions — the
// per-component PC of the cylinder zone in the Lambda-scaled frame (encounter.h)
// — as a rigorous bracket [lower, upper] with gaussian_ball.h's guarantees
// (docs/design.md#exact-pc). Write S as blocks S_hh (2 x 2), S_hz, S_zz.
//  0. Cheap bounds first: P <= min(P_slab, the half-plane bound of the disc),
//     and for a mean inside, P >= P_slab - P(||y_h - m_h|| > 1 - ||m_h||) with
//     the chi-square tail of tr(S_hh) chi^2_2.
//  1. S_hz = 0 (the paper's models keep horizontal and vertical apart): the
//     disc and the slab are independent, P = P_disc P_slab, bracketed by the
//     products of their brackets (UnitBallBracket in 2 dims; the slab's
//     closed form).
//  2. Otherwise condition on y_3 = z: y_h ~ N(m_h + k (z - m_z), C), k =
//     S_hz / S_zz, C = S_hh - S_hz S_hz' / S_zz fixed. Over an interval of z
//     the conditional mean stays within rho = |k| (half the interval's width)
//     of its value at the midpoint, and the unit disc around any such mean
//     contains the disc of radius 1 - rho and lies in that of radius 1 + rho
//     around the midpoint's mean: the interval contributes between its normal
//     mass times those two disc probabilities. Intervals are bisected where
//     the bracket is widest; the slab's normal mass beyond 8.5 standard
//     deviations counts in the upper bound only.
// Floating-point rounding: the ball brackets' allowance (64 eps, relative).
#ifndef CDR_CORE_PROBABILITY_GAUSSIAN_CYLINDER_H_
#define CDR_CORE_PROBABILITY_GAUSSIAN_CYLINDER_H_

#include "core/probability/ball_batch.h"
#include "core/probability/gaussian_ball.h"

namespace cdr {

// The bracket of P(y_1^2 + y_2^2 <= 1, |y_3| <= 1), y ~ N(mean, cov), `cov`
// symmetric positive semi-definite. Pure function, no allocation.
BallBracket UnitCylinderBracket(const Vector3d& mean, const Matrix3d& cov,
                                const BallBracketOptions& options = {});

// Step 0 alone (closed forms, no series).
BallBracket UnitCylinderQuickBracket(const Vector3d& mean, const Matrix3d& cov);

// Several problems with S_hz = 0 at once (the leaf loop of the exact PC): the
// discs through BallBracketBatch2, the slabs in closed form. Same brackets as
// UnitCylinderBracket.
struct CylinderBatch {
  int size = 0;  // <= kBallBatch
  double m1[kBallBatch], m2[kBallBatch], m3[kBallBatch];
  double s11[kBallBatch], s12[kBallBatch], s22[kBallBatch], s33[kBallBatch];
};

void CylinderBracketBatch(const CylinderBatch& batch, const BallBracketOptions& options,
                          BallBracket* out);

}  // namespace cdr

#endif  // CDR_CORE_PROBABILITY_GAUSSIAN_CYLINDER_H_
