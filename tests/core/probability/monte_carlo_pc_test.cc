// Monte Carlo PC (Table I): closed forms for Gaussian separations, a naive
// double-precision recount of the same samples, and the conflict test.
#include "core/probability/monte_carlo_pc.h"

#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/prediction/intruder_samples.h"
#include "core/random/standard_draws.h"
#include "tests/core/testing_encounters.h"
#include "tests/testing/status_matchers.h"

namespace cdr {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::StatusIs;

// A Gaussian with the given position mean and position covariance (x, y, z).
Gaussian PositionGaussian(const Vector3d& mean, const Matrix3d& cov) {
  Gaussian g;
  g.mean = testing::StateVector(mean[0], 0, mean[1], 0, mean[2]);
  const int idx[3] = {kX, kY, kZ};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) g.covariance(idx[i], idx[j]) = cov(i, j);
  return g;
}

Matrix3d Diag(double x, double y, double z) { return Vector3d(x, y, z).asDiagonal(); }

// One intruder given as a single Gaussian per step, the estimator over it.
struct Fixture {
  std::vector<SampleCloud> clouds;
  std::vector<std::shared_ptr<const StandardDraws>> draws;
  std::unique_ptr<MonteCarloPcEstimator> pc;
};

Fixture SingleGaussianIntruder(const std::vector<Gaussian>& per_step, const ProtectedZone& zone,
                               int samples, uint64_t seed, double threshold = 1e-3) {
  Fixture f;
  std::vector<PredictedMixture> mixtures;
  for (const Gaussian& g : per_step) mixtures.push_back({{{0, 1.0, g}}, 0.0});
  const int steps = static_cast<int>(per_step.size());
  f.draws.push_back(GetStandardDraws(seed, 0, samples, steps));
  f.clouds.push_back(SampleMixtures(mixtures, *f.draws[0]));
  auto pc = MonteCarloPcEstimator::Create(f.clouds, f.draws, zone, steps, {.threshold = threshold});
  EXPECT_THAT(pc, IsOk());
  if (pc.ok()) f.pc = std::move(*pc);
  return f;
}

double BinomialSe(double p, int r) { return std::sqrt(p * (1 - p) / r); }

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

// P(||rho|| <= lambda) for rho ~ N(d, s^2 I_2): Rice distribution, by Simpson.
double OffsetDiskProbability(double d, double s, double lambda) {
  const int k = 4000;
  const double h = lambda / k;
  auto density = [&](double r) {
    return r / (s * s) * std::exp(-(r * r + d * d) / (2 * s * s)) * std::cyl_bessel_i(0.0, r * d / (s * s));
  };
  double sum = density(0) + density(lambda);
  for (int i = 1; i < k; ++i) sum += (i % 2 ? 4 : 2) * density(i * h);
  return sum * h / 3;
}

TEST(MonteCarloPc, MatchesTheClosedFormForAnIsotropicGaussianCentredInTheZone) {
  // rho ~ N(0, s^2 I_2) horizontally, z identical: P = 1 - exp(-l^2 / 2 s^2).
  const ProtectedZone zone{5000.0, 1000.0};
  const double lambda = zone.horizontal_m;
  const std::vector<double> ratios = {0.5, 1.0, 2.0};  // s / lambda at steps 1..3
  const int r_count = 100000;
  const Vector3d centre(25000, -12000, 3000);  // far from the origin on purpose
  // How P_A + P_B = s^2 I is split: ownship share 1/2, 1, 0.
  for (double own_share : {0.5, 1.0, 0.0}) {
    std::vector<Gaussian> intruder;
    for (double ratio : ratios) {
      const double v = std::pow(ratio * lambda, 2) * (1 - own_share);
      intruder.push_back(PositionGaussian(centre, Diag(v, v, 0)));
    }
    const Fixture f = SingleGaussianIntruder(intruder, zone, r_count, 31);
    ASSERT_NE(f.pc, nullptr);
    for (int n = 1; n <= 3; ++n) {
      const double s = ratios[n - 1] * lambda, v = s * s * own_share;
      const OwnshipPosition own = OwnshipPositionOf(PositionGaussian(centre, Diag(v, v, 0)));
      const double exact = 1 - std::exp(-lambda * lambda / (2 * s * s));
      const PcResult r = f.pc->Evaluate(0, n, own);
      EXPECT_NEAR(r.pc, exact, 3 * BinomialSe(exact, r_count))
          << "s/lambda = " << ratios[n - 1] << ", ownship share " << own_share;
      EXPECT_TRUE(r.conflict);
    }
  }
}

TEST(MonteCarloPc, MatchesTheRiceProbabilityForAnOffsetGaussian) {
  const ProtectedZone zone{3000.0, 500.0};
  const double lambda = zone.horizontal_m;
  const int r_count = 100000;
  struct Case { double d, s; };
  const std::vector<Case> cases = {{0.5, 0.5}, {1.0, 0.5}, {1.5, 0.5}, {1.0, 1.0}, {2.0, 1.0}};
  std::vector<Gaussian> intruder;
  const Vector3d origin(-4000, 7000, 1500);
  for (const Case& c : cases) {
    const double v = std::pow(c.s * lambda, 2) / 2;
    intruder.push_back(PositionGaussian(origin, Diag(v, v, 0)));
  }
  const Fixture f = SingleGaussianIntruder(intruder, zone, r_count, 5);
  for (size_t n = 1; n <= cases.size(); ++n) {
    const Case& c = cases[n - 1];
    const double v = std::pow(c.s * lambda, 2) / 2, a = 0.6;  // offset direction (0.6, 0.8)
    const Vector3d mean = origin + c.d * lambda * Vector3d(a, 0.8, 0);
    const OwnshipPosition own = OwnshipPositionOf(PositionGaussian(mean, Diag(v, v, 0)));
    const double exact = OffsetDiskProbability(c.d * lambda, c.s * lambda, lambda);
    EXPECT_NEAR(f.pc->Evaluate(0, static_cast<int>(n), own).pc, exact, 4 * BinomialSe(exact, r_count))
        << "d/lambda = " << c.d << ", s/lambda = " << c.s << ", exact " << exact;
  }
}

TEST(MonteCarloPc, VerticalSeparationIsScaledByTheVerticalThreshold) {
  // Horizontal offset h fixed (no horizontal noise), z ~ N(dz, s^2): the
  // ellipsoid (h/lxy)^2 + (z/lz)^2 <= 1 leaves |z| <= lz sqrt(1 - (h/lxy)^2).
  const ProtectedZone zone{4000.0, 300.0};
  const int r_count = 100000;
  struct Case { double h, dz, s; };  // in units of lxy, lz, lz
  const std::vector<Case> cases = {{0.0, 0.0, 0.5}, {0.6, 0.0, 0.5}, {0.6, 0.5, 1.0},
                                   {0.9, -0.2, 0.3}, {1.05, 0.0, 0.5}};
  std::vector<Gaussian> intruder;
  for (const Case& c : cases) {
    const double v = std::pow(c.s * zone.vertical_m, 2) / 4;  // a quarter on the intruder
    intruder.push_back(PositionGaussian(Vector3d(0, 0, 5000), Diag(0, 0, v)));
  }
  const Fixture f = SingleGaussianIntruder(intruder, zone, r_count, 12);
  for (size_t n = 1; n <= cases.size(); ++n) {
    const Case& c = cases[n - 1];
    const double s = c.s * zone.vertical_m, v = 0.75 * s * s;
    const Vector3d mean(0.8 * c.h * zone.horizontal_m, -0.6 * c.h * zone.horizontal_m,
                        5000 + c.dz * zone.vertical_m);
    const OwnshipPosition own = OwnshipPositionOf(PositionGaussian(mean, Diag(0, 0, v)));
    const double pc = f.pc->Evaluate(0, static_cast<int>(n), own).pc;
    if (c.h >= 1) {
      EXPECT_EQ(pc, 0.0) << "outside the zone horizontally";
      continue;
    }
    const double half = zone.vertical_m * std::sqrt(1 - c.h * c.h), dz = c.dz * zone.vertical_m;
    const double exact = NormalCdf((half - dz) / s) - NormalCdf((-half - dz) / s);
    EXPECT_NEAR(pc, exact, 4 * BinomialSe(exact, r_count)) << "case " << n << ", exact " << exact;
  }
}

// The count over the same samples and ownship normals, in double precision,
// without any shortcut; `ambiguous` counts samples within 1e-4 of the boundary
// (where float and double may disagree).
int NaiveCount(const SampleCloud& cloud, const StandardDraws& draws, const ProtectedZone& zone,
               int step, const OwnshipPosition& own, int* ambiguous) {
  const Vector3d scale(1 / zone.horizontal_m, 1 / zone.horizontal_m, 1 / zone.vertical_m);
  int hits = 0;
  *ambiguous = 0;
  for (int r = 0; r < cloud.samples; ++r) {
    const size_t i = draws.Index(step, r);
    const Vector3d u(draws.ownship_normal[0][i], draws.ownship_normal[1][i], draws.ownship_normal[2][i]);
    const Vector3d d = (own.mean + own.factor * u - cloud.At(step, r)).cwiseProduct(scale);
    const double q = d.squaredNorm();
    hits += q <= 1.0;
    *ambiguous += std::abs(q - 1.0) < 1e-4;
  }
  return hits;
}

TEST(MonteCarloPc, BoundingBoxShortcutNeverChangesTheCount) {
  // Three MJLS intruders, the ownship anywhere from inside the sample cloud
  // to far outside its bounding box, with small and large uncertainty.
  const ProtectedZone zone{2000.0, 300.0};
  const int r_count = 2000, steps = 4;
  std::vector<SampleCloud> clouds;
  std::vector<std::shared_ptr<const StandardDraws>> draws;
  for (int b = 0; b < 3; ++b) {
    Gaussian g;
    g.mean = testing::StateVector(8000 * b, -150 + 100 * b, 3000 - 2000 * b, 40, 3000 + 200 * b);
    g.covariance = testing::DiagonalCovariance(150, 4, b == 2 ? 60 : 0);
    Intruder in = testing::PaperIntruder(g, 3.0 + b, b == 2 ? 1.0 : 0.0, b == 2);
    draws.push_back(GetStandardDraws(17, b, r_count, steps));
    auto cloud = SampleTrajectories(in, 5.0, steps, *draws.back());
    ASSERT_THAT(cloud, IsOk());
    clouds.push_back(std::move(*cloud));
  }
  auto pc = MonteCarloPcEstimator::Create(clouds, draws, zone, steps, {});
  ASSERT_THAT(pc, IsOk());
  ASSERT_EQ((*pc)->samples(), r_count);
  ASSERT_EQ((*pc)->num_intruders(), 3);
  ASSERT_EQ((*pc)->num_steps(), steps);

  std::mt19937_64 rng(99);
  std::normal_distribution<double> normal;
  int zero = 0, partial = 0, checked = 0, skipped = 0;
  for (int b = 0; b < 3; ++b) {
    for (int n = 1; n <= steps; ++n) {
      // Bounding box of the samples (m).
      Vector3d lo = Vector3d::Constant(1e300), hi = -lo;
      for (int r = 0; r < r_count; ++r) {
        lo = lo.cwiseMin(clouds[b].At(n, r));
        hi = hi.cwiseMax(clouds[b].At(n, r));
      }
      const Vector3d centre = (lo + hi) / 2, half = (hi - lo) / 2;
      // Just inside and just outside the reach of the extremal sample of each
      // face of the box, with an exactly known ownship position: inside, that
      // sample hits; outside, nothing can.
      const Vector3d zone_radius(zone.horizontal_m, zone.horizontal_m, zone.vertical_m);
      for (int axis = 0; axis < 3; ++axis) {
        for (int side : {-1, 1}) {
          int extremal = 0;
          for (int r = 1; r < r_count; ++r) {
            const double v = clouds[b].At(n, r)[axis], best = clouds[b].At(n, extremal)[axis];
            if (side * v > side * best) extremal = r;
          }
          for (double gap : {0.5, 0.9, 0.99, 1.01, 1.1, 2.0}) {
            OwnshipPosition own;
            own.mean = clouds[b].At(n, extremal);
            own.mean[axis] += side * gap * zone_radius[axis];
            int ambiguous = 0;
            const int naive = NaiveCount(clouds[b], *draws[b], zone, n, own, &ambiguous);
            const int fast = (*pc)->CountHitsAt(b, n, own);
            EXPECT_EQ(fast, naive) << "intruder " << b << " step " << n << " axis " << axis;
            if (gap < 1) {
              EXPECT_GE(fast, 1) << "the extremal sample is inside the zone";
            } else {
              EXPECT_EQ(fast, 0) << "no sample is within reach";
            }
          }
        }
      }
      for (int k = 0; k < 150; ++k) {
        // Direction and distance: from the centre out to ~3 zone radii beyond the box.
        Vector3d dir(normal(rng), normal(rng), b == 2 ? normal(rng) : 0.3 * normal(rng));
        dir.normalize();
        const double reach = std::uniform_real_distribution<double>(0, 1.6)(rng);
        const Vector3d extent(half[0] + 3 * zone.horizontal_m, half[1] + 3 * zone.horizontal_m,
                              half[2] + 3 * zone.vertical_m);
        OwnshipPosition own;
        own.mean = centre + reach * dir.cwiseProduct(extent);
        const double sd = k % 3 == 0 ? 0.0 : (k % 3 == 1 ? 50.0 : 1500.0);
        Matrix3d a;
        for (int i = 0; i < 9; ++i) a(i / 3, i % 3) = normal(rng);
        own.factor = LowerFactorPsd<3>(Matrix3d(sd * sd * (a * a.transpose() / 3 + 0.1 * Matrix3d::Identity())));
        int ambiguous = 0;
        const int naive = NaiveCount(clouds[b], *draws[b], zone, n, own, &ambiguous);
        const int fast = (*pc)->CountHitsAt(b, n, own);
        if (ambiguous > 0) {
          EXPECT_LE(std::abs(fast - naive), ambiguous);
          ++skipped;
          continue;
        }
        ASSERT_EQ(fast, naive) << "intruder " << b << " step " << n << " case " << k;
        EXPECT_EQ((*pc)->Evaluate(b, n, own).pc, static_cast<double>(naive) / r_count);
        ++checked;
        zero += naive == 0;
        partial += naive > 0 && naive < r_count / 4;
      }
    }
  }
  std::cout << "positions checked " << checked << " (no hit " << zero << ", a few hits " << partial
            << "), near the boundary " << skipped << "\n";
  // Not degenerate: many positions with no hit and many with a few.
  EXPECT_GE(zero, 300);
  EXPECT_GE(partial, 150);
  EXPECT_LE(skipped, checked / 10);
}

TEST(MonteCarloPc, EarlyStopKeepsTheConflictExactAndThePcABound) {
  // pc_estimator.h: Evaluate may stop counting once the conflict is decided
  // and pc exceeds stop_above_pc; `conflict` stays exact, pc a lower bound.
  const ProtectedZone zone{2000.0, 300.0};
  const int r_count = 1000;
  Gaussian g;
  g.mean = testing::StateVector(0, -150, 0, 20, 3000);
  g.covariance = testing::DiagonalCovariance(300, 4, 0);
  const Intruder in = testing::PaperIntruder(g, 4.0, 0.0);
  std::vector<std::shared_ptr<const StandardDraws>> draws = {GetStandardDraws(4, 0, r_count, 3)};
  auto cloud = SampleTrajectories(in, 5.0, 3, *draws[0]);
  ASSERT_THAT(cloud, IsOk());
  auto pc = MonteCarloPcEstimator::Create({*cloud}, draws, zone, 3, {.threshold = 0.004});
  ASSERT_THAT(pc, IsOk());
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> pos(-6000, 6000);
  int stopped_early = 0, exact_conflicts = 0;
  for (int k = 0; k < 400; ++k) {
    OwnshipPosition own;
    own.mean = Vector3d(pos(rng), pos(rng) / 3, 3000);
    own.factor = Vector3d(100, 100, 0).asDiagonal();
    const int n = 1 + k % 3;
    const PcResult full = (*pc)->Evaluate(0, n, own);
    ASSERT_TRUE(full.exact);
    EXPECT_EQ(full.pc, (*pc)->CountHitsAt(0, n, own) / double(r_count));
    EXPECT_EQ(full.conflict, full.pc >= 0.004);
    for (double stop : {0.0, 0.003, 0.004, 0.05, 0.3}) {
      const PcResult r = (*pc)->Evaluate(0, n, own, stop);
      ASSERT_EQ(r.conflict, full.conflict) << "position " << k << ", stop above " << stop;
      if (r.exact) {
        EXPECT_EQ(r.pc, full.pc);
        exact_conflicts += r.conflict;
      } else {
        ++stopped_early;
        EXPECT_TRUE(r.conflict);
        EXPECT_LE(r.pc, full.pc);
        EXPECT_GT(r.pc, stop) << "stopped before exceeding stop_above_pc";
      }
    }
  }
  EXPECT_GE(stopped_early, 50);
  EXPECT_GE(exact_conflicts, 50);
}

TEST(MonteCarloPc, EstimateIsTheHitFractionAndConflictStartsAtTheThreshold) {
  // The intruder is a point; the ownship a 1-D Gaussian along x: exactly the
  // samples with |x_own - x_b| <= l hit. Move the ownship so that the count
  // goes through 0, 1, 2, ... and check conflict == (hits / R >= delta).
  const ProtectedZone zone{1000.0, 100.0};
  const int r_count = 2000;
  const double delta = 2.0 / r_count;  // two hits needed
  const Fixture f =
      SingleGaussianIntruder({PositionGaussian(Vector3d::Zero(), Diag(0, 0, 0))}, zone, r_count, 3, delta);
  int seen_below = 0, seen_at = 0;
  for (double x = 2000; x <= 5000; x += 50) {
    const OwnshipPosition own = OwnshipPositionOf(PositionGaussian(Vector3d(x, 0, 0), Diag(1e6, 0, 0)));
    const int hits = f.pc->CountHitsAt(0, 1, own);
    const PcResult r = f.pc->Evaluate(0, 1, own);
    EXPECT_EQ(r.pc, hits / double(r_count));
    EXPECT_EQ(r.conflict, hits >= 2) << "x = " << x << ", hits = " << hits;
    seen_below += hits == 1;
    seen_at += hits == 2;
  }
  EXPECT_GT(seen_below, 0);
  EXPECT_GT(seen_at, 0);
}

TEST(MonteCarloPc, PaperThresholdFlagsASingleHitInAThousand) {
  const ProtectedZone zone{5000.0, 1000.0};
  const Fixture f =
      SingleGaussianIntruder({PositionGaussian(Vector3d::Zero(), Diag(0, 0, 0))}, zone, 1000, 8);
  bool one_hit_seen = false;
  for (double x = 10000; x <= 30000 && !one_hit_seen; x += 1) {
    const OwnshipPosition own = OwnshipPositionOf(PositionGaussian(Vector3d(x, 0, 0), Diag(1.6e7, 0, 0)));
    const PcResult r = f.pc->Evaluate(0, 1, own);
    if (f.pc->CountHitsAt(0, 1, own) == 1) {
      one_hit_seen = true;
      EXPECT_EQ(r.pc, 1e-3);
      EXPECT_TRUE(r.conflict);
    } else if (r.pc == 0) {
      EXPECT_FALSE(r.conflict);
    }
  }
  EXPECT_TRUE(one_hit_seen);
}

TEST(MonteCarloPc, CreateRejectsInconsistentInputs) {
  const auto d100 = GetStandardDraws(1, 0, 100, 3);
  const auto d50 = GetStandardDraws(1, 1, 50, 3);
  std::vector<PredictedMixture> mix(3, PredictedMixture{{{0, 1.0, Gaussian{}}}, 0.0});
  const SampleCloud c100 = SampleMixtures(mix, *d100);
  const SampleCloud c50 = SampleMixtures(mix, *d50);
  const ProtectedZone zone;
  EXPECT_THAT(MonteCarloPcEstimator::Create({c100}, {}, zone, 3, {}),
              StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(MonteCarloPcEstimator::Create({c100, c50}, {d100, d50}, zone, 3, {}),
              StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(MonteCarloPcEstimator::Create({c100}, {d100}, zone, 4, {}),
              StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(MonteCarloPcEstimator::Create({c100}, {d100}, {0.0, 100.0}, 3, {}),
              StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(MonteCarloPcEstimator::Create({c100}, {d100}, zone, 3, {}), IsOk());
}

}  // namespace
}  // namespace cdr
