// The batched 2-D series (ball_batch.h) against the one-by-one bracket it
// replaces: every lane's bracket overlaps the scalar one and is as tight, for
// full, partial and mixed batches, including lanes outside the batch's domain
// (rank 1, no variance, out of reach, a series too long) that fall back.
#include "core/probability/ball_batch.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/random/counter_rng.h"

namespace cdr {
namespace {

BallBracket Scalar(double m1, double m2, double s11, double s12, double s22, double t,
                   const BallBracketOptions& options) {
  Matrix3d cov = Matrix3d::Zero();
  cov(0, 0) = s11, cov(0, 1) = cov(1, 0) = s12, cov(1, 1) = s22;
  // The dead third direction: its squared mean is 1 - t.
  return UnitBallBracket(Vector3d(m1, m2, std::sqrt(std::max(0.0, 1.0 - t))), cov, 3, options);
}

TEST(BallBatch2, AgreesWithTheScalarBracketLaneByLane) {
  CounterRng rng(42, RandomStream::kSimulation, 1, 1, 1);
  BallBracketOptions options;
  options.rel_tolerance = 1e-6;
  int lanes = 0, fallbacks = 0;
  for (int round = 0; round < 200; ++round) {
    BallBatch2 batch;
    batch.size = 1 + round % kBallBatch;
    for (int i = 0; i < batch.size; ++i) {
      const int kind = static_cast<int>(rng.Uniform() * 10);
      const double sd1 = 0.02 + 0.5 * rng.Uniform(), sd2 = sd1 * (0.05 + 0.95 * rng.Uniform());
      const double a = 6.283185307179586 * rng.Uniform();
      const double c = std::cos(a), s = std::sin(a);
      batch.s11[i] = c * c * sd1 * sd1 + s * s * sd2 * sd2;
      batch.s22[i] = s * s * sd1 * sd1 + c * c * sd2 * sd2;
      batch.s12[i] = c * s * (sd1 * sd1 - sd2 * sd2);
      const double d = 2.0 * rng.Uniform(), b = 6.283185307179586 * rng.Uniform();
      batch.m1[i] = d * std::cos(b);
      batch.m2[i] = d * std::sin(b);
      batch.t[i] = 1.0 - 0.5 * rng.Uniform() * rng.Uniform();
      if (kind == 0) batch.s22[i] = batch.s12[i] = 0.0;             // rank 1
      if (kind == 1) batch.s11[i] = batch.s22[i] = batch.s12[i] = 0.0;  // no variance
      if (kind == 2) batch.t[i] = -0.1;                              // out of reach
      if (kind == 3) batch.s11[i] = batch.s22[i] = 1e-7, batch.s12[i] = 0.0;  // a long series
      fallbacks += kind <= 3;
    }
    BallBracket out[kBallBatch];
    BallBracketBatch2(batch, options, out);
    for (int i = 0; i < batch.size; ++i) {
      const BallBracket want = Scalar(batch.m1[i], batch.m2[i], batch.s11[i], batch.s12[i],
                                      batch.s22[i], batch.t[i], options);
      const std::string where = "round " + std::to_string(round) + " lane " + std::to_string(i);
      EXPECT_LE(out[i].lower, want.upper * (1 + 1e-12) + 1e-15) << where;
      EXPECT_GE(out[i].upper, want.lower * (1 - 1e-12) - 1e-15) << where;
      EXPECT_LE(out[i].width(), std::max(1e-11, 2e-6 * out[i].estimate) + want.width()) << where;
      ++lanes;
    }
  }
  EXPECT_GT(lanes, 800);
  EXPECT_GT(fallbacks, 100);
}

}  // namespace
}  // namespace cdr
