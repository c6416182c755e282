// The step screen against the PC it bounds: for an intruder that the
// relevance screen keeps, every (ownship mode sequence, step) that the step
// screen calls negligible has an exact PC (brackets tightened far below the
// bound) at most epsilon and no Monte Carlo hit; and it calls negligible some
// steps that the plan-independent bound cannot.
#include "core/screening/step_screen.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/prediction/intruder_samples.h"
#include "core/prediction/mixture_prediction.h"
#include "core/probability/exact_pc.h"
#include "core/probability/monte_carlo_pc.h"
#include "core/random/standard_draws.h"
#include "core/screening/relevance_screen.h"
#include "tests/core/testing_encounters.h"

namespace cdr {
namespace {

using testing::DiagonalCovariance;
using testing::StateVector;

constexpr double kEpsilon = 1e-12;

// Ownship at the origin heading east at 200 m/s (5 paper modes); one paper
// intruder abeam on the left at `y` m, flying east a little faster, so the
// ownship's left turns close on it and its right turns stay far.
Encounter Abeam(double y, int steps) {
  Encounter e = testing::BasicEncounter(steps);
  e.zone = {1500.0, 300.0};
  e.ownship.noise = {0.5, 0.0};
  e.ownship.state.covariance = DiagonalCovariance(30, 1, 0);
  Gaussian b;
  b.mean = StateVector(0, 210, y, 0, 3000);
  b.covariance = DiagonalCovariance(60, 1, 0);
  e.intruders = {testing::PaperIntruder(b, 0.5, 0.0)};
  return e;
}

std::vector<std::vector<int>> AllSequences(int modes, int steps) {
  std::vector<std::vector<int>> out(1);
  for (int n = 0; n < steps; ++n) {
    std::vector<std::vector<int>> next;
    for (const auto& s : out)
      for (int m = 0; m < modes; ++m) {
        next.push_back(s);
        next.back().push_back(m);
      }
    out = std::move(next);
  }
  return out;
}

TEST(StepScreen, NegligibleChecksHaveAPcBelowEpsilon) {
  for (const ZoneShape shape : {ZoneShape::kEllipsoid, ZoneShape::kCylinder})
  for (double y : {3000.0, 4000.0, 5000.0}) {
    SCOPED_TRACE(::testing::Message() << "intruder abeam at " << y << " m, shape "
                                      << static_cast<int>(shape));
    const int steps = 6;
    Encounter e = Abeam(y, steps);
    e.zone.shape = shape;
    const auto dynamics = DiscretizeModes(e.ownship.modes, e.step_s, e.ownship.noise);
    const RelevanceScreen relevance = ScreenIntruders(e, dynamics, kEpsilon);
    ASSERT_FALSE(relevance.intruders[0].screened);
    ASSERT_EQ(relevance.intruders[0].reach.size(), static_cast<size_t>(steps));
    const Vector3d scale(1.0 / e.zone.horizontal_m, 1.0 / e.zone.horizontal_m,
                         1.0 / e.zone.vertical_m);
    const StepScreen screen({relevance.intruders[0].reach}, scale, shape, kEpsilon);

    MixturePredictionOptions merge;
    merge.merge_identical = true;
    auto mixture = PredictMixture(e.intruders[0], e.step_s, steps, merge);
    ASSERT_TRUE(mixture.ok());
    ExactPcOptions tight;
    tight.value_abs_tolerance = 1e-300;
    tight.value_rel_tolerance = 1e-3;
    auto exact = ExactPcEstimator::Create({*mixture}, e.zone, steps, tight);
    ASSERT_TRUE(exact.ok());
    auto draws = GetStandardDraws(3, 0, 1000, steps);
    auto cloud = SampleIntruder(e.intruders[0], e.step_s, steps, *draws);
    ASSERT_TRUE(cloud.ok());
    auto mc = MonteCarloPcEstimator::Create({*cloud}, {draws}, e.zone, steps, {});
    ASSERT_TRUE(mc.ok());

    int negligible = 0, kept = 0, beyond_plan_bound = 0;
    // Every seventh of the 5^6 plans (all of them took minutes under the
    // sanitizers); 7 is prime to 5, so every mode still appears at every step.
    const auto plans = AllSequences(static_cast<int>(dynamics.size()), steps);
    for (size_t p = 0; p < plans.size(); p += 7) {
      const std::vector<int>& seq = plans[p];
      Gaussian g = e.ownship.state;
      for (int n = 1; n <= steps; ++n) {
        g = Propagate(g, dynamics[seq[n - 1]]);
        const OwnshipPosition own = OwnshipPositionOf(g);
        if (!screen.Negligible(0, n, own, screen.OwnVariance(own))) {
          ++kept;
          continue;
        }
        ++negligible;
        if (relevance.intruders[0].step_bound[n - 1] > kEpsilon) ++beyond_plan_bound;
        const PcResult r = (*exact)->Evaluate(0, n, own);
        ASSERT_LE(r.upper_bound, kEpsilon) << "step " << n;
        ASSERT_EQ((*mc)->CountHitsAt(0, n, own), 0) << "step " << n;
      }
    }
    // Both verdicts occur, and the prefix's own state proves more than the
    // bound over every plan does.
    EXPECT_GT(negligible, 0);
    EXPECT_GT(kept, 0);
    EXPECT_GT(beyond_plan_bound, 0);
  }
}

// Enclose holds both reaches: random points of either disc, around and ahead
// (and its altitude interval), lie in the enclosure, whose variance is the
// larger.
TEST(StepScreen, EncloseHoldsBothReaches) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    StepReach a, b;
    for (StepReach* r : {&a, &b}) {
      const double size = trial % 2 == 0 ? 1e3 : 1e6;
      r->x = size * u(rng);
      r->y = size * u(rng);
      r->radius = trial % 7 == 0 ? 0.0 : size * std::abs(u(rng));
      r->z_lo = 3000 + 500 * u(rng);
      r->z_hi = r->z_lo + 300 * std::abs(u(rng));
      r->variance = std::abs(u(rng));
      if (trial % 3 != 0) {  // a disc ahead too (else none: infinite)
        r->ahead_x = r->x + size * u(rng);
        r->ahead_y = r->y + size * u(rng);
        r->ahead_radius = trial % 5 == 0 ? 0.0 : size * std::abs(u(rng));
      }
    }
    const StepReach c = Enclose(a, b);
    EXPECT_EQ(c.variance, std::max(a.variance, b.variance));
    EXPECT_EQ(c.z_lo, std::min(a.z_lo, b.z_lo));
    EXPECT_EQ(c.z_hi, std::max(a.z_hi, b.z_hi));
    for (const StepReach* r : {&a, &b})
      for (int k = 0; k < 16; ++k) {
        const double angle = 0.4 * k;
        const double px = r->x + r->radius * std::cos(angle);
        const double py = r->y + r->radius * std::sin(angle);
        EXPECT_LE(std::hypot(px - c.x, py - c.y), c.radius) << "trial " << trial;
        if (!std::isfinite(a.ahead_radius) || !std::isfinite(b.ahead_radius)) {
          EXPECT_FALSE(std::isfinite(c.ahead_radius));
          continue;
        }
        const double qx = r->ahead_x + r->ahead_radius * std::cos(angle);
        const double qy = r->ahead_y + r->ahead_radius * std::sin(angle);
        EXPECT_LE(std::hypot(qx - c.ahead_x, qy - c.ahead_y), c.ahead_radius)
            << "trial " << trial << " (disc ahead)";
      }
  }
}

}  // namespace
}  // namespace cdr
