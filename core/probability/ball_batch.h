// UnitBallBracket for several two-dimensional problems at once — the inner loop
// of the exact PC, where a tree leaf's components are integrated together. A
// problem is P((m1 + e1)^2 + (m2 + e2)^2 <= t) with (e1, e2) ~ N(0, [s11 s12;
// s12 s22]): a 3-D ball problem with one direction of zero variance (a
// horizontal encounter has no vertical variance, t = 1 - mz^2; a vertical-plane
// one none across). Same method and guarantees as gaussian_ball.h's step 3
// (Ruben's series with its rigorous remainder), the series of all lanes run in
// lockstep so that the compiler vectorises them; lanes the batch cannot take
// (rank 1, a series too long, values that would underflow) go through
// AxesBracket one by one. Internal to core/probability.
#ifndef CDR_CORE_PROBABILITY_BALL_BATCH_H_
#define CDR_CORE_PROBABILITY_BALL_BATCH_H_

#include "core/probability/gaussian_ball.h"

namespace cdr {

inline constexpr int kBallBatch = 8;

struct BallBatch2 {
  int size = 0;  // <= kBallBatch
  double m1[kBallBatch], m2[kBallBatch];
  double s11[kBallBatch], s12[kBallBatch], s22[kBallBatch];
  double t[kBallBatch];  // squared radius left after the dead direction
};

// out[i] brackets problem i of `batch`. Pure function, no allocation.
void BallBracketBatch2(const BallBatch2& batch, const BallBracketOptions& options,
                       BallBracket* out);

// Three-dimensional problems whose covariance is a 2 x 2 block and one
// independent axis (a horizontal encounter with its own vertical
// uncertainty): P((m1 + e1)^2 + (m2 + e2)^2 + (m3 + e3)^2 <= 1), (e1, e2) ~
// N(0, [s11 s12; s12 s22]) independent of e3 ~ N(0, s33). The same series in
// three dimensions, lanes in lockstep; the rest one by one.
struct BallBatch3 {
  int size = 0;  // <= kBallBatch
  double m1[kBallBatch], m2[kBallBatch], m3[kBallBatch];
  double s11[kBallBatch], s12[kBallBatch], s22[kBallBatch], s33[kBallBatch];
};

void BallBracketBatch3(const BallBatch3& batch, const BallBracketOptions& options,
                       BallBracket* out);

}  // namespace cdr

#endif  // CDR_CORE_PROBABILITY_BALL_BATCH_H_
