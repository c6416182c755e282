// The key property of docs/design.md#guarantees: on real encounters (MJLS intruders, Monte
// Carlo PC, and the certified exact PC) all four algorithms return the first conflict-free path in
// (cost, lexicographic) order — the same path, cost, termination and depth —
// with the PC-check counts the tightened Table III implies. The reference is
// an independent walk over the brute-force order with full PC tables from
// PreparedEncounter::Evaluate.
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/resolver/prepared_encounter.h"
#include "core/search/search.h"
#include "core/trellis/path_count.h"
#include "tests/core/search/search_oracle.h"
#include "tests/core/testing_encounters.h"
#include "tests/testing/status_matchers.h"

namespace cdr {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::kAllAlgorithms;
using ::cdr::testing::OracleAnswer;
using ::cdr::testing::PathTable;
using ::cdr::testing::RankedPath;

PathTable TableFromEvaluation(const PreparedEncounter& prepared, double threshold,
                              const std::vector<int>& path) {
  const PlanEvaluation ev = prepared.Evaluate(path).value();
  PathTable t;
  t.pc = ev.pc.pc;
  // The conflict test reads the upper bound where the method has one (eq. 14).
  const auto& tested = ev.pc.pc_upper_bound.empty() ? ev.pc.pc : ev.pc.pc_upper_bound;
  for (const auto& row : tested) {
    std::vector<bool> c;
    for (double p : row) c.push_back(p >= threshold);
    t.conflict.push_back(c);
  }
  return t;
}

// Monte Carlo at R = 200 over 220 encounters; the exact PC over the first 90
// (its full tables for the oracle cost more).
class SearchEquivalence : public ::testing::TestWithParam<PcMethod> {};

TEST_P(SearchEquivalence, AllAlgorithmsReturnTheFirstConflictFreePathOnRandomEncounters) {
  const PcMethod method = GetParam();
  const int wanted = method == PcMethod::kExact ? 90 : 220;
  std::mt19937_64 rng(20240611);
  int cases = 0, resolved = 0, no_safe = 0, unreachable = 0, masked = 0;
  std::map<std::string, int> depth_hist, kinds;
  uint64_t max_depth = 0;
  while (cases < wanted) {
    testing::RandomEncounterInfo info;
    const Encounter e = testing::RandomConflictEncounter(rng, &info);
    ResolverOptions options;
    options.pc_method = method;
    options.samples = 200;
    options.seed = static_cast<uint64_t>(cases) * 7919 + 1;
    const std::vector<RankedPath> order = testing::BruteForceOrder(testing::SpecOf(e));
    auto prepared = PreparedEncounter::Create(e, options);
    if (order.empty()) {  // start/end modes that the mask cannot connect
      EXPECT_THAT(prepared, ::cdr::testing::StatusIs(absl::StatusCode::kInvalidArgument,
                                                     ::testing::HasSubstr("end_mode")));
      ++unreachable;
      continue;
    }
    ASSERT_THAT(prepared, IsOk());
    ++cases;
    masked += info.masked;
    ++kinds[info.kind];
    const std::string where = "case " + std::to_string(cases) + " (" + info.kind + ", M = " +
                              std::to_string(e.ownship.modes.size()) + ", N = " +
                              std::to_string(e.horizon_steps) + ", B = " +
                              std::to_string(e.intruders.size()) + ")";

    const OracleAnswer want = testing::RunOracle(
        order, static_cast<int>(e.intruders.size()),
        [&](const std::vector<int>& p) { return TableFromEvaluation(*prepared, options.pc_threshold, p); });

    std::vector<SearchResult> got;
    for (Algorithm a : kAllAlgorithms) {
      auto r = Search(prepared->problem(), a, {});
      ASSERT_THAT(r, IsOk()) << where << " " << AlgorithmName(a);
      got.push_back(*r);
    }
    const SearchResult &brute = got[0], &slva = got[1], &cslva = got[2], &best = got[3];
    const Termination expect_term = want.resolved ? Termination::kResolved : Termination::kNoSafeManeuver;
    for (size_t i = 0; i < got.size(); ++i) {
      const char* name = AlgorithmName(kAllAlgorithms[i]);
      EXPECT_EQ(got[i].termination, expect_term) << where << " " << name;
      EXPECT_EQ(got[i].stop_reason, StopReason::kNone) << where << " " << name;
      EXPECT_EQ(got[i].path, want.path) << where << " " << name;
      EXPECT_EQ(got[i].cost, want.cost) << where << " " << name;
      EXPECT_EQ(got[i].safe, want.resolved) << where << " " << name;
      EXPECT_EQ(got[i].stats.search_depth, want.depth) << where << " " << name;
    }
    // PC checks: brute == slva (full checks), cslva == best-first (each
    // prefix once), and the latter never more. The step screen (exact PC)
    // answers some of them without the estimator.
    const auto checks = [](const SearchResult& r) {
      return r.stats.pc_checks + r.stats.pc_checks_screened;
    };
    EXPECT_EQ(checks(brute), want.full_checks) << where;
    EXPECT_EQ(checks(slva), want.full_checks) << where;
    EXPECT_EQ(checks(cslva), want.distinct_checks) << where;
    EXPECT_EQ(checks(best), want.distinct_checks) << where;
    EXPECT_EQ(cslva.stats.pc_checks, best.stats.pc_checks) << where;
    EXPECT_LE(cslva.stats.pc_checks, slva.stats.pc_checks) << where;
    EXPECT_EQ(cslva.stats.paths_rejected_without_pc, want.rejected_without_pc) << where;
    EXPECT_EQ(slva.stats.paths_rejected_without_pc, 0u) << where;
    for (const SearchResult* r : {&brute, &slva, &cslva})
      EXPECT_EQ(r->stats.paths_enumerated, want.depth) << where;

    if (want.resolved) {
      ++resolved;
      // The answer is really conflict-free, and every path before it conflicts.
      EXPECT_FALSE(prepared->Evaluate(best.path).value().pc.conflict) << where;
      EXPECT_EQ(RankOf(prepared->trellis(), best.path), want.depth) << where;
      ASSERT_EQ(want.conflicting_ranks.size(), want.depth - 1) << where;
      const uint64_t d = want.depth;
      max_depth = std::max(max_depth, d);
      ++depth_hist[d == 1 ? "1" : d <= 10 ? "2-10" : d <= 100 ? "11-100" : ">100"];
    } else {
      ++no_safe;
      EXPECT_EQ(want.depth, CountPaths(prepared->trellis())) << where;
      // The least-risk candidate is a trellis path and is not safe.
      EXPECT_TRUE(prepared->Evaluate(best.path).value().pc.conflict) << where;
    }
    if (::testing::Test::HasFailure()) break;  // one detailed failure is enough
  }
  std::printf("search equivalence: %d cases (%d masked, %d unreachable skipped): %d RESOLVED, %d NO_SAFE_MANEUVER\n",
              cases, masked, unreachable, resolved, no_safe);
  std::printf("  RESOLVED depth histogram:");
  for (const auto& [k, v] : depth_hist) std::printf(" [%s]=%d", k.c_str(), v);
  std::printf(" (max %llu)\n  kinds:", static_cast<unsigned long long>(max_depth));
  for (const auto& [k, v] : kinds) std::printf(" %s=%d", k.c_str(), v);
  std::printf("\n");
  EXPECT_GE(resolved, wanted / 11);
  EXPECT_GE(no_safe, wanted / 11);
  EXPECT_GE(masked, wanted / 8);
  // Non-trivial searches: answers deep in the order occur.
  EXPECT_GE(depth_hist["11-100"] + depth_hist[">100"], wanted / 22);
}

INSTANTIATE_TEST_SUITE_P(PcMethods, SearchEquivalence,
                         ::testing::Values(PcMethod::kMonteCarlo, PcMethod::kExact),
                         [](const ::testing::TestParamInfo<PcMethod>& info) {
                           return info.param == PcMethod::kExact ? "Exact" : "MonteCarlo";
                         });

}  // namespace
}  // namespace cdr
