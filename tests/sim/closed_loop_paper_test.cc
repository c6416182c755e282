// The reduced closed loop of issue #4: 200 runs per paper scenario, fixed
// seed, truth-based estimates, resolution on and off on the same runs.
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
  // Largest accepted LoS-with / LoS-without ratio on these paired runs.
  // Measured at this seed (truth estimates, 200 runs): H1:1 12/174, H1:2
  // 14/170, H2:1 1/131, H2:2 2/143, V:1 1/200, V:2 131/200 — not the paper's
  // zero: our geometries (tuned for SPEC 5's one-shot search) leave only
  // edge-of-delta escapes at step 0 and often none at later re-detections.
  // V:2 sandwiches the ownship between intruders ~450 m above and below,
  // both closest approaches beyond the 50 s horizon; escaping either by
  // lambda_z = 1000 m needs ~19-25 m/s sustained, at or past the 20 m/s mode,
  // so resolution only has to help there.
  double max_risk_ratio;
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

TEST_P(PaperClosedLoop, ResolutionCutsLossesOfSeparation) {
  auto scenario = Load(GetParam().stem);
  ASSERT_THAT(scenario, IsOk());
  ClosedLoopOptions o;
  o.seed = kSeed;
  o.resolver = scenario->second;
  o.resolver.limits.max_pc_checks = 20000;  // cdr-sim's default
  auto on = SimulateRuns(scenario->first, o, kRuns, 2);
  o.resolution = false;
  auto off = SimulateRuns(scenario->first, o, kRuns, 2);
  ASSERT_THAT(on, IsOk());
  ASSERT_THAT(off, IsOk());
  const RunSummary with = Summarise(*on), without = Summarise(*off);
  std::printf("%s: LoS %d with resolution, %d without (of %d); min %.3f vs %.3f\n",
              GetParam().stem, with.losses_of_separation, without.losses_of_separation, kRuns,
              with.min_separation, without.min_separation);
  // The nominal plans conflict: without resolution separation is lost.
  EXPECT_GT(without.losses_of_separation, 0);
  EXPECT_GT(with.runs_alerted, 0);
  // Resolution lowers the risk (it can fail: a resolver that does nothing
  // useful gives equal counts on these paired runs).
  EXPECT_LT(with.losses_of_separation, without.losses_of_separation);
  EXPECT_LE(with.losses_of_separation,
            GetParam().max_risk_ratio * without.losses_of_separation);
}

INSTANTIATE_TEST_SUITE_P(Paper, PaperClosedLoop,
                         ::testing::Values(Case{"h1-1", 0.1}, Case{"h1-2", 0.1},
                                           Case{"h2-1", 0.1}, Case{"h2-2", 0.1},
                                           Case{"v-1", 0.1}, Case{"v-2", 1.0}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           std::string name = info.param.stem;
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

}  // namespace
}  // namespace cdr::simulation
