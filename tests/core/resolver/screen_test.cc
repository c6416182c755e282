// The relevance screen inside the resolver: on random encounters with many
// intruders — some aimed at the ownship, some far, some just outside the
// screen's margin — a screened resolution gives the same answer as the
// unscreened one (ResolverOptions::screen off), for Monte Carlo and the exact
// PC, with fewer PC checks; the step screen inside the search (exact PC)
// answers checks without the estimator and changes nothing else; Monte Carlo
// draws stay keyed by the intruder's index in the request.
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "core/motion/mode_dynamics.h"
#include "core/resolver/prepared_encounter.h"
#include "core/resolver/resolver.h"
#include "core/screening/relevance_screen.h"
#include "tests/core/testing_encounters.h"

namespace cdr {
namespace {

using testing::Uniform;

// A paper intruder at `distance` from the ownship's start, flying straight at
// it at `speed`.
Intruder Approaching(const Encounter& e, double distance, double bearing, double speed,
                     const std::string& id) {
  const Vector5d& own = e.ownship.state.mean;
  Gaussian g;
  g.mean = testing::StateVector(own[kX] + distance * std::cos(bearing), -speed * std::cos(bearing),
                                own[kY] + distance * std::sin(bearing), -speed * std::sin(bearing),
                                own[kZ]);
  g.covariance = testing::DiagonalCovariance(80, 2, 0);
  const bool vertical = e.ownship.modes[1].vertical_rate_mps != 0.0;
  Intruder in = testing::PaperIntruder(g, vertical ? 0.0 : 1.0, vertical ? 0.3 : 0.0, vertical);
  in.id = id;
  return in;
}

// The distance (to 1 m) from which `make(d)` is screened in encounter `e`.
double EdgeOf(const Encounter& e, const std::function<Intruder(double)>& make) {
  const auto own = DiscretizeModes(e.ownship.modes, e.step_s, e.ownship.noise);
  const auto screened = [&](double d) {
    Encounter probe = e;
    probe.intruders = {make(d)};
    return ScreenIntruders(probe, own, 1e-12).intruders[0].screened;
  };
  double lo = 0.0, hi = 2e6;
  if (!screened(hi)) return hi;
  while (hi - lo > 1.0) {
    const double mid = 0.5 * (lo + hi);
    (screened(mid) ? hi : lo) = mid;
  }
  return hi;
}

// RandomConflictEncounter plus `extra` intruders: a third just outside the
// screen's margin (edge + 0..200 m, ids "E.."), a third just inside (edge -
// 0..2 km, "I.."), a third far (edge + 1..60 km, "F.."), at random bearings,
// interleaved with the conflicting ones.
Encounter ManyIntruders(std::mt19937_64& rng, int extra, ZoneShape shape) {
  testing::RandomEncounterInfo info;
  Encounter e = testing::RandomConflictEncounter(rng, &info);
  e.zone.shape = shape;
  std::vector<Intruder> all = e.intruders;
  for (int k = 0; k < extra; ++k) {
    const double bearing = Uniform(rng, -std::numbers::pi, std::numbers::pi);
    const double speed = Uniform(rng, 80, 250);
    const std::string id = std::string(1, "EIF"[k % 3]) + std::to_string(k);
    const auto make = [&](double d) { return Approaching(e, d, bearing, speed, id); };
    const double edge = EdgeOf(e, make);
    double d = edge + Uniform(rng, 1e3, 60e3);
    if (k % 3 == 0) d = edge + Uniform(rng, 0, 200);
    if (k % 3 == 1) d = std::max(0.0, edge - Uniform(rng, 1, 2e3));
    const size_t at = std::uniform_int_distribution<size_t>(0, all.size())(rng);
    all.insert(all.begin() + static_cast<std::ptrdiff_t>(at), make(d));
  }
  e.intruders = std::move(all);
  return e;
}

void ExpectSameAnswer(const Resolution& screened, const Resolution& full, PcMethod method) {
  EXPECT_EQ(screened.termination, full.termination);
  EXPECT_EQ(screened.safe, full.safe);
  EXPECT_EQ(screened.maneuver.modes, full.maneuver.modes);
  EXPECT_EQ(screened.maneuver.cost, full.maneuver.cost);
  for (const auto* pair : {&screened.maneuver, &screened.current_plan}) {
    const PlanEvaluation& s = *pair;
    const PlanEvaluation& f = pair == &screened.maneuver ? full.maneuver : full.current_plan;
    if (s.modes != f.modes) continue;
    EXPECT_EQ(s.pc.conflict, f.pc.conflict);
    EXPECT_EQ(s.pc.earliest_conflict_step, f.pc.earliest_conflict_step);
    ASSERT_EQ(s.pc.pc.size(), f.pc.pc.size());
    ASSERT_EQ(s.alerts.intruders.size(), f.alerts.intruders.size());
    EXPECT_EQ(s.alerts.overall.level, f.alerts.overall.level);
    EXPECT_EQ(s.alerts.overall.step, f.alerts.overall.step);
    for (size_t b = 0; b < s.pc.pc.size(); ++b) {
      EXPECT_EQ(s.alerts.intruders[b].level, f.alerts.intruders[b].level);
      if (!s.pc.screened[b]) {
        EXPECT_EQ(s.pc.screened_bound[b], 0.0);
        // Kept: bit-identical PC (the same draws, the same mixture).
        EXPECT_EQ(s.pc.pc[b], f.pc.pc[b]) << "intruder " << b;
        continue;
      }
      // Screened: the unscreened estimate agrees with the bound.
      for (size_t n = 0; n < s.pc.pc[b].size(); ++n) {
        EXPECT_EQ(s.pc.pc[b][n], 0.0);
        if (method == PcMethod::kExact) {
          const double lower = f.pc.pc[b][n] - f.pc.pc_error_bound[b][n];
          EXPECT_LE(lower, s.pc.screened_bound[b]) << "intruder " << b << " step " << n + 1;
          EXPECT_EQ(s.pc.pc_upper_bound[b][n], s.pc.pc_error_bound[b][n]);
          EXPECT_LE(s.pc.pc_upper_bound[b][n], s.pc.screened_bound[b]);
        } else {
          EXPECT_EQ(f.pc.pc[b][n], 0.0) << "intruder " << b << " step " << n + 1;
        }
      }
    }
  }
  EXPECT_LE(screened.stats.pc_checks, full.stats.pc_checks);
}

// The method and the zone's shape (the cylinder is screened by its own gaps,
// never closer than its circumscribed ball).
class ScreenNeverChangesTheAnswer
    : public ::testing::TestWithParam<std::tuple<PcMethod, ZoneShape>> {
 protected:
  PcMethod Method() const { return std::get<0>(GetParam()); }
  ZoneShape Shape() const { return std::get<1>(GetParam()); }
};

TEST_P(ScreenNeverChangesTheAnswer, OnRandomEncountersWithManyIntruders) {
  std::mt19937_64 rng((Method() == PcMethod::kExact ? 11 : 12) +
                      (Shape() == ZoneShape::kCylinder ? 100 : 0));
  const int trials = Shape() == ZoneShape::kCylinder ? 12 : 24;
  int screened_total = 0;
  uint64_t step_screened_total = 0;
  for (int trial = 0; trial < trials; ++trial) {
    SCOPED_TRACE(::testing::Message() << "trial " << trial);
    const Encounter e = ManyIntruders(rng, 9, Shape());
    ResolverOptions on;
    on.pc_method = Method();
    if (Method() == PcMethod::kMonteCarloConfidence) on.samples = kConfidenceDefaultSamples;
    on.seed = static_cast<uint64_t>(trial);
    on.limits.max_pc_checks = 200'000;
    ResolverOptions off = on;
    off.screen.enabled = false;
    ResolverOptions whole_only = on;
    whole_only.screen.per_step = false;
    auto screened = Resolve(e, on);
    auto full = Resolve(e, off);
    auto whole = Resolve(e, whole_only);
    ASSERT_TRUE(screened.ok()) << screened.status();
    ASSERT_TRUE(full.ok()) << full.status();
    ASSERT_TRUE(whole.ok()) << whole.status();
    EXPECT_EQ(full->intruders_screened, 0);
    EXPECT_EQ(full->stats.pc_checks_screened, 0u);
    ExpectSameAnswer(*screened, *full, Method());
    ExpectSameAnswer(*whole, *full, Method());
    // The step screen only replaces estimator calls: the search visits the
    // same checks (exact PC); Monte Carlo has no step screen.
    EXPECT_EQ(screened->stats.pc_checks + screened->stats.pc_checks_screened,
              whole->stats.pc_checks);
    EXPECT_EQ(whole->stats.pc_checks_screened, 0u);
    if (Method() != PcMethod::kExact) EXPECT_EQ(screened->stats.pc_checks_screened, 0u);
    step_screened_total += screened->stats.pc_checks_screened;
    screened_total += screened->intruders_screened;
    // Just outside the margin: screened; just inside: kept.
    for (size_t b = 0; b < e.intruders.size(); ++b) {
      const bool out = screened->current_plan.pc.screened[b];
      if (e.intruders[b].id[0] == 'E') EXPECT_TRUE(out) << e.intruders[b].id;
      if (e.intruders[b].id[0] == 'I') EXPECT_FALSE(out) << e.intruders[b].id;
    }
  }
  EXPECT_GE(screened_total, trials * 6);  // the edge and far ones at least
  if (Method() == PcMethod::kExact) EXPECT_GT(step_screened_total, 0u);
}

INSTANTIATE_TEST_SUITE_P(
    Methods, ScreenNeverChangesTheAnswer,
    ::testing::Values(std::tuple{PcMethod::kMonteCarlo, ZoneShape::kEllipsoid},
                      std::tuple{PcMethod::kExact, ZoneShape::kEllipsoid},
                      std::tuple{PcMethod::kMonteCarloConfidence, ZoneShape::kEllipsoid},
                      std::tuple{PcMethod::kMonteCarlo, ZoneShape::kCylinder},
                      std::tuple{PcMethod::kExact, ZoneShape::kCylinder}),
    [](const auto& info) {
      const PcMethod m = std::get<0>(info.param);
      return std::string(m == PcMethod::kExact         ? "Exact"
                         : m == PcMethod::kMonteCarlo ? "MonteCarlo"
                                                      : "Confidence") +
             (std::get<1>(info.param) == ZoneShape::kCylinder ? "Cylinder" : "Ellipsoid");
    });

// The confidence method screens as the others do once R can decide at all
// (fewer samples are refused by ValidateOptions).
TEST(Screen, ScreensUnderTheConfidenceMethod) {
  Encounter e = testing::BasicEncounter(6);
  e.intruders[0] = Approaching(e, 400e3, 1.0, 150, "far");
  ResolverOptions o;
  o.pc_method = PcMethod::kMonteCarloConfidence;
  o.samples = kConfidenceDefaultSamples;
  EXPECT_GT(ScreenEpsilon(o), 0.0);
  auto r = Detect(e, o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->intruders_screened, 1);
  EXPECT_FALSE(r->current_plan.pc.conflict);
}

// A screened intruder before a relevant one does not shift the relevant one's
// Monte Carlo draws: its PC row is the one of the encounter without it.
TEST(Screen, MonteCarloDrawsStayKeyedByTheRequestIndex) {
  Encounter alone = testing::BasicEncounter(8);
  alone.intruders.push_back(alone.intruders[0]);
  alone.intruders[1].id = "near";
  alone.intruders[0] = Approaching(alone, 400e3, 1.0, 150, "far");
  ResolverOptions on;
  on.seed = 5;
  ResolverOptions off = on;
  off.screen.enabled = false;
  auto prepared = PreparedEncounter::Create(alone, on);
  ASSERT_TRUE(prepared.ok());
  EXPECT_EQ(prepared->screen().screened, 1);
  EXPECT_TRUE(prepared->clouds()[0].x.empty());
  EXPECT_FALSE(prepared->clouds()[1].x.empty());
  auto a = Detect(alone, on);
  auto b = Detect(alone, off);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->intruders_screened, 1);
  EXPECT_EQ(a->current_plan.pc.pc[1], b->current_plan.pc.pc[1]);
  EXPECT_GT(a->current_plan.pc.max_pc, 0.0);  // the near one matters
  EXPECT_GT(a->current_plan.pc.screened_bound[0], 0.0);
  EXPECT_EQ(a->current_plan.pc.screened_bound[1], 0.0);
}

}  // namespace
}  // namespace cdr
