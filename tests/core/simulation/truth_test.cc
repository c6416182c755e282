#include "core/simulation/truth.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/random/counter_rng.h"
#include "tests/core/testing_encounters.h"

namespace cdr::simulation {
namespace {

using ::cdr::testing::StateVector;

TEST(TruthDynamics, LastSubStepIsTheEngineModelStep) {
  const std::vector<FlightMode> modes = {{"CV", 0, 0}, {"L2", 2, 0}, {"C10", 0, 10}};
  const ProcessNoise noise{3.0, 1.0};
  const TruthDynamics truth(modes, 5.0, noise, 7);
  const Vector5d x = StateVector(100, 210, -50, 30, 2000);
  const Vector3d w(0.3, -1.2, 0.7);
  for (int m = 0; m < 3; ++m) {
    const ModeDynamics d = DiscretizeMode(modes[m], 5.0, noise);
    const Vector5d want = d.transition * x + d.input + d.noise_gain * w;  // eq. 4
    EXPECT_LT((truth.Step(x, m, w) - want).norm(), 1e-9) << "mode " << m;
  }
  // Noiseless CV sub-steps are on the straight line.
  const Vector5d mid = truth.At(x, 0, 3, Vector3d::Zero());
  EXPECT_NEAR(mid[kX], 100 + 210 * 5.0 * 3 / 7, 1e-9);
  EXPECT_NEAR(mid[kY], -50 + 30 * 5.0 * 3 / 7, 1e-9);
  // A climb's sub-step rises linearly (eq. 21).
  EXPECT_NEAR(truth.At(x, 2, 2, Vector3d::Zero())[kZ], 2000 + 10 * 5.0 * 2 / 7, 1e-9);
}

TEST(SampleCategory, FrequenciesMatchProbabilitiesAndSkipZeros) {
  const std::vector<double> p = {0.9, 0.0, 0.1};
  std::vector<int> count(3, 0);
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    CounterRng rng(1, RandomStream::kSimulation, 0, 0, i);
    ++count[SampleCategory(p, rng.Uniform())];
  }
  EXPECT_EQ(count[1], 0);
  EXPECT_NEAR(count[0] / double(n), 0.9, 4 * std::sqrt(0.09 / n));
  EXPECT_EQ(SampleCategory(p, 0.0), 0);
  EXPECT_EQ(SampleCategory(p, 0.95), 2);
  EXPECT_EQ(SampleCategory(p, std::nextafter(1.0, 0.0)), 2);
}

TEST(ScaledSeparation, IsTheEllipsoidNorm) {
  const ProtectedZone zone{5000, 1000};
  EXPECT_DOUBLE_EQ(ScaledSeparation({3000, 4000, 0}, {0, 0, 0}, zone), 1.0);
  EXPECT_DOUBLE_EQ(ScaledSeparation({0, 0, 1500}, {0, 0, 0}, zone), 1.5);
  EXPECT_NEAR(ScaledSeparation({3000, 0, 800}, {0, 0, 0}, zone), 1.0, 1e-15);
}

TEST(ScaledSeparation, IsTheCylinderGaugeForTheCylinder) {
  const ProtectedZone zone{5000, 1000, ZoneShape::kCylinder};
  // Inside the cylinder but outside the ellipsoid: a loss of separation only
  // for the cylinder.
  EXPECT_DOUBLE_EQ(ScaledSeparation({3000, 3000, 900}, {0, 0, 0}, zone), 0.9);
  EXPECT_GT(ScaledSeparation({3000, 3000, 900}, {0, 0, 0}, {5000, 1000}), 1.0);
  EXPECT_DOUBLE_EQ(ScaledSeparation({3000, 4000, 0}, {0, 0, 0}, zone), 1.0);
  EXPECT_DOUBLE_EQ(ScaledSeparation({100, 0, -1500}, {0, 0, 0}, zone), 1.5);
  EXPECT_DOUBLE_EQ(ScaledSeparation({0, 6000, 200}, {0, 0, 0}, zone), 1.2);
}

TEST(SeparationOpening, FollowsTheCylindersLargerPart) {
  const ProtectedZone zone{5000, 1000, ZoneShape::kCylinder};
  // Horizontally far (gauge 2), closing; vertically opening fast: the
  // horizontal part sets the separation, which is closing.
  const Vector5d own = StateVector(0, 200, 0, 0, 0);
  EXPECT_FALSE(SeparationOpening(own, 30, StateVector(10000, -200, 0, 0, -500), 0, zone));
  // Slowly closing horizontally, opening vertically: the ellipsoid's rate is
  // opening, the cylinder's (the horizontal part) closing.
  const Vector5d slow = StateVector(10000, 199, 0, 0, -900);
  EXPECT_TRUE(SeparationOpening(own, 30, slow, 0, ProtectedZone{5000, 1000}));
  EXPECT_FALSE(SeparationOpening(own, 30, slow, 0, zone));
  // Vertically far (gauge 2), opening: over although closing horizontally.
  EXPECT_TRUE(SeparationOpening(own, 10, StateVector(2000, -200, 0, 0, -2000), 0, zone));
}

TEST(SeparationOpening, IsTheSignOfTheRangeRate) {
  const ProtectedZone zone{5000, 1000};
  const Vector5d own = StateVector(0, 200, 0, 0, 0);
  EXPECT_FALSE(SeparationOpening(own, 0, StateVector(10000, -200, 1000, 0, 0), 0, zone));
  EXPECT_TRUE(SeparationOpening(own, 0, StateVector(-10000, -200, 1000, 0, 0), 0, zone));
  // Vertical: a level pair, the ownship climbing away from an intruder below.
  const Vector5d level = StateVector(0, 0, 0, 0, 3000);
  EXPECT_TRUE(SeparationOpening(level, 10, StateVector(0, 0, 0, 0, 2500), 0, zone));
  EXPECT_FALSE(SeparationOpening(level, -10, StateVector(0, 0, 0, 0, 2500), 0, zone));
}

}  // namespace
}  // namespace cdr::simulation
