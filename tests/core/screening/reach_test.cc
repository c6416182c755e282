// ReachOf against the Kalman prediction along explicit mode sequences: every
// sequence's mean lies in the step's cylinder and its scaled position
// covariance below the variance bound; the hardest turns and straight flight
// meet the bounds.
#include "core/motion/reach.h"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "core/motion/mode_dynamics.h"
#include "tests/core/testing_encounters.h"

namespace cdr {
namespace {

using testing::DiagonalCovariance;
using testing::StateVector;
using testing::Uniform;

double LargestEigenvalue(const Matrix3d& m) {
  return Eigen::SelfAdjointEigenSolver<Matrix3d>(m).eigenvalues().maxCoeff();
}

// A random start with position-velocity correlation.
Gaussian RandomStart(std::mt19937_64& rng) {
  Gaussian g;
  const double speed = Uniform(rng, 50, 260), heading = Uniform(rng, -3.14, 3.14);
  g.mean = StateVector(Uniform(rng, -5e4, 5e4), speed * std::cos(heading), Uniform(rng, -5e4, 5e4),
                       speed * std::sin(heading), Uniform(rng, 0, 1e4));
  Eigen::Matrix<double, 5, 5> a;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) a(i, j) = Uniform(rng, -1, 1);
  const Vector5d scale = StateVector(Uniform(rng, 10, 300), Uniform(rng, 0.5, 8),
                                     Uniform(rng, 10, 300), Uniform(rng, 0.5, 8),
                                     Uniform(rng, 0, 60));
  const Matrix5d l = scale.asDiagonal() * a;
  g.covariance = l * l.transpose();
  return g;
}

std::vector<FlightMode> RandomModes(std::mt19937_64& rng) {
  std::vector<FlightMode> modes = {{"CV", 0.0, 0.0}};
  const int extra = std::uniform_int_distribution<int>(1, 8)(rng);
  for (int i = 0; i < extra; ++i)
    modes.push_back({"M", Uniform(rng, -4, 4), Uniform(rng, 0, 1) < 0.5 ? 0.0 : Uniform(rng, -25, 25)});
  return modes;
}

TEST(Reach, CoversEverySequenceOfTheModes) {
  std::mt19937_64 rng(7);
  const Vector3d scale(1 / 5000.0, 1 / 5000.0, 1 / 1000.0);
  for (int trial = 0; trial < 40; ++trial) {
    const Gaussian start = RandomStart(rng);
    ProcessNoise noise{Uniform(rng, 0, 6), Uniform(rng, 0, 2)};
    if (trial % 3 == 0) noise.y_mps2 = Uniform(rng, 0, 6);  // per-axis override
    const std::vector<FlightMode> modes = RandomModes(rng);
    const double step_s = Uniform(rng, 1, 10);
    const int steps = 12;
    const std::vector<ModeDynamics> dynamics = DiscretizeModes(modes, step_s, noise);
    const std::vector<StepReach> reach = ReachOf(start, dynamics, steps, scale);
    ASSERT_EQ(reach.size(), static_cast<size_t>(steps));
    for (int seq = 0; seq < 60; ++seq) {
      Gaussian g = start;
      // Sequence 0 turns hardest one way, 1 the other, the rest at random.
      for (int n = 1; n <= steps; ++n) {
        int m = std::uniform_int_distribution<int>(0, static_cast<int>(modes.size()) - 1)(rng);
        if (seq < 2) {
          m = 0;
          for (size_t k = 0; k < modes.size(); ++k)
            if ((seq == 0 ? 1 : -1) * (modes[k].turn_rate_deg_s - modes[m].turn_rate_deg_s) > 0)
              m = static_cast<int>(k);
        }
        g = Propagate(g, dynamics[m]);
        const StepReach& r = reach[n - 1];
        EXPECT_LE(std::hypot(g.mean[kX] - r.x, g.mean[kY] - r.y), r.radius * (1 + 1e-9) + 1e-6)
            << "trial " << trial << " step " << n;
        EXPECT_LE(std::hypot(g.mean[kX] - r.ahead_x, g.mean[kY] - r.ahead_y),
                  r.ahead_radius * (1 + 1e-9) + 1e-6)
            << "trial " << trial << " step " << n << " (disc ahead)";
        EXPECT_GE(g.mean[kZ], r.z_lo - 1e-6);
        EXPECT_LE(g.mean[kZ], r.z_hi + 1e-6);
        const Matrix3d s =
            scale.asDiagonal() * PositionCovarianceOf(g.covariance) * scale.asDiagonal();
        EXPECT_LE(LargestEigenvalue(s), r.variance) << "trial " << trial << " step " << n;
      }
    }
  }
}

// An exact start under straight flight and turns of +-2 deg/s: straight
// flight reaches the edge of the disc around the start (radius n T |v|); the
// disc ahead is centred on the straight-flight mean (the reference that gives
// the smallest disc) and the hardest turns come within 20 % of its edge (the
// fan of headings: far smaller than n T |v|); the variance bound is exact
// along straight flight.
TEST(Reach, TurnsMeetTheDiscAndStraightFlightTheVariance) {
  const Vector3d scale(1 / 5000.0, 1 / 5000.0, 1 / 1000.0);
  Gaussian start;
  start.mean = StateVector(100, 200, -300, 50, 3000);
  start.covariance = DiagonalCovariance(150, 0, 0);
  const ProcessNoise noise{2.0, 0.0};
  const std::vector<ModeDynamics> dynamics =
      DiscretizeModes({{"CV", 0.0, 0.0}, {"L", 2.0, 0.0}, {"R", -2.0, 0.0}}, 5.0, noise);
  const std::vector<StepReach> reach = ReachOf(start, dynamics, 10, scale);
  ASSERT_EQ(reach.size(), 10u);
  Gaussian straight = start, left = start, right = start;
  for (int n = 1; n <= 10; ++n) {
    straight = Propagate(straight, dynamics[0]);
    left = Propagate(left, dynamics[1]);
    right = Propagate(right, dynamics[2]);
    const StepReach& r = reach[n - 1];
    const double moved = std::hypot(straight.mean[kX] - start.mean[kX],
                                    straight.mean[kY] - start.mean[kY]);
    EXPECT_NEAR(r.radius, moved, 1e-6 * moved);
    EXPECT_NEAR(r.ahead_x, straight.mean[kX], 1e-6);
    EXPECT_NEAR(r.ahead_y, straight.mean[kY], 1e-6);
    // Up to 60 degrees of turn the disc ahead is the smaller (beyond, the
    // chord bound 2 sin(a / 2) <= a it rests on loses to the disc around).
    if (n <= 6) EXPECT_LT(r.ahead_radius, 0.6 * r.radius) << "step " << n;
    for (const Gaussian* g : {&left, &right}) {
      const double d = std::hypot(g->mean[kX] - r.ahead_x, g->mean[kY] - r.ahead_y);
      EXPECT_LE(d, r.ahead_radius) << "step " << n;
      EXPECT_GE(d, 0.8 * r.ahead_radius) << "step " << n;
    }
    const Matrix3d s =
        scale.asDiagonal() * PositionCovarianceOf(straight.covariance) * scale.asDiagonal();
    EXPECT_NEAR(r.variance, LargestEigenvalue(s), 1e-6 * LargestEigenvalue(s));
  }
}

// HorizontalGap never exceeds the distance between two means the reaches
// hold: random pairs of discs, points drawn in both discs of each reach.
TEST(Reach, HorizontalGapIsBelowTheDistanceOfAnyHeldMeans) {
  std::mt19937_64 rng(11);
  auto point_in_both = [&](const StepReach& r, double* x, double* y) {
    for (int tries = 0; tries < 1000; ++tries) {
      const double a = Uniform(rng, 0, 6.2832), d = r.radius * std::sqrt(Uniform(rng, 0, 1));
      *x = r.x + d * std::cos(a);
      *y = r.y + d * std::sin(a);
      if (std::hypot(*x - r.ahead_x, *y - r.ahead_y) <= r.ahead_radius) return true;
    }
    return false;
  };
  int checked = 0, ahead_decided = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    StepReach r[2];
    for (StepReach& s : r) {
      s.x = Uniform(rng, -2e4, 2e4);
      s.y = Uniform(rng, -2e4, 2e4);
      s.radius = Uniform(rng, 0, 1.5e4);
      const double a = Uniform(rng, 0, 6.2832), d = Uniform(rng, 0, 1) * s.radius;
      s.ahead_x = s.x + d * std::cos(a);
      s.ahead_y = s.y + d * std::sin(a);
      s.ahead_radius = Uniform(rng, 0.1, 1.0) * s.radius;
    }
    const double gap = HorizontalGap(r[0], r[1]);
    StepReach around[2] = {r[0], r[1]};
    for (StepReach& s : around) s.ahead_radius = std::numeric_limits<double>::infinity();
    ahead_decided += gap > HorizontalGap(around[0], around[1]);
    for (int k = 0; k < 20; ++k) {
      double x0, y0, x1, y1;
      if (!point_in_both(r[0], &x0, &y0) || !point_in_both(r[1], &x1, &y1)) continue;
      ++checked;
      ASSERT_LE(gap, std::hypot(x0 - x1, y0 - y1)) << "trial " << trial;
      ASSERT_LE(HorizontalGap(r[0], x1, y1), std::hypot(x0 - x1, y0 - y1)) << "trial " << trial;
    }
  }
  EXPECT_GT(checked, 10000);
  EXPECT_GT(ahead_decided, 100);  // the disc ahead is what makes the gap larger
}

TEST(Reach, OtherDynamicsGiveNoBound) {
  std::vector<ModeDynamics> dynamics = DiscretizeModes({{"CV", 0.0, 0.0}}, 5.0, {1.0, 0.0});
  dynamics[0].transition(kVx, kX) = 0.1;  // velocity driven by position
  Gaussian start;
  start.covariance = DiagonalCovariance(10, 1, 0);
  EXPECT_TRUE(ReachOf(start, dynamics, 5, Vector3d(1, 1, 1)).empty());
}

TEST(Reach, PointReachBoundsTheComponentCovariance) {
  std::mt19937_64 rng(3);
  const Vector3d scale(1 / 5000.0, 1 / 5000.0, 1 / 1000.0);
  for (int i = 0; i < 50; ++i) {
    const Gaussian g = RandomStart(rng);
    const StepReach r = PointReach(g, scale);
    EXPECT_EQ(r.radius, 0.0);
    EXPECT_EQ(r.z_lo, g.mean[kZ]);
    const Matrix3d s = scale.asDiagonal() * PositionCovarianceOf(g.covariance) * scale.asDiagonal();
    EXPECT_LE(LargestEigenvalue(s), r.variance);
  }
}

}  // namespace
}  // namespace cdr
