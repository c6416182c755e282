#include "core/simulation/closed_loop.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/simulation/batch.h"
#include "tests/core/testing_encounters.h"
#include "tests/testing/status_matchers.h"

namespace cdr::simulation {
namespace {

using ::cdr::testing::AbsDifferenceCost;
using ::cdr::testing::BasicEncounter;
using ::cdr::testing::DiagonalCovariance;
using ::cdr::testing::IsOk;
using ::cdr::testing::PaperHorizontalModes;
using ::cdr::testing::PaperIntruder;
using ::cdr::testing::PaperVerticalModes;
using ::cdr::testing::StateVector;
using ::cdr::testing::StatusIs;

// An exactly known encounter: no estimate errors, no process noise, one
// constant-velocity intruder mode.
Encounter Noiseless(const Vector5d& own, const Vector5d& intruder, bool vertical) {
  Encounter e;
  e.zone = {5000, 1000};
  e.step_s = 5.0;
  e.horizon_steps = 10;
  e.ownship.state.mean = own;
  e.ownship.modes = vertical ? PaperVerticalModes() : PaperHorizontalModes();
  e.ownship.noise = {0, 0};
  e.ownship.transition_cost = AbsDifferenceCost(e.ownship.modes);
  e.ownship.plan.assign(10, 0);
  Intruder in;
  in.modes = {{"CV", 0, 0}};
  in.transition_probabilities = {1.0};
  in.noise = {0, 0};
  in.filter = {{0, 1.0, Gaussian{intruder, Matrix5d::Zero()}}};
  e.intruders.push_back(in);
  return e;
}

ClosedLoopOptions Off() {
  ClosedLoopOptions o;
  o.resolution = ResolutionMode::kOff;
  return o;
}

TEST(ClosedLoop, TrueMinimumSeparationMatchesClosedForm) {
  // Head-on with a 3000 m lateral offset: closest approach 3000 m at t = 50 s.
  auto r = SimulateRun(Noiseless(StateVector(0, 200, 0, 0, 0), StateVector(20000, -200, 3000, 0, 0),
                                 false), Off(), 0);
  ASSERT_THAT(r, IsOk());
  EXPECT_NEAR(r->min_separation, 0.6, 1e-9);
  EXPECT_NEAR(r->min_separation_time_s, 50.0, 1e-9);
  EXPECT_TRUE(r->loss_of_separation);
  EXPECT_LE(r->steps, 12);  // ends once the pair is opening
  EXPECT_GE(r->steps, 10);

  // Closest approach between sub-steps (t = 50.25 s): the 0.5 s sampling
  // overestimates the minimum by under 1e-3.
  r = SimulateRun(Noiseless(StateVector(0, 200, 0, 0, 0), StateVector(20100, -200, 3000, 0, 0),
                            false), Off(), 0);
  ASSERT_THAT(r, IsOk());
  EXPECT_GE(r->min_separation, 0.6);
  EXPECT_LT(r->min_separation - 0.6, 1e-3);

  // A miss: 6000 m abeam, ||Lambda rho|| = 1.2.
  r = SimulateRun(Noiseless(StateVector(0, 200, 0, 0, 0), StateVector(20000, -200, -6000, 0, 0),
                            false), Off(), 0);
  ASSERT_THAT(r, IsOk());
  EXPECT_NEAR(r->min_separation, 1.2, 1e-9);
  EXPECT_FALSE(r->loss_of_separation);

  // Vertical (plane Oxz): 600 m below, meeting at t = 60 s: 600 / 1000.
  r = SimulateRun(Noiseless(StateVector(0, 100, 0, 0, 3000), StateVector(12000, -100, 0, 0, 2400),
                            true), Off(), 0);
  ASSERT_THAT(r, IsOk());
  EXPECT_NEAR(r->min_separation, 0.6, 1e-9);
  EXPECT_NEAR(r->min_separation_time_s, 60.0, 1e-9);
}

TEST(ClosedLoop, IntruderModesFollowTheirMarkovModel) {
  // A far head-on intruder (closing through all 30 steps) with the paper's
  // model; the true modes of 1000 runs against mu_0 and pi.
  Encounter e = Noiseless(StateVector(0, 200, 0, 0, 0), StateVector(200000, -200, 0, 0, 0), false);
  e.intruders[0] = PaperIntruder(Gaussian{StateVector(200000, -200, 0, 0, 0),
                                          DiagonalCovariance(10, 1, 0)}, 1.0, 0.0);
  ClosedLoopOptions o = Off();
  o.record_trace = true;
  auto records = SimulateRuns(e, o, 1000, 2);
  ASSERT_THAT(records, IsOk());
  const std::vector<double>& pi = e.intruders[0].transition_probabilities;
  std::vector<double> from(3, 0.0), pair(9, 0.0), initial(3, 0.0);
  for (const RunRecord& r : *records) {
    ASSERT_TRUE(r.trace);
    ASSERT_EQ(r.steps, 30);
    const std::vector<int>& modes = r.trace->intruder_modes[0];
    ASSERT_EQ(modes.size(), 31u);
    initial[modes[0]] += 1;
    for (size_t k = 1; k < modes.size(); ++k) {
      from[modes[k - 1]] += 1;
      pair[modes[k - 1] * 3 + modes[k]] += 1;
    }
  }
  const double mu0[3] = {0.8, 0.1, 0.1};
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(initial[i] / 1000, mu0[i], 4 * std::sqrt(mu0[i] * (1 - mu0[i]) / 1000));
  for (int i = 0; i < 3; ++i) {
    ASSERT_GT(from[i], 1000);
    for (int j = 0; j < 3; ++j) {
      const double p = pi[i * 3 + j];
      if (p == 0.0) {
        EXPECT_EQ(pair[i * 3 + j], 0) << i << "->" << j;
      } else {
        EXPECT_NEAR(pair[i * 3 + j] / from[i], p, 4 * std::sqrt(p * (1 - p) / from[i]))
            << i << "->" << j;
      }
    }
  }
}

ClosedLoopOptions Small(EstimateSource estimates) {
  ClosedLoopOptions o;
  o.estimates = estimates;
  o.resolver.samples = 200;
  o.max_steps = 12;
  o.seed = 42;
  return o;
}

void ExpectSameRecords(const std::vector<RunRecord>& a, const std::vector<RunRecord>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].run, b[i].run);
    EXPECT_EQ(a[i].steps, b[i].steps);
    EXPECT_EQ(a[i].min_separation, b[i].min_separation) << "run " << i;
    EXPECT_EQ(a[i].alert_steps, b[i].alert_steps) << "run " << i;
    EXPECT_EQ(a[i].resolutions, b[i].resolutions) << "run " << i;
    EXPECT_EQ(a[i].flown_modes, b[i].flown_modes) << "run " << i;
    EXPECT_EQ(a[i].maneuver_cost, b[i].maneuver_cost) << "run " << i;
  }
}

TEST(ClosedLoop, RunsAreIndependentOfThreadCount) {
  const Encounter e = BasicEncounter(6);
  for (EstimateSource source : {EstimateSource::kTruth, EstimateSource::kImm}) {
    auto one = SimulateRuns(e, Small(source), 12, 1);
    auto three = SimulateRuns(e, Small(source), 12, 3);
    ASSERT_THAT(one, IsOk());
    ASSERT_THAT(three, IsOk());
    ExpectSameRecords(*one, *three);
    // Not vacuous: the engine alerted and the ownship maneuvered in some run.
    const RunSummary s = Summarise(*one);
    EXPECT_GT(s.runs_alerted, 0) << EstimateSourceName(source);
    EXPECT_GT(s.mean_maneuver_cost, 0.0) << EstimateSourceName(source);
  }
}

TEST(ClosedLoop, IntruderTruthIsPairedAcrossResolutionAndEstimates) {
  const Encounter e = BasicEncounter(6);
  ClosedLoopOptions on = Small(EstimateSource::kTruth);
  on.record_trace = true;
  ClosedLoopOptions imm = on;
  imm.estimates = EstimateSource::kImm;
  ClosedLoopOptions off = on;
  off.resolution = ResolutionMode::kOff;
  for (int run = 0; run < 6; ++run) {
    auto a = SimulateRun(e, on, run), b = SimulateRun(e, imm, run), c = SimulateRun(e, off, run);
    ASSERT_THAT(a, IsOk());
    ASSERT_THAT(b, IsOk());
    ASSERT_THAT(c, IsOk());
    const auto& ia = a->trace->intruders[0];
    const auto& ib = b->trace->intruders[0];
    const auto& ic = c->trace->intruders[0];
    const size_t n = std::min({ia.size(), ib.size(), ic.size()});
    for (size_t k = 0; k < n; ++k) {
      EXPECT_EQ(ia[k], ib[k]) << "run " << run << " step " << k;
      EXPECT_EQ(ia[k], ic[k]) << "run " << run << " step " << k;
    }
    EXPECT_EQ(c->alert_steps, 0);
    EXPECT_EQ(c->maneuver_cost, 0.0);
  }
}

TEST(ClosedLoop, WithoutReplanningTheFirstResolvedPlanIsFlownOverItsHorizon) {
  const Encounter e = BasicEncounter(6);
  ClosedLoopOptions replan = Small(EstimateSource::kTruth);
  replan.record_trace = true;
  ClosedLoopOptions paper = replan;
  paper.replan = false;
  int checked = 0;
  for (int run = 0; run < 12; ++run) {
    auto a = SimulateRun(e, paper, run), b = SimulateRun(e, replan, run);
    ASSERT_THAT(a, IsOk());
    ASSERT_THAT(b, IsOk());
    const RunTrace& t = *a->trace;
    if (t.first_alert_step < 0 || t.first_resolution->termination != Termination::kResolved)
      continue;
    ++checked;
    const int k0 = t.first_alert_step;
    const std::vector<int>& plan = t.first_resolution->maneuver.modes;
    // One engine call alerted; the resolved plan is flown as answered and the
    // run ends with it (or when the encounter is over).
    EXPECT_EQ(a->alert_steps, 1) << "run " << run;
    EXPECT_LE(a->steps, k0 + e.horizon_steps) << "run " << run;
    for (int k = k0; k < a->steps; ++k)
      EXPECT_EQ(a->flown_modes[k], plan[k - k0]) << "run " << run << " step " << k;
    // Up to and including the first resolution both loops are the same run.
    ASSERT_GT(b->steps, k0);
    for (int k = 0; k <= k0; ++k)
      EXPECT_EQ(a->flown_modes[k], b->flown_modes[k]) << "run " << run << " step " << k;
  }
  EXPECT_GT(checked, 0) << "no run resolved at its first alert";
}

TEST(ClosedLoop, RejectsBadOptionsAndPredictedIntruders) {
  const Encounter e = BasicEncounter(6);
  ClosedLoopOptions o;
  o.substeps = 0;
  EXPECT_THAT(SimulateRun(e, o, 0), StatusIs(absl::StatusCode::kInvalidArgument));
  Encounter predicted = e;
  predicted.intruders[0].predicted.resize(6);
  EXPECT_THAT(SimulateRun(predicted, ClosedLoopOptions{}, 0),
              StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(SimulateRuns(e, ClosedLoopOptions{}, -1),
              StatusIs(absl::StatusCode::kInvalidArgument));
}

TEST(Percentile, IsNearestRank) {
  std::vector<double> v = {5, 1, 4, 2, 3};
  EXPECT_EQ(Percentile(&v, 0.5), 3);
  EXPECT_EQ(Percentile(&v, 0.0), 1);
  EXPECT_EQ(Percentile(&v, 0.01), 1);
  EXPECT_EQ(Percentile(&v, 1.0), 5);
  std::vector<double> empty;
  EXPECT_EQ(Percentile(&empty, 0.5), 0);
}

}  // namespace
}  // namespace cdr::simulation
