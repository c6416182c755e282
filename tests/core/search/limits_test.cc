// Search limits (docs/design.md#limits): depth, PC checks, nodes, deadline and cancellation
// stop the search with LIMIT_REACHED, the reason, and an unsafe candidate.
#include <atomic>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "absl/time/clock.h"
#include "core/motion/mode_dynamics.h"
#include "core/resolver/prepared_encounter.h"
#include "core/search/search.h"
#include "core/trellis/path_count.h"
#include "core/trellis/prefix_search.h"
#include "core/trellis/trellis.h"
#include "tests/core/search/search_oracle.h"
#include "tests/core/testing_encounters.h"
#include "tests/testing/status_matchers.h"

namespace cdr {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::kAllAlgorithms;
using ::cdr::testing::StatusIs;

ResolverOptions SmallOptions() {
  ResolverOptions o;
  o.samples = 200;
  return o;
}

const Algorithm kListAlgorithms[] = {Algorithm::kBruteForce, Algorithm::kSlva, Algorithm::kCslva};

// A real encounter where every maneuver conflicts: one intruder on the ownship.
Encounter IntruderOnTop() {
  Encounter e = testing::BasicEncounter(6);
  e.intruders[0].filter.clear();
  Gaussian g = e.ownship.state;
  g.covariance = testing::DiagonalCovariance(50, 2, 0);
  e.intruders[0] = testing::PaperIntruder(g, 2.0, 0.0);
  return e;
}

// A synthetic problem where every prefix is feasible until the last step,
// where everything conflicts: each algorithm visits the whole trellis
// (5^5 = 3125 paths, 3906 prefixes) before it can say NO_SAFE_MANEUVER.
struct LateConflictProblem {
  LateConflictProblem() {
    trellis.emplace(*Trellis::Create(5, 6, 0, 0, testing::AbsDifferenceCost(modes), {}));
    dyn = DiscretizeModes(modes, 5.0, {0.5, 0.0});
    own.mean = testing::StateVector(0, 200, 0, 0, 3000);
    std::vector<double> rate(6, 0.0);
    rate[5] = 1.0;
    pc.emplace(2, 6, 5, rate);
  }
  SearchProblem problem() const { return {&*trellis, &own, &dyn, &*pc}; }
  std::vector<FlightMode> modes = testing::PaperHorizontalModes();
  std::optional<Trellis> trellis;
  std::vector<ModeDynamics> dyn;
  Gaussian own;
  std::optional<testing::SyntheticPc> pc;
};

void ExpectUnsafeCandidate(const Trellis& t, const SearchResult& r) {
  EXPECT_FALSE(r.safe);
  ASSERT_EQ(static_cast<int>(r.path.size()), t.horizon());
  EXPECT_LT(t.PathCost(r.path), kInfiniteCost) << "the candidate is a trellis path";
  EXPECT_EQ(r.cost, t.PathCost(r.path));
}

TEST(SearchLimits, WithoutLimitsEveryAlgorithmExhaustsTheLateConflictTrellis) {
  const LateConflictProblem p;
  for (Algorithm a : kAllAlgorithms) {
    auto r = Search(p.problem(), a, {});
    ASSERT_THAT(r, IsOk());
    EXPECT_EQ(r->termination, Termination::kNoSafeManeuver) << AlgorithmName(a);
    EXPECT_EQ(r->stats.search_depth, 3125u) << AlgorithmName(a);
  }
}

TEST(SearchLimits, BestFirstNoSafeManeuverCountsPathsOnlyWhenTheCountFits) {
  for (const int horizon : {6, 40}) {
    SCOPED_TRACE(horizon);
    Encounter e = IntruderOnTop();
    e.horizon_steps = horizon;
    e.ownship.plan.assign(horizon, 0);
    auto prepared = PreparedEncounter::Create(e, SmallOptions());
    ASSERT_THAT(prepared, IsOk());
    auto r = Search(prepared->problem(), Algorithm::kBestFirst, {});
    ASSERT_THAT(r, IsOk());
    ASSERT_EQ(r->termination, Termination::kNoSafeManeuver);
    const uint64_t paths = CountPaths(prepared->trellis());
    if (horizon == 6) {
      EXPECT_EQ(r->stats.search_depth, paths);
    } else {  // 5^39 paths do not fit in 64 bits: not counted, not 2^64 - 1
      EXPECT_EQ(paths, std::numeric_limits<uint64_t>::max());
      EXPECT_EQ(r->stats.search_depth, 0u);
    }
  }
}

TEST(SearchLimits, MemoryCapStopsTheSearchWithNodes) {
  // 31 modes, every prefix feasible until the last step: the prefix tree
  // would grow to 31^5 nodes; 8 MiB hold ~10^5.
  std::vector<FlightMode> modes;
  for (int k = 0; k < 31; ++k) modes.push_back({"m", 0.1 * k - 1.5, 0.0});
  const Trellis trellis = *Trellis::Create(31, 6, 15, 15, testing::AbsDifferenceCost(modes), {});
  const std::vector<ModeDynamics> dyn = DiscretizeModes(modes, 5.0, {0.5, 0.0});
  Gaussian own;
  own.mean = testing::StateVector(0, 200, 0, 0, 3000);
  std::vector<double> rate(6, 0.0);
  rate[5] = 1.0;
  const testing::SyntheticPc pc(1, 6, 9, rate);
  SearchLimits limits;
  limits.max_memory_bytes = 8 << 20;
  for (Algorithm a : {Algorithm::kBestFirst, Algorithm::kCslva}) {
    auto r = Search({&trellis, &own, &dyn, &pc}, a, limits);
    ASSERT_THAT(r, IsOk());
    EXPECT_EQ(r->termination, Termination::kLimitReached) << AlgorithmName(a);
    EXPECT_EQ(r->stop_reason, StopReason::kNodes) << AlgorithmName(a);
    // The nodes alone fit; and the cap, not something else, stopped it.
    EXPECT_LE(r->stats.nodes * sizeof(PrefixNode), limits.max_memory_bytes) << AlgorithmName(a);
    EXPECT_GT(r->stats.nodes * kSearchBytesPerNode, limits.max_memory_bytes / 20) << AlgorithmName(a);
  }
}

TEST(SearchLimits, MaxSearchDepthOneStopsListAlgorithmsAfterOnePath) {
  auto prepared = PreparedEncounter::Create(IntruderOnTop(), SmallOptions());
  ASSERT_THAT(prepared, IsOk());
  ASSERT_TRUE(prepared->Evaluate(prepared->encounter().ownship.plan).value().pc.conflict);
  SearchLimits limits;
  limits.max_search_depth = 1;
  for (Algorithm a : kListAlgorithms) {
    auto r = Search(prepared->problem(), a, limits);
    ASSERT_THAT(r, IsOk());
    EXPECT_EQ(r->termination, Termination::kLimitReached) << AlgorithmName(a);
    EXPECT_EQ(r->stop_reason, StopReason::kSearchDepth) << AlgorithmName(a);
    EXPECT_EQ(r->stats.paths_enumerated, 1u) << AlgorithmName(a);
    EXPECT_EQ(r->stats.search_depth, 1u) << AlgorithmName(a);
    ExpectUnsafeCandidate(prepared->trellis(), *r);
    // The candidate is the only path seen or a hold plan with no higher max PC.
    const double seen = prepared->Evaluate(prepared->trellis().BestPath()).value().pc.max_pc;
    EXPECT_LE(prepared->Evaluate(r->path).value().pc.max_pc, seen) << AlgorithmName(a);
  }
  // Best-first lists no paths behind infeasible prefixes and ignores it.
  auto r = Search(prepared->problem(), Algorithm::kBestFirst, limits);
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->termination, Termination::kNoSafeManeuver);
}

TEST(SearchLimits, MaxSearchDepthAtTheAnswerStillResolves) {
  // Synthetic PC with a resolved answer deep in the order: a depth limit of
  // exactly that rank resolves, one less stops.
  const std::vector<FlightMode> modes = testing::PaperHorizontalModes();
  auto trellis = Trellis::Create(5, 5, 0, 0, testing::AbsDifferenceCost(modes), {});
  ASSERT_THAT(trellis, IsOk());
  const std::vector<ModeDynamics> dyn = DiscretizeModes(modes, 5.0, {0.5, 0.0});
  Gaussian own;
  own.mean = testing::StateVector(0, 200, 0, 0, 3000);
  const std::vector<double> rate = {0.3, 0.3, 0.3, 0.3, 0.3};
  int checked = 0;
  for (uint64_t salt = 1; salt < 40 && checked < 5; ++salt) {
    const testing::SyntheticPc pc(1, 5, salt, rate);
    const SearchProblem problem{&*trellis, &own, &dyn, &pc};
    auto free_run = Search(problem, Algorithm::kSlva, {});
    ASSERT_THAT(free_run, IsOk());
    if (free_run->termination != Termination::kResolved || free_run->stats.search_depth < 3) continue;
    ++checked;
    const uint64_t depth = free_run->stats.search_depth;
    for (Algorithm a : kListAlgorithms) {
      SearchLimits at;
      at.max_search_depth = depth;
      auto r = Search(problem, a, at);
      ASSERT_THAT(r, IsOk());
      EXPECT_EQ(r->termination, Termination::kResolved) << AlgorithmName(a);
      EXPECT_EQ(r->path, free_run->path);
      SearchLimits below;
      below.max_search_depth = depth - 1;
      r = Search(problem, a, below);
      ASSERT_THAT(r, IsOk());
      EXPECT_EQ(r->termination, Termination::kLimitReached) << AlgorithmName(a);
      EXPECT_EQ(r->stop_reason, StopReason::kSearchDepth);
      EXPECT_EQ(r->stats.search_depth, depth - 1);
      ExpectUnsafeCandidate(*trellis, *r);
    }
  }
  EXPECT_EQ(checked, 5);
}

TEST(SearchLimits, MaxPcChecksStopsEveryAlgorithm) {
  auto prepared = PreparedEncounter::Create(IntruderOnTop(), SmallOptions());
  ASSERT_THAT(prepared, IsOk());
  SearchLimits limits;
  limits.max_pc_checks = 1;
  for (Algorithm a : kAllAlgorithms) {
    auto r = Search(prepared->problem(), a, limits);
    ASSERT_THAT(r, IsOk());
    EXPECT_EQ(r->termination, Termination::kLimitReached) << AlgorithmName(a);
    EXPECT_EQ(r->stop_reason, StopReason::kPcChecks) << AlgorithmName(a);
    EXPECT_GE(r->stats.pc_checks, 1u);
    EXPECT_LE(r->stats.pc_checks, 6u) << "at most one path's worth of checks";
    ExpectUnsafeCandidate(prepared->trellis(), *r);
  }
  // Same on the synthetic late-conflict problem, with a larger budget.
  const LateConflictProblem p;
  limits.max_pc_checks = 100;
  for (Algorithm a : kAllAlgorithms) {
    auto r = Search(p.problem(), a, limits);
    ASSERT_THAT(r, IsOk());
    EXPECT_EQ(r->termination, Termination::kLimitReached) << AlgorithmName(a);
    EXPECT_EQ(r->stop_reason, StopReason::kPcChecks) << AlgorithmName(a);
    EXPECT_GE(r->stats.pc_checks, 100u);
    EXPECT_LE(r->stats.pc_checks, 100u + 12u) << AlgorithmName(a);
    ExpectUnsafeCandidate(*p.trellis, *r);
  }
}

TEST(SearchLimits, PassedDeadlineStopsEveryAlgorithm) {
  const LateConflictProblem p;
  SearchLimits limits;
  limits.deadline = absl::Now() - absl::Seconds(1);
  for (Algorithm a : kAllAlgorithms) {
    auto r = Search(p.problem(), a, limits);
    ASSERT_THAT(r, IsOk());
    EXPECT_EQ(r->termination, Termination::kLimitReached) << AlgorithmName(a);
    EXPECT_EQ(r->stop_reason, StopReason::kDeadline) << AlgorithmName(a);
    // The clock is read every 64 iterations: far less than the whole trellis.
    EXPECT_LT(r->stats.pc_checks, 2u * 6u * 64u) << AlgorithmName(a);
    ExpectUnsafeCandidate(*p.trellis, *r);
  }
}

// Counts the full-value evaluations (the least-risk candidate's; search
// checks ask for less).
class CountingPc final : public PcEstimator {
 public:
  explicit CountingPc(const PcEstimator& inner) : inner_(inner) {}
  int num_intruders() const override { return inner_.num_intruders(); }
  int num_steps() const override { return inner_.num_steps(); }
  using PcEstimator::Evaluate;
  PcResult Evaluate(int intruder, int step, const OwnshipPosition& own,
                    double stop_above_pc) const override {
    if (stop_above_pc >= kFullValue) ++full_values;
    return inner_.Evaluate(intruder, step, own, stop_above_pc);
  }
  mutable int full_values = 0;

 private:
  const PcEstimator& inner_;
};

// Past SearchLimits::answer_deadline the least-risk candidate is the first
// listed, unevaluated, not the best of every kept conflict and hold plan: a
// stopped search answers in time.
TEST(SearchLimits, PassedAnswerDeadlineEvaluatesOneCandidate) {
  const LateConflictProblem p;
  for (Algorithm a : kAllAlgorithms) {
    SCOPED_TRACE(AlgorithmName(a));
    // 0: no answer deadline; 1: passed; 2: no deadline, the call cancelled
    // (the search stops at once, the candidate is not compared either).
    for (int stop : {0, 1, 2}) {
      CountingPc counting(*p.pc);
      SearchProblem problem = p.problem();
      problem.pc = &counting;
      SearchLimits limits;
      limits.max_pc_checks = 200;
      if (stop == 1) limits.answer_deadline = absl::Now() - absl::Seconds(1);
      const std::atomic<bool> cancelled{stop == 2};
      limits.cancelled = &cancelled;
      auto r = Search(problem, a, limits);
      ASSERT_THAT(r, IsOk());
      EXPECT_EQ(r->termination, Termination::kLimitReached);
      EXPECT_EQ(r->stop_reason, stop == 2 ? StopReason::kCancelled : StopReason::kPcChecks);
      ExpectUnsafeCandidate(*p.trellis, *r);
      const int one_plan = p.pc->num_intruders() * p.trellis->horizon();
      if (stop != 0) EXPECT_EQ(counting.full_values, 0);
      else EXPECT_GT(counting.full_values, 4 * one_plan);
    }
  }
}

TEST(SearchLimits, CancelledFlagStopsEveryAlgorithm) {
  const LateConflictProblem p;
  std::atomic<bool> cancelled{true};
  SearchLimits limits;
  limits.cancelled = &cancelled;
  for (Algorithm a : kAllAlgorithms) {
    auto r = Search(p.problem(), a, limits);
    ASSERT_THAT(r, IsOk());
    EXPECT_EQ(r->termination, Termination::kLimitReached) << AlgorithmName(a);
    EXPECT_EQ(r->stop_reason, StopReason::kCancelled) << AlgorithmName(a);
    EXPECT_LT(r->stats.pc_checks, 2u * 6u * 64u) << AlgorithmName(a);
    ExpectUnsafeCandidate(*p.trellis, *r);
  }
  // An unset flag changes nothing.
  cancelled = false;
  for (Algorithm a : kAllAlgorithms) {
    auto r = Search(p.problem(), a, limits);
    ASSERT_THAT(r, IsOk());
    EXPECT_EQ(r->termination, Termination::kNoSafeManeuver) << AlgorithmName(a);
  }
}

TEST(SearchLimits, MaxNodesBoundsTheTreeOfTreeBasedAlgorithms) {
  const LateConflictProblem p;
  SearchLimits limits;
  limits.max_nodes = 200;
  for (Algorithm a : {Algorithm::kSlva, Algorithm::kCslva, Algorithm::kBestFirst}) {
    auto r = Search(p.problem(), a, limits);
    ASSERT_THAT(r, IsOk());
    EXPECT_EQ(r->termination, Termination::kLimitReached) << AlgorithmName(a);
    EXPECT_EQ(r->stop_reason, StopReason::kNodes) << AlgorithmName(a);
    EXPECT_LE(r->stats.nodes, 200u + 5u) << AlgorithmName(a);
    ExpectUnsafeCandidate(*p.trellis, *r);
  }
}

TEST(SearchLimits, BruteForceRefusesTrellisesOverTwoToThe22Paths) {
  const auto modes = testing::PaperHorizontalModes();
  auto t = Trellis::Create(5, 11, 0, 0, testing::AbsDifferenceCost(modes), {});  // 5^10 > 2^22
  ASSERT_THAT(t, IsOk());
  const std::vector<ModeDynamics> dyn = DiscretizeModes(modes, 5.0, {});
  Gaussian own;
  const testing::SyntheticPc pc(1, 11, 1, std::vector<double>(11, 0.0));
  const SearchProblem problem{&*t, &own, &dyn, &pc};
  EXPECT_THAT(Search(problem, Algorithm::kBruteForce, {}),
              StatusIs(absl::StatusCode::kInvalidArgument, ::testing::HasSubstr("brute")));
  // The others handle it (nothing conflicts: the best path at depth 1).
  for (Algorithm a : {Algorithm::kSlva, Algorithm::kCslva, Algorithm::kBestFirst}) {
    auto r = Search(problem, a, {});
    ASSERT_THAT(r, IsOk());
    EXPECT_EQ(r->termination, Termination::kResolved);
    EXPECT_EQ(r->stats.search_depth, 1u);
    EXPECT_EQ(r->path, std::vector<int>(11, 0));
  }
}

TEST(SearchNames, AreTheWireNames) {
  EXPECT_STREQ(AlgorithmName(Algorithm::kBruteForce), "brute");
  EXPECT_STREQ(AlgorithmName(Algorithm::kSlva), "slva");
  EXPECT_STREQ(AlgorithmName(Algorithm::kCslva), "cslva");
  EXPECT_STREQ(AlgorithmName(Algorithm::kBestFirst), "best-first");
  EXPECT_STREQ(TerminationName(Termination::kNoConflict), "NO_CONFLICT");
  EXPECT_STREQ(TerminationName(Termination::kResolved), "RESOLVED");
  EXPECT_STREQ(TerminationName(Termination::kNoSafeManeuver), "NO_SAFE_MANEUVER");
  EXPECT_STREQ(TerminationName(Termination::kLimitReached), "LIMIT_REACHED");
}

TEST(SearchLimits, BruteForceHonoursAnExpiredDeadlineWhileListingPaths) {
  const auto modes = testing::PaperHorizontalModes();
  auto t = Trellis::Create(5, 10, 0, 0, testing::AbsDifferenceCost(modes), {});  // 5^9 paths
  ASSERT_THAT(t, IsOk());
  const std::vector<ModeDynamics> dyn = DiscretizeModes(modes, 5.0, {});
  Gaussian own;
  const testing::SyntheticPc pc(1, 10, 1, std::vector<double>(10, 0.0));
  const SearchProblem problem{&*t, &own, &dyn, &pc};
  SearchLimits limits;
  limits.deadline = absl::Now() - absl::Seconds(1);
  auto r = Search(problem, Algorithm::kBruteForce, limits);
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->termination, Termination::kLimitReached);
  EXPECT_EQ(r->stop_reason, StopReason::kDeadline);
  EXPECT_EQ(r->stats.paths_enumerated, 0u);
  EXPECT_FALSE(r->safe);
}

}  // namespace
}  // namespace cdr
