// The relevance screen against the PC it bounds: intruders placed just outside
// its margin (the smallest distance it screens at, found by bisection) have an
// exact PC below the step bound on every ownship plan and no Monte Carlo hit;
// just inside they are kept.
#include "core/screening/relevance_screen.h"

#include <cmath>
#include <functional>
#include <cstdio>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "core/prediction/intruder_samples.h"
#include "core/prediction/mixture_prediction.h"
#include "core/probability/exact_pc.h"
#include "core/probability/monte_carlo_pc.h"
#include "core/random/standard_draws.h"
#include "tests/core/testing_encounters.h"

namespace cdr {
namespace {

using testing::DiagonalCovariance;
using testing::PaperIntruder;
using testing::StateVector;

constexpr double kEpsilon = 1e-12;

// Ownship at the origin heading east at 200 m/s (5 paper modes), one paper
// intruder `distance` m away at `bearing` (rad from east) and `dz` m above,
// flying straight at the ownship's start at 150 m/s.
Encounter EncounterAt(double distance, double bearing, double dz = 0.0, int steps = 5) {
  Encounter e = testing::BasicEncounter(steps);
  e.zone = {5000.0, 1000.0};
  e.ownship.noise = {0.5, 0.2};
  e.ownship.state.covariance = DiagonalCovariance(50, 1, 20);
  Gaussian b;
  const double x = distance * std::cos(bearing), y = distance * std::sin(bearing);
  b.mean = StateVector(x, -150 * std::cos(bearing), y, -150 * std::sin(bearing), 3000 + dz);
  b.covariance = DiagonalCovariance(100, 3, 30);
  e.intruders = {PaperIntruder(b, 2.0, 0.5)};
  return e;
}

IntruderScreen ScreenOf(const Encounter& e, double epsilon = kEpsilon) {
  const auto own = DiscretizeModes(e.ownship.modes, e.step_s, e.ownship.noise);
  return ScreenIntruders(e, own, epsilon).intruders[0];
}

// The smallest value (to 1 m) of a placement's free distance at which the
// intruder is screened.
double Edge(const std::function<Encounter(double)>& at) {
  double lo = 0.0, hi = 400e3;
  EXPECT_FALSE(ScreenOf(at(lo)).screened);
  EXPECT_TRUE(ScreenOf(at(hi)).screened);
  while (hi - lo > 1.0) {
    const double mid = 0.5 * (lo + hi);
    (ScreenOf(at(mid)).screened ? hi : lo) = mid;
  }
  return hi;
}
double EdgeDistance(double bearing) {
  return Edge([&](double d) { return EncounterAt(d, bearing); });
}

// Every mode sequence of the ownship's modes (start/end constraints ignored).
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

TEST(RelevanceScreen, FarIsScreenedNearIsNot) {
  EXPECT_TRUE(ScreenOf(EncounterAt(150e3, 0.0)).screened);
  EXPECT_FALSE(ScreenOf(EncounterAt(12e3, 0.0)).screened);
  // Above the ownship, beyond every climb and the vertical tail: screened
  // although horizontally on top of it.
  EXPECT_TRUE(ScreenOf(EncounterAt(0.0, 0.0, 30e3)).screened);
  // 1100 m above (the zone is 1000 m high, z std devs 20 and 30 m): kept.
  EXPECT_FALSE(ScreenOf(EncounterAt(0.0, 0.0, 1100.0)).screened);
  // epsilon 0 screens nothing.
  EXPECT_FALSE(ScreenOf(EncounterAt(150e3, 0.0), 0.0).screened);
}

TEST(RelevanceScreen, BoundsAreMonotoneAndBelowEpsilonWhenScreened) {
  const IntruderScreen s = ScreenOf(EncounterAt(EdgeDistance(0.3), 0.3));
  ASSERT_TRUE(s.screened);
  ASSERT_EQ(s.step_bound.size(), 5u);
  for (double b : s.step_bound) {
    EXPECT_GT(b, 0.0);
    EXPECT_LE(b, kEpsilon);
  }
  EXPECT_EQ(s.bound, s.step_bound.back());  // approaching: the last step binds
}

// Intruders just beyond the margin — ahead, abeam, behind, oblique, and above
// (vertical distance free, horizontally on top): the exact PC (brackets
// tightened far below the bound) of every ownship mode sequence at every step
// is below the step bound, and an unscreened Monte Carlo estimate has no hit;
// 300 m closer they are not screened.
TEST(RelevanceScreen, JustOutsideTheMarginTheTruePcIsBelowTheBound) {
  const std::function<Encounter(double)> placements[] = {
      [](double d) { return EncounterAt(d, 0.0); },
      [](double d) { return EncounterAt(d, 0.5 * std::numbers::pi); },
      [](double d) { return EncounterAt(d, std::numbers::pi); },
      [](double d) { return EncounterAt(d, -2.0); },
      [](double d) { return EncounterAt(0.0, 0.0, d); },
  };
  int placement = 0;
  for (const auto& at : placements) {
    SCOPED_TRACE(::testing::Message() << "placement " << placement++);
    const double edge = Edge(at);
    const Encounter e = at(edge);
    const IntruderScreen s = ScreenOf(e);
    ASSERT_TRUE(s.screened);
    EXPECT_FALSE(ScreenOf(at(edge - 300.0)).screened);

    const int steps = e.horizon_steps;
    MixturePredictionOptions merge;
    merge.merge_identical = true;
    auto mixture = PredictMixture(e.intruders[0], e.step_s, steps, merge);
    ASSERT_TRUE(mixture.ok());
    ExactPcOptions tight;
    tight.value_abs_tolerance = 1e-300;
    tight.value_rel_tolerance = 1e-3;
    auto exact = ExactPcEstimator::Create({*mixture}, e.zone, steps, tight);
    ASSERT_TRUE(exact.ok());
    auto draws = GetStandardDraws(0, 0, 1000, steps);
    auto cloud = SampleIntruder(e.intruders[0], e.step_s, steps, *draws);
    ASSERT_TRUE(cloud.ok());
    auto mc = MonteCarloPcEstimator::Create({*cloud}, {draws}, e.zone, steps, {});
    ASSERT_TRUE(mc.ok());

    const auto dynamics = DiscretizeModes(e.ownship.modes, e.step_s, e.ownship.noise);
    double largest_ratio = 0.0;
    for (const auto& seq : AllSequences(static_cast<int>(dynamics.size()), steps)) {
      Gaussian g = e.ownship.state;
      for (int n = 1; n <= steps; ++n) {
        g = Propagate(g, dynamics[seq[n - 1]]);
        const OwnshipPosition own = OwnshipPositionOf(g);
        const PcResult r = (*exact)->Evaluate(0, n, own);
        ASSERT_LE(r.upper_bound, s.step_bound[n - 1]) << "step " << n;
        largest_ratio = std::max(largest_ratio, r.upper_bound / s.step_bound[n - 1]);
        ASSERT_EQ((*mc)->CountHitsAt(0, n, own), 0);
      }
    }
    // The check has teeth: the exact brackets are far from vacuous zeros.
    EXPECT_GT(largest_ratio, 0.0);
    std::printf("placement %d: edge %.0f m, bound %.3g, largest exact upper / bound %.3g\n",
                placement - 1, edge, s.bound, largest_ratio);
  }
}

// A ground station's predicted mixture is screened by its components: one
// component within reach keeps the intruder, however small its weight.
TEST(RelevanceScreen, PredictedComponentsCountByPresenceNotWeight) {
  Encounter e = EncounterAt(150e3, 0.0);
  Intruder& in = e.intruders[0];
  const int steps = e.horizon_steps;
  for (int n = 1; n <= steps; ++n) {
    PredictedComponent far;
    far.weight = 1.0;
    far.state.mean = StateVector(150e3, 0, 0, 0, 3000);
    far.state.covariance = DiagonalCovariance(300, 5, 30);
    in.predicted.push_back({far});
  }
  EXPECT_TRUE(ScreenOf(e).screened);
  PredictedComponent near = in.predicted[2][0];
  near.weight = 1e-9;
  near.state.mean = StateVector(9e3, 0, 0, 0, 3000);
  in.predicted[2][0].weight = 1.0 - 1e-9;
  in.predicted[2].push_back(near);
  const IntruderScreen s = ScreenOf(e);
  EXPECT_FALSE(s.screened);
  EXPECT_GT(s.step_bound[2], kEpsilon);
  EXPECT_LE(s.step_bound[1], kEpsilon);
}

}  // namespace
}  // namespace cdr
