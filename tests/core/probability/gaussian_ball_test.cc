// The rigorous bracket of P(||y|| <= 1), y ~ N(m, S) (gaussian_ball.h), against
// closed forms (1-D, isotropic 2-D Rice / Marcum Q, isotropic 3-D) and an
// independent nested quadrature in the principal frame, on random covariances
// with eigenvalue ratios up to 1e6 and means inside, on and far outside the
// ball; plus the two shapes that used to defeat the series: thin directions and
// near-point covariances.
#include "core/probability/gaussian_ball.h"

#include <cmath>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <gtest/gtest.h>

#include "core/random/counter_rng.h"
#include "tests/core/probability/ball_reference.h"

namespace cdr {
namespace {

using testing::Ball2;
using testing::Ball3;
using testing::Integrate;

// The quadrature's own accuracy, relative and absolute.
constexpr double kReferenceRelative = 1e-7;
constexpr double kReferenceAbsolute = 1e-13;

// The bracket contains `truth` up to the reference's accuracy.
void ExpectContains(const BallBracket& b, double truth, const std::string& where) {
  const double slack = kReferenceRelative * truth + kReferenceAbsolute;
  EXPECT_LE(b.lower, truth + slack) << where << " bracket [" << b.lower << ", " << b.upper << "]";
  EXPECT_GE(b.upper, truth - slack) << where << " bracket [" << b.lower << ", " << b.upper << "]";
  EXPECT_GE(b.estimate, b.lower) << where;
  EXPECT_LE(b.estimate, b.upper) << where;
}

// Independent reference: rotate into the covariance's principal frame (so the
// coordinates are independent) and integrate the nested conditional problems.
double Reference(const Vector3d& m, const Matrix3d& s, int dim, int panels) {
  if (dim == 1) return testing::Ball1(m[0], s(0, 0), 1.0);
  Eigen::SelfAdjointEigenSolver<Matrix3d> es(s);
  const Vector3d l = es.eigenvalues().cwiseMax(0.0);
  const Vector3d p = es.eigenvectors().transpose() * m;
  // Directions of zero variance are deterministic: they shrink the radius.
  double c0 = 0.0;
  std::vector<int> live;
  for (int k = 0; k < 3; ++k) {
    if (l[k] <= 1e-300) c0 += p[k] * p[k];
    else live.push_back(k);
  }
  const double rho2 = 1.0 - c0;
  if (rho2 <= 0) return 0.0;
  if (live.empty()) return 1.0;
  if (live.size() == 1) return testing::Ball1(p[live[0]], l[live[0]], std::sqrt(rho2));
  if (live.size() == 2) {
    return Ball2(Eigen::Vector2d(p[live[0]], p[live[1]]),
                 Eigen::Vector2d(l[live[0]], l[live[1]]).asDiagonal(), std::sqrt(rho2), panels);
  }
  return Ball3(p, l.asDiagonal(), panels);
}

TEST(UnitBallBracket, MatchesTheOneDimensionalClosedForm) {
  for (double m : {0.0, 0.3, -0.9, 1.0, 1.7, 4.0}) {
    for (double sd : {0.01, 0.2, 1.0, 5.0}) {
      Matrix3d s = Matrix3d::Zero();
      s(0, 0) = sd * sd;
      const BallBracket b = UnitBallBracket(Vector3d(m, 0, 0), s, 1);
      ExpectContains(b, testing::Ball1(m, sd * sd, 1.0), "m " + std::to_string(m));
      EXPECT_LE(b.width(), 1e-14 + 1e-6 * b.estimate);  // the default tolerance
    }
  }
}

// Rice: ||y|| for y ~ N(m, sd^2 I_2) has density (r / sd^2) exp(-(r^2 + nu^2) /
// 2 sd^2) I_0(r nu / sd^2); P(||y|| <= 1) = 1 - Q_1(nu / sd, 1 / sd) (Marcum Q).
TEST(UnitBallBracket, MatchesRiceInTwoDimensions) {
  for (double nu : {0.0, 0.5, 1.0, 1.5, 3.0}) {
    for (double sd : {0.1, 0.4, 1.0, 3.0}) {
      const auto density = [&](double r) {
        const double x = r * nu / (sd * sd);
        const double i0_scaled = std::cyl_bessel_i(0.0, x) * std::exp(-x);
        return r / (sd * sd) * std::exp(-(r - nu) * (r - nu) / (2 * sd * sd)) * i0_scaled;
      };
      const double truth = Integrate(density, 0.0, 1.0, 200);
      const Vector3d m(nu / std::sqrt(2.0), nu / std::sqrt(2.0), 0.0);
      const Matrix3d s = Vector3d(sd * sd, sd * sd, 0.0).asDiagonal();
      ExpectContains(UnitBallBracket(m, s, 3), truth, "nu " + std::to_string(nu));
    }
  }
}

// In 3-D, ||y|| for y ~ N(m, sd^2 I_3), nu = ||m||, has density
// (r / nu) [phi_sd(r - nu) - phi_sd(r + nu)].
TEST(UnitBallBracket, MatchesTheIsotropicThreeDimensionalForm) {
  for (double nu : {0.2, 1.0, 2.0, 4.0}) {
    for (double sd : {0.15, 0.5, 2.0}) {
      const auto phi = [&](double x) {
        return std::exp(-0.5 * x * x / (sd * sd)) / (sd * std::sqrt(2 * std::numbers::pi));
      };
      const double truth =
          Integrate([&](double r) { return r / nu * (phi(r - nu) - phi(r + nu)); }, 0.0, 1.0, 200);
      const Vector3d m = Vector3d(1, -2, 2) / 3.0 * nu;
      const Matrix3d s = Matrix3d::Identity() * sd * sd;
      ExpectContains(UnitBallBracket(m, s, 3), truth, "nu " + std::to_string(nu));
    }
  }
}

TEST(UnitBallBracket, ReducesZeroVarianceDirectionsToALowerDimension) {
  // No vertical variance: the vertical offset moves to the right-hand side.
  Matrix3d s = Matrix3d::Zero();
  s.topLeftCorner<2, 2>() << 0.09, 0.02, 0.02, 0.04;
  const Vector3d m(0.3, -0.4, 0.6);
  const double rho = std::sqrt(1 - 0.36);
  ExpectContains(UnitBallBracket(m, s, 3), Ball2(m.head<2>(), s.topLeftCorner<2, 2>(), rho, 400),
                 "z offset");
  // Out of reach vertically: exactly zero. No variance at all: an indicator.
  EXPECT_EQ(UnitBallBracket(Vector3d(0, 0, 1.2), s, 3).upper, 0.0);
  EXPECT_EQ(UnitBallBracket(Vector3d(0.5, 0.5, 0.5), Matrix3d::Zero(), 3).lower, 1.0);
  EXPECT_EQ(UnitBallBracket(Vector3d(0.8, 0.5, 0.5), Matrix3d::Zero(), 3).upper, 0.0);
  // A degenerate direction that is not a coordinate axis (rank 2 in 3-D).
  const Vector3d u = Vector3d(1, 1, 0).normalized(), v(0, 0, 1);
  const Matrix3d flat = 0.2 * u * u.transpose() + 0.05 * v * v.transpose();
  const Vector3d w = Vector3d(1, -1, 0).normalized();
  const Vector3d mean = 0.5 * w + 0.3 * u;
  ExpectContains(UnitBallBracket(mean, flat, 3),
                 Ball2(Eigen::Vector2d(0.3, 0.0), Eigen::Vector2d(0.2, 0.05).asDiagonal(),
                       std::sqrt(1 - 0.25), 400),
                 "rank 2");
}

// Random covariances (eigenvalue ratios up to 1e6, i.e. ellipsoids 1000 times
// thinner than long) and means inside, near the surface and far outside,
// against the principal-frame quadrature. The bracket is tight where the
// method promises it (1e-6 relative or 1e-14 absolute by default) and never
// wider than the half-space tail bound.
TEST(UnitBallBracket, HoldsAgainstQuadratureOnRandomCasesUpToRatioOneMillion) {
  CounterRng rng(11, RandomStream::kSimulation, 1, 2, 3);
  int tight = 0;
  for (int c = 0; c < 60; ++c) {
    const int dim = c % 3 == 0 ? 2 : 3;
    const double major = 0.02 + 0.6 * rng.Uniform();
    const double ratio = std::pow(1e3, rng.Uniform());  // sd ratio 1..1000: variance 1..1e6
    Eigen::Matrix3d q;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) q(i, j) = rng.Normal();
    Eigen::Matrix3d basis = q.householderQr().householderQ();
    Vector3d sds(major, major / ratio, major * (0.1 + 0.9 * rng.Uniform()));
    if (dim == 2) {
      const double a = 2 * std::numbers::pi * rng.Uniform();
      basis = Eigen::Matrix3d::Identity();
      basis.topLeftCorner<2, 2>() << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
      sds[2] = 0.0;
    }
    const Matrix3d s = basis * sds.cwiseAbs2().asDiagonal() * basis.transpose();
    // Inside, on the surface, just outside, far outside.
    const double dist = c % 4 == 0 ? 0.5 * rng.Uniform()
                        : c % 4 == 1 ? 1.0
                        : c % 4 == 2 ? 1.0 + 2.0 * major * rng.Uniform()
                                     : 1.0 + 5.0 * major;
    Vector3d m(rng.Normal(), rng.Normal(), dim == 3 ? rng.Normal() : 0.0);
    m = m.normalized() * dist;
    const std::string where = "case " + std::to_string(c) + " dim " + std::to_string(dim) +
                              " ratio " + std::to_string(ratio) + " dist " + std::to_string(dist);
    const BallBracket b = UnitBallBracket(m, s, dim);
    ExpectContains(b, Reference(m, s, dim, dim == 2 ? 600 : 60), where);
    EXPECT_LE(b.upper, UnitBallTailBound(m, s) * (1 + 1e-9) + 1e-300) << where;
    // Rounding of a long series: ~4 k eps absolute (up to max_terms = 30000
    // terms: ~3e-11).
    if (b.width() <= std::max(1e-10, 1e-6 * b.estimate) * 1.01) ++tight;
    EXPECT_LE(b.width(), std::max(1e-10, 5e-2 * b.estimate)) << where;
  }
  // The exceptions: thin directions that matter, conditioned on (a bracket
  // that narrows like 1 / intervals), within a few per cent at the default 64.
  EXPECT_GE(tight, 40);
}

// Defect seen in the field: a vertical encounter whose Lambda-scaled relative
// covariance is ~1000 times thinner vertically (z sd 3 m over a 1000 m zone,
// x/y sd 300 m over 5000 m) made the series stop at its term cap with the
// component's whole weight as error (PC 4e-68 +- 0.1 for a true 4e-11). The
// bracket must stay within the component's tail bound and be tight.
TEST(UnitBallBracket, ThinDirectionIsTightAndNeverAboveItsTailBound) {
  const Matrix3d s = Vector3d(0.06 * 0.06, 0.06 * 0.06, 0.003 * 0.003).asDiagonal();
  for (double z : {0.6, 0.95, 1.02, 1.05}) {
    for (double x : {0.0, 0.3, 0.85}) {
      const Vector3d m(x, 0.1, z);
      const BallBracket b = UnitBallBracket(m, s, 3);
      const std::string where = "x " + std::to_string(x) + " z " + std::to_string(z);
      ExpectContains(b, Reference(m, s, 3, 80), where);
      EXPECT_LE(b.upper, UnitBallTailBound(m, s) * (1 + 1e-9) + 1e-300) << where;
      // Conditioned on z at the default 64 intervals: within 2 %; 512 give 0.2 %.
      EXPECT_LE(b.width(), std::max(1e-11, 2e-2 * b.estimate)) << where;
      BallBracketOptions finer;
      finer.max_intervals = 512;
      const BallBracket f = UnitBallBracket(m, s, 3, finer);
      EXPECT_LE(f.width(), std::max(1e-11, 2e-3 * f.estimate)) << where;
      EXPECT_LE(f.width(), b.width()) << where;
    }
  }
}

// Defect seen in the field: standard deviations of 0.01 m (precise
// surveillance) gave PC 0 +- 1 inside the zone. Now: ~1 inside, ~0 outside,
// and a tight value on the surface, whatever the variance's size.
TEST(UnitBallBracket, NearPointCovariancesGiveTheIndicatorAndTheSurfaceValue) {
  for (double sd : {1e-3, 1e-6, 2e-9}) {
    const Matrix3d s = Matrix3d::Identity() * sd * sd;
    const BallBracket inside = UnitBallBracket(Vector3d(0.2, 0.3, -0.4), s, 3);
    EXPECT_GE(inside.lower, 1.0 - 1e-12) << sd;
    const BallBracket outside = UnitBallBracket(Vector3d(0.9, 0.3, 0.4), s, 3);
    EXPECT_LE(outside.upper, 1e-12) << sd;
    // On the surface the ball looks like a half-space: P -> 1/2.
    const BallBracket surface = UnitBallBracket(Vector3d(0.6, 0.8, 0.0), s, 3);
    EXPECT_NEAR(surface.estimate, 0.5, 1e-2) << sd;
    EXPECT_LE(surface.width(), sd <= 1e-6 ? 1e-3 : 2e-2) << sd;
  }
}

TEST(UnitBallQuickBracket, BoundsTheProbabilityWithoutASeries) {
  CounterRng rng(5, RandomStream::kSimulation, 9, 9, 9);
  for (int c = 0; c < 200; ++c) {
    Matrix3d a;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) a(i, j) = 0.3 * rng.Normal();
    const Matrix3d s = a * a.transpose();
    const Vector3d m = Vector3d(rng.Normal(), rng.Normal(), rng.Normal()) * 1.2;
    const BallBracket quick = UnitBallQuickBracket(m, s);
    const BallBracket full = UnitBallBracket(m, s, 3);
    EXPECT_LE(quick.lower, full.upper) << c;
    EXPECT_GE(quick.upper, full.lower) << c;
  }
  const Matrix3d s = Vector3d(0.04, 0.01, 0.02).asDiagonal();
  EXPECT_EQ(UnitBallTailBound(Vector3d(0.5, 0, 0), s), 1.0);
}

}  // namespace
}  // namespace cdr
