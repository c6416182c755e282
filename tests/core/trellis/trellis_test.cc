// The trellis (paper §III-B): reachability, backward cost-to-go, cheapest
// completions, path counts and ranks, all against brute-force enumeration.
#include "core/trellis/trellis.h"

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "core/trellis/path_count.h"
#include "tests/core/testing_encounters.h"
#include "tests/core/trellis/trellis_random.h"
#include "tests/testing/status_matchers.h"

namespace cdr {
namespace {

using ::cdr::testing::BruteForceOrder;
using ::cdr::testing::IsOk;
using ::cdr::testing::RankedPath;
using ::cdr::testing::StatusIs;
using ::cdr::testing::TrellisSpec;
using ::testing::HasSubstr;

// Minimum cost from (step, mode) to the end mode at step N over every suffix,
// by enumeration; kNoPath when none.
int64_t BruteCostToGo(const TrellisSpec& t, int step, int mode) {
  if (step == t.horizon) return mode == t.end ? 0 : testing::kNoPath;
  const int len = t.horizon - step;
  int64_t best = testing::kNoPath;
  std::vector<int> suffix(len);
  uint64_t total = 1;
  for (int i = 0; i < len; ++i) total *= t.modes;
  for (uint64_t code = 0; code < total; ++code) {
    uint64_t c = code;
    for (int i = len - 1; i >= 0; --i) {
      suffix[i] = static_cast<int>(c % t.modes);
      c /= t.modes;
    }
    if (suffix.back() != t.end) continue;
    int64_t cost = 0;
    int prev = mode;
    bool ok = true;
    for (int m : suffix) {
      if (!testing::Allowed(t, prev, m)) { ok = false; break; }
      cost += testing::MicroUnits(t.cost[prev * t.modes + m]);
      prev = m;
    }
    if (ok) best = std::min(best, cost);
  }
  return best;
}

TEST(Trellis, RejectsAnUnreachableEndModeExactlyWhenNoPathExists) {
  std::mt19937_64 rng(1001);
  int rejected = 0, accepted = 0;
  for (int instance = 0; instance < 400; ++instance) {
    const TrellisSpec t = testing::RandomTrellisSpec(rng);
    const std::vector<RankedPath> brute = BruteForceOrder(t);
    auto trellis = testing::Build(t);
    if (brute.empty()) {
      EXPECT_THAT(trellis, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("end_mode")))
          << "instance " << instance;
      ++rejected;
    } else {
      EXPECT_THAT(trellis, IsOk()) << "instance " << instance;
      ++accepted;
    }
  }
  EXPECT_GE(rejected, 30);
  EXPECT_GE(accepted, 200);
}

TEST(Trellis, CostToGoBestPathAndPathCostMatchBruteForce) {
  std::mt19937_64 rng(1002);
  int tested = 0;
  for (int instance = 0; instance < 200; ++instance) {
    const TrellisSpec t = testing::RandomTrellisSpec(rng);
    auto trellis = testing::Build(t);
    if (!trellis.ok()) continue;
    ++tested;
    const std::vector<RankedPath> brute = BruteForceOrder(t);
    ASSERT_FALSE(brute.empty());
    for (int n = 0; n <= t.horizon; ++n)
      for (int i = 0; i < t.modes; ++i) {
        const int64_t want = BruteCostToGo(t, n, i);
        const Cost got = trellis->CostToGo(n, i);
        if (want == testing::kNoPath) EXPECT_GE(got, kInfiniteCost) << instance << ": step " << n << " mode " << i;
        else EXPECT_EQ(got, want) << instance << ": step " << n << " mode " << i;
      }
    EXPECT_EQ(trellis->BestPath(), brute.front().modes) << "instance " << instance;
    for (const RankedPath& p : brute) ASSERT_EQ(trellis->PathCost(p.modes), p.cost);
    // Not paths: wrong end mode, wrong length, a forbidden transition.
    std::vector<int> wrong_end = brute.front().modes;
    if (t.modes > 1) {
      wrong_end.back() = (t.end + 1) % t.modes;
      EXPECT_GE(trellis->PathCost(wrong_end), kInfiniteCost);
    }
    std::vector<int> longer = brute.front().modes;
    longer.push_back(t.end);
    EXPECT_GE(trellis->PathCost(longer), kInfiniteCost);
  }
  EXPECT_GE(tested, 100);
}

TEST(Trellis, CheapestCompletionIsTheFirstPathWithThatPrefixInSearchOrder) {
  std::mt19937_64 rng(1003);
  int tested = 0, empty_seen = 0;
  for (int instance = 0; instance < 200; ++instance) {
    const TrellisSpec t = testing::RandomTrellisSpec(rng);
    auto trellis = testing::Build(t);
    if (!trellis.ok()) continue;
    ++tested;
    const std::vector<RankedPath> brute = BruteForceOrder(t);
    // The first path (in search order) through each prefix of finite cost.
    std::map<std::vector<int>, std::vector<int>> first;
    for (const RankedPath& p : brute)
      for (int d = 0; d < t.horizon; ++d) first.emplace(std::vector<int>(p.modes.begin(), p.modes.begin() + d), p.modes);
    // Every prefix of finite cost (reachable or not), up to length N - 1.
    std::vector<std::vector<int>> frontier = {{}};
    for (int d = 0; d < t.horizon; ++d) {
      std::vector<std::vector<int>> next;
      for (const std::vector<int>& prefix : frontier) {
        const auto it = first.find(prefix);
        const std::vector<int> got = trellis->CheapestCompletion(prefix);
        if (it == first.end()) {
          EXPECT_TRUE(got.empty()) << "instance " << instance << ": a prefix with no completion";
          ++empty_seen;
        } else {
          EXPECT_EQ(got, it->second) << "instance " << instance << ", prefix length " << d;
        }
        if (d + 1 < t.horizon) {
          const int prev = prefix.empty() ? t.start : prefix.back();
          for (int j = 0; j < t.modes; ++j) {
            if (!testing::Allowed(t, prev, j)) continue;
            std::vector<int> longer = prefix;
            longer.push_back(j);
            next.push_back(longer);
          }
        }
      }
      frontier = std::move(next);
    }
  }
  EXPECT_GE(tested, 100);
  EXPECT_GE(empty_seen, 20);
}

TEST(PathCount, CountPathsAndRankOfMatchBruteForce) {
  std::mt19937_64 rng(1004);
  int tested = 0, ranked = 0;
  for (int instance = 0; instance < 150; ++instance) {
    const TrellisSpec t = testing::RandomTrellisSpec(rng);
    auto trellis = testing::Build(t);
    if (!trellis.ok()) continue;
    ++tested;
    const std::vector<RankedPath> brute = BruteForceOrder(t);
    EXPECT_EQ(CountPaths(*trellis), brute.size()) << "instance " << instance;
    // Every path when there are few, else every 7th plus the last.
    const size_t stride = brute.size() <= 3000 ? 1 : 7;
    for (size_t k = 0; k < brute.size(); k += stride) {
      ASSERT_EQ(RankOf(*trellis, brute[k].modes), k + 1) << "instance " << instance << " path " << k;
      ++ranked;
    }
    EXPECT_EQ(RankOf(*trellis, brute.back().modes), brute.size());
  }
  EXPECT_GE(tested, 80);
  EXPECT_GE(ranked, 10000);
}

TEST(PathCount, PaperTrellisHasTheSpecifiedSizeAndRanks) {
  // docs/design.md#search-order: the full 5-mode, N = 10 trellis with c = |dw| has 5^9 paths;
  // 1 of cost 0, 90 of cost 2, 2070 of cost 4, 16524 of cost 6, 70050 of cost 8.
  const auto modes = testing::PaperHorizontalModes();
  auto t = Trellis::Create(5, 10, 0, 0, testing::AbsDifferenceCost(modes), {});
  ASSERT_THAT(t, IsOk());
  EXPECT_EQ(CountPaths(*t), 1953125u);
  EXPECT_EQ(RankOf(*t, std::vector<int>(10, 0)), 1u);
  // The first path of cost 2 in lexicographic order: (0,...,0,1,0).
  std::vector<int> p(10, 0);
  p[8] = 1;
  EXPECT_EQ(RankOf(*t, p), 2u);
  // Derived by hand: the cost-2 paths are the 90 single blocks of +-1 deg/s,
  // the lexicographically last is all R1; the cost-4 class (2070 paths) ends
  // with all R2; the first cost-6 path is (0 x7, L1, R2, 0): 1 + 3 + 2.
  EXPECT_EQ(RankOf(*t, std::vector<int>{2, 2, 2, 2, 2, 2, 2, 2, 2, 0}), 1u + 90u);
  EXPECT_EQ(RankOf(*t, std::vector<int>{4, 4, 4, 4, 4, 4, 4, 4, 4, 0}), 1u + 90u + 2070u);
  EXPECT_EQ(RankOf(*t, std::vector<int>{0, 0, 0, 0, 0, 0, 0, 1, 4, 0}), 1u + 90u + 2070u + 1u);
  // Paths are counted by the mask too: forbid left <-> right (Fig. 1).
  auto masked = Trellis::Create(5, 3, 0, 0, testing::AbsDifferenceCost(modes),
                                testing::NoDirectReversalMask(modes));
  ASSERT_THAT(masked, IsOk());
  // m_1, m_2 free with m_1 -> m_2 allowed: 25 pairs minus 8 left/right pairs.
  EXPECT_EQ(CountPaths(*masked), 17u);
}

TEST(Trellis, CostsAreExactIntegersSoDecimalTiesAreTies) {
  // Two routes that tie in exact arithmetic but not in binary floating point:
  // 0 -> 1 -> 0 costs 0.1 + 0.2, 0 -> 2 -> 0 costs 0.3 + 0.0.
  const std::vector<double> cost = {0.0, 0.1, 0.3,  //
                                    0.2, 0.0, 9.0,  //
                                    0.0, 9.0, 0.0};
  ASSERT_NE(0.1 + 0.2, 0.3 + 0.0);  // the premise
  auto t = Trellis::Create(3, 2, 0, 0, cost, {});
  ASSERT_THAT(t, IsOk());
  EXPECT_EQ(t->PathCost(std::vector<int>{1, 0}), t->PathCost(std::vector<int>{2, 0}));
  EXPECT_EQ(t->PathCost(std::vector<int>{1, 0}), ToCost(0.3));
  EXPECT_EQ(RankOf(*t, std::vector<int>{1, 0}), 2u);  // (0, 0) first, then lexicographic
  EXPECT_EQ(RankOf(*t, std::vector<int>{2, 0}), 3u);
  EXPECT_EQ(ToCost(2.5), 2'500'000);
  EXPECT_EQ(FromCost(ToCost(1.25)), 1.25);
}

TEST(Trellis, CreateRejectsMalformedInput) {
  const std::vector<double> c4(4, 1.0);
  EXPECT_THAT(Trellis::Create(0, 3, 0, 0, {}, {}), StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(Trellis::Create(2, 0, 0, 0, c4, {}), StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(Trellis::Create(2, 3, 0, 0, std::vector<double>(3, 1.0), {}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("transition_cost")));
  EXPECT_THAT(Trellis::Create(2, 3, 0, 0, c4, std::vector<bool>(3, true)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("allowed_transitions")));
  EXPECT_THAT(Trellis::Create(2, 3, 2, 0, c4, {}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("start_mode")));
  EXPECT_THAT(Trellis::Create(2, 3, 0, -1, c4, {}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("end_mode")));
  EXPECT_THAT(Trellis::Create(2, 3, 0, 0, {1.0, -1.0, 0.0, 0.0}, {}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       ::testing::AllOf(HasSubstr("transition_cost"), HasSubstr("[1]"))));
  EXPECT_THAT(Trellis::Create(2, 3, 0, 0, {1.0, 0.0, std::nan(""), 0.0}, {}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       ::testing::AllOf(HasSubstr("transition_cost"), HasSubstr("[2]"))));
  // 31 modes need 5 bits per step: 25 steps fit in 128 bits, 26 do not.
  const std::vector<double> c31(31 * 31, 1.0);
  EXPECT_THAT(Trellis::Create(31, 25, 0, 0, c31, {}), IsOk());
  EXPECT_THAT(Trellis::Create(31, 26, 0, 0, c31, {}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("horizon_steps")));
  // Unreachable: mode 1 can be entered from nowhere.
  EXPECT_THAT(Trellis::Create(2, 3, 0, 1, c4, {true, false, true, true}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("end_mode")));
}

}  // namespace
}  // namespace cdr
