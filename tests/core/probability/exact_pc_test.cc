// ExactPcEstimator against Monte Carlo at R = 10^6 on random Gaussian and
// mixture cases (2-D and 3-D, thin ellipsoids, far components), and the
// bookkeeping of its error bound (pruned weight, skipped components, early stop).
#include "core/probability/exact_pc.h"
#include "core/probability/binomial_bound.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/random/counter_rng.h"
#include "tests/core/probability/ball_reference.h"
#include "tests/testing/status_matchers.h"

namespace cdr {
namespace {

constexpr ProtectedZone kZone{5000.0, 1000.0};

Gaussian PositionGaussian(const Vector3d& pos, const Matrix3d& cov) {
  Gaussian g;
  g.mean = Vector5d(pos[0], 0.0, pos[1], 0.0, pos[2]);
  g.covariance = Matrix5d::Identity();
  constexpr int idx[3] = {kX, kY, kZ};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) g.covariance(idx[r], idx[c]) = cov(r, c);
  return g;
}

// A random position covariance in metres: sds along a random frame, the
// smallest up to `max_ratio` times below the largest; 2-D cases have none
// vertically.
Matrix3d RandomCovariance(CounterRng& rng, bool three_d, double max_ratio) {
  const double major = 300.0 + 2200.0 * rng.Uniform();
  const double ratio = std::pow(max_ratio, rng.Uniform());
  Eigen::Matrix3d basis = Eigen::Matrix3d::Identity();
  const double a = 6.283185307179586 * rng.Uniform();
  basis.topLeftCorner<2, 2>() << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  Vector3d sds(major, major / ratio, three_d ? 50.0 + 300.0 * rng.Uniform() : 0.0);
  return basis * sds.cwiseAbs2().asDiagonal() * basis.transpose();
}

struct Case {
  OwnshipPosition own;
  PredictedMixture mixture;
};

Case RandomCase(uint64_t seed) {
  CounterRng rng(seed, RandomStream::kSimulation, 5, 6, 7);
  const bool three_d = seed % 2 == 1;
  Case c;
  const Matrix3d own_cov = RandomCovariance(rng, three_d, 3.0) * 0.25;
  c.own.mean = Vector3d(0, 0, three_d ? 3000.0 : 0.0);
  c.own.factor = LowerFactorPsd<3>(own_cov);
  const int components = 1 + static_cast<int>(rng.Uniform() * 4);
  double total = 0.0;
  std::vector<double> w;
  for (int j = 0; j < components; ++j) w.push_back(0.2 + rng.Uniform()), total += w.back();
  for (int j = 0; j < components; ++j) {
    // Thin ellipsoids (sd ratio up to 20) and, for every fourth component,
    // one far away (12-30 km): it must be skipped or computed as ~0.
    const bool far = (seed + j) % 4 == 0;
    const double dist = far ? 12000.0 + 18000.0 * rng.Uniform() : 9000.0 * rng.Uniform();
    const double a = 6.283185307179586 * rng.Uniform();
    const double dz = three_d ? 600.0 * rng.Normal() : 0.0;
    const Vector3d pos(dist * std::cos(a), dist * std::sin(a), c.own.mean[2] + dz);
    MixtureComponent comp;
    comp.weight = w[j] / total;
    comp.state = PositionGaussian(pos, RandomCovariance(rng, three_d, 20.0));
    c.mixture.components.push_back(comp);
  }
  return c;
}

// Monte Carlo of the same PC: the difference per component is Gaussian with
// the summed covariance (eq. 13), all in the Lambda-scaled frame.
int64_t MonteCarloHits(const Case& c, int64_t samples, uint64_t seed) {
  const Vector3d scale(1 / kZone.horizontal_m, 1 / kZone.horizontal_m, 1 / kZone.vertical_m);
  const Matrix3d own_cov = c.own.factor * c.own.factor.transpose();
  std::vector<double> w;
  std::vector<Vector3d> means;
  std::vector<Matrix3d> factors;
  for (const MixtureComponent& comp : c.mixture.components) {
    w.push_back(comp.weight);
    means.push_back((c.own.mean - PositionOf(comp.state.mean)).cwiseProduct(scale));
    const Matrix3d s = scale.asDiagonal() *
                       (own_cov + PositionCovarianceOf(comp.state.covariance)) *
                       scale.asDiagonal();
    factors.push_back(LowerFactorPsd<3>(s));
  }
  return testing::MonteCarloBallHits(w, means, factors, samples, seed);
}

// Two-sided Clopper–Pearson interval at `level` (exact, conservative even
// for a handful of hits).
void ClopperPearson(int64_t hits, int64_t n, double level, double* lo, double* hi) {
  const double side = 1 - (1 - level) / 2;
  const int k = static_cast<int>(hits), m = static_cast<int>(n);
  *hi = ClopperPearsonUpper(k, m, side);
  *lo = hits == 0 ? 0.0 : 1 - ClopperPearsonUpper(m - k, m, side);
}

// 60 cases: the first 20 at R = 10^6, the rest at 2 10^5 (their interval is
// wider accordingly); each against the 99.9 % interval widened by the bound.
TEST(ExactPc, AgreesWithMonteCarloWithinTheCombinedErrorOnRandomCases) {
  int nontrivial = 0, skipped_far = 0;
  for (uint64_t seed = 0; seed < 60; ++seed) {
    const int64_t kSamples = seed < 20 ? 1'000'000 : 200'000;
    const Case c = RandomCase(seed);
    auto est = ExactPcEstimator::Create({{c.mixture}}, kZone, 1, {});
    ASSERT_THAT(est, testing::IsOk());
    const PcResult r = (*est)->Evaluate(0, 1, c.own);
    ASSERT_TRUE(r.exact);
    EXPECT_LE(r.error_bound, 1e-8) << seed;
    EXPECT_DOUBLE_EQ(r.upper_bound, r.pc + r.error_bound);
    const int64_t hits = MonteCarloHits(c, kSamples, seed);
    double lo, hi;
    ClopperPearson(hits, kSamples, 0.999, &lo, &hi);
    EXPECT_GE(r.pc, lo - r.error_bound) << "seed " << seed << " MC " << hits;
    EXPECT_LE(r.pc, hi + r.error_bound) << "seed " << seed << " MC " << hits;
    if (r.pc > 1e-4 && r.pc < 0.999) ++nontrivial;
    for (const MixtureComponent& comp : c.mixture.components)
      if ((PositionOf(comp.state.mean) - c.own.mean).head<2>().norm() > 12000.0) ++skipped_far;
  }
  // The cases exercise the interesting range, and far components occur.
  EXPECT_GE(nontrivial, 30);
  EXPECT_GE(skipped_far, 10);
}

TEST(ExactPc, ErrorBoundCarriesPrunedWeightAndDecidesTheConflict) {
  // One component well clear (PC ~ 1e-5) and 2e-3 of weight pruned away: the
  // estimate stays below delta but the bound makes it a conflict.
  Case c;
  c.own.mean = Vector3d::Zero();
  c.own.factor = Matrix3d::Identity() * 100.0;
  c.own.factor(2, 2) = 0.0;
  MixtureComponent comp;
  comp.weight = 0.998;
  comp.state = PositionGaussian(Vector3d(9000, 0, 0), Vector3d(1e6, 1e6, 0).asDiagonal());
  c.mixture.components = {comp};
  c.mixture.discarded_weight = 2e-3;
  ExactPcOptions options;
  options.threshold = 1e-3;
  auto est = ExactPcEstimator::Create({{c.mixture}}, kZone, 1, options);
  ASSERT_THAT(est, testing::IsOk());
  const PcResult r = (*est)->Evaluate(0, 1, c.own);
  EXPECT_LT(r.pc, 1e-3);
  EXPECT_GT(r.pc, 0.0);
  EXPECT_GE(r.error_bound, 2e-3);
  EXPECT_TRUE(r.conflict);
  // Without the pruned weight: no conflict, and the estimate is unchanged.
  c.mixture.discarded_weight = 0.0;
  auto clean = ExactPcEstimator::Create({{c.mixture}}, kZone, 1, options);
  ASSERT_THAT(clean, testing::IsOk());
  const PcResult q = (*clean)->Evaluate(0, 1, c.own);
  EXPECT_FALSE(q.conflict);
  EXPECT_DOUBLE_EQ(q.pc, r.pc);
  EXPECT_LT(q.error_bound, 1e-9);
}

TEST(ExactPc, StopsEarlyOnlyWithAConflictAboveTheRequestedLevel) {
  Case c;
  c.own.mean = Vector3d::Zero();
  c.own.factor = Matrix3d::Identity() * 100.0;
  for (int j = 0; j < 6; ++j) {
    MixtureComponent comp;
    comp.weight = 1.0 / 6;
    comp.state = PositionGaussian(Vector3d(1000.0 * j, 0, 0), Matrix3d::Identity() * 4e4);
    c.mixture.components.push_back(comp);
  }
  auto est = ExactPcEstimator::Create({{c.mixture}}, kZone, 1, {});
  ASSERT_THAT(est, testing::IsOk());
  const PcResult full = (*est)->Evaluate(0, 1, c.own);
  ASSERT_TRUE(full.exact);
  EXPECT_GT(full.pc, 0.5);
  const PcResult early = (*est)->Evaluate(0, 1, c.own, 0.1);
  EXPECT_FALSE(early.exact);
  EXPECT_TRUE(early.conflict);
  EXPECT_GT(early.pc, 0.1);
  EXPECT_LE(early.pc, full.pc + 1e-12);
  EXPECT_GE(early.upper_bound, full.pc - 1e-12);  // the unseen weight is in the bound
}

TEST(ExactPc, RejectsBadInput) {
  EXPECT_THAT(ExactPcEstimator::Create({{}}, kZone, 1, {}),
              testing::StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(ExactPcEstimator::Create({}, ProtectedZone{0.0, 1.0}, 1, {}),
              testing::StatusIs(absl::StatusCode::kInvalidArgument));
}

}  // namespace
}  // namespace cdr
