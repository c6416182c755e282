// The cylinder zone: the Monte Carlo count against a naive double-precision
// recount, the per-component bracket (UnitCylinderBracket, the batch) against
// an independent quadrature, and the exact estimator on mixtures against the
// weighted references.
#include <cmath>
#include <iostream>
#include <memory>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "core/prediction/intruder_samples.h"
#include "core/probability/exact_pc.h"
#include "core/probability/gaussian_cylinder.h"
#include "core/probability/monte_carlo_pc.h"
#include "core/random/counter_rng.h"
#include "core/random/standard_draws.h"
#include "tests/core/probability/ball_reference.h"
#include "tests/core/testing_encounters.h"
#include "tests/testing/status_matchers.h"

namespace cdr {
namespace {

using ::cdr::testing::IsOk;

// ---- Monte Carlo ----------------------------------------------------------

// The hit count over the same samples and normals in double precision, no
// shortcut; `ambiguous` counts samples within 1e-4 of either boundary.
int NaiveCylinderCount(const SampleCloud& cloud, const StandardDraws& draws,
                       const ProtectedZone& zone, int step, const OwnshipPosition& own,
                       int* ambiguous) {
  const Vector3d scale(1 / zone.horizontal_m, 1 / zone.horizontal_m, 1 / zone.vertical_m);
  int hits = 0;
  *ambiguous = 0;
  for (int r = 0; r < cloud.samples; ++r) {
    const size_t i = draws.Index(step, r);
    const Vector3d u(draws.ownship_normal[0][i], draws.ownship_normal[1][i],
                     draws.ownship_normal[2][i]);
    const Vector3d d = (own.mean + own.factor * u - cloud.At(step, r)).cwiseProduct(scale);
    const double h = d[0] * d[0] + d[1] * d[1], z = d[2] * d[2];
    hits += h <= 1.0 && z <= 1.0;
    *ambiguous += (std::abs(h - 1.0) < 1e-4 && z <= 1.0 + 1e-4) ||
                  (std::abs(z - 1.0) < 1e-4 && h <= 1.0 + 1e-4);
  }
  return hits;
}

TEST(CylinderMonteCarlo, CountsTheSamplesInsideTheCylinderExactly) {
  const ProtectedZone cylinder{2000.0, 300.0, ZoneShape::kCylinder};
  const ProtectedZone ellipsoid{2000.0, 300.0, ZoneShape::kEllipsoid};
  const int r_count = 2000, steps = 3;
  std::vector<SampleCloud> clouds;
  std::vector<std::shared_ptr<const StandardDraws>> draws;
  for (int b = 0; b < 2; ++b) {
    Gaussian g;
    g.mean = testing::StateVector(6000 * b, -150 + 100 * b, 2000 - 2000 * b, 40, 3000 + 200 * b);
    g.covariance = testing::DiagonalCovariance(150, 4, 60);
    Intruder in = testing::PaperIntruder(g, 3.0 + b, 1.0, true);
    draws.push_back(GetStandardDraws(23, b, r_count, steps));
    auto cloud = SampleTrajectories(in, 5.0, steps, *draws.back());
    ASSERT_THAT(cloud, IsOk());
    clouds.push_back(std::move(*cloud));
  }
  auto pc = MonteCarloPcEstimator::Create(clouds, draws, cylinder, steps, {});
  auto ball = MonteCarloPcEstimator::Create(clouds, draws, ellipsoid, steps, {});
  ASSERT_THAT(pc, IsOk());
  ASSERT_THAT(ball, IsOk());
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  int checked = 0, skipped = 0, zero = 0, partial = 0, more_than_ball = 0;
  for (int b = 0; b < 2; ++b) {
    for (int n = 1; n <= steps; ++n) {
      Vector3d lo = Vector3d::Constant(1e300), hi = -lo;
      for (int r = 0; r < r_count; ++r) {
        lo = lo.cwiseMin(clouds[b].At(n, r));
        hi = hi.cwiseMax(clouds[b].At(n, r));
      }
      const Vector3d centre = (lo + hi) / 2, half = (hi - lo) / 2;
      for (int k = 0; k < 200; ++k) {
        Vector3d dir(normal(rng), normal(rng), normal(rng));
        dir.normalize();
        const double reach = std::uniform_real_distribution<double>(0, 1.4)(rng);
        const Vector3d extent(half[0] + 2 * cylinder.horizontal_m, half[1] + 2 * cylinder.horizontal_m,
                              half[2] + 2 * cylinder.vertical_m);
        OwnshipPosition own;
        own.mean = centre + reach * dir.cwiseProduct(extent);
        const double sd = k % 3 == 0 ? 0.0 : (k % 3 == 1 ? 50.0 : 800.0);
        Matrix3d a;
        for (int i = 0; i < 9; ++i) a(i / 3, i % 3) = normal(rng);
        own.factor = LowerFactorPsd<3>(
            Matrix3d(sd * sd * (a * a.transpose() / 3 + 0.1 * Matrix3d::Identity())));
        int ambiguous = 0;
        const int naive = NaiveCylinderCount(clouds[b], *draws[b], cylinder, n, own, &ambiguous);
        const int fast = (*pc)->CountHitsAt(b, n, own);
        if (ambiguous > 0) {
          EXPECT_LE(std::abs(fast - naive), ambiguous);
          ++skipped;
          continue;
        }
        ASSERT_EQ(fast, naive) << "intruder " << b << " step " << n << " case " << k;
        EXPECT_EQ((*pc)->Evaluate(b, n, own).pc, static_cast<double>(naive) / r_count);
        // The ellipsoid lies inside the cylinder.
        const int in_ball = (*ball)->CountHitsAt(b, n, own);
        EXPECT_LE(in_ball, fast);
        more_than_ball += fast > in_ball;
        ++checked;
        zero += naive == 0;
        partial += naive > 0 && naive < r_count / 4;
      }
    }
  }
  std::cout << "positions checked " << checked << " (no hit " << zero << ", a few " << partial
            << ", more than the ellipsoid " << more_than_ball << "), near the boundary "
            << skipped << "\n";
  EXPECT_GE(zero, 200);
  EXPECT_GE(partial, 100);
  EXPECT_GE(more_than_ball, 100);
  EXPECT_LE(skipped, checked / 10);
}

// ---- The bracket ----------------------------------------------------------

// Independent reference: condition on y_3 = z, the disc by ball_reference's
// Ball2 (nested Gauss-Legendre), the z integral over [-1, 1] cut to 12
// standard deviations, by composite Gauss-Legendre too.
double CylinderReference(const Vector3d& m, const Matrix3d& s, int panels) {
  const double sz = std::sqrt(s(2, 2));
  const Eigen::Vector2d k = s.block<2, 1>(0, 2) / s(2, 2);
  const Eigen::Matrix2d c = s.topLeftCorner<2, 2>() - k * s.block<1, 2>(2, 0);
  const double lo = std::max(-1.0, m[2] - 12 * sz), hi = std::min(1.0, m[2] + 12 * sz);
  if (lo >= hi) return 0.0;
  const auto f = [&](double z) {
    const double dens = std::exp(-0.5 * (z - m[2]) * (z - m[2]) / s(2, 2)) /
                        (sz * std::sqrt(2 * std::numbers::pi));
    const Eigen::Vector2d mc = m.head<2>() + k * (z - m[2]);
    return dens * testing::Ball2(mc, c, 1.0, panels);
  };
  return testing::Integrate(f, lo, hi, panels);
}

struct Problem {
  Vector3d mean;
  Matrix3d cov;
};

// Random problems in the scaled frame: anisotropic horizontal blocks (sd
// ratio up to 30), vertical sds from thin to wide, correlation between the
// horizontal and vertical parts in half of them, means inside, on the
// boundary and far outside.
Problem RandomProblem(uint64_t seed) {
  CounterRng rng(seed, RandomStream::kSimulation, 31, 5, 9);
  const double major = 0.05 + 0.9 * rng.Uniform();
  const double ratio = std::pow(30.0, rng.Uniform());
  const double angle = 6.283185307179586 * rng.Uniform();
  Eigen::Matrix2d r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  const Eigen::Matrix2d hh =
      r * Eigen::Vector2d(major * major, major * major / (ratio * ratio)).asDiagonal() * r.transpose();
  const double sz = std::pow(10.0, -1.5 + 1.8 * rng.Uniform());
  Matrix3d cov = Matrix3d::Zero();
  cov.topLeftCorner<2, 2>() = hh;
  cov(2, 2) = sz * sz;
  if (seed % 2 == 1) {
    // S = [hh, b; b', sz^2] with b = sz * (chol(hh) * rho), |rho| < 1: PSD.
    const Eigen::Matrix2d l = hh.llt().matrixL();
    Eigen::Vector2d rho(rng.Normal(), rng.Normal());
    rho *= (0.2 + 0.75 * rng.Uniform()) / rho.norm();
    const Eigen::Vector2d b = sz * (l * rho);
    cov.block<2, 1>(0, 2) = b;
    cov.block<1, 2>(2, 0) = b.transpose();
  }
  Vector3d mean;
  const int where = static_cast<int>(seed / 2 % 4);
  const double a = 6.283185307179586 * rng.Uniform();
  const double radius = where == 0 ? 0.8 * rng.Uniform() : where == 1 ? 1.0 : 1.0 + 2.5 * rng.Uniform();
  const double z = where == 0 ? 0.9 * (2 * rng.Uniform() - 1)
                   : where == 1 ? (rng.Uniform() < 0.5 ? 1.0 : 0.5)
                                : (2 * rng.Uniform() - 1) * (1.0 + 3 * sz);
  mean << radius * std::cos(a), radius * std::sin(a), z;
  return {mean, cov};
}

TEST(UnitCylinderBracket, HoldsTheQuadratureReferenceOnRandomComponents) {
  int independent_tight = 0, correlated = 0, nonzero = 0;
  double worst_correlated_rel = 0.0;
  for (uint64_t seed = 0; seed < 160; ++seed) {
    const Problem p = RandomProblem(seed);
    const double ref = CylinderReference(p.mean, p.cov, 24);
    BallBracketOptions options;
    options.max_intervals = 1024;
    const BallBracket b = UnitCylinderBracket(p.mean, p.cov, options);
    const double slack = 1e-10 + 1e-8 * ref;  // the reference's own error
    const std::string where = "seed " + std::to_string(seed) + " ref " + std::to_string(ref);
    EXPECT_LE(b.lower, ref + slack) << where;
    EXPECT_GE(b.upper, ref - slack) << where;
    EXPECT_LE(b.lower, b.estimate) << where;
    EXPECT_LE(b.estimate, b.upper) << where;
    nonzero += ref > 1e-6;
    if (seed % 2 == 0) {
      // Independent: the product of the ball brackets, to the requested width
      // (a disc with a thin direction is conditioned on it by the ball
      // bracket, to a few per mille at 1024 intervals).
      EXPECT_LE(b.width(), std::max(1e-10, 1e-3 * ref)) << where;
      independent_tight += b.width() <= std::max(1e-14, 1e-6 * b.estimate);
    } else {
      ++correlated;
      if (ref > 1e-6) worst_correlated_rel = std::max(worst_correlated_rel, b.width() / ref);
      // Conditioned with up to 1024 intervals: narrowing like 1 / intervals,
      // a few per cent where the conditional mean moves fast.
      EXPECT_LE(b.width(), std::max(1e-10, 3e-2 * ref)) << where;
    }
  }
  std::cout << "non-zero " << nonzero << ", independent to tolerance " << independent_tight
            << " of 80, correlated " << correlated << " worst relative width "
            << worst_correlated_rel << "\n";
  EXPECT_GE(nonzero, 80);
  EXPECT_GE(independent_tight, 60);
}

TEST(UnitCylinderBracket, LiesBetweenTheInscribedAndTheCircumscribedBall) {
  for (uint64_t seed = 0; seed < 60; ++seed) {
    const Problem p = RandomProblem(seed);
    const BallBracket cyl = UnitCylinderBracket(p.mean, p.cov);
    const BallBracket inner = UnitBallBracket(p.mean, p.cov, 3);
    const BallBracket outer = UnitBallBracket(p.mean / std::sqrt(2.0), p.cov / 2.0, 3);
    EXPECT_GE(cyl.upper, inner.lower) << "seed " << seed;
    EXPECT_LE(cyl.lower, outer.upper) << "seed " << seed;
  }
}

TEST(UnitCylinderBracket, HandlesDegenerateCovariances) {
  // No vertical variance: the slab is an indicator.
  Matrix3d s = Vector3d(0.04, 0.09, 0.0).asDiagonal();
  BallBracket b = UnitCylinderBracket(Vector3d(0.3, 0.0, 0.5), s);
  const double disc = testing::Ball2(Eigen::Vector2d(0.3, 0.0), s.topLeftCorner<2, 2>(), 1.0, 64);
  EXPECT_LE(b.lower, disc + 1e-12);
  EXPECT_GE(b.upper, disc - 1e-12);
  EXPECT_EQ(UnitCylinderBracket(Vector3d(0.3, 0.0, 1.5), s).upper, 0.0);
  // No variance at all: inside or outside.
  EXPECT_GE(UnitCylinderBracket(Vector3d(0.7, 0.7, 0.9), Matrix3d::Zero()).lower, 1.0 - 1e-12);
  EXPECT_EQ(UnitCylinderBracket(Vector3d(0.8, 0.8, 0.0), Matrix3d::Zero()).upper, 0.0);
  // Perfect correlation: the horizontal position is a function of z (C = 0).
  Matrix3d full;
  full << 0.04, 0.0, 0.02, 0.0, 0.0, 0.0, 0.02, 0.0, 0.01;
  b = UnitCylinderBracket(Vector3d(0.5, 0.0, 0.0), full, {.max_intervals = 1024});
  // y_x = 0.5 + 2 (z), |y_x| <= 1 <=> z in [-0.75, 0.25]; z ~ N(0, 0.1^2) in [-1, 1].
  const double ref = testing::NormalCdf(2.5) - testing::NormalCdf(-7.5);
  EXPECT_LE(b.lower, ref + 1e-12);
  EXPECT_GE(b.upper, ref - 1e-12);
  EXPECT_LE(b.width(), 1e-3);
}

TEST(CylinderBracketBatch, IsTheSingleProblemBracket) {
  CylinderBatch batch;
  Problem problems[kBallBatch];
  for (int i = 0; i < kBallBatch; ++i) {
    problems[i] = RandomProblem(2 * i);  // even seeds: independent
    const Problem& p = problems[i];
    batch.m1[i] = p.mean[0], batch.m2[i] = p.mean[1], batch.m3[i] = p.mean[2];
    batch.s11[i] = p.cov(0, 0), batch.s12[i] = p.cov(0, 1), batch.s22[i] = p.cov(1, 1);
    batch.s33[i] = p.cov(2, 2);
  }
  batch.size = kBallBatch;
  BallBracket out[kBallBatch];
  CylinderBracketBatch(batch, {}, out);
  for (int i = 0; i < kBallBatch; ++i) {
    const double ref = CylinderReference(problems[i].mean, problems[i].cov, 24);
    EXPECT_LE(out[i].lower, ref + 1e-10 + 1e-8 * ref) << i;
    EXPECT_GE(out[i].upper, ref - 1e-10 - 1e-8 * ref) << i;
    const BallBracket one = UnitCylinderBracket(problems[i].mean, problems[i].cov);
    EXPECT_NEAR(out[i].lower, one.lower, 1e-15 + 1e-12 * one.lower) << i;
    EXPECT_NEAR(out[i].upper, one.upper, 1e-15 + 1e-12 * one.upper) << i;
  }
}

// ---- The exact estimator --------------------------------------------------

Gaussian PositionGaussian(const Vector3d& pos, const Matrix3d& cov) {
  Gaussian g;
  g.mean = Vector5d(pos[0], 0.0, pos[1], 0.0, pos[2]);
  g.covariance = Matrix5d::Identity();
  constexpr int idx[3] = {kX, kY, kZ};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) g.covariance(idx[r], idx[c]) = cov(r, c);
  return g;
}

TEST(ExactCylinderPc, BracketsTheWeightedReferenceOfAMixture) {
  const ProtectedZone zone{2000.0, 300.0, ZoneShape::kCylinder};
  const Vector3d radius(zone.horizontal_m, zone.horizontal_m, zone.vertical_m);
  const Matrix3d lambda = radius.cwiseInverse().asDiagonal();
  int conflicts = 0, clear = 0;
  for (uint64_t seed = 0; seed < 24; ++seed) {
    CounterRng rng(seed, RandomStream::kSimulation, 41, 2, 3);
    OwnshipPosition own;
    own.mean = Vector3d(0, 0, 1000);
    const Matrix3d own_cov = Vector3d(200.0 * 200.0, 150.0 * 150.0, 40.0 * 40.0).asDiagonal();
    own.factor = LowerFactorPsd<3>(own_cov);
    PredictedMixture mixture;
    const int count = 3 + static_cast<int>(rng.Uniform() * 40);  // one leaf or several
    double total = 0.0;
    std::vector<double> w;
    for (int j = 0; j < count; ++j) w.push_back(0.1 + rng.Uniform()), total += w.back();
    double reference = 0.0;
    for (int j = 0; j < count; ++j) {
      // Means from inside the zone to 6 radii out; every third component
      // with a horizontal-vertical correlation.
      // (all beyond 3 radii for every fourth seed).
      const double dist =
          (seed % 4 == 1 ? 3.0 + 3.0 * rng.Uniform() : 2.5 * rng.Uniform()) * zone.horizontal_m;
      const double a = 6.283185307179586 * rng.Uniform();
      const Vector3d pos(dist * std::cos(a), dist * std::sin(a),
                         own.mean[2] + 1.5 * zone.vertical_m * (2 * rng.Uniform() - 1));
      const double sh = 100 + (seed % 4 == 1 ? 300 : 900) * rng.Uniform();
      const double sz = 20 + 200 * rng.Uniform();
      Matrix3d cov = Vector3d(sh * sh, 0.5 * sh * sh, sz * sz).asDiagonal();
      if (j % 3 == 0) cov(0, 2) = cov(2, 0) = 0.6 * sh * sz;
      MixtureComponent c;
      c.weight = w[j] / total;
      c.state = PositionGaussian(pos, cov);
      mixture.components.push_back(c);
      const Matrix3d s = lambda * (cov + own_cov) * lambda;
      reference += c.weight * CylinderReference(lambda * (own.mean - pos), s, 12);
    }
    ExactPcOptions options;
    options.leaf_size = 16;
    auto pc = ExactPcEstimator::Create({{mixture}}, zone, 1, options);
    ASSERT_THAT(pc, IsOk());
    const PcResult r = (*pc)->Evaluate(0, 1, own);
    const std::string where = "seed " + std::to_string(seed) + " ref " + std::to_string(reference);
    EXPECT_LE(r.pc - r.error_bound, reference + 1e-9) << where;
    EXPECT_GE(r.upper_bound, reference - 1e-9) << where;
    EXPECT_LE(r.upper_bound - (r.pc - r.error_bound), std::max(2e-2 * reference, 2e-7)) << where;
    EXPECT_EQ(r.conflict, r.upper_bound >= options.threshold) << where;
    // The decision alone (stopping early) is the same decision.
    EXPECT_EQ((*pc)->Evaluate(0, 1, own, 0.0).conflict, r.conflict) << where;
    conflicts += r.conflict;
    clear += !r.conflict;
  }
  EXPECT_GE(conflicts, 4);
  EXPECT_GE(clear, 1);
}

TEST(ExactCylinderPc, AgreesWithMonteCarloOnTheSameIntruder) {
  // One Gaussian intruder per step: the exact bracket against Monte Carlo at
  // R = 200000 with four binomial standard errors.
  const ProtectedZone zone{3000.0, 300.0, ZoneShape::kCylinder};
  Gaussian g;
  g.mean = testing::StateVector(4500, -100, 500, 0, 1000);
  g.covariance = testing::DiagonalCovariance(400, 3, 80);
  Intruder in = testing::PaperIntruder(g, 3.0, 1.0, true);
  const int steps = 4, r_count = 200000;
  auto draws = GetStandardDraws(5, 0, r_count, steps);
  auto cloud = SampleTrajectories(in, 5.0, steps, *draws);
  ASSERT_THAT(cloud, IsOk());
  auto mc = MonteCarloPcEstimator::Create({*cloud}, {draws}, zone, steps, {});
  ASSERT_THAT(mc, IsOk());
  auto mixture = PredictMixture(in, 5.0, steps, {});
  ASSERT_THAT(mixture, IsOk());
  auto exact = ExactPcEstimator::Create({*mixture}, zone, steps, {});
  ASSERT_THAT(exact, IsOk());
  OwnshipPosition own;
  own.factor = LowerFactorPsd<3>(Matrix3d(Vector3d(150.0 * 150, 150.0 * 150, 30.0 * 30).asDiagonal()));
  int compared = 0;
  for (int n = 1; n <= steps; ++n) {
    for (double z : {1000.0, 1250.0, 1400.0}) {
      own.mean = Vector3d(0, 0, z);
      const double p = (*mc)->Evaluate(0, n, own).pc;
      const PcResult e = (*exact)->Evaluate(0, n, own);
      const double se = std::sqrt(std::max(p, 1e-5) * (1 - p) / r_count);
      EXPECT_GE(p, e.pc - e.error_bound - 4 * se) << "step " << n << " z " << z;
      EXPECT_LE(p, e.upper_bound + 4 * se) << "step " << n << " z " << z;
      compared += p > 1e-3;
    }
  }
  EXPECT_GE(compared, 4);
}

}  // namespace
}  // namespace cdr
