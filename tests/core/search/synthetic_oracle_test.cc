// Search equivalence on random trellises with a synthetic, prefix-dependent
// PC function (search_oracle.h): many more feasibility patterns than real
// encounters give, quantised PCs for the least-risk tie-breaks, and exact
// PC-check counts.
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/motion/mode_dynamics.h"
#include "core/search/search.h"
#include "core/trellis/path_count.h"
#include "core/trellis/trellis.h"
#include "tests/core/search/search_oracle.h"
#include "tests/core/testing_encounters.h"
#include "tests/testing/status_matchers.h"

namespace cdr {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::kAllAlgorithms;
using ::cdr::testing::OracleAnswer;
using ::cdr::testing::RankedPath;
using ::cdr::testing::TrellisSpec;

TEST(SearchEquivalence, AllAlgorithmsAgreeWithTheOracleOnSyntheticPcFunctions) {
  std::mt19937_64 rng(777);
  int tested = 0, resolved = 0, no_safe = 0, deep = 0;
  const std::vector<FlightMode> all_modes = {{"CV", 0, 0},   {"L1", 1, 0},  {"R1", -1, 0},
                                             {"L2", 2, 0},   {"R2", -2, 0}, {"C", 0.5, 10}};
  for (int instance = 0; instance < 600; ++instance) {
    TrellisSpec t;
    t.modes = std::uniform_int_distribution<int>(1, 5)(rng);
    t.horizon = std::uniform_int_distribution<int>(1, 7)(rng);
    t.start = std::uniform_int_distribution<int>(0, t.modes - 1)(rng);
    t.end = std::uniform_int_distribution<int>(0, t.modes - 1)(rng);
    for (int k = 0; k < t.modes * t.modes; ++k) t.cost.push_back(std::uniform_int_distribution<int>(0, 4)(rng));
    if (instance % 3 == 0)
      for (int k = 0; k < t.modes * t.modes; ++k) t.allowed.push_back(rng() % 4 != 0);
    auto trellis = Trellis::Create(t.modes, t.horizon, t.start, t.end, t.cost, t.allowed);
    const std::vector<RankedPath> order = testing::BruteForceOrder(t);
    if (!trellis.ok()) {
      EXPECT_TRUE(order.empty());
      continue;
    }
    ++tested;
    const std::vector<FlightMode> modes(all_modes.begin(), all_modes.begin() + t.modes);
    const std::vector<ModeDynamics> dyn = DiscretizeModes(modes, 5.0, {0.5, 0.2});
    Gaussian own;
    own.mean = testing::StateVector(0, 200, 0, 0, 3000);
    own.covariance = testing::DiagonalCovariance(50, 1, 5);
    const int intruders = std::uniform_int_distribution<int>(1, 3)(rng);
    // Conflict rates: low to high, sometimes rising with the step.
    const double base = std::vector<double>{0.02, 0.08, 0.2, 0.4, 0.7}[instance % 5];
    std::vector<double> rate;
    for (int n = 1; n <= t.horizon; ++n) rate.push_back(instance % 2 ? base : base * n / t.horizon);
    const testing::SyntheticPc pc(intruders, t.horizon, rng(), rate);
    const SearchProblem problem{&*trellis, &own, &dyn, &pc};

    const OracleAnswer want = testing::RunOracle(order, intruders, [&](const std::vector<int>& p) {
      return testing::TableOf(pc, own, dyn, p);
    });
    const std::string where = "instance " + std::to_string(instance);
    std::vector<SearchResult> got;
    for (Algorithm a : kAllAlgorithms) {
      auto r = Search(problem, a, {});
      ASSERT_THAT(r, IsOk());
      got.push_back(*r);
    }
    for (size_t i = 0; i < got.size(); ++i) {
      const char* name = AlgorithmName(kAllAlgorithms[i]);
      EXPECT_EQ(got[i].termination, want.resolved ? Termination::kResolved : Termination::kNoSafeManeuver)
          << where << " " << name;
      EXPECT_EQ(got[i].path, want.path) << where << " " << name;
      EXPECT_EQ(got[i].cost, want.cost) << where << " " << name;
      EXPECT_EQ(got[i].safe, want.resolved) << where << " " << name;
      EXPECT_EQ(got[i].stats.search_depth, want.depth) << where << " " << name;
    }
    EXPECT_EQ(got[0].stats.pc_checks, want.full_checks) << where;
    EXPECT_EQ(got[1].stats.pc_checks, want.full_checks) << where;
    EXPECT_EQ(got[2].stats.pc_checks, want.distinct_checks) << where;
    EXPECT_EQ(got[3].stats.pc_checks, want.distinct_checks) << where;
    EXPECT_EQ(got[2].stats.paths_rejected_without_pc, want.rejected_without_pc) << where;
    if (want.resolved) {
      ++resolved;
      deep += want.depth > 20;
    } else {
      ++no_safe;
    }
    if (::testing::Test::HasFailure()) break;
  }
  std::printf("synthetic: %d trellises, %d RESOLVED (%d deeper than 20), %d NO_SAFE_MANEUVER\n", tested,
              resolved, deep, no_safe);
  EXPECT_GE(tested, 300);
  EXPECT_GE(resolved, 100);
  EXPECT_GE(no_safe, 50);
  EXPECT_GE(deep, 20);
}

}  // namespace
}  // namespace cdr
