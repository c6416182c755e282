// Ruben's series for P(||y|| <= 1) against closed forms (1-D, isotropic 2-D
// Rice / Marcum Q, isotropic 3-D) and independent nested quadrature, with the
// error bound checked in every case.
#include "core/probability/gaussian_ball.h"

#include <cmath>
#include <numbers>

#include <Eigen/QR>
#include <gtest/gtest.h>

#include "core/random/counter_rng.h"
#include "tests/core/probability/ball_reference.h"

namespace cdr {
namespace {

using testing::Ball2;
using testing::Ball3;
using testing::Integrate;
using testing::NormalCdf;

// The reference's own accuracy (quadrature), far below the PCs that matter.
constexpr double kReferenceSlack = 1e-11;

TEST(UnitBallProbability, MatchesTheOneDimensionalClosedForm) {
  for (double m : {0.0, 0.3, -0.9, 1.0, 1.7, 4.0}) {
    for (double sd : {0.01, 0.2, 1.0, 5.0}) {
      Matrix3d s = Matrix3d::Zero();
      s(0, 0) = sd * sd;
      const BallProbability p = UnitBallProbability(Vector3d(m, 0, 0), s, 1);
      const double truth = NormalCdf((1 - m) / sd) - NormalCdf((-1 - m) / sd);
      EXPECT_NEAR(p.probability, truth, p.error_bound + 1e-14) << m << " " << sd;
      EXPECT_LE(p.error_bound, 1e-9);
    }
  }
}

// Rice: ||y|| for y ~ N(m, sd^2 I_2) has density (r / sd^2) exp(-(r^2 + nu^2) /
// 2 sd^2) I_0(r nu / sd^2); P(||y|| <= 1) = 1 - Q_1(nu / sd, 1 / sd) (Marcum Q).
TEST(UnitBallProbability, MatchesRiceInTwoDimensions) {
  for (double nu : {0.0, 0.5, 1.0, 1.5, 3.0}) {
    for (double sd : {0.1, 0.4, 1.0, 3.0}) {
      const auto density = [&](double r) {
        const double x = r * nu / (sd * sd);
        // I_0(x) e^{-x} keeps the exponentials representable.
        const double i0_scaled = std::cyl_bessel_i(0.0, x) * std::exp(-x);
        return r / (sd * sd) * std::exp(-(r - nu) * (r - nu) / (2 * sd * sd)) * i0_scaled;
      };
      const double truth = Integrate(density, 0.0, 1.0, 200);
      const Vector3d m(nu / std::sqrt(2.0), nu / std::sqrt(2.0), 0.0);
      const Matrix3d s = Vector3d(sd * sd, sd * sd, 0.0).asDiagonal();
      const BallProbability p = UnitBallProbability(m, s, 3);  // rank 2 in 3-D
      EXPECT_NEAR(p.probability, truth, p.error_bound + kReferenceSlack) << nu << " " << sd;
    }
  }
}

// In 3-D, ||y|| for y ~ N(m, sd^2 I_3), nu = ||m||, has density
// (r / nu) [phi_sd(r - nu) - phi_sd(r + nu)].
TEST(UnitBallProbability, MatchesTheIsotropicThreeDimensionalForm) {
  for (double nu : {0.2, 1.0, 2.0, 4.0}) {
    for (double sd : {0.15, 0.5, 2.0}) {
      const auto phi = [&](double x) {
        return std::exp(-0.5 * x * x / (sd * sd)) / (sd * std::sqrt(2 * std::numbers::pi));
      };
      const double truth =
          Integrate([&](double r) { return r / nu * (phi(r - nu) - phi(r + nu)); }, 0.0, 1.0, 200);
      const Vector3d m = Vector3d(1, -2, 2) / 3.0 * nu;
      const Matrix3d s = Matrix3d::Identity() * sd * sd;
      const BallProbability p = UnitBallProbability(m, s, 3);
      EXPECT_NEAR(p.probability, truth, p.error_bound + kReferenceSlack) << nu << " " << sd;
    }
  }
}

TEST(UnitBallProbability, ReducesZeroVarianceDirectionsToALowerDimension) {
  // No vertical variance: the vertical offset moves to the right-hand side.
  Matrix3d s = Matrix3d::Zero();
  s.topLeftCorner<2, 2>() << 0.09, 0.02, 0.02, 0.04;
  const Vector3d m(0.3, -0.4, 0.6);
  const BallProbability p3 = UnitBallProbability(m, s, 3);
  const double rho = std::sqrt(1 - 0.36);
  const double truth = Ball2(m.head<2>(), s.topLeftCorner<2, 2>(), rho, 400);
  EXPECT_NEAR(p3.probability, truth, p3.error_bound + kReferenceSlack);
  // Out of reach vertically: exactly zero. No variance at all: an indicator.
  EXPECT_EQ(UnitBallProbability(Vector3d(0, 0, 1.2), s, 3).probability, 0.0);
  EXPECT_EQ(UnitBallProbability(Vector3d(0.5, 0.5, 0.5), Matrix3d::Zero(), 3).probability, 1.0);
  EXPECT_EQ(UnitBallProbability(Vector3d(0.8, 0.5, 0.5), Matrix3d::Zero(), 3).probability, 0.0);
  // A degenerate direction that is not a coordinate axis (rank 2 in 3-D).
  const Vector3d u = Vector3d(1, 1, 0).normalized(), v(0, 0, 1);
  const Matrix3d flat = 0.2 * u * u.transpose() + 0.05 * v * v.transpose();
  const Vector3d w = Vector3d(1, -1, 0).normalized();
  const Vector3d mean = 0.5 * w + 0.3 * u;
  const BallProbability pf = UnitBallProbability(mean, flat, 3);
  const double ref = Ball2(Eigen::Vector2d(0.3, 0.0), Eigen::Vector2d(0.2, 0.05).asDiagonal(),
                           std::sqrt(1 - 0.25), 400);
  EXPECT_NEAR(pf.probability, ref, pf.error_bound + kReferenceSlack);
}

// Random covariances (eigenvalue ratios up to 400, i.e. ellipsoids 20 times
// thinner than long) and means near and far, against nested quadrature.
TEST(UnitBallProbability, ErrorBoundHoldsAgainstQuadratureOnRandomCases) {
  CounterRng rng(11, RandomStream::kSimulation, 1, 2, 3);
  int checked = 0;
  for (int c = 0; c < 40; ++c) {
    const int dim = c % 2 == 0 ? 2 : 3;
    const double major = 0.05 + 0.6 * rng.Uniform();
    const double ratio = std::pow(20.0, rng.Uniform());  // sd ratio 1..20
    Eigen::Matrix3d q = Eigen::Matrix3d::Zero();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) q(i, j) = rng.Normal();
    Eigen::Matrix3d basis = q.householderQr().householderQ();
    Vector3d sds(major, major / ratio, major * (0.3 + 0.7 * rng.Uniform()));
    if (dim == 2) {
      const double a = 2 * std::numbers::pi * rng.Uniform();
      basis = Eigen::Matrix3d::Identity();
      basis.topLeftCorner<2, 2>() << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
      sds[2] = 0.0;
    }
    const Matrix3d s = basis * sds.cwiseAbs2().asDiagonal() * basis.transpose();
    const double dist = 2.5 * rng.Uniform();
    Vector3d m(rng.Normal(), rng.Normal(), dim == 3 ? rng.Normal() : 0.0);
    m = m.normalized() * dist;
    const BallProbability p = UnitBallProbability(m, s, dim);
    const double ref = dim == 2 ? Ball2(m.head<2>(), s.topLeftCorner<2, 2>(), 1.0, 600)
                                : Ball3(m, s, 50);
    EXPECT_NEAR(p.probability, ref, p.error_bound + 1e-9)
        << "case " << c << " dim " << dim << " ratio " << ratio << " dist " << dist;
    EXPECT_LE(p.error_bound, 1e-9) << "case " << c;
    ++checked;
  }
  EXPECT_EQ(checked, 40);
}

TEST(UnitBallProbability, ReportsAnHonestBoundWhenTheTermCapStopsIt) {
  // A very thin ellipsoid with few allowed terms: the value is a lower bound
  // and value + bound still covers the truth.
  Matrix3d s = Vector3d(0.25, 1e-4, 0.0).asDiagonal();
  const Vector3d m(0.2, 0.1, 0.0);
  GaussianBallOptions few;
  few.max_terms = 50;
  const BallProbability p = UnitBallProbability(m, s, 3, few);
  const double ref = Ball2(m.head<2>(), s.topLeftCorner<2, 2>(), 1.0, 2000);
  EXPECT_GT(p.error_bound, 1e-6);
  EXPECT_LE(p.probability, ref + 1e-12);
  EXPECT_GE(p.probability + p.error_bound, ref - 1e-12);
  const BallProbability full = UnitBallProbability(m, s, 3);
  EXPECT_NEAR(full.probability, ref, full.error_bound + kReferenceSlack);
}

TEST(UnitBallTailBound, BoundsTheProbabilityOfFarComponents) {
  const Matrix3d s = Vector3d(0.04, 0.01, 0.02).asDiagonal();
  for (double d : {1.2, 1.5, 2.0, 3.0}) {
    const Vector3d m = Vector3d(1, 2, -1).normalized() * d;
    const double bound = UnitBallTailBound(m, s);
    EXPECT_LE(UnitBallProbability(m, s, 3).probability, bound) << d;
  }
  EXPECT_EQ(UnitBallTailBound(Vector3d(0.5, 0, 0), s), 1.0);
}

}  // namespace
}  // namespace cdr
