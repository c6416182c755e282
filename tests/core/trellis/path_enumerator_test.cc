// The list Viterbi enumerator (docs/design.md#enumeration): every finite path exactly once, in
// (cost, lexicographic) order, with its split step; checked against
// brute-force enumeration and the cost-class counts of docs/design.md#search-order.
#include "core/trellis/path_enumerator.h"

#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/trellis/path_count.h"
#include "core/trellis/prefix_search.h"
#include "tests/core/testing_encounters.h"
#include "tests/core/trellis/trellis_random.h"
#include "tests/testing/status_matchers.h"

namespace cdr {
namespace {

using ::cdr::testing::BruteForceOrder;
using ::cdr::testing::IsOk;
using ::cdr::testing::RankedPath;
using ::cdr::testing::TrellisSpec;

TEST(PathEnumerator, ListsEveryFinitePathOnceInBruteForceOrderWithItsSplitStep) {
  std::mt19937_64 rng(2001);
  int tested = 0, masked = 0, listed_total = 0;
  for (int instance = 0; instance < 250; ++instance) {
    const TrellisSpec t = testing::RandomTrellisSpec(rng);
    auto trellis = testing::Build(t);
    if (!trellis.ok()) continue;  // unreachable end mode (tested in trellis_test)
    ++tested;
    masked += !t.allowed.empty();
    const std::vector<RankedPath> brute = BruteForceOrder(t);
    PathEnumerator e(*trellis);
    // Prefixes of the paths listed so far, for the longest common prefix.
    std::set<std::vector<int>> prefixes;
    size_t k = 0;
    while (auto listed = e.Next()) {
      ASSERT_LT(k, brute.size()) << "instance " << instance << ": more paths than exist";
      const std::vector<int> modes = e.tree().ModesOf(listed->leaf);
      ASSERT_EQ(modes, brute[k].modes) << "instance " << instance << ", path " << k + 1;
      ASSERT_EQ(listed->cost, brute[k].cost) << "instance " << instance << ", path " << k + 1;
      ASSERT_TRUE(e.tree().IsComplete(listed->leaf));
      int lcp = 0;
      while (lcp < t.horizon && prefixes.count(std::vector<int>(modes.begin(), modes.begin() + lcp + 1))) ++lcp;
      ASSERT_EQ(listed->split_step, lcp + 1) << "instance " << instance << ", path " << k + 1;
      for (int d = 1; d <= t.horizon; ++d) prefixes.insert(std::vector<int>(modes.begin(), modes.begin() + d));
      ++k;
    }
    EXPECT_EQ(k, brute.size()) << "instance " << instance << ": paths missing";
    EXPECT_FALSE(e.Next().has_value()) << "exhausted stays exhausted";
    listed_total += static_cast<int>(k);
  }
  EXPECT_GE(tested, 100);
  EXPECT_GE(masked, 30);
  EXPECT_GE(listed_total, 20000);
}

TEST(PathEnumerator, SplitStepAgreesWithPairwiseLongestCommonPrefix) {
  // A second, quadratic oracle on small instances: 1 + max over earlier paths
  // of the common prefix length.
  std::mt19937_64 rng(2002);
  int tested = 0;
  for (int instance = 0; instance < 120; ++instance) {
    TrellisSpec t = testing::RandomTrellisSpec(rng);
    auto trellis = testing::Build(t);
    if (!trellis.ok()) continue;
    const std::vector<RankedPath> brute = BruteForceOrder(t);
    if (brute.size() > 600) continue;
    ++tested;
    PathEnumerator e(*trellis);
    for (size_t k = 0; k < brute.size(); ++k) {
      const auto listed = e.Next();
      ASSERT_TRUE(listed.has_value());
      int best = 0;
      for (size_t j = 0; j < k; ++j) best = std::max(best, testing::CommonPrefix(brute[k].modes, brute[j].modes));
      ASSERT_EQ(listed->split_step, best + 1) << "instance " << instance << ", path " << k + 1;
    }
  }
  EXPECT_GE(tested, 50);
}

TEST(PathEnumerator, PaperTrellisCostClassesHaveTheSpecifiedSizes) {
  // docs/design.md#search-order: 2070 paths cost 4, 16524 cost 6, 70050 cost 8 on the full 5-mode
  // N = 10 trellis (and 1 of cost 0, 90 of cost 2).
  const auto modes = testing::PaperHorizontalModes();
  auto t = Trellis::Create(5, 10, 0, 0, testing::AbsDifferenceCost(modes), {});
  ASSERT_THAT(t, IsOk());
  PathEnumerator e(*t);
  std::map<Cost, uint64_t> classes;
  std::vector<int> previous;
  Cost previous_cost = -1;
  uint64_t listed = 0;
  while (auto p = e.Next()) {
    if (p->cost > ToCost(8)) break;
    std::vector<int> m = e.tree().ModesOf(p->leaf);
    ++listed;
    ASSERT_TRUE(p->cost > previous_cost || (p->cost == previous_cost && m > previous))
        << "out of order at path " << listed;
    if (listed % 997 == 0) {
      ASSERT_EQ(RankOf(*t, m), listed);
    }
    previous = std::move(m);
    previous_cost = p->cost;
    ++classes[p->cost];
  }
  EXPECT_EQ(classes[ToCost(0)], 1u);
  EXPECT_EQ(classes[ToCost(2)], 90u);
  EXPECT_EQ(classes[ToCost(4)], 2070u);
  EXPECT_EQ(classes[ToCost(6)], 16524u);
  EXPECT_EQ(classes[ToCost(8)], 70050u);
  EXPECT_EQ(classes.size(), 5u) << "costs are even";
}

TEST(PrefixSearch, PopsNodesInNonDecreasingCostThenKeyOrderWithExactEstimates) {
  std::mt19937_64 rng(2003);
  for (int instance = 0; instance < 60; ++instance) {
    const TrellisSpec t = testing::RandomTrellisSpec(rng);
    auto trellis = testing::Build(t);
    if (!trellis.ok()) continue;
    const std::vector<RankedPath> brute = BruteForceOrder(t);
    PrefixSearch s(*trellis);
    std::optional<PrefixSearch::Popped> last;
    size_t popped = 0;
    while (auto p = s.Pop()) {
      ++popped;
      if (last) {
        ASSERT_TRUE(p->f > last->f || (p->f == last->f && p->key > last->key)) << "instance " << instance;
      }
      // f is the cost of the cheapest completion of the prefix.
      const std::vector<int> prefix = s.ModesOf(p->node);
      const std::vector<int> completion = trellis->CheapestCompletion(prefix);
      ASSERT_FALSE(completion.empty()) << "a prefix that cannot finish was created";
      ASSERT_EQ(p->f, trellis->PathCost(completion));
      last = p;
      s.Expand(*p);
    }
    // Full expansion: every prefix of every finite path, plus the root.
    std::set<std::vector<int>> prefixes;
    for (const RankedPath& r : brute)
      for (int d = 1; d <= t.horizon; ++d) prefixes.insert(std::vector<int>(r.modes.begin(), r.modes.begin() + d));
    EXPECT_EQ(popped, prefixes.size() + 1) << "instance " << instance;
    EXPECT_EQ(s.num_nodes(), prefixes.size() + 1);
    EXPECT_EQ(s.frontier_size(), 0u);
  }
}

}  // namespace
}  // namespace cdr
