// Early stopping (PcEstimator::Evaluate's stop_above_pc) must never change an
// answer. Two independent checks:
//  - the estimators keep their side of the contract: a stopped evaluation has
//    the full evaluation's conflict decision and a pc that is a lower bound of
//    the full value, above stop_above_pc for a conflict (so a stopped
//    conflict still ranks above every entry the caller compares it with);
//  - the search keeps its side: with an adversarial estimator that stops as
//    early as the contract allows (the smallest legal pc), every algorithm
//    returns exactly what it returns when every evaluation gives the full value — termination, path,
//    cost, depth and PC checks — on random encounters, the no-safe-maneuver
//    ones (where the least-risk candidate ranks conflicts by pc) included.
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "core/motion/mode_dynamics.h"
#include "core/resolver/prepared_encounter.h"
#include "core/search/search.h"
#include "tests/core/search/search_oracle.h"
#include "tests/core/testing_encounters.h"
#include "tests/testing/status_matchers.h"

namespace cdr {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::kAllAlgorithms;

// Stops every conflict whose pc exceeds stop_above_pc as early as the contract
// allows: the pc returned is the smallest double above stop_above_pc, not the
// value. Non-conflicts and ranking/full-value requests are answered in full.
class EarliestStopPc final : public PcEstimator {
 public:
  explicit EarliestStopPc(const PcEstimator& inner) : inner_(inner) {}
  int num_intruders() const override { return inner_.num_intruders(); }
  int num_steps() const override { return inner_.num_steps(); }
  using PcEstimator::Evaluate;
  PcResult Evaluate(int intruder, int step, const OwnshipPosition& own,
                    double stop_above_pc) const override {
    PcResult r = inner_.Evaluate(intruder, step, own, kFullValue);
    if (stop_above_pc <= 1.0 && r.conflict && r.pc > stop_above_pc) {
      r.pc = std::nextafter(stop_above_pc, 2.0);
      r.exact = false;
      ++stopped;
    }
    return r;
  }
  mutable int stopped = 0;

 private:
  const PcEstimator& inner_;
};

// Never stops: every evaluation answered with the full value (the reference).
class FullValuePc final : public PcEstimator {
 public:
  explicit FullValuePc(const PcEstimator& inner) : inner_(inner) {}
  int num_intruders() const override { return inner_.num_intruders(); }
  int num_steps() const override { return inner_.num_steps(); }
  using PcEstimator::Evaluate;
  PcResult Evaluate(int intruder, int step, const OwnshipPosition& own, double) const override {
    return inner_.Evaluate(intruder, step, own, kFullValue);
  }

 private:
  const PcEstimator& inner_;
};

struct Case {
  Encounter encounter;
  ResolverOptions options;
  std::string where;
};

std::vector<Case> RandomCases(PcMethod method, int wanted, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Case> out;
  while (static_cast<int>(out.size()) < wanted) {
    testing::RandomEncounterInfo info;
    Case c{testing::RandomConflictEncounter(rng, &info), ResolverOptions{}, ""};
    c.options.pc_method = method;
    c.options.samples = 200;
    c.options.seed = out.size() * 104729 + 3;
    if (!PreparedEncounter::Create(c.encounter, c.options).ok()) continue;  // unreachable end
    c.where = "case " + std::to_string(out.size()) + " (" + info.kind + ")";
    out.push_back(std::move(c));
  }
  return out;
}

class EarlyStop : public ::testing::TestWithParam<PcMethod> {};

TEST_P(EarlyStop, StoppedEvaluationsKeepTheDecisionAndBoundTheValueFromBelow) {
  const PcMethod method = GetParam();
  int stopped = 0, conflicts = 0;
  for (const Case& c : RandomCases(method, method == PcMethod::kExact ? 12 : 30, 7001)) {
    SCOPED_TRACE(c.where);
    auto prepared = PreparedEncounter::Create(c.encounter, c.options);
    ASSERT_THAT(prepared, IsOk());
    const PcEstimator& pc = *prepared->problem().pc;
    // Along mode 0 and mode 1 held: near and far positions.
    for (int mode : {0, 1}) {
      std::vector<int> plan(c.encounter.horizon_steps, mode);
      Gaussian g = c.encounter.ownship.state;
      for (int n = 1; n <= c.encounter.horizon_steps; ++n) {
        g = Propagate(g, prepared->ownship_dynamics()[plan[n - 1]]);
        const OwnshipPosition own = OwnshipPositionOf(g);
        for (int b = 0; b < pc.num_intruders(); ++b) {
          const PcResult full = pc.Evaluate(b, n, own);
          conflicts += full.conflict;
          for (double stop : {0.0, 1e-4, 1e-3, 5e-3, 0.05, 0.5, 1.0}) {
            const PcResult r = pc.Evaluate(b, n, own, stop);
            EXPECT_EQ(r.conflict, full.conflict) << "step " << n << " stop " << stop;
            if (r.exact) continue;
            ++stopped;
            // A stopped conflict ranks above stop_above_pc; a stopped
            // non-conflict carries no value the search reads.
            if (full.conflict) EXPECT_GT(r.pc, stop) << "a stopped conflict must exceed it";
            // Either way a lower bound of the value: of the full value's upper end.
            const double high = full.upper_bound >= 0 ? full.upper_bound : full.pc;
            EXPECT_LE(r.pc, high * (1 + 1e-12) + 1e-300) << "step " << n << " stop " << stop;
          }
        }
      }
    }
  }
  EXPECT_GT(conflicts, 0);
  // The property is about stopped evaluations: make sure there were some.
  EXPECT_GT(stopped, 0);
}

TEST_P(EarlyStop, TheSearchAnswersTheSameWhenEveryConflictStopsAsEarlyAsAllowed) {
  const PcMethod method = GetParam();
  int no_safe = 0, stopped = 0;
  for (const Case& c : RandomCases(method, method == PcMethod::kExact ? 60 : 300, 7002)) {
    SCOPED_TRACE(c.where);
    auto prepared = PreparedEncounter::Create(c.encounter, c.options);
    ASSERT_THAT(prepared, IsOk());
    const SearchProblem base = prepared->problem();
    FullValuePc full(*base.pc);
    EarliestStopPc earliest(*base.pc);
    SearchProblem plain = base, stingy = base;
    plain.pc = &full;
    stingy.pc = &earliest;
    for (Algorithm a : kAllAlgorithms) {
      SCOPED_TRACE(AlgorithmName(a));
      SearchLimits limits;
      limits.max_pc_checks = 200'000;
      auto want = Search(plain, a, limits);
      auto got = Search(stingy, a, limits);
      ASSERT_THAT(want, IsOk());
      ASSERT_THAT(got, IsOk());
      EXPECT_EQ(got->termination, want->termination);
      EXPECT_EQ(got->path, want->path);
      EXPECT_EQ(got->cost, want->cost);
      EXPECT_EQ(got->safe, want->safe);
      EXPECT_EQ(got->stats.search_depth, want->stats.search_depth);
      EXPECT_EQ(got->stats.pc_checks, want->stats.pc_checks);
      no_safe += want->termination == Termination::kNoSafeManeuver;
    }
    stopped += earliest.stopped;
  }
  // The cases that rank conflicts by pc (least-risk candidate) must be there.
  EXPECT_GT(no_safe, 0);
  EXPECT_GT(stopped, 0);
}

INSTANTIATE_TEST_SUITE_P(Methods, EarlyStop,
                         ::testing::Values(PcMethod::kMonteCarlo, PcMethod::kExact),
                         [](const auto& info) {
                           return std::string(info.param == PcMethod::kExact ? "Exact"
                                                                             : "MonteCarlo");
                         });

}  // namespace
}  // namespace cdr
