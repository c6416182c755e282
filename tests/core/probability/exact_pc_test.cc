// ExactPcEstimator against Monte Carlo at R = 10^6 on random Gaussian and
// mixture cases (2-D and 3-D, thin ellipsoids, far components), and the
// bookkeeping of its error bound (pruned weight, skipped components, early stop).
#include "core/probability/exact_pc.h"
#include "core/probability/component_tree.h"
#include "core/probability/binomial_bound.h"
#include "core/probability/gaussian_ball.h"
#include "core/prediction/mixture_prediction.h"

#include <cmath>
#include <string>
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
    // The stated accuracy of a full value: 1 % or a ten-thousandth of delta.
    EXPECT_LE(r.error_bound, std::max(1e-2 * r.pc, 1e-4 * ExactPcOptions{}.threshold)) << seed;
    EXPECT_LE(r.upper_bound, r.pc + r.error_bound) << seed;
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
  EXPECT_EQ(r.pruned_weight, 2e-3);  // reported apart from the numerical error
  EXPECT_TRUE(r.conflict);
  // Without the pruned weight: no conflict, and the estimate is unchanged.
  c.mixture.discarded_weight = 0.0;
  auto clean = ExactPcEstimator::Create({{c.mixture}}, kZone, 1, options);
  ASSERT_THAT(clean, testing::IsOk());
  const PcResult q = (*clean)->Evaluate(0, 1, c.own);
  EXPECT_FALSE(q.conflict);
  EXPECT_NEAR(q.pc, r.pc, 1e-2 * r.pc);
  EXPECT_EQ(q.pruned_weight, 0.0);
  EXPECT_LE(q.error_bound, 1e-2 * q.pc);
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
  // Asked to refine only below 0.1: it stops once the lower bound passes it
  // (pc is then that lower bound), or has ranking accuracy (1 %) by then.
  const PcResult early = (*est)->Evaluate(0, 1, c.own, 0.1);
  EXPECT_TRUE(early.conflict);
  if (!early.exact) EXPECT_GT(early.pc, 0.1);
  EXPECT_LE(early.pc - early.error_bound, full.pc + full.error_bound);
  EXPECT_GE(early.upper_bound, full.pc - full.error_bound);  // the unseen weight is in the bound
  // Decision only (0): a lower bound that reaches delta, no more.
  const PcResult decided = (*est)->Evaluate(0, 1, c.own, 0.0);
  EXPECT_TRUE(decided.conflict);
  EXPECT_GE(decided.pc, 1e-3);
  EXPECT_LE(decided.pc, full.pc + full.error_bound);
}

// A realistic mixture: the paper's intruder model (CV, CT +-1 deg/s, its mu_0
// and pi, q = 5 m/s^2; with vertical modes and noise in 3-D), expanded exactly
// over `steps` steps with identical components merged.
std::vector<PredictedMixture> PaperMixtures(bool three_d, int steps, uint64_t seed) {
  CounterRng rng(seed, RandomStream::kSimulation, 3, 1, 4);
  Intruder in;
  in.modes = {{"CV", 0.0, 0.0}, {"CT+1", 1.0, three_d ? 10.0 : 0.0},
              {"CT-1", -1.0, three_d ? -10.0 : 0.0}};
  in.transition_probabilities = {0.8, 0.1, 0.1, 0.9, 0.1, 0.0, 0.9, 0.0, 0.1};
  in.noise = {5.0, three_d ? 1.0 : 0.0};
  Gaussian g;
  g.mean = Vector5d(15000.0 * rng.Uniform(), -200.0 + 40 * rng.Normal(), 3000.0 * rng.Normal(),
                    30.0 * rng.Normal(), 0.0);
  const double sd[5] = {200, 5.5, 200, 5.5, three_d ? 30.0 : 0.0};
  for (int k = 0; k < 5; ++k) g.covariance(k, k) = sd[k] * sd[k];
  for (int mode = 0; mode < 3; ++mode) in.filter.push_back({mode, mode == 0 ? 0.8 : 0.1, g});
  MixturePredictionOptions options;
  options.merge_identical = true;
  return PredictMixture(in, 5.0, steps, options).value();
}

// The brute-force reference: every component integrated on its own to 1e-9.
void BruteForce(const PredictedMixture& mixture, const OwnshipPosition& own, double* lower,
                double* upper) {
  const Vector3d scale(1 / kZone.horizontal_m, 1 / kZone.horizontal_m, 1 / kZone.vertical_m);
  const Matrix3d own_cov = own.factor * own.factor.transpose();
  BallBracketOptions tight;
  tight.rel_tolerance = 1e-9;
  tight.abs_tolerance = 1e-18;
  *lower = *upper = 0.0;
  for (const MixtureComponent& c : mixture.components) {
    const Vector3d m = (own.mean - PositionOf(c.state.mean)).cwiseProduct(scale);
    const Matrix3d s = scale.asDiagonal() * (own_cov + PositionCovarianceOf(c.state.covariance)) *
                       scale.asDiagonal();
    const BallBracket b = UnitBallBracket(m, s, 3, tight);
    *lower += c.weight * b.lower;
    *upper += c.weight * b.upper;
  }
}

// The tree, its bounds (half-space, Taylor, log-concave) and the refinement
// against integrating every component, at ownship positions from the
// mixture's core to its far tail: the bracket always holds, a conflict is
// decided the same way whatever the caller asks for next, and a full value
// meets its stated accuracy.
TEST(ExactPc, TreeBracketsMatchIntegratingEveryComponentOnPaperMixtures) {
  int checks = 0, conflicts = 0, near_threshold = 0;
  for (uint64_t seed = 0; seed < 6; ++seed) {
    const bool three_d = seed % 2 == 1;
    const int steps = 6 + static_cast<int>(seed % 3);
    const std::vector<PredictedMixture> mixtures = PaperMixtures(three_d, steps, seed);
    auto est = ExactPcEstimator::Create({mixtures}, kZone, steps, {});
    ASSERT_THAT(est, testing::IsOk());
    CounterRng rng(seed, RandomStream::kSimulation, 8, 8, 8);
    for (int k = 0; k < 40; ++k) {
      const int n = 1 + static_cast<int>(rng.Uniform() * steps);
      const PredictedMixture& mix = mixtures[n - 1];
      // Near the heaviest component, 0-12 km off.
      const Vector3d center = PositionOf(mix.components[0].state.mean);
      const double dist = 12000.0 * rng.Uniform(), a = 6.283185307179586 * rng.Uniform();
      OwnshipPosition own;
      own.mean = center + Vector3d(dist * std::cos(a), dist * std::sin(a),
                                   three_d ? 400.0 * rng.Normal() : 0.0);
      own.factor = Vector3d(80.0, 80.0, three_d ? 20.0 : 0.0).asDiagonal();
      double lo, hi;
      BruteForce(mix, own, &lo, &hi);
      const std::string where = "seed " + std::to_string(seed) + " check " + std::to_string(k) +
                                " step " + std::to_string(n) + " brute [" + std::to_string(lo) +
                                ", " + std::to_string(hi) + "]";
      const PcResult full = (*est)->Evaluate(0, n, own);
      EXPECT_LE(full.pc - full.error_bound, hi * (1 + 1e-9) + 1e-15) << where;
      EXPECT_GE(full.pc + full.error_bound, lo * (1 - 1e-9) - 1e-15) << where;
      EXPECT_GE(full.upper_bound, lo * (1 - 1e-9) - 1e-15) << where;
      EXPECT_TRUE(full.exact) << where;
      // The stated accuracy: 1 % or a ten-thousandth of delta.
      EXPECT_LE(full.error_bound, std::max(1e-2 * full.pc, 1e-4 * ExactPcOptions{}.threshold) * 1.001)
          << where;
      // The conflict decision is the same in every mode and matches the truth
      // wherever the truth is clear of the threshold.
      for (double stop : {0.0, 0.5e-3, 0.3, kRankingValue}) {
        const PcResult r = (*est)->Evaluate(0, n, own, stop);
        EXPECT_EQ(r.conflict, full.conflict) << where << " stop " << stop;
        EXPECT_LE(r.pc - r.error_bound, hi * (1 + 1e-9) + 1e-15) << where;
        EXPECT_GE(r.upper_bound, lo * (1 - 1e-9) - 1e-15) << where;
        if (!r.exact) {  // stopped at the decision: pc is a lower bound
          EXPECT_LE(r.pc, hi * (1 + 1e-9) + 1e-15) << where;
          // A conflict stops refining only once it is above the requested level.
          if (r.conflict && stop > 0.0 && stop < 1.0) EXPECT_GT(r.pc, stop) << where;
        }
      }
      if (lo >= 1e-3) EXPECT_TRUE(full.conflict) << where;
      if (hi < 1e-3) EXPECT_FALSE(full.conflict) << where;
      ++checks;
      conflicts += full.conflict;
      near_threshold += lo > 0.5e-3 && hi < 2e-3;
    }
  }
  EXPECT_EQ(checks, 240);
  EXPECT_GE(conflicts, 40);
  EXPECT_LE(conflicts, 200);
}

// Clustered mixtures with anisotropic, unequal covariances (the paper's
// scenarios are isotropic): clusters of 20-400 components around a few
// centres, each covariance a random rotation and stretch of a base, so that
// whole-node brackets (moment-matched, log-concave with the exact Jensen loss
// and Bennett's bound) decide most of the value. The bracket of every full
// value holds against integrating each component on its own, and meets the
// stated accuracy.
PredictedMixture ClusteredMixture(CounterRng& rng, bool three_d) {
  PredictedMixture mix;
  const int clusters = 1 + static_cast<int>(rng.Uniform() * 3);
  const Matrix3d base = RandomCovariance(rng, three_d, 4.0);
  double total = 0.0;
  for (int k = 0; k < clusters; ++k) {
    const Vector3d centre(4000.0 * rng.Normal(), 4000.0 * rng.Normal(),
                          three_d ? 300.0 * rng.Normal() : 0.0);
    const double spread = 30.0 + 400.0 * rng.Uniform();
    const int count = 20 + static_cast<int>(rng.Uniform() * 380);
    for (int j = 0; j < count; ++j) {
      MixtureComponent comp;
      comp.weight = 0.05 + rng.Uniform();
      total += comp.weight;
      const Vector3d pos = centre + Vector3d(spread * rng.Normal(), 0.3 * spread * rng.Normal(),
                                             three_d ? 0.1 * spread * rng.Normal() : 0.0);
      const Matrix3d perturbed =
          base * (0.9 + 0.2 * rng.Uniform()) + RandomCovariance(rng, three_d, 4.0) * 0.01;
      comp.state = PositionGaussian(pos, perturbed);
      mix.components.push_back(comp);
    }
  }
  for (MixtureComponent& c : mix.components) c.weight /= total;
  return mix;
}

TEST(ExactPc, NodeBracketsHoldOnAnisotropicClusters) {
  int checks = 0, valued = 0;
  for (uint64_t seed = 0; seed < 24; ++seed) {
    CounterRng rng(seed, RandomStream::kSimulation, 9, 9, 9);
    const bool three_d = seed % 3 == 2;
    const PredictedMixture mix = ClusteredMixture(rng, three_d);
    auto est = ExactPcEstimator::Create({{mix}}, kZone, 1, {});
    ASSERT_THAT(est, testing::IsOk());
    for (int k = 0; k < 8; ++k) {
      const MixtureComponent& near =
          mix.components[static_cast<size_t>(rng.Uniform() * mix.components.size())];
      OwnshipPosition own;
      const double dist = 9000.0 * rng.Uniform(), a = 6.283185307179586 * rng.Uniform();
      own.mean = PositionOf(near.state.mean) +
                 Vector3d(dist * std::cos(a), dist * std::sin(a), three_d ? 300.0 * rng.Normal() : 0.0);
      own.factor = LowerFactorPsd<3>(RandomCovariance(rng, three_d, 3.0) * 0.1);
      double lo, hi;
      BruteForce(mix, own, &lo, &hi);
      const PcResult full = (*est)->Evaluate(0, 1, own);
      const std::string where = "seed " + std::to_string(seed) + " check " + std::to_string(k) +
                                " brute [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
      EXPECT_LE(full.pc - full.error_bound, hi * (1 + 1e-9) + 1e-15) << where;
      EXPECT_GE(full.upper_bound, lo * (1 - 1e-9) - 1e-15) << where;
      EXPECT_TRUE(full.exact) << where;
      EXPECT_LE(full.error_bound,
                std::max(1e-2 * full.pc, 1e-4 * ExactPcOptions{}.threshold) * 1.001)
          << where;
      ++checks;
      valued += lo > 1e-5;
    }
  }
  EXPECT_EQ(checks, 192);
  EXPECT_GE(valued, 40);  // not all in the far tail
}

// The moment-matched bracket of one tree node against integrating its
// components: |sum_j w_j P_j - W g(own - c; P + C + M / W)| <= MomentRemainder,
// on every node of random clustered trees; and on nodes of small spread (means
// and covariances) it is the tighter of the two series-free remainders (third
// order against second).
TEST(ComponentTree, MomentMatchedBracketHoldsOnEveryNode) {
  const Vector3d scale(1 / kZone.horizontal_m, 1 / kZone.horizontal_m, 1 / kZone.vertical_m);
  BallBracketOptions tight;
  tight.rel_tolerance = 1e-10;
  tight.abs_tolerance = 1e-18;
  int nodes = 0, tighter = 0, small_spread = 0;
  for (uint64_t seed = 0; seed < 16; ++seed) {
    CounterRng rng(seed, RandomStream::kSimulation, 7, 7, 7);
    const bool three_d = seed % 2 == 1;
    const PredictedMixture mix = ClusteredMixture(rng, three_d);
    const ComponentTree tree(mix, scale, 16);
    const Matrix3d own_cov_m = RandomCovariance(rng, three_d, 3.0) * 0.1;
    const Matrix3d p = scale.asDiagonal() * own_cov_m * scale.asDiagonal();
    uint8_t support = 0;
    for (int d = 0; d < 3; ++d)
      if (p(d, d) > 0.0) support |= 1 << d;
    for (int k = 0; k < 3; ++k) {
      const MixtureComponent& near =
          mix.components[static_cast<size_t>(rng.Uniform() * mix.components.size())];
      const Vector3d a = (PositionOf(near.state.mean) +
                          Vector3d(3000.0 * rng.Normal(), 3000.0 * rng.Normal(), 0.0))
                             .cwiseProduct(scale);
      for (const ComponentTree::Node& node : tree.nodes()) {
        const uint8_t sup = support | node.active;
        const double r3 = ComponentTree::MomentRemainder(node, sup, MinEigenvalueOn(p, sup));
        if (!std::isfinite(r3)) continue;
        double lo = 0.0, hi = 0.0;
        for (int i = node.begin; i < node.end; ++i) {
          const BallBracket b = UnitBallBracket(a - tree.mean(i), p + tree.covariance(i), 3, tight);
          lo += tree.weight(i) * b.lower;
          hi += tree.weight(i) * b.upper;
        }
        const Vector3d c(node.center[0], node.center[1], node.center[2]);
        const BallBracket g =
            UnitBallBracket(a - c, p + ComponentTree::MomentCovariance(node), 3, tight);
        EXPECT_LE(node.weight * g.lower - r3, hi * (1 + 1e-12) + 1e-16) << seed << " " << nodes;
        EXPECT_GE(node.weight * g.upper + r3, lo * (1 - 1e-12) - 1e-16) << seed << " " << nodes;
        const double r2 = ComponentTree::TaylorRemainder(node, sup, MinEigenvalueOn(p, sup));
        const double lambda = 0.24197073 * node.spread / r2;
        if (node.mean_spread / node.weight < 0.01 * lambda && node.eta < 0.01 * lambda) {
          ++small_spread;
          tighter += r3 < r2;
        }
        ++nodes;
      }
    }
  }
  EXPECT_GE(nodes, 300);
  EXPECT_GE(small_spread, 5);
  EXPECT_EQ(tighter, small_spread);
}

// A component budget cuts the mixture; the cut weight's contribution is
// bounded by where it can be (each pruned component's reach, grouped into
// cylinders): the upper bound still covers the uncut mixture's PC at ownship
// positions on the cut components' descendants, and away from them it is far
// below the cut weight (which the bound used to add in full).
TEST(ExactPc, PrunedWeightIsBoundedByWhereItCanBe) {
  const Vector3d scale(1 / kZone.horizontal_m, 1 / kZone.horizontal_m, 1 / kZone.vertical_m);
  int checks = 0, below_tenth = 0, far_checks = 0;
  for (uint64_t seed = 0; seed < 4; ++seed) {
    const bool three_d = seed % 2 == 1;
    const int steps = 7;
    const std::vector<PredictedMixture> exact = PaperMixtures(three_d, steps, seed);
    // The same intruder, cut to 20 components a step.
    CounterRng rng0(seed, RandomStream::kSimulation, 3, 1, 4);
    Intruder in;
    in.modes = {{"CV", 0.0, 0.0}, {"CT+1", 1.0, three_d ? 10.0 : 0.0},
                {"CT-1", -1.0, three_d ? -10.0 : 0.0}};
    in.transition_probabilities = {0.8, 0.1, 0.1, 0.9, 0.1, 0.0, 0.9, 0.0, 0.1};
    in.noise = {5.0, three_d ? 1.0 : 0.0};
    Gaussian g;
    g.mean = Vector5d(15000.0 * rng0.Uniform(), -200.0 + 40 * rng0.Normal(),
                      3000.0 * rng0.Normal(), 30.0 * rng0.Normal(), 0.0);
    const double sd[5] = {200, 5.5, 200, 5.5, three_d ? 30.0 : 0.0};
    for (int k = 0; k < 5; ++k) g.covariance(k, k) = sd[k] * sd[k];
    for (int mode = 0; mode < 3; ++mode) in.filter.push_back({mode, mode == 0 ? 0.8 : 0.1, g});
    MixturePredictionOptions cut;
    cut.merge_identical = true;
    cut.max_components = 20;
    cut.pruned_scale = scale;
    const std::vector<PredictedMixture> pruned = PredictMixture(in, 5.0, steps, cut).value();
    ASSERT_EQ(exact[0].components.size(), PaperMixtures(three_d, steps, seed)[0].components.size());
    auto est = ExactPcEstimator::Create({pruned}, kZone, steps, {});
    ASSERT_THAT(est, testing::IsOk());
    CounterRng rng(seed, RandomStream::kSimulation, 6, 6, 6);
    for (int n = 4; n <= steps; ++n) {
      const PredictedMixture& cut_step = pruned[n - 1];
      ASSERT_GT(cut_step.discarded_weight, 0.0) << n;
      ASSERT_FALSE(cut_step.pruned.empty()) << n;
      ASSERT_LE(cut_step.pruned.size(), static_cast<size_t>(kMaxPrunedPieces));
      double pieces = 0.0;
      for (const PrunedPiece& p : cut_step.pruned) pieces += p.weight;
      EXPECT_NEAR(pieces, cut_step.discarded_weight, 1e-12) << n;
      for (int k = 0; k < 12; ++k) {
        // On a light component of the uncut mixture (likely cut), or far off.
        const bool far = k >= 8;
        const PredictedMixture& full = exact[n - 1];
        const auto& c = full.components[full.components.size() - 1 -
                                        static_cast<size_t>(rng.Uniform() * full.components.size() / 2)];
        OwnshipPosition own;
        const double off = far ? 20000.0 + 10000.0 * rng.Uniform() : 300.0 * rng.Normal();
        const double a = 6.283185307179586 * rng.Uniform();
        own.mean = PositionOf(c.state.mean) + Vector3d(off * std::cos(a), off * std::sin(a), 0.0);
        own.factor = Vector3d(80.0, 80.0, three_d ? 20.0 : 0.0).asDiagonal();
        double lo, hi;
        BruteForce(full, own, &lo, &hi);
        const PcResult r = (*est)->Evaluate(0, n, own);
        EXPECT_GE(r.upper_bound, lo * (1 - 1e-9) - 1e-15)
            << "seed " << seed << " step " << n << " check " << k;
        EXPECT_EQ(r.pruned_weight, cut_step.discarded_weight);
        if (far) {
          ++far_checks;
          below_tenth += r.upper_bound < 0.1 * cut_step.discarded_weight;
        }
        ++checks;
      }
    }
  }
  EXPECT_EQ(checks, 4 * 4 * 12);
  EXPECT_EQ(below_tenth, far_checks);
}

TEST(ExactPc, IdenticalComponentsAreMergedWithTheirWeightsAdded) {
  Case c;
  c.own.mean = Vector3d(4000, 0, 0);
  c.own.factor = Matrix3d::Identity() * 100.0;
  c.own.factor(2, 2) = 0.0;
  MixtureComponent a;
  a.weight = 0.25;
  a.state = PositionGaussian(Vector3d(0, 0, 0), Vector3d(4e5, 4e5, 0).asDiagonal());
  MixtureComponent b = a;
  b.state.mean[kVx] = 50.0;  // another velocity, the same position distribution
  MixtureComponent far = a;
  far.state.mean[kX] = 30000.0;
  c.mixture.components = {a, b, a, far};
  auto merged = ExactPcEstimator::Create({{c.mixture}}, kZone, 1, {});
  ASSERT_THAT(merged, testing::IsOk());
  EXPECT_EQ((*merged)->components(0, 1), 2);
  Case one = c;
  one.mixture.components = {a, far};
  one.mixture.components[0].weight = 0.75;
  auto single = ExactPcEstimator::Create({{one.mixture}}, kZone, 1, {});
  ASSERT_THAT(single, testing::IsOk());
  EXPECT_EQ((*merged)->Evaluate(0, 1, c.own).pc, (*single)->Evaluate(0, 1, c.own).pc);
}

TEST(ExactPc, RejectsBadInput) {
  EXPECT_THAT(ExactPcEstimator::Create({{}}, kZone, 1, {}),
              testing::StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(ExactPcEstimator::Create({}, ProtectedZone{0.0, 1.0}, 1, {}),
              testing::StatusIs(absl::StatusCode::kInvalidArgument));
}

}  // namespace
}  // namespace cdr
