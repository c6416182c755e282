// Maneuver options (core/search/maneuver_options.h) against brute force: for
// every first mode, the first path in (cost, lexicographic) order that starts
// with that mode and has no conflict in its full PC table — on random
// trellises with a synthetic PC and on random small encounters with the real
// Monte Carlo PC.
#include "core/search/maneuver_options.h"

#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/motion/mode_dynamics.h"
#include "core/resolver/prepared_encounter.h"
#include "core/trellis/trellis.h"
#include "tests/core/search/search_oracle.h"
#include "tests/core/testing_encounters.h"
#include "tests/testing/status_matchers.h"

namespace cdr {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::PathTable;
using ::cdr::testing::RankedPath;
using ::cdr::testing::TrellisSpec;

bool Conflicts(const PathTable& t) {
  for (const auto& row : t.conflict)
    for (bool c : row)
      if (c) return true;
  return false;
}

// Brute force: per first mode (in increasing order, only modes some path
// starts with), the first conflict-free path of `order`, or none.
struct BruteOption {
  int first_mode = 0;
  bool safe = false;
  RankedPath path;
};
template <typename ConflictFn>
std::vector<BruteOption> BruteOptions(const std::vector<RankedPath>& order, int modes,
                                      ConflictFn conflicts) {
  std::vector<BruteOption> out;
  for (int j = 0; j < modes; ++j) {
    BruteOption o;
    o.first_mode = j;
    bool any = false;
    for (const RankedPath& p : order) {
      if (p.modes[0] != j) continue;
      any = true;
      if (!conflicts(p.modes)) {
        o.safe = true;
        o.path = p;
        break;
      }
    }
    if (any) out.push_back(o);
  }
  return out;
}

void ExpectMatches(const ManeuverOptionsResult& got, const std::vector<BruteOption>& want,
                   const std::string& where) {
  ASSERT_EQ(got.options.size(), want.size()) << where;
  EXPECT_EQ(got.stop_reason, StopReason::kNone) << where;
  for (size_t k = 0; k < want.size(); ++k) {
    const FirstModeOption& g = got.options[k];
    EXPECT_EQ(g.first_mode, want[k].first_mode) << where;
    EXPECT_EQ(g.termination, want[k].safe ? Termination::kResolved : Termination::kNoSafeManeuver)
        << where << " first mode " << want[k].first_mode;
    if (want[k].safe) {
      EXPECT_EQ(g.path, want[k].path.modes) << where << " first mode " << want[k].first_mode;
      EXPECT_EQ(g.cost, want[k].path.cost) << where;
    } else {
      EXPECT_TRUE(g.path.empty()) << where;
      EXPECT_EQ(g.cost, kInfiniteCost) << where;
    }
  }
}

TEST(ManeuverOptions, MatchBruteForcePerFirstModeOnSyntheticPcFunctions) {
  std::mt19937_64 rng(4242);
  const std::vector<FlightMode> all_modes = {{"CV", 0, 0}, {"L1", 1, 0},  {"R1", -1, 0},
                                             {"L2", 2, 0}, {"R2", -2, 0}, {"C", 0.5, 10}};
  int tested = 0, mixed = 0;
  for (int instance = 0; instance < 400; ++instance) {
    TrellisSpec t;
    t.modes = std::uniform_int_distribution<int>(1, 6)(rng);
    t.horizon = std::uniform_int_distribution<int>(1, 6)(rng);
    t.start = std::uniform_int_distribution<int>(0, t.modes - 1)(rng);
    t.end = std::uniform_int_distribution<int>(0, t.modes - 1)(rng);
    for (int k = 0; k < t.modes * t.modes; ++k)
      t.cost.push_back(std::uniform_int_distribution<int>(0, 4)(rng));
    if (instance % 3 == 0)
      for (int k = 0; k < t.modes * t.modes; ++k) t.allowed.push_back(rng() % 4 != 0);
    auto trellis = Trellis::Create(t.modes, t.horizon, t.start, t.end, t.cost, t.allowed);
    if (!trellis.ok()) continue;
    ++tested;
    const std::vector<RankedPath> order = testing::BruteForceOrder(t);
    const std::vector<FlightMode> modes(all_modes.begin(), all_modes.begin() + t.modes);
    const std::vector<ModeDynamics> dyn = DiscretizeModes(modes, 5.0, {0.5, 0.2});
    Gaussian own;
    own.mean = testing::StateVector(0, 200, 0, 0, 3000);
    own.covariance = testing::DiagonalCovariance(50, 1, 5);
    const int intruders = std::uniform_int_distribution<int>(1, 3)(rng);
    const double rate = std::vector<double>{0.05, 0.15, 0.3, 0.5}[instance % 4];
    const testing::SyntheticPc pc(intruders, t.horizon, rng(),
                                  std::vector<double>(t.horizon, rate));
    const SearchProblem problem{&*trellis, &own, &dyn, &pc};
    const auto want = BruteOptions(order, t.modes, [&](const std::vector<int>& p) {
      return Conflicts(testing::TableOf(pc, own, dyn, p));
    });
    const std::string where = "instance " + std::to_string(instance);
    const ManeuverOptionsResult got = SearchManeuverOptions(problem, {});
    ExpectMatches(got, want, where);

    // The shared search makes exactly the checks of the searches restricted
    // to each first mode (each (prefix, intruder) once, up to its answer).
    uint64_t restricted_checks = 0;
    int safe = 0;
    for (const BruteOption& o : want) {
      std::vector<RankedPath> sub;
      for (const RankedPath& p : order)
        if (p.modes[0] == o.first_mode) sub.push_back(p);
      restricted_checks +=
          testing::RunOracle(sub, intruders, [&](const std::vector<int>& p) {
            return testing::TableOf(pc, own, dyn, p);
          }).distinct_checks;
      safe += o.safe;
    }
    EXPECT_EQ(got.stats.pc_checks, restricted_checks) << where;
    mixed += safe > 0 && safe < static_cast<int>(want.size());

    // The cheapest option is best-first's answer.
    auto best = Search(problem, Algorithm::kBestFirst, {});
    ASSERT_THAT(best, IsOk());
    const FirstModeOption* cheapest = nullptr;
    for (const FirstModeOption& o : got.options)
      if (o.termination == Termination::kResolved &&
          (cheapest == nullptr || o.cost < cheapest->cost))
        cheapest = &o;
    EXPECT_EQ(cheapest != nullptr, best->termination == Termination::kResolved) << where;
    if (cheapest != nullptr) {
      EXPECT_EQ(cheapest->path, best->path) << where;
    }
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_GE(tested, 200);
  EXPECT_GE(mixed, 50);  // instances where some first modes are safe and some are not
}

TEST(ManeuverOptions, MatchBruteForceOnRandomEncountersWithMonteCarloPc) {
  std::mt19937_64 rng(99);
  int mixed = 0;
  for (int instance = 0; instance < 40; ++instance) {
    testing::RandomEncounterInfo info;
    const Encounter e = testing::RandomConflictEncounter(rng, &info);
    ResolverOptions o;
    o.samples = 200;
    o.seed = instance;
    auto prepared = PreparedEncounter::Create(e, o);
    ASSERT_THAT(prepared, IsOk());
    const TrellisSpec spec = testing::SpecOf(e);
    const auto want =
        BruteOptions(testing::BruteForceOrder(spec), spec.modes, [&](const std::vector<int>& p) {
          auto eval = prepared->Evaluate(p);
          return !eval.ok() || eval->pc.conflict;
        });
    const std::string where = "instance " + std::to_string(instance) + " (" + info.kind + ")";
    const ManeuverOptionsResult got = SearchManeuverOptions(prepared->problem(), {});
    ExpectMatches(got, want, where);
    int safe = 0;
    for (const BruteOption& b : want) safe += b.safe;
    mixed += safe > 0 && safe < static_cast<int>(want.size());
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_GE(mixed, 5);
}

TEST(ManeuverOptions, APcCheckLimitLeavesUnsettledModesLimitReachedAndIsDeterministic) {
  Encounter e = testing::BasicEncounter(6);
  auto prepared = PreparedEncounter::Create(e, ResolverOptions{});
  ASSERT_THAT(prepared, IsOk());
  const ManeuverOptionsResult full = SearchManeuverOptions(prepared->problem(), {});
  ASSERT_EQ(full.options.size(), 5u);
  SearchLimits limits;
  limits.max_pc_checks = full.stats.pc_checks / 2;
  const ManeuverOptionsResult a = SearchManeuverOptions(prepared->problem(), limits);
  const ManeuverOptionsResult b = SearchManeuverOptions(prepared->problem(), limits);
  EXPECT_EQ(a.stop_reason, StopReason::kPcChecks);
  int limited = 0;
  for (size_t k = 0; k < a.options.size(); ++k) {
    EXPECT_EQ(a.options[k].termination, b.options[k].termination);
    EXPECT_EQ(a.options[k].path, b.options[k].path);
    if (a.options[k].termination == Termination::kLimitReached) {
      ++limited;
      EXPECT_TRUE(a.options[k].path.empty());
    } else {  // settled before the stop: the same answer as without a limit
      EXPECT_EQ(a.options[k].termination, full.options[k].termination);
      EXPECT_EQ(a.options[k].path, full.options[k].path);
    }
  }
  EXPECT_GE(limited, 1);
}

}  // namespace
}  // namespace cdr
