// Resolver entry points: detection, resolution, determinism, guidance, and
// the evidence tables (PreparedEncounter::Evaluate).
#include "core/resolver/resolver.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "core/motion/mode_dynamics.h"
#include "core/resolver/prepared_encounter.h"
#include "tests/core/testing_encounters.h"
#include "tests/testing/status_matchers.h"

namespace cdr {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::StatusIs;
using ::testing::HasSubstr;

const Algorithm kAll[] = {Algorithm::kBruteForce, Algorithm::kSlva, Algorithm::kCslva,
                          Algorithm::kBestFirst};

// Ownship east at 200 m/s; one paper intruder far away.
Encounter ConflictFree() {
  Encounter e = testing::BasicEncounter(8);
  e.intruders[0].filter.clear();
  Gaussian g;
  g.mean = testing::StateVector(150000, -200, 90000, 0, 3000);
  g.covariance = testing::DiagonalCovariance(100, 3, 0);
  e.intruders[0] = testing::PaperIntruder(g, 2.0, 0.0);
  return e;
}

// Head-on at 200 + 200 m/s, meeting near step 7 of 8, 300 m off the
// ownship's track: the plan conflicts and a turn resolves it.
Encounter HeadOn() {
  Encounter e = testing::BasicEncounter(8);
  Gaussian g;
  g.mean = testing::StateVector(14000, -200, 300, 0, 3000);
  g.covariance = testing::DiagonalCovariance(60, 1, 0);
  e.intruders[0] = testing::PaperIntruder(g, 0.5, 0.0);
  e.zone = {1500.0, 300.0};
  return e;
}

void ExpectSameTable(const PcTable& a, const PcTable& b) {
  EXPECT_EQ(a.pc, b.pc);
  EXPECT_EQ(a.earliest_conflict_step, b.earliest_conflict_step);
  EXPECT_EQ(a.earliest_conflict_step_any, b.earliest_conflict_step_any);
  EXPECT_EQ(a.max_pc, b.max_pc);
  EXPECT_EQ(a.conflict, b.conflict);
}

void ExpectSameEvaluation(const PlanEvaluation& a, const PlanEvaluation& b) {
  EXPECT_EQ(a.modes, b.modes);
  EXPECT_EQ(a.cost, b.cost);
  ExpectSameTable(a.pc, b.pc);
  ASSERT_EQ(a.track.size(), b.track.size());
  for (size_t i = 0; i < a.track.size(); ++i) {
    EXPECT_EQ(a.track[i].mean, b.track[i].mean);
    EXPECT_EQ(a.track[i].covariance, b.track[i].covariance);
  }
}

void ExpectSameResolution(const Resolution& a, const Resolution& b) {
  EXPECT_EQ(a.termination, b.termination);
  EXPECT_EQ(a.stop_reason, b.stop_reason);
  EXPECT_EQ(a.algorithm, b.algorithm);
  EXPECT_EQ(a.safe, b.safe);
  ExpectSameEvaluation(a.maneuver, b.maneuver);
  ExpectSameEvaluation(a.current_plan, b.current_plan);
  EXPECT_EQ(a.stats.search_depth, b.stats.search_depth);
  EXPECT_EQ(a.stats.paths_enumerated, b.stats.paths_enumerated);
  EXPECT_EQ(a.stats.paths_rejected_without_pc, b.stats.paths_rejected_without_pc);
  EXPECT_EQ(a.stats.pc_checks, b.stats.pc_checks);
  EXPECT_EQ(a.stats.nodes, b.stats.nodes);
  ASSERT_EQ(a.guidance.has_value(), b.guidance.has_value());
  if (a.guidance) {
    EXPECT_EQ(a.guidance->bearing_deg, b.guidance->bearing_deg);
    EXPECT_EQ(a.guidance->distance_m, b.guidance->distance_m);
  }
}

TEST(Resolve, ConflictFreeEncounterIsNoConflictWithThePlanAsManeuver) {
  Encounter e = ConflictFree();
  e.ownship.plan = {0, 1, 1, 0, 0, 2, 2, 0};  // a non-trivial plan is kept as is
  for (Algorithm a : kAll) {
    ResolverOptions options;
    options.algorithm = a;
    auto r = Resolve(e, options);
    ASSERT_THAT(r, IsOk());
    EXPECT_EQ(r->termination, Termination::kNoConflict) << AlgorithmName(a);
    EXPECT_TRUE(r->safe);
    EXPECT_EQ(r->maneuver.modes, e.ownship.plan);
    ExpectSameEvaluation(r->maneuver, r->current_plan);
    EXPECT_FALSE(r->current_plan.pc.conflict);
    EXPECT_EQ(r->current_plan.pc.earliest_conflict_step_any, 0);
    EXPECT_EQ(r->stats.pc_checks, 0u) << "no search was run";
    EXPECT_EQ(r->stats.search_depth, 0u);
    EXPECT_EQ(r->maneuver.cost, 4.0);  // |1| + |1| + |-1| + |-1|
    EXPECT_FALSE(r->guidance.has_value());
  }
}

TEST(Resolve, EncounterWithoutIntrudersHasNoConflict) {
  Encounter e = ConflictFree();
  e.intruders.clear();
  auto r = Resolve(e, {});
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->termination, Termination::kNoConflict);
  EXPECT_TRUE(r->safe);
  EXPECT_EQ(r->maneuver.modes, e.ownship.plan);
  EXPECT_TRUE(r->maneuver.pc.pc.empty());
  EXPECT_EQ(r->maneuver.track.size(), e.ownship.plan.size() + 1);
}

TEST(Resolve, SameEncounterTwiceGivesIdenticalResolutions) {
  for (Algorithm a : kAll) {
    for (const Encounter& e : {HeadOn(), ConflictFree()}) {
      ResolverOptions options;
      options.algorithm = a;
      options.seed = 99;
      Encounter with_waypoint = e;
      with_waypoint.next_waypoint = Vector3d(60000, 5000, 3000);
      auto first = Resolve(with_waypoint, options);
      auto second = Resolve(with_waypoint, options);
      ASSERT_THAT(first, IsOk());
      ASSERT_THAT(second, IsOk());
      ExpectSameResolution(*first, *second);
      // Through an already prepared encounter: the same answer.
      auto prepared = PreparedEncounter::Create(with_waypoint, options);
      ASSERT_THAT(prepared, IsOk());
      auto third = Resolve(*prepared, options);
      ASSERT_THAT(third, IsOk());
      ExpectSameResolution(*first, *third);
    }
  }
}

TEST(Resolve, HeadOnConflictIsResolvedIdenticallyByEveryAlgorithm) {
  const Encounter e = HeadOn();
  std::vector<Resolution> results;
  for (Algorithm a : kAll) {
    ResolverOptions options;
    options.algorithm = a;
    auto r = Resolve(e, options);
    ASSERT_THAT(r, IsOk());
    results.push_back(*r);
  }
  const Resolution& best = results.back();
  ASSERT_EQ(best.termination, Termination::kResolved);
  EXPECT_TRUE(best.safe);
  EXPECT_TRUE(best.current_plan.pc.conflict);
  EXPECT_GT(best.current_plan.pc.earliest_conflict_step_any, 0);
  EXPECT_FALSE(best.maneuver.pc.conflict);
  EXPECT_LT(best.maneuver.pc.max_pc, 1e-3);
  EXPECT_GT(best.maneuver.cost, 0.0);
  EXPECT_GE(best.stats.search_depth, 2u);
  std::printf("head-on: %s cost %g depth %llu\n", TerminationName(best.termination), best.maneuver.cost,
              static_cast<unsigned long long>(best.stats.search_depth));
  for (const Resolution& r : results) {
    EXPECT_EQ(r.termination, best.termination) << AlgorithmName(r.algorithm);
    EXPECT_EQ(r.maneuver.modes, best.maneuver.modes) << AlgorithmName(r.algorithm);
    EXPECT_EQ(r.maneuver.cost, best.maneuver.cost);
    EXPECT_EQ(r.stats.search_depth, best.stats.search_depth) << AlgorithmName(r.algorithm);
    ExpectSameTable(r.maneuver.pc, best.maneuver.pc);
    ExpectSameTable(r.current_plan.pc, best.current_plan.pc);
  }
}

TEST(Detect, TableEqualsResolveCurrentPlanTable) {
  for (const Encounter& e : {HeadOn(), ConflictFree()}) {
    ResolverOptions options;
    options.seed = 5;
    auto d = Detect(e, options);
    auto r = Resolve(e, options);
    ASSERT_THAT(d, IsOk());
    ASSERT_THAT(r, IsOk());
    ExpectSameEvaluation(d->current_plan, r->current_plan);
    EXPECT_EQ(d->current_plan.modes, e.ownship.plan);
  }
  auto d = Detect(HeadOn(), {});
  ASSERT_THAT(d, IsOk());
  EXPECT_TRUE(d->current_plan.pc.conflict);
}

TEST(PreparedEncounter, EvaluateIsTheKalmanTrackAndTheEstimatorsPcTable) {
  const Encounter e = HeadOn();
  ResolverOptions options;
  options.samples = 500;
  auto p = PreparedEncounter::Create(e, options);
  ASSERT_THAT(p, IsOk());
  const std::vector<int> plan = {0, 3, 3, 0, 4, 4, 1, 0};
  const PlanEvaluation ev = p->Evaluate(plan).value();
  EXPECT_EQ(ev.modes, plan);
  EXPECT_EQ(ev.cost, 2 + 0 + 2 + 2 + 0 + 3 + 1.0);
  const std::vector<ModeDynamics> dyn = DiscretizeModes(e.ownship.modes, e.step_s, e.ownship.noise);
  ASSERT_EQ(ev.track.size(), plan.size() + 1);
  Gaussian g = e.ownship.state;
  EXPECT_EQ(ev.track[0].mean, g.mean);
  double max_pc = 0;
  int first_any = 0;
  for (size_t n = 1; n <= plan.size(); ++n) {
    g = Propagate(g, dyn[plan[n - 1]]);
    EXPECT_LE((ev.track[n].mean - g.mean).cwiseAbs().maxCoeff(), 1e-9) << n;
    const double pc = p->pc().Evaluate(0, static_cast<int>(n), OwnshipPositionOf(g)).pc;
    EXPECT_EQ(ev.pc.pc[0][n - 1], pc) << n;
    max_pc = std::max(max_pc, pc);
    if (pc >= options.pc_threshold && first_any == 0) first_any = static_cast<int>(n);
  }
  EXPECT_EQ(ev.pc.max_pc, max_pc);
  EXPECT_EQ(ev.pc.earliest_conflict_step_any, first_any);
  EXPECT_EQ(ev.pc.earliest_conflict_step[0], first_any);
  EXPECT_EQ(ev.pc.conflict, first_any != 0);
  // A mode sequence that is no trellis path (ends in a turn) costs +inf.
  std::vector<int> not_a_path(8, 0);
  not_a_path.back() = 1;
  EXPECT_EQ(p->Evaluate(not_a_path).value().cost, std::numeric_limits<double>::infinity());
}

TEST(Resolve, GuidanceGivesBearingAndDistanceFromTheFinalPredictedPosition) {
  // Bearing clockwise from north: east 90, south 180, west 270, north 0.
  struct Case { double dx, dy, bearing; };
  for (const Case& c : {Case{1000, 0, 90}, Case{0, -500, 180}, Case{-300, 0, 270}, Case{0, 800, 0},
                        Case{1000, 1000, 45}, Case{-1000, -1000, 225}}) {
    Encounter e = ConflictFree();
    const Vector3d final_pos(200.0 * e.step_s * e.horizon_steps, 0, 3000);  // CV plan east
    e.next_waypoint = final_pos + Vector3d(c.dx, c.dy, 250);
    auto r = Resolve(e, {});
    ASSERT_THAT(r, IsOk());
    ASSERT_TRUE(r->guidance.has_value());
    EXPECT_NEAR(PositionOf(r->maneuver.track.back().mean)[0], final_pos[0], 1e-6);
    EXPECT_NEAR(r->guidance->bearing_deg, c.bearing, 1e-9) << c.dx << "," << c.dy;
    EXPECT_NEAR(r->guidance->distance_m, std::hypot(c.dx, c.dy), 1e-6);
    EXPECT_NEAR(r->guidance->vertical_offset_m, 250, 1e-9);
    EXPECT_GE(r->guidance->bearing_deg, 0.0);
    EXPECT_LT(r->guidance->bearing_deg, 360.0);
  }
}

TEST(Resolve, LimitReachedAnswerCarriesAnUnsafeCandidate) {
  ResolverOptions options;
  options.limits.max_pc_checks = 1;
  auto r = Resolve(HeadOn(), options);
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->termination, Termination::kLimitReached);
  EXPECT_EQ(r->stop_reason, StopReason::kPcChecks);
  EXPECT_FALSE(r->safe);
  EXPECT_EQ(r->maneuver.modes.size(), 8u);
  EXPECT_TRUE(std::isfinite(r->maneuver.cost));
}

TEST(Resolve, MalformedEncounterOrOptionsAreInvalidArgument) {
  Encounter e = HeadOn();
  e.step_s = -1;
  EXPECT_THAT(Resolve(e, {}), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("encounter.step_s")));
  EXPECT_THAT(Detect(e, {}), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("encounter.step_s")));
  ResolverOptions options;
  options.samples = 0;
  EXPECT_THAT(Resolve(HeadOn(), options), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("options.samples")));
  options.samples = 1000;
  options.pc_threshold = 0;
  EXPECT_THAT(Resolve(HeadOn(), options),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("options.pc_threshold")));
}

}  // namespace
}  // namespace cdr
