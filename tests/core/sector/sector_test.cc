// Sector mode: DetectSector and ResolveSector against independent
// single-ownship Detect / Resolve calls built here from the aircraft fields
// (not by core/sector's own encounter builder), on generated and hand-made
// sectors; input validation with field paths.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/resolver/resolver.h"
#include "core/sector/detect_sector.h"
#include "core/sector/generate_sector.h"
#include "core/sector/resolve_sector.h"
#include "tests/testing/status_matchers.h"

namespace cdr {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::StatusIs;
using ::testing::HasSubstr;

using PairSet = std::set<std::pair<int, int>>;

// ------------------------------------------- the independent reference

Ownship OwnshipOf(const SectorAircraft& a) {
  Ownship o;
  o.state = a.state;
  o.modes = a.modes;
  o.noise = a.noise;
  o.transition_cost = a.transition_cost;
  o.allowed_transitions = a.allowed_transitions;
  o.start_mode = a.start_mode;
  o.end_mode = a.end_mode;
  o.plan = a.plan;
  return o;
}

Intruder IntentOf(const SectorAircraft& a) {
  Intruder in;
  in.id = a.id;
  in.modes = a.intent.modes;
  in.transition_probabilities = a.intent.transition_probabilities;
  in.noise = a.intent.noise;
  in.filter = a.intent.filter;
  if (in.filter.empty())
    for (size_t m = 0; m < a.intent.initial_mode_probabilities.size(); ++m)
      in.filter.push_back({static_cast<int>(m), a.intent.initial_mode_probabilities[m], a.state});
  return in;
}

Encounter Alone(const Sector& s, const SectorAircraft& a) {
  Encounter e;
  e.ownship = OwnshipOf(a);
  e.zone = s.zone;
  e.step_s = s.step_s;
  e.horizon_steps = s.horizon_steps;
  return e;
}

// The aircraft as an intruder flying `a.plan`: its ownship prediction along
// the plan (Detect's track of an encounter with no intruders).
Intruder AlongPlan(const Sector& s, const SectorAircraft& a, const ResolverOptions& options) {
  auto d = Detect(Alone(s, a), options);
  EXPECT_THAT(d, IsOk());
  Intruder in;
  in.id = a.id;
  if (!d.ok()) return in;
  for (int n = 1; n <= s.horizon_steps; ++n)
    in.predicted.push_back({{1.0, d->current_plan.track[n]}});
  return in;
}

ResolverOptions Wide(ResolverOptions o, int aircraft) {
  o.caps.max_intruders = std::max(o.caps.max_intruders, 2 * aircraft);
  return o;
}

// The pairs in conflict under the pair PC: aircraft i along its plan against
// every other j, j seen along its plan when committed[j], else with its
// intent; a pair conflicts when either view does.
PairSet ReferenceConflicts(const Sector& s, const std::vector<bool>& committed,
                           const ResolverOptions& options) {
  const int count = static_cast<int>(s.aircraft.size());
  const ResolverOptions o = Wide(options, count);
  PairSet out;
  for (int i = 0; i < count; ++i) {
    Encounter e = Alone(s, s.aircraft[i]);
    std::vector<int> who;
    for (int j = 0; j < count; ++j) {
      if (j == i) continue;
      e.intruders.push_back(committed[j] ? AlongPlan(s, s.aircraft[j], o) : IntentOf(s.aircraft[j]));
      who.push_back(j);
    }
    auto d = Detect(e, o);
    EXPECT_THAT(d, IsOk());
    if (!d.ok()) continue;
    for (size_t b = 0; b < who.size(); ++b)
      if (d->current_plan.pc.earliest_conflict_step[b] != 0)
        out.insert({std::min(i, who[b]), std::max(i, who[b])});
  }
  return out;
}

// The pairs whose plans conflict with both aircraft seen along their plans.
PairSet PlanAgainstPlanConflicts(const Sector& s, const ResolverOptions& options) {
  const int count = static_cast<int>(s.aircraft.size());
  return ReferenceConflicts(s, std::vector<bool>(count, true), options);
}

PairSet ConflictsOf(const SectorDetection& d) {
  PairSet out;
  for (const SectorPair& p : d.pairs)
    if (p.conflict) out.insert({p.first, p.second});
  return out;
}

Sector WithPlans(Sector s, const SectorResolution& r) {
  for (size_t i = 0; i < s.aircraft.size(); ++i) s.aircraft[i].plan = r.aircraft[i].plan;
  return s;
}

std::vector<bool> Committed(const SectorResolution& r) {
  std::vector<bool> out;
  for (const auto& a : r.aircraft) out.push_back(a.committed);
  return out;
}

// ------------------------------------------------------------- sectors

SectorGeneratorOptions SmallSectorOptions(uint64_t seed, int aircraft, int pairs) {
  SectorGeneratorOptions g;
  g.seed = seed;
  g.aircraft = aircraft;
  g.conflicting_pairs = pairs;
  g.side_m = 30'000;
  g.min_speed_mps = 150;
  g.max_speed_mps = 230;
  g.levels = 2;
  g.zone = {1500.0, 300.0};
  g.step_s = 5.0;
  g.horizon_steps = 8;
  // Late enough that a 2 deg/s turn can open 1500 m in time.
  g.meet_from = 0.8;
  g.meet_to = 0.95;
  return g;
}

// An aircraft of the generator's model flying `heading_deg` (clockwise from
// north) at `speed` from (x, y) at 3000 m.
SectorAircraft Aircraft(const std::string& id, double x, double y, double heading_deg,
                        double speed) {
  SectorGeneratorOptions g = SmallSectorOptions(1, 1, 0);
  SectorAircraft a = GenerateSector(g).aircraft[0];
  const double h = heading_deg * std::numbers::pi / 180.0;
  a.id = id;
  a.state.mean << x, speed * std::sin(h), y, speed * std::cos(h), 3000.0;
  a.intent.noise = {0.5, 0.0};
  return a;
}

// Two aircraft meeting head-on near step 7 of 8, `offset_m` apart
// laterally; a third one far away.
Sector HeadOn(double offset_m = 200.0) {
  Sector s;
  s.zone = {1500.0, 300.0};
  s.step_s = 5.0;
  s.horizon_steps = 8;
  s.aircraft.push_back(Aircraft("A", 0, 0, 0, 200));
  s.aircraft.push_back(Aircraft("B", offset_m, 14'000, 180, 200));
  s.aircraft.push_back(Aircraft("C", 60'000, 60'000, 90, 200));
  for (auto& a : s.aircraft) a.plan.assign(s.horizon_steps, 0);
  return s;
}

// --------------------------------------------------------------- tests

TEST(DetectSector, PairsMatchIndependentSingleOwnshipDetects) {
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    const Sector s = GenerateSector(SmallSectorOptions(seed, 5, 2));
    SectorOptions o;
    auto d = DetectSector(s, o);
    ASSERT_THAT(d, IsOk());
    const PairSet want = ReferenceConflicts(s, std::vector<bool>(5, false), o.resolver);
    EXPECT_EQ(ConflictsOf(*d), want) << "seed " << seed;
    EXPECT_FALSE(want.empty()) << "seed " << seed << ": the seeded pairs should conflict";
    EXPECT_EQ(d->conflicting_pairs, static_cast<int>(want.size()));
    for (const SectorPair& p : d->pairs) {
      EXPECT_LT(p.first, p.second);
      EXPECT_EQ(p.conflict, p.first_view.conflict || p.second_view.conflict);
      EXPECT_EQ(p.first_view.pc.size(), 8u);
      EXPECT_GE(p.alert.level, std::max(p.first_view.alert.level, p.second_view.alert.level));
      for (int k : {p.first, p.second}) EXPECT_GE(d->aircraft[k].alert.level, p.alert.level);
    }
  }
}

void ExpectConsistent(const Sector& s, const SectorOptions& o, const SectorResolution& r,
                      const std::string& what) {
  const Sector returned = WithPlans(s, r);
  const PairSet after = ReferenceConflicts(returned, Committed(r), o.resolver);
  EXPECT_EQ(ConflictsOf(r.after), after) << what;
  EXPECT_EQ(r.unresolved.empty(), after.empty()) << what;
  std::set<int> unresolved;
  for (const auto& u : r.unresolved) unresolved.insert(u.aircraft);
  for (const auto& [i, j] : after) {
    EXPECT_TRUE(unresolved.count(i)) << what << ": aircraft " << i << " not reported";
    EXPECT_TRUE(unresolved.count(j)) << what << ": aircraft " << j << " not reported";
  }
}

TEST(ResolveSector, GeneratedSectorsGetConflictFreePlans) {
  int resolved = 0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const int count = 3 + static_cast<int>(seed % 3);
    const Sector s = GenerateSector(SmallSectorOptions(seed, count, 1 + count / 4));
    SectorOptions o;
    auto r = ResolveSector(s, o);
    ASSERT_THAT(r, IsOk());
    const std::string what = "seed " + std::to_string(seed);
    EXPECT_GT(r->before.conflicting_pairs, 0) << what;
    ExpectConsistent(s, o, *r, what);
    for (const auto& u : r->unresolved)
      ADD_FAILURE() << what << ": aircraft " << u.aircraft << " unresolved, "
                    << UnresolvedReasonName(u.reason) << ", rounds " << r->rounds
                    << ", with " << u.conflicts_with[0] << ", max pc " << r->aircraft[u.aircraft].max_pc;
    if (r->unresolved.empty()) {
      ++resolved;
      // The returned plans do not fly into each other either.
      EXPECT_TRUE(PlanAgainstPlanConflicts(WithPlans(s, *r), o.resolver).empty()) << what;
    }
    for (size_t i = 0; i < s.aircraft.size(); ++i) {
      if (r->aircraft[i].maneuvered) {
        EXPECT_TRUE(r->aircraft[i].committed) << what;
      }
    }
  }
  EXPECT_EQ(resolved, 6);
}

TEST(ResolveSector, LaterRoundsSettleWhatTheFirstLeft) {
  // Found by scanning seeds: one round leaves a pair in conflict, the second
  // settles it.
  const Sector s = GenerateSector(SmallSectorOptions(14, 4, 2));
  SectorOptions one;
  one.max_rounds = 1;
  auto r1 = ResolveSector(s, one);
  ASSERT_THAT(r1, IsOk());
  EXPECT_EQ(r1->rounds, 1);
  EXPECT_FALSE(r1->unresolved.empty());
  ExpectConsistent(s, one, *r1, "one round");
  SectorOptions more;
  auto r = ResolveSector(s, more);
  ASSERT_THAT(r, IsOk());
  EXPECT_GE(r->rounds, 2);
  EXPECT_TRUE(r->unresolved.empty());
  ExpectConsistent(s, more, *r, "default rounds");
}

TEST(ResolveSector, ExactPcSectorGetsConflictFreePlans) {
  const Sector s = GenerateSector(SmallSectorOptions(3, 4, 2));
  SectorOptions o;
  o.resolver.pc_method = PcMethod::kExact;
  auto r = ResolveSector(s, o);
  ASSERT_THAT(r, IsOk());
  EXPECT_GT(r->before.conflicting_pairs, 0);
  EXPECT_TRUE(r->unresolved.empty());
  ExpectConsistent(s, o, *r, "exact");
  EXPECT_TRUE(PlanAgainstPlanConflicts(WithPlans(s, *r), o.resolver).empty());
}

TEST(ResolveSector, OneManeuverableAircraftGetsTheSingleOwnshipManeuver) {
  Sector s = HeadOn();
  s.aircraft[1].maneuverable = false;
  SectorOptions o;
  auto r = ResolveSector(s, o);
  ASSERT_THAT(r, IsOk());
  Encounter pair = Alone(s, s.aircraft[0]);
  pair.intruders.push_back(IntentOf(s.aircraft[1]));
  auto single = Resolve(pair, o.resolver);
  ASSERT_THAT(single, IsOk());
  ASSERT_EQ(single->termination, Termination::kResolved);
  EXPECT_EQ(r->aircraft[0].plan, single->maneuver.modes);
  EXPECT_EQ(r->aircraft[0].termination, Termination::kResolved);
  EXPECT_DOUBLE_EQ(r->aircraft[0].cost, single->maneuver.cost);
  EXPECT_DOUBLE_EQ(r->total_cost, single->maneuver.cost);
  EXPECT_EQ(r->aircraft[1].plan, s.aircraft[1].plan);
  EXPECT_FALSE(r->aircraft[1].committed);
  EXPECT_EQ(r->aircraft[1].resolve_calls, 0);
  EXPECT_TRUE(r->unresolved.empty());
  ExpectConsistent(s, o, *r, "one maneuverable");
}

TEST(ResolveSector, HeadOnPairDoesNotTurnIntoEachOther) {
  for (double offset : {0.0, 200.0, -400.0}) {
    const Sector s = HeadOn(offset);
    SectorOptions o;
    auto r = ResolveSector(s, o);
    ASSERT_THAT(r, IsOk());
    const std::string what = "offset " + std::to_string(offset);
    EXPECT_EQ(ConflictsOf(r->before), (PairSet{{0, 1}})) << what;
    EXPECT_TRUE(r->unresolved.empty()) << what;
    EXPECT_TRUE(r->aircraft[0].maneuvered || r->aircraft[1].maneuvered) << what;
    ExpectConsistent(s, o, *r, what);
    EXPECT_TRUE(PlanAgainstPlanConflicts(WithPlans(s, *r), o.resolver).empty()) << what;
    EXPECT_FALSE(r->aircraft[2].maneuvered) << what;
  }
}

TEST(ResolveSector, ManeuverAvoidsTheOthersPlanNotOnlyItsIntent) {
  // B is not maneuverable and plans a right turn (west, into A's left-turn
  // escape) that its intent model, mostly straight, barely expects. A must
  // keep clear of both: the pair PC sees B along its plan in B's view of A.
  Sector s = HeadOn();
  s.aircraft[1].maneuverable = false;
  s.aircraft[1].plan.assign(s.horizon_steps, 2);  // R1
  SectorOptions o;
  auto r = ResolveSector(s, o);
  ASSERT_THAT(r, IsOk());
  EXPECT_GT(r->before.conflicting_pairs, 0);
  EXPECT_TRUE(r->unresolved.empty());
  EXPECT_TRUE(r->aircraft[0].maneuvered);
  EXPECT_EQ(r->aircraft[1].plan, s.aircraft[1].plan);
  ExpectConsistent(s, o, *r, "turning intruder");
  EXPECT_TRUE(PlanAgainstPlanConflicts(WithPlans(s, *r), o.resolver).empty());
}

TEST(ResolveSector, PriorityDecidesWhoMovesFirst) {
  // The lower priority is resolved first, against the other's intent; the
  // higher one then sees that plan and keeps its own.
  for (int low : {0, 1}) {
    Sector s = HeadOn();
    s.aircraft[low].priority = 0;
    s.aircraft[1 - low].priority = 5;
    auto r = ResolveSector(s, SectorOptions{});
    ASSERT_THAT(r, IsOk());
    EXPECT_TRUE(r->unresolved.empty());
    EXPECT_TRUE(r->aircraft[low].maneuvered) << "low " << low;
    EXPECT_FALSE(r->aircraft[1 - low].maneuvered) << "low " << low;
    EXPECT_TRUE(r->aircraft[1 - low].committed) << "low " << low;
  }
}

TEST(ResolveSector, NonManeuverableAircraftKeepTheirPlans) {
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    Sector s = GenerateSector(SmallSectorOptions(seed, 4, 2));
    s.aircraft[1].maneuverable = false;
    s.aircraft[2].maneuverable = false;
    s.aircraft[1].plan.assign(8, 1);  // a left turn it will fly regardless
    SectorOptions o;
    auto r = ResolveSector(s, o);
    ASSERT_THAT(r, IsOk());
    for (int k : {1, 2}) {
      EXPECT_EQ(r->aircraft[k].plan, s.aircraft[k].plan);
      EXPECT_FALSE(r->aircraft[k].maneuvered);
      EXPECT_FALSE(r->aircraft[k].committed);
      EXPECT_EQ(r->aircraft[k].resolve_calls, 0);
    }
    ExpectConsistent(s, o, *r, "seed " + std::to_string(seed));
  }
}

TEST(ResolveSector, ConflictBetweenNonManeuverableAircraftIsReported) {
  Sector s = HeadOn();
  s.aircraft[0].maneuverable = false;
  s.aircraft[1].maneuverable = false;
  auto r = ResolveSector(s, SectorOptions{});
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->rounds, 0);
  EXPECT_EQ(r->after.conflicting_pairs, 1);
  ASSERT_EQ(r->unresolved.size(), 2u);
  for (int k : {0, 1}) {
    EXPECT_EQ(r->unresolved[k].aircraft, k);
    EXPECT_EQ(r->unresolved[k].reason, UnresolvedReason::kNotManeuverable);
    EXPECT_EQ(r->unresolved[k].conflicts_with, std::vector<int>{1 - k});
  }
}

TEST(ResolveSector, NoSafeManeuverIsReportedNotHidden) {
  // B sits on A: every plan of A conflicts at step 1.
  Sector s = HeadOn();
  s.aircraft[1] = Aircraft("B", 100, 0, 0, 200);
  s.aircraft[1].plan.assign(8, 0);
  s.aircraft[1].maneuverable = false;
  auto r = ResolveSector(s, SectorOptions{});
  ASSERT_THAT(r, IsOk());
  ASSERT_FALSE(r->unresolved.empty());
  EXPECT_EQ(r->unresolved[0].aircraft, 0);
  EXPECT_EQ(r->unresolved[0].reason, UnresolvedReason::kNoSafeManeuver);
  EXPECT_EQ(r->aircraft[0].termination, Termination::kNoSafeManeuver);
}

TEST(ResolveSector, SameInputSameAnswer) {
  const Sector s = GenerateSector(SmallSectorOptions(5, 5, 2));
  auto a = ResolveSector(s, SectorOptions{});
  auto b = ResolveSector(s, SectorOptions{});
  ASSERT_THAT(a, IsOk());
  ASSERT_THAT(b, IsOk());
  ASSERT_EQ(a->aircraft.size(), b->aircraft.size());
  for (size_t i = 0; i < a->aircraft.size(); ++i) {
    EXPECT_EQ(a->aircraft[i].plan, b->aircraft[i].plan);
    EXPECT_EQ(a->aircraft[i].max_pc, b->aircraft[i].max_pc);
  }
  EXPECT_EQ(a->rounds, b->rounds);
  EXPECT_EQ(a->total_cost, b->total_cost);
}

// ------------------------------------------------ shared predictions

void ExpectSameView(const PairView& a, const PairView& b, const std::string& what) {
  EXPECT_EQ(a.pc, b.pc) << what;
  EXPECT_EQ(a.pc_upper_bound, b.pc_upper_bound) << what;
  EXPECT_EQ(a.screened, b.screened) << what;
  EXPECT_EQ(a.screened_bound, b.screened_bound) << what;
  EXPECT_EQ(a.pc_error_bound, b.pc_error_bound) << what;
  EXPECT_EQ(a.pc_pruned_weight, b.pc_pruned_weight) << what;
  EXPECT_EQ(a.earliest_conflict_step, b.earliest_conflict_step) << what;
  EXPECT_EQ(a.conflict, b.conflict) << what;
  EXPECT_EQ(a.alert.level, b.alert.level) << what;
  EXPECT_EQ(a.alert.step, b.alert.step) << what;
  EXPECT_EQ(a.other_committed, b.other_committed) << what;
}

void ExpectSameDetection(const SectorDetection& a, const SectorDetection& b,
                         const std::string& what) {
  EXPECT_EQ(a.conflicting_pairs, b.conflicting_pairs) << what;
  EXPECT_EQ(a.intruders_screened, b.intruders_screened) << what;
  EXPECT_EQ(a.pairs_screened, b.pairs_screened) << what;
  ASSERT_EQ(a.pairs.size(), b.pairs.size()) << what;
  for (size_t k = 0; k < a.pairs.size(); ++k) {
    const std::string pair = what + " pair " + std::to_string(a.pairs[k].first) + "-" +
                             std::to_string(a.pairs[k].second);
    EXPECT_EQ(a.pairs[k].first, b.pairs[k].first) << pair;
    EXPECT_EQ(a.pairs[k].second, b.pairs[k].second) << pair;
    ExpectSameView(a.pairs[k].first_view, b.pairs[k].first_view, pair + " first view");
    ExpectSameView(a.pairs[k].second_view, b.pairs[k].second_view, pair + " second view");
  }
  ASSERT_EQ(a.aircraft.size(), b.aircraft.size()) << what;
  for (size_t i = 0; i < a.aircraft.size(); ++i) {
    EXPECT_EQ(a.aircraft[i].max_pc, b.aircraft[i].max_pc) << what << " aircraft " << i;
    EXPECT_EQ(a.aircraft[i].alert.level, b.aircraft[i].alert.level) << what << " aircraft " << i;
    EXPECT_EQ(a.aircraft[i].conflicts, b.aircraft[i].conflicts) << what << " aircraft " << i;
    EXPECT_EQ(a.aircraft[i].plan_cost, b.aircraft[i].plan_cost) << what << " aircraft " << i;
  }
}

// Each aircraft predicted once and shared between the encounters that see it
// answers exactly what one independent Detect / Resolve per aircraft answers:
// every PC, bound, alert and plan, with Monte Carlo (draws keyed by each
// encounter's intruder index) and with the exact PC under a component budget
// small enough to cut (budgets that differ with the relevant intruder count).
TEST(SectorPredictions, SharedPredictionsGiveTheIndependentAnswers) {
  int shared_pairs = 0, reused = 0;
  for (PcMethod method : {PcMethod::kMonteCarlo, PcMethod::kExact}) {
    const bool exact = method == PcMethod::kExact;
    for (uint64_t seed = 1; seed <= (exact ? 1u : 3u); ++seed) {
      SectorGeneratorOptions g = SmallSectorOptions(seed, exact ? 5 : 10, 2);
      g.side_m = 40'000;
      g.levels = 3;
      const Sector s = GenerateSector(g);
      SectorOptions on;
      on.resolver.pc_method = method;
      on.resolver.exact_max_components = 1 << 12;
      SectorOptions off = on;
      off.share_predictions = false;
      const std::string what = std::string(exact ? "exact" : "mc") + " seed " + std::to_string(seed);
      auto a = DetectSector(s, on);
      auto b = DetectSector(s, off);
      ASSERT_THAT(a, IsOk());
      ASSERT_THAT(b, IsOk());
      ExpectSameDetection(*a, *b, what);
      EXPECT_EQ(b->predictions_made + b->predictions_reused, 0) << what;
      reused += a->predictions_reused;
      shared_pairs += static_cast<int>(a->pairs.size());
      auto ra = ResolveSector(s, on);
      auto rb = ResolveSector(s, off);
      ASSERT_THAT(ra, IsOk());
      ASSERT_THAT(rb, IsOk());
      EXPECT_EQ(ra->rounds, rb->rounds) << what;
      EXPECT_EQ(ra->resolve_calls, rb->resolve_calls) << what;
      EXPECT_EQ(ra->total_cost, rb->total_cost) << what;
      EXPECT_EQ(ra->unresolved.size(), rb->unresolved.size()) << what;
      for (size_t i = 0; i < s.aircraft.size(); ++i) {
        EXPECT_EQ(ra->aircraft[i].plan, rb->aircraft[i].plan) << what << " aircraft " << i;
        EXPECT_EQ(ra->aircraft[i].termination, rb->aircraft[i].termination) << what;
        EXPECT_EQ(ra->aircraft[i].max_pc, rb->aircraft[i].max_pc) << what;
        EXPECT_EQ(ra->aircraft[i].committed, rb->aircraft[i].committed) << what;
      }
      ExpectSameDetection(ra->after, rb->after, what + " after");
    }
  }
  EXPECT_GT(shared_pairs, 0);
  EXPECT_GT(reused, 0) << "no prediction was shared";
}

TEST(SectorPredictions, ScreenPiecesAreScreenIntruders) {
  // The pair screen's verdicts, from each side's reach computed once, are the
  // relevance screen's of the whole encounter.
  const Sector s = GenerateSector(SmallSectorOptions(3, 8, 2));
  Encounter e = Alone(s, s.aircraft[0]);
  for (size_t j = 1; j < s.aircraft.size(); ++j) e.intruders.push_back(IntentOf(s.aircraft[j]));
  e.intruders.push_back(AlongPlan(s, s.aircraft[1], ResolverOptions{}));
  const auto dynamics = DiscretizeModes(e.ownship.modes, e.step_s, e.ownship.noise);
  const double eps = ScreenEpsilon(ResolverOptions{});
  const RelevanceScreen whole = ScreenIntruders(e, dynamics, eps);
  const auto own = OwnshipReach(e, dynamics);
  const Vector3d scale = ZoneScale(e.zone);
  int screened = 0;
  for (size_t b = 0; b < e.intruders.size(); ++b) {
    const IntruderScreen one = ScreenPieces(
        own, PiecesOf(e.intruders[b], e.step_s, e.horizon_steps, scale), e.horizon_steps, scale,
        e.zone.shape, eps);
    EXPECT_EQ(one.screened, whole.intruders[b].screened) << b;
    EXPECT_EQ(one.step_bound, whole.intruders[b].step_bound) << b;
    EXPECT_EQ(one.reach.size(), whole.intruders[b].reach.size()) << b;
    screened += one.screened;
  }
  EXPECT_GT(screened, 0);
  EXPECT_LT(screened, static_cast<int>(e.intruders.size()));
}

// ----------------------------------------------------------- bad input

absl::Status DetectStatus(const Sector& s, const SectorOptions& o = {}) {
  return DetectSector(s, o).status();
}

TEST(SectorValidation, BadInputNamesTheField) {
  const Sector good = GenerateSector(SmallSectorOptions(1, 5, 1));
  ASSERT_THAT(DetectStatus(good), IsOk());
  {
    Sector s = good;
    s.aircraft[3].id = s.aircraft[1].id;
    EXPECT_THAT(DetectStatus(s), StatusIs(absl::StatusCode::kInvalidArgument,
                                          HasSubstr("sector.aircraft[3].id: duplicate of "
                                                    "sector.aircraft[1].id")));
    EXPECT_THAT(ResolveSector(s, {}), StatusIs(absl::StatusCode::kInvalidArgument,
                                               HasSubstr("sector.aircraft[3].id")));
  }
  {
    Sector s = good;
    s.aircraft[2].id.clear();
    EXPECT_THAT(DetectStatus(s), StatusIs(absl::StatusCode::kInvalidArgument,
                                          HasSubstr("sector.aircraft[2].id: empty")));
  }
  {
    Sector s = good;
    s.aircraft[2].modes.clear();
    EXPECT_THAT(DetectStatus(s), StatusIs(absl::StatusCode::kInvalidArgument,
                                          HasSubstr("sector.aircraft[2].modes: at least one")));
  }
  {
    Sector s = good;
    s.aircraft[4].plan.pop_back();
    EXPECT_THAT(DetectStatus(s), StatusIs(absl::StatusCode::kInvalidArgument,
                                          HasSubstr("sector.aircraft[4].plan: 7 modes")));
  }
  {
    Sector s = good;
    s.aircraft[1].plan[2] = 9;
    EXPECT_THAT(DetectStatus(s), StatusIs(absl::StatusCode::kInvalidArgument,
                                          HasSubstr("sector.aircraft[1].plan[2]")));
  }
  {
    Sector s = good;
    s.aircraft[0].intent.modes.clear();
    EXPECT_THAT(DetectStatus(s),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         HasSubstr("sector.aircraft[0].intent.modes: at least one")));
  }
  {
    Sector s = good;
    s.aircraft[3].intent.transition_probabilities[0] = 0.5;
    EXPECT_THAT(DetectStatus(s),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         HasSubstr("sector.aircraft[3].intent.transition_probabilities")));
  }
  {
    Sector s = good;
    s.aircraft[2].state.covariance(kX, kX) = -1.0;
    EXPECT_THAT(DetectStatus(s), StatusIs(absl::StatusCode::kInvalidArgument,
                                          HasSubstr("sector.aircraft[2].state")));
  }
  {
    Sector s = good;
    s.step_s = 0;
    EXPECT_THAT(DetectStatus(s), StatusIs(absl::StatusCode::kInvalidArgument,
                                          HasSubstr("sector.step_s")));
  }
  {
    SectorOptions o;
    o.max_aircraft = 4;
    EXPECT_THAT(DetectStatus(good, o),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         HasSubstr("sector.aircraft: 5 aircraft exceed the cap of 4")));
    o = {};
    o.max_rounds = 0;
    EXPECT_THAT(ResolveSector(good, o), StatusIs(absl::StatusCode::kInvalidArgument,
                                                 HasSubstr("options.max_rounds")));
  }
}

TEST(SectorValidation, UnreachableEndModeNamesTheAircraft) {
  Sector s = GenerateSector(SmallSectorOptions(1, 3, 1));
  // No transition into R2 is allowed: the end mode cannot be reached.
  s.aircraft[2].allowed_transitions.assign(25, true);
  for (int i = 0; i < 5; ++i) s.aircraft[2].allowed_transitions[i * 5 + 4] = false;
  s.aircraft[2].end_mode = 4;
  s.aircraft[2].plan.back() = 4;
  EXPECT_THAT(DetectStatus(s), StatusIs(absl::StatusCode::kInvalidArgument,
                                        HasSubstr("sector.aircraft[2]")));
}

}  // namespace
}  // namespace cdr
