// The clairvoyant resolver against brute force on a tiny trellis: every path
// flown through the real closed loop as a nominal plan with resolution off
// (its own truth draws and separation sampling), the cheapest truly safe one
// in (cost, lexicographic) order, or the largest true minimum when none is.
#include "core/simulation/clairvoyant.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vector>

#include "core/simulation/closed_loop.h"
#include "core/simulation/run_truth.h"
#include "tests/core/testing_encounters.h"
#include "tests/testing/status_matchers.h"

namespace cdr::simulation {
namespace {

using ::cdr::testing::AbsDifferenceCost;
using ::cdr::testing::BruteForceOrder;
using ::cdr::testing::DiagonalCovariance;
using ::cdr::testing::IsOk;
using ::cdr::testing::MicroUnits;
using ::cdr::testing::NoDirectReversalMask;
using ::cdr::testing::PaperHorizontalModes;
using ::cdr::testing::PaperIntruder;
using ::cdr::testing::RankedPath;
using ::cdr::testing::SpecOf;
using ::cdr::testing::StateVector;
using ::cdr::testing::StatusIs;

// Head-on at 400 m/s closure, meeting around t = 25 s, past the 20-s horizon
// (N = 4: 5^3 paths, fewer with the paper's no-reversal mask); the intruder's
// position spread and its turns make some runs miss without a maneuver, some
// need one, and some cannot be saved by any.
Encounter TinyEncounter() {
  Encounter e;
  e.step_s = 5.0;
  e.horizon_steps = 4;
  e.zone = {2000.0, 300.0};
  Ownship& own = e.ownship;
  own.state.mean = StateVector(0, 200, 0, 0, 3000);
  own.state.covariance = DiagonalCovariance(30, 1, 0);
  own.modes = PaperHorizontalModes();
  own.noise = {0.5, 0.0};
  own.transition_cost = AbsDifferenceCost(own.modes);
  own.allowed_transitions = NoDirectReversalMask(own.modes);
  own.plan.assign(4, 0);
  Gaussian b;
  b.mean = StateVector(10000, -200, 0, 0, 3000);
  b.covariance = DiagonalCovariance(1500, 10, 0);
  e.intruders.push_back(PaperIntruder(b, 3.0, 0.0));
  return e;
}

ClosedLoopOptions Options(ResolutionMode resolution) {
  ClosedLoopOptions o;
  o.resolution = resolution;
  o.seed = 7;
  o.max_steps = 20;
  return o;
}

// The true minimum of `plan` flown as the nominal plan, resolution off.
double FlownMinimum(Encounter e, const std::vector<int>& plan, int run) {
  e.ownship.plan = plan;
  auto r = SimulateRun(e, Options(ResolutionMode::kOff), run);
  EXPECT_THAT(r, IsOk());
  return r.ok() ? r->min_separation : 0.0;
}

TEST(Clairvoyant, IsTheCheapestTrulySafePlanOrTheLargestMinimum) {
  const Encounter e = TinyEncounter();
  const std::vector<RankedPath> paths = BruteForceOrder(SpecOf(e));
  ASSERT_GT(paths.size(), 20u);
  const ClosedLoopOptions options = Options(ResolutionMode::kClairvoyant);
  int nominal_safe = 0, maneuvered = 0, not_first_maneuver = 0, unavoidable = 0;
  for (int run = 0; run < 40; ++run) {
    const RunTruth truth = DrawRunTruth(e, options, run);
    const TrueFlight flight(e, truth);
    auto found = FindClairvoyantPlan(e, flight);
    ASSERT_THAT(found, IsOk());
    EXPECT_TRUE(found->exhaustive);

    // Brute force: every path's true minimum, through the closed loop.
    const RankedPath* cheapest_safe = nullptr;
    double best_min = -1.0;
    int rank = 0, safe_rank = -1;
    for (const RankedPath& p : paths) {
      const double min = FlownMinimum(e, p.modes, run);
      best_min = std::max(best_min, min);
      if (!cheapest_safe && min > 1.0) {
        cheapest_safe = &p;
        safe_rank = rank;
      }
      ++rank;
    }
    if (cheapest_safe) {
      ASSERT_TRUE(found->safe) << "run " << run;
      EXPECT_EQ(found->modes, cheapest_safe->modes) << "run " << run;
      EXPECT_EQ(MicroUnits(found->cost), cheapest_safe->cost) << "run " << run;
      EXPECT_EQ(found->min_separation, FlownMinimum(e, found->modes, run)) << "run " << run;
      EXPECT_GT(found->min_separation, 1.0);
      if (safe_rank == 0) ++nominal_safe;
      else ++maneuvered;
      // Cheaper safe candidates were skipped: the path right after CV-only is not it.
      if (safe_rank > 2) ++not_first_maneuver;
    } else {
      ++unavoidable;
      EXPECT_FALSE(found->safe) << "run " << run;
      EXPECT_EQ(found->min_separation, best_min) << "run " << run;
      EXPECT_LE(found->min_separation, 1.0);
    }
  }
  // The cases are all exercised (seed 7: 7 runs safe as planned, 26 saved by a
  // maneuver, 7 that no path saves).
  EXPECT_GT(nominal_safe, 0);
  EXPECT_GT(maneuvered, 0);
  EXPECT_GT(not_first_maneuver, 0);
  EXPECT_GT(unavoidable, 0);
}

TEST(Clairvoyant, TheClosedLoopFliesItsPlanAndMeasuresItsSeparation) {
  const Encounter e = TinyEncounter();
  const ClosedLoopOptions options = Options(ResolutionMode::kClairvoyant);
  int alerted = 0;
  for (int run = 0; run < 40; ++run) {
    auto record = SimulateRun(e, options, run);
    ASSERT_THAT(record, IsOk());
    const RunTruth truth = DrawRunTruth(e, options, run);
    const TrueFlight flight(e, truth);
    const double nominal = FlownMinimum(e, e.ownship.plan, run);
    EXPECT_EQ(TrueMinSeparation(flight, e.ownship.plan, e.ownship.end_mode), nominal);
    if (nominal > 1.0) {  // nothing to resolve: the nominal plan is flown
      EXPECT_EQ(record->alert_steps, 0) << "run " << run;
      EXPECT_EQ(record->min_separation, nominal) << "run " << run;
      EXPECT_EQ(record->maneuver_cost, 0.0) << "run " << run;
      continue;
    }
    ++alerted;
    auto found = FindClairvoyantPlan(e, flight);
    ASSERT_THAT(found, IsOk());
    EXPECT_EQ(record->alert_steps, 1);
    EXPECT_EQ(record->resolutions[static_cast<int>(found->safe ? Termination::kResolved
                                                               : Termination::kNoSafeManeuver)],
              1);
    EXPECT_EQ(record->min_separation, found->min_separation) << "run " << run;
    EXPECT_EQ(record->loss_of_separation, !found->safe) << "run " << run;
    EXPECT_NEAR(record->maneuver_cost, found->cost, 1e-9) << "run " << run;
    for (int k = 0; k < record->steps && k < e.horizon_steps; ++k)
      EXPECT_EQ(record->flown_modes[k], found->modes[k]) << "run " << run << " step " << k;
  }
  EXPECT_GT(alerted, 0);
}

TEST(Clairvoyant, ANodeLimitStopsTheSearchAndSaysSo) {
  const Encounter e = TinyEncounter();
  ClosedLoopOptions options = Options(ResolutionMode::kClairvoyant);
  int cut = 0;
  for (int run = 0; run < 40; ++run) {
    const RunTruth truth = DrawRunTruth(e, options, run);
    const TrueFlight flight(e, truth);
    auto full = FindClairvoyantPlan(e, flight);
    ASSERT_THAT(full, IsOk());
    if (full->nodes <= 4) continue;
    auto limited = FindClairvoyantPlan(e, flight, ClairvoyantOptions{2});
    ASSERT_THAT(limited, IsOk());
    EXPECT_FALSE(limited->exhaustive) << "run " << run;
    EXPECT_EQ(limited->modes.size(), 4u);  // a plan to fly all the same
    ++cut;
  }
  EXPECT_GT(cut, 0);
}

TEST(Clairvoyant, PlansOnceSoReplanOffIsRejected) {
  ClosedLoopOptions o = Options(ResolutionMode::kClairvoyant);
  o.replan = false;
  EXPECT_THAT(SimulateRun(TinyEncounter(), o, 0), StatusIs(absl::StatusCode::kInvalidArgument));
}

}  // namespace
}  // namespace cdr::simulation
