// The reduced closed loop of docs/validation.md: 200 runs per paper scenario, fixed
// seed, truth-based estimates, resolution on and off on the same runs; the
// closed loop (docs/design.md#closed-loop) and the paper's own experiment (no re-planning).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "api/convert.h"
#include "api/json.h"
#include "core/simulation/batch.h"
#include "tests/testing/status_matchers.h"

namespace cdr::simulation {
namespace {

using ::cdr::testing::IsOk;

constexpr int kRuns = 200;
constexpr uint64_t kSeed = 2026;

struct Case {
  const char* stem;
  // Largest accepted LoS-with / LoS-without ratio on these paired runs, for
  // the closed loop (replanning every step) and for the paper's
  // experiment (the first resolved plan flown over its horizon), with the
  // truth flying exactly the model (q x 1). Measured at this seed (truth
  // estimates, 200 runs; without resolution H1:1 174, H1:2 170, H2:1 131,
  // H2:2 143, V:1 200, V:2 200 LoS): closed loop H1:1 6, H1:2 6, H2:1 0,
  // H2:2 2, V:1 0, V:2 0; paper experiment 1, 0, 0, 0, 0, 0. The horizontal
  // scenarios are not at the paper's zero (docs/validation.md):
  // the intruders' q = 5 m/s^2 random walk (25 m/s of velocity per step) is
  // as agile as a 2 deg/s ownship, and R = 1000 resolutions sit at the edge
  // of delta.
  double max_risk_ratio_closed_loop;
  double max_risk_ratio_paper_experiment;
  // The vertical scenarios (q = 1 m/s^2) keep separation in every run even
  // with the truth at the model's full q: asserted as zero.
  bool zero_at_full_noise;
};

class PaperClosedLoop : public ::testing::TestWithParam<Case> {};

absl::StatusOr<std::pair<Encounter, ResolverOptions>> Load(const std::string& stem) {
  const char* root = std::getenv("CDR_SOURCE_DIR");
  std::ifstream in(std::string(root ? root : ".") + "/clients/scenarios/paper/" + stem + ".json");
  std::stringstream text;
  text << in.rdbuf();
  auto request = api::ParseResolveRequestJson(text.str());
  if (!request.ok()) return request.status();
  auto encounter = api::EncounterFromProto(request->encounter());
  if (!encounter.ok()) return encounter.status();
  auto options = api::OptionsFromProto(request->options(), ResolverOptions{});
  if (!options.ok()) return options.status();
  return std::make_pair(*encounter, *options);
}

struct OnOff {
  RunSummary with, without;
};

OnOff RunPaired(const std::string& stem, bool replan, double truth_noise_scale = 1.0) {
  OnOff out;
  auto scenario = Load(stem);
  EXPECT_THAT(scenario, IsOk());
  if (!scenario.ok()) return out;
  ClosedLoopOptions o;
  o.seed = kSeed;
  o.replan = replan;
  o.truth_process_noise_scale = truth_noise_scale;
  o.resolver = scenario->second;
  o.resolver.limits.max_pc_checks = 20000;  // cdr-sim's default
  // The paper's test, cdr-sim's default (the request files leave the method to
  // the wire default, EXACT), as the counts above were measured.
  o.resolver.pc_method = PcMethod::kMonteCarlo;
  auto on = SimulateRuns(scenario->first, o, kRuns, 2);
  o.resolution = ResolutionMode::kOff;
  auto off = SimulateRuns(scenario->first, o, kRuns, 2);
  EXPECT_THAT(on, IsOk());
  EXPECT_THAT(off, IsOk());
  if (!on.ok() || !off.ok()) return out;
  out.with = Summarise(*on);
  out.without = Summarise(*off);
  std::printf("%s (%s, truth q x %g): LoS %d with resolution, %d without (of %d); min %.3f vs %.3f\n",
              stem.c_str(), replan ? "closed loop" : "paper experiment", truth_noise_scale,
              out.with.losses_of_separation, out.without.losses_of_separation, kRuns,
              out.with.min_separation, out.without.min_separation);
  return out;
}

void ExpectResolutionCutsLosses(const OnOff& r, double max_ratio) {
  // The nominal plans conflict: without resolution separation is lost.
  EXPECT_GT(r.without.losses_of_separation, 0);
  EXPECT_GT(r.with.runs_alerted, 0);
  // Resolution lowers the risk (it can fail: a resolver that does nothing
  // useful gives equal counts on these paired runs).
  EXPECT_LT(r.with.losses_of_separation, r.without.losses_of_separation);
  EXPECT_LE(r.with.losses_of_separation, max_ratio * r.without.losses_of_separation);
}

TEST_P(PaperClosedLoop, ResolutionCutsLossesOfSeparation) {
  const OnOff r = RunPaired(GetParam().stem, true);
  ExpectResolutionCutsLosses(r, GetParam().max_risk_ratio_closed_loop);
  if (GetParam().zero_at_full_noise) EXPECT_EQ(r.with.losses_of_separation, 0);
}

TEST_P(PaperClosedLoop, PaperExperimentResolvedTrajectoriesRarelyLoseSeparation) {
  ExpectResolutionCutsLosses(RunPaired(GetParam().stem, false),
                             GetParam().max_risk_ratio_paper_experiment);
}

// The model's q covering more than the truth does (a tracker's usual tuning):
// the intruders' true process noise at half their model's. Then the closed
// loop (docs/design.md#closed-loop) keeps separation in every run of every paper scenario
// (measured: 0 of 200 each, min ||Lambda rho|| 1.11-1.78; without resolution
// 173-200 of 200).
TEST_P(PaperClosedLoop, NoLossOfSeparationWhenTheModelNoiseCoversTheTruth) {
  const OnOff r = RunPaired(GetParam().stem, true, 0.5);
  EXPECT_GT(r.without.losses_of_separation, 0);
  EXPECT_EQ(r.with.losses_of_separation, 0);
}

INSTANTIATE_TEST_SUITE_P(Paper, PaperClosedLoop,
                         ::testing::Values(Case{"h1-1", 0.05, 0.02, false},
                                           Case{"h1-2", 0.05, 0.02, false},
                                           Case{"h2-1", 0.05, 0.02, false},
                                           Case{"h2-2", 0.05, 0.02, false},
                                           Case{"v-1", 0.05, 0.02, true},
                                           Case{"v-2", 0.05, 0.02, true}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           std::string name = info.param.stem;
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

}  // namespace
}  // namespace cdr::simulation
