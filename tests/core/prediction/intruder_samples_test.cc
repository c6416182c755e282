// Monte Carlo intruder samples: deterministic in the draws, keyed by sample,
// and distributed as the model says (closed forms for simple intruders).
#include "core/prediction/intruder_samples.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "core/random/standard_draws.h"
#include "tests/core/testing_encounters.h"
#include "tests/testing/status_matchers.h"

namespace cdr {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::StatusIs;

Intruder Paper() {
  Gaussian g;
  g.mean = testing::StateVector(5000, -150, 2000, 30, 3000);
  g.covariance = testing::DiagonalCovariance(150, 4, 0);
  return testing::PaperIntruder(g, 5.0, 0.0);
}

TEST(SampleTrajectories, IsAPureFunctionOfTheDrawsAndKeyedBySample) {
  const Intruder in = Paper();
  const auto small = ComputeStandardDraws(8, 0, 100, 6);
  const auto large = ComputeStandardDraws(8, 0, 300, 6);
  auto a = SampleTrajectories(in, 5.0, 6, *small);
  auto b = SampleTrajectories(in, 5.0, 6, *small);
  auto c = SampleTrajectories(in, 5.0, 6, *large);
  ASSERT_THAT(a, IsOk());
  ASSERT_THAT(c, IsOk());
  EXPECT_EQ(a->x, b->x);
  EXPECT_EQ(a->y, b->y);
  EXPECT_EQ(a->z, b->z);
  for (int n = 1; n <= 6; ++n)
    for (int r = 0; r < 100; ++r) ASSERT_EQ(a->At(n, r), c->At(n, r)) << n << "," << r;
  // A shorter horizon gives the same first steps.
  auto d = SampleTrajectories(in, 5.0, 4, *small);
  ASSERT_THAT(d, IsOk());
  for (int n = 1; n <= 4; ++n)
    for (int r = 0; r < 100; ++r) ASSERT_EQ(a->At(n, r), d->At(n, r));
}

TEST(SampleTrajectories, NoiseFreeSingleModeIntruderFliesItsCircle) {
  // One mode (CT 1.5 deg/s, climbing 4 m/s), no uncertainty: every sample is
  // on the closed-form circle x(t) = x0 + (sin wt vx - (1 - cos wt) vy) / w.
  Intruder in;
  in.modes = {{"CT", 1.5, 4.0}};
  in.transition_probabilities = {1.0};
  in.noise = {0.0, 0.0};
  Gaussian g;
  g.mean = testing::StateVector(100, 120, -50, 80, 1000);
  in.filter = {{0, 1.0, g}};
  const auto draws = ComputeStandardDraws(1, 0, 50, 10);
  auto cloud = SampleTrajectories(in, 5.0, 10, *draws);
  ASSERT_THAT(cloud, IsOk());
  const double w = 1.5 * std::numbers::pi / 180;
  for (int n = 1; n <= 10; ++n) {
    const double t = 5.0 * n;
    const Vector3d expect(100 + (std::sin(w * t) * 120 - (1 - std::cos(w * t)) * 80) / w,
                          -50 + ((1 - std::cos(w * t)) * 120 + std::sin(w * t) * 80) / w,
                          1000 + 4.0 * t);
    for (int r = 0; r < 50; ++r)
      ASSERT_LE((cloud->At(n, r) - expect).norm(), 1e-6) << "step " << n << " sample " << r;
  }
}

TEST(SampleTrajectories, ConstantVelocityWithNoiseHasTheKalmanMoments) {
  // One CV mode: the position at step n is Gaussian with the Kalman
  // prediction's mean and variance, accumulated here by hand on one axis.
  Intruder in;
  in.modes = {{"CV", 0.0, 0.0}};
  in.transition_probabilities = {1.0};
  in.noise = {3.0, 0.0};
  Gaussian g;
  g.mean = testing::StateVector(0, 100, 0, -50, 500);
  g.covariance = testing::DiagonalCovariance(80, 3, 0);
  in.filter = {{0, 1.0, g}};
  const int r_count = 20000;
  const auto draws = ComputeStandardDraws(77, 0, r_count, 6);
  auto cloud = SampleTrajectories(in, 5.0, 6, *draws);
  ASSERT_THAT(cloud, IsOk());
  const double t = 5.0, q = 3.0;
  double pxx = 80 * 80, pxv = 0, pvv = 9;  // one horizontal axis
  for (int n = 1; n <= 6; ++n) {
    // F = [[1, T], [0, 1]], Q = q^2 [[T^4/4, T^3/2], [T^3/2, T^2]].
    const double nxx = pxx + 2 * t * pxv + t * t * pvv + q * q * std::pow(t, 4) / 4;
    const double nxv = pxv + t * pvv + q * q * std::pow(t, 3) / 2;
    const double nvv = pvv + q * q * t * t;
    pxx = nxx, pxv = nxv, pvv = nvv;
    double sx = 0, sy = 0, sxx = 0, syy = 0;
    for (int r = 0; r < r_count; ++r) {
      const Vector3d p = cloud->At(n, r);
      sx += p[0], sy += p[1];
      sxx += p[0] * p[0], syy += p[1] * p[1];
    }
    const double mx = sx / r_count, my = sy / r_count;
    const double vx = sxx / r_count - mx * mx, vy = syy / r_count - my * my;
    const double se_mean = std::sqrt(pxx / r_count), se_var = pxx * std::sqrt(2.0 / r_count);
    EXPECT_NEAR(mx, 100 * t * n, 5 * se_mean) << "step " << n;
    EXPECT_NEAR(my, -50 * t * n, 5 * se_mean) << "step " << n;
    EXPECT_NEAR(vx, pxx, 5 * se_var) << "step " << n;
    EXPECT_NEAR(vy, pxx, 5 * se_var) << "step " << n;
  }
}

TEST(SampleMixtures, ChoosesComponentsByWeightAndDrawsEachGaussian) {
  // Two well-separated components with a correlated covariance.
  std::vector<PredictedMixture> mixtures(2);
  for (PredictedMixture& mix : mixtures) {
    MixtureComponent a, b;
    a.weight = 0.3;
    a.state.mean = testing::StateVector(-1e5, 0, 0, 0, 0);
    a.state.covariance = testing::DiagonalCovariance(100, 0, 0);
    b.weight = 0.7;
    b.state.mean = testing::StateVector(1e5, 0, 2000, 0, 300);
    Matrix3d pos;
    pos << 400 * 400, 0.5 * 400 * 200, 0, 0.5 * 400 * 200, 200 * 200, 0, 0, 0, 50 * 50;
    b.state.covariance = Matrix5d::Zero();
    const int idx[3] = {kX, kY, kZ};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) b.state.covariance(idx[i], idx[j]) = pos(i, j);
    mix.components = {a, b};
  }
  const int r_count = 40000;
  const auto draws = ComputeStandardDraws(5, 0, r_count, 2);
  const SampleCloud cloud = SampleMixtures(mixtures, *draws);
  ASSERT_EQ(cloud.steps, 2);
  ASSERT_EQ(cloud.samples, r_count);
  for (int n = 1; n <= 2; ++n) {
    int count_b = 0;
    Vector3d sum = Vector3d::Zero();
    Matrix3d sq = Matrix3d::Zero();
    for (int r = 0; r < r_count; ++r) {
      const Vector3d p = cloud.At(n, r);
      if (p[0] > 0) {
        ++count_b;
        const Vector3d d = p - Vector3d(1e5, 2000, 300);
        sum += d;
        sq += d * d.transpose();
      }
    }
    EXPECT_NEAR(count_b / double(r_count), 0.7, 5 * std::sqrt(0.21 / r_count));
    const Vector3d mean = sum / count_b;
    const Matrix3d cov = sq / count_b - mean * mean.transpose();
    EXPECT_NEAR(mean[0], 0, 5 * 400 / std::sqrt(count_b));
    EXPECT_NEAR(mean[1], 0, 5 * 200 / std::sqrt(count_b));
    EXPECT_NEAR(mean[2], 0, 5 * 50 / std::sqrt(count_b));
    EXPECT_NEAR(cov(0, 0), 160000, 5 * 160000 * std::sqrt(2.0 / count_b));
    EXPECT_NEAR(cov(1, 1), 40000, 5 * 40000 * std::sqrt(2.0 / count_b));
    EXPECT_NEAR(cov(2, 2), 2500, 5 * 2500 * std::sqrt(2.0 / count_b));
    // Correlation 0.5: se of the sample correlation ~ (1 - rho^2)/sqrt(n).
    EXPECT_NEAR(cov(0, 1) / std::sqrt(cov(0, 0) * cov(1, 1)), 0.5, 5 * 0.75 / std::sqrt(count_b));
    EXPECT_NEAR(cov(0, 2) / std::sqrt(cov(0, 0) * cov(2, 2)), 0.0, 5 / std::sqrt(count_b));
  }
}

// Zero-probability categories must never be drawn. Mode 1 (climbing at
// 100 m/s) cannot be entered (pi column 1 is zero) and the second filter
// component has weight 0; both would show as a jump in z.
Intruder ZeroProbabilityClimber() {
  Intruder in;
  in.modes = {{"CV", 0.0, 0.0}, {"CLIMB", 0.0, 100.0}};
  in.transition_probabilities = {1.0, 0.0, 1.0, 0.0};
  in.noise = {0.0, 0.0};
  Gaussian g;
  g.mean = testing::StateVector(0, 100, 0, 0, 1000);
  Gaussian never = g;
  never.mean[kZ] = 9000;
  in.filter = {{0, 1.0, g}, {0, 0.0, never}};
  return in;
}

int CountOffLevel(const SampleCloud& cloud, double z) {
  int bad = 0;
  for (int n = 1; n <= cloud.steps; ++n)
    for (int r = 0; r < cloud.samples; ++r) bad += cloud.At(n, r)[2] != z;
  return bad;
}

TEST(SampleTrajectories, NeverDrawsAZeroProbabilityModeOrComponent) {
  const Intruder in = ZeroProbabilityClimber();
  // Seeds whose draws once held a uniform rounded to 1.0f (see
  // StandardDraws.UniformsStayBelowOneAfterRoundingToFloat).
  for (uint64_t seed : {1664ull, 3959ull, 6402ull, 137897ull}) {
    const auto draws = ComputeStandardDraws(seed, 0, 1000, 10);
    auto cloud = SampleTrajectories(in, 5.0, 10, *draws);
    ASSERT_THAT(cloud, IsOk());
    EXPECT_EQ(CountOffLevel(*cloud, 1000.0), 0) << "seed " << seed;
  }
  // The largest uniform a float can hold below 1, and 0, in every slot.
  for (float u : {std::nextafter(1.0f, 0.0f), 0.0f}) {
    auto draws = ComputeStandardDraws(1, 0, 16, 4);
    std::fill(draws->initial_uniform.begin(), draws->initial_uniform.end(), u);
    std::fill(draws->step_uniform.begin(), draws->step_uniform.end(), u);
    auto cloud = SampleTrajectories(in, 5.0, 4, *draws);
    ASSERT_THAT(cloud, IsOk());
    EXPECT_EQ(CountOffLevel(*cloud, 1000.0), 0) << "u = " << u;
  }
}

TEST(SampleMixtures, NeverDrawsAZeroWeightComponent) {
  std::vector<PredictedMixture> mixtures(10);
  for (PredictedMixture& m : mixtures) {
    MixtureComponent zero_first, a, zero_last;
    zero_first.weight = 0.0;
    zero_first.state.mean[kZ] = -9000;
    a.weight = 1.0;
    zero_last.weight = 0.0;
    zero_last.state.mean[kZ] = 9000;
    m.components = {zero_first, a, zero_last};
  }
  const auto draws = ComputeStandardDraws(1664, 0, 1000, 10);
  EXPECT_EQ(CountOffLevel(SampleMixtures(mixtures, *draws), 0.0), 0);
  for (float u : {std::nextafter(1.0f, 0.0f), 0.0f}) {
    auto edge = ComputeStandardDraws(1, 0, 16, 10);
    std::fill(edge->step_uniform.begin(), edge->step_uniform.end(), u);
    EXPECT_EQ(CountOffLevel(SampleMixtures(mixtures, *edge), 0.0), 0) << "u = " << u;
  }
}

TEST(SampleIntruder, UsesTheGivenPredictionWhenThereIsOne) {
  Intruder in = Paper();
  const auto draws = ComputeStandardDraws(3, 0, 200, 3);
  for (int n = 0; n < 3; ++n) {
    Gaussian g;
    g.mean = testing::StateVector(1000.0 * (n + 1), 0, -7, 0, 42);
    in.predicted.push_back({{1.0, g}});
  }
  auto cloud = SampleIntruder(in, 5.0, 3, *draws);
  ASSERT_THAT(cloud, IsOk());
  for (int n = 1; n <= 3; ++n)
    for (int r = 0; r < 200; ++r) ASSERT_EQ(cloud->At(n, r), Vector3d(1000.0 * n, -7, 42));
  // Without the prediction it samples the MJLS (the same as SampleTrajectories).
  in.predicted.clear();
  auto mjls = SampleIntruder(in, 5.0, 3, *draws);
  auto direct = SampleTrajectories(in, 5.0, 3, *draws);
  ASSERT_THAT(mjls, IsOk());
  EXPECT_EQ(mjls->x, direct->x);
  EXPECT_EQ(mjls->y, direct->y);
}

TEST(SampleTrajectories, RejectsAnIntruderWithoutFilterOrTooFewDraws) {
  Intruder in = Paper();
  const auto draws = ComputeStandardDraws(3, 0, 10, 3);
  EXPECT_THAT(SampleTrajectories(in, 5.0, 4, *draws), StatusIs(absl::StatusCode::kInvalidArgument));
  in.filter.clear();
  EXPECT_THAT(SampleTrajectories(in, 5.0, 3, *draws), StatusIs(absl::StatusCode::kInvalidArgument));
}

}  // namespace
}  // namespace cdr
