// Mode dynamics (eqs. 4, 19, 21): checked against the matrices written out
// by hand, closed-form circular motion, and the white-noise-acceleration Q.
#include "core/motion/mode_dynamics.h"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "tests/core/testing_encounters.h"

namespace cdr {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

FlightMode Turn(double deg_s, double vertical_mps = 0.0) { return {"m", deg_s, vertical_mps}; }

// The constant-velocity F (eq. 19 at w = 0, eq. 21), written out.
Matrix5d ConstantVelocityF(double t) {
  Matrix5d f;
  f << 1, t, 0, 0, 0,  //
      0, 1, 0, 0, 0,   //
      0, 0, 1, t, 0,   //
      0, 0, 0, 1, 0,   //
      0, 0, 0, 0, 1;
  return f;
}

// Eq. 19 exactly as printed (1 - cos, sin / w), on (x, vx, y, vy), identity on z.
Matrix5d Equation19(double omega_deg_s, double t) {
  const double w = omega_deg_s * kDeg;
  const double s = std::sin(w * t), c = std::cos(w * t);
  Matrix5d f;
  f << 1, s / w, 0, -(1 - c) / w, 0,  //
      0, c, 0, -s, 0,                 //
      0, (1 - c) / w, 1, s / w, 0,    //
      0, s, 0, c, 0,                  //
      0, 0, 0, 0, 1;
  return f;
}

// Eq. 19 in long double with the cancellation-free half-angle form
// (1 - cos a) = 2 sin^2(a/2): accurate for every w != 0.
Matrix5d Equation19LongDouble(double omega_deg_s, double t) {
  const long double w = static_cast<long double>(omega_deg_s) * std::numbers::pi_v<long double> / 180;
  const long double a = w * t;
  const long double s = std::sin(a), c = std::cos(a), h = std::sin(a / 2);
  const long double sw = s / w, cw = 2 * h * h / w;
  Matrix5d f;
  f << 1, double(sw), 0, double(-cw), 0,  //
      0, double(c), 0, double(-s), 0,     //
      0, double(cw), 1, double(sw), 0,    //
      0, double(s), 0, double(c), 0,      //
      0, 0, 0, 0, 1;
  return f;
}

double MaxAbs(const Matrix5d& m) { return m.cwiseAbs().maxCoeff(); }

TEST(ConstantTurn, ExactlyZeroTurnRateIsTheConstantVelocityModel) {
  for (double t : {1.0, 5.0, 12.5}) {
    const ModeDynamics d = DiscretizeMode(Turn(0.0), t, {});
    EXPECT_EQ(d.transition, ConstantVelocityF(t)) << "T = " << t;
    EXPECT_EQ(d.input, Vector5d::Zero());
  }
}

TEST(ConstantTurn, ReducesToConstantVelocityAsTurnRateVanishes) {
  const double t = 5.0;
  const Matrix5d cv = ConstantVelocityF(t);
  for (double omega : {1e-9, -1e-9, 1e-10, 0.0}) {
    const Matrix5d f = DiscretizeMode(Turn(omega), t, {}).transition;
    EXPECT_LE(MaxAbs(f - cv), 1e-9 * MaxAbs(cv)) << "omega = " << omega << " deg/s";
  }
  // At 1e-6 deg/s the turn is real but tiny: F - F_CV is first order in w T
  // (entries w T^2 / 2 and w T), nothing larger and no NaN.
  for (double omega : {1e-6, -1e-6}) {
    const Matrix5d f = DiscretizeMode(Turn(omega), t, {}).transition;
    ASSERT_TRUE(f.allFinite());
    const double wt = std::abs(omega) * kDeg * t;
    EXPECT_LE(MaxAbs(f - cv), 1.01 * wt * t / 2 + 1e-15) << "omega = " << omega;
    EXPECT_GT(MaxAbs(f - cv), 0.99 * wt * t / 2) << "omega = " << omega;
  }

  // Propagated mean over 10 steps against straight-line motion.
  Gaussian g0;
  g0.mean = testing::StateVector(1200, 210, -800, -35, 3000);
  Vector5d straight = g0.mean;
  straight[kX] += 10 * t * 210;
  straight[kY] += 10 * t * -35;
  for (double omega : {1e-9, -1e-9, 0.0}) {
    const ModeDynamics d = DiscretizeMode(Turn(omega), t, {});
    Gaussian g = g0;
    for (int k = 0; k < 10; ++k) g = Propagate(g, d);
    EXPECT_LE((g.mean - straight).cwiseAbs().maxCoeff(), 1e-9 * straight.cwiseAbs().maxCoeff())
        << "omega = " << omega;
  }
}

TEST(ConstantTurn, SmallAndModerateTurnRatesMatchTheClosedForm) {
  // Covers the series branch (|w T| < 1e-3 rad), both sides of the switch
  // (w T = 1e-3 rad at w = 0.011459 deg/s for T = 5) and ordinary rates.
  for (double t : {1.0, 5.0}) {
    for (double omega : {1e-6, -1e-5, 1e-4, 3e-3, 0.01145, 0.011459, 0.01146, -0.0115, 0.1,
                         0.5, 1.0, -2.0, 3.0}) {
      const Matrix5d f = DiscretizeMode(Turn(omega), t, {}).transition;
      const Matrix5d ref = Equation19LongDouble(omega, t);
      EXPECT_LE(MaxAbs(f - ref), 1e-13 * t) << "omega = " << omega << " deg/s, T = " << t;
    }
  }
}

TEST(ConstantTurn, MatrixMatchesEquation19) {
  for (double t : {1.0, 5.0, 10.0}) {
    for (double omega : {1.0, -1.0, 2.0, -2.0, 3.7, -15.0}) {
      const ModeDynamics d = DiscretizeMode(Turn(omega), t, {});
      const Matrix5d ref = Equation19(omega, t);
      EXPECT_LE(MaxAbs(d.transition - ref), 1e-12 * t) << "omega = " << omega << ", T = " << t;
      EXPECT_EQ(d.input, Vector5d::Zero());
    }
  }
}

TEST(ConstantTurn, FullCircleReturnsToTheStartAndHalfCircleToTheOppositeSide) {
  const double t = 5.0;
  for (double omega : {2.0, -2.0}) {  // 36 steps of 10 degrees
    const ModeDynamics d = DiscretizeMode(Turn(omega), t, {});
    Gaussian g;
    g.mean = testing::StateVector(500, 180, -700, 60, 3000);
    const Vector5d start = g.mean;
    const double speed = std::hypot(start[kVx], start[kVy]);
    const double w = omega * kDeg;
    for (int k = 1; k <= 36; ++k) {
      g = Propagate(g, d);
      EXPECT_NEAR(std::hypot(g.mean[kVx], g.mean[kVy]), speed, 1e-9) << "step " << k;
      if (k == 18) {
        // Half a circle: velocity reversed, position moved by the diameter
        // 2 v / w to the left (w > 0, counter-clockwise) of the velocity.
        EXPECT_NEAR(g.mean[kVx], -start[kVx], 1e-9);
        EXPECT_NEAR(g.mean[kVy], -start[kVy], 1e-9);
        EXPECT_NEAR(g.mean[kX], start[kX] - 2 * start[kVy] / w, 1e-6);
        EXPECT_NEAR(g.mean[kY], start[kY] + 2 * start[kVx] / w, 1e-6);
      }
    }
    EXPECT_NEAR(g.mean[kX], start[kX], 1e-6) << "omega = " << omega;
    EXPECT_NEAR(g.mean[kY], start[kY], 1e-6);
    EXPECT_NEAR(g.mean[kVx], start[kVx], 1e-9);
    EXPECT_NEAR(g.mean[kVy], start[kVy], 1e-9);
    EXPECT_EQ(g.mean[kZ], start[kZ]);
  }
}

TEST(Propagation, IsTheKalmanPrediction) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  for (double omega : {0.0, 1.0, -2.0}) {
    const ModeDynamics d = DiscretizeMode(Turn(omega, 10.0), 5.0, {3.0, 1.5});
    Eigen::Matrix<double, 5, 5> a;
    for (int i = 0; i < 25; ++i) a(i / 5, i % 5) = normal(rng);
    Gaussian g;
    g.covariance = a * a.transpose();
    for (int i = 0; i < 5; ++i) g.mean[i] = 100 * normal(rng);
    const Gaussian out = Propagate(g, d);
    const Vector5d mean = d.transition * g.mean + d.input;
    const Matrix5d cov = d.transition * g.covariance * d.transition.transpose() +
                         d.noise_gain * d.noise_gain.transpose();
    EXPECT_LE((out.mean - mean).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LE(MaxAbs(out.covariance - cov), 1e-9 * MaxAbs(cov));
  }
}

TEST(Propagation, CovarianceStaysSymmetricPsdOverManyMixedModeSteps) {
  const std::vector<FlightMode> modes = {Turn(0), Turn(1), Turn(-1), Turn(2, 10), Turn(-2, -20),
                                         Turn(0, 5)};
  const std::vector<ModeDynamics> dyn = DiscretizeModes(modes, 5.0, {5.0, 1.0});
  ASSERT_EQ(dyn.size(), modes.size());
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(modes.size()) - 1);
  for (int trial = 0; trial < 5; ++trial) {
    Gaussian g;
    // Start singular in z and correlated in the horizontal plane.
    g.covariance = testing::DiagonalCovariance(100, 5, 0);
    g.covariance(kX, kVx) = g.covariance(kVx, kX) = 0.9 * 100 * 5;
    for (int k = 1; k <= 300; ++k) {
      g = Propagate(g, dyn[pick(rng)]);
      ASSERT_EQ(g.covariance, g.covariance.transpose()) << "step " << k;
      const double scale = g.covariance.cwiseAbs().maxCoeff();
      const Eigen::SelfAdjointEigenSolver<Matrix5d> eig(g.covariance, Eigen::EigenvaluesOnly);
      ASSERT_GE(eig.eigenvalues().minCoeff(), -1e-9 * scale) << "step " << k;
    }
  }
}

TEST(VerticalMode, AltitudeAdvancesByStepTimesRate) {
  for (double v : {10.0, -10.0, 20.0, -20.0, 0.0}) {
    for (double omega : {0.0, 2.0}) {
      const ModeDynamics d = DiscretizeMode(Turn(omega, v), 5.0, {});
      const ModeDynamics level = DiscretizeMode(Turn(omega, 0.0), 5.0, {});
      Gaussian g;
      g.mean = testing::StateVector(100, 150, 200, -40, 2500);
      Gaussian flat = g;
      for (int k = 1; k <= 10; ++k) {
        g = Propagate(g, d);
        flat = Propagate(flat, level);
        EXPECT_NEAR(g.mean[kZ], 2500 + k * 5.0 * v, 1e-9) << "v = " << v << ", step " << k;
        // The vertical rate does not touch the horizontal motion.
        EXPECT_EQ(g.mean.head<4>(), flat.mean.head<4>());
      }
    }
  }
  // Eq. 21: the input is (0, 0, 0, 0, T v).
  const ModeDynamics d = DiscretizeMode(Turn(0, 12.0), 4.0, {});
  EXPECT_EQ(d.input, testing::StateVector(0, 0, 0, 0, 48.0));
}

TEST(ProcessNoise, HasTheWhiteNoiseAccelerationForm) {
  for (double t : {1.0, 5.0}) {
    const double qh = 5.0, qv = 1.5;
    const ModeDynamics d = DiscretizeMode(Turn(1.0, 10.0), t, {qh, qv});
    const Matrix5d& q = d.process_covariance;
    EXPECT_LE(MaxAbs(q - d.noise_gain * d.noise_gain.transpose()), 1e-12 * MaxAbs(q));
    for (int p : {kX, kY}) {
      const int v = p + 1;
      EXPECT_NEAR(q(p, p), qh * qh * std::pow(t, 4) / 4, 1e-9);
      EXPECT_NEAR(q(p, v), qh * qh * std::pow(t, 3) / 2, 1e-9);
      EXPECT_NEAR(q(v, p), qh * qh * std::pow(t, 3) / 2, 1e-9);
      EXPECT_NEAR(q(v, v), qh * qh * t * t, 1e-9);
    }
    // z has no velocity state (the rate is the mode's): only its position term.
    EXPECT_NEAR(q(kZ, kZ), qv * qv * std::pow(t, 4) / 4, 1e-12);
    // No coupling between the axes.
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j) {
        const bool same_axis = (i <= kVx && j <= kVx) || (i >= kY && i <= kVy && j >= kY && j <= kVy) ||
                               (i == kZ && j == kZ);
        if (!same_axis) {
          EXPECT_EQ(q(i, j), 0.0) << "(" << i << "," << j << ")";
        }
      }
  }
  // Zero noise: Q = 0.
  EXPECT_EQ(DiscretizeMode(Turn(2.0), 5.0, {0.0, 0.0}).process_covariance, Matrix5d::Zero());
}

TEST(ModeSet, DiscretizeModesKeepsTheOrderOfTheSet) {
  const std::vector<FlightMode> modes = testing::PaperHorizontalModes();
  const std::vector<ModeDynamics> dyn = DiscretizeModes(modes, 5.0, {2.0, 1.0});
  ASSERT_EQ(dyn.size(), modes.size());
  for (size_t i = 0; i < modes.size(); ++i) {
    const ModeDynamics one = DiscretizeMode(modes[i], 5.0, {2.0, 1.0});
    EXPECT_EQ(dyn[i].transition, one.transition) << i;
    EXPECT_EQ(dyn[i].process_covariance, one.process_covariance) << i;
  }
}

}  // namespace
}  // namespace cdr
