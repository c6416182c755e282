// The resolver with pc_method EXACT on the paper scenarios: deterministic
// (no seed dependence, identical answers on repeat), the nominal plan
// conflicts, and the maneuver is safe with certainty about the numerics
// (every PC + error bound below delta). Also the confidence option end to end.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "api/convert.h"
#include "api/engine.h"
#include "api/json.h"
#include "core/probability/exact_pc.h"
#include "core/resolver/prepared_encounter.h"
#include "core/resolver/resolver.h"
#include "tests/testing/status_matchers.h"

namespace cdr {
namespace {

struct Loaded {
  Encounter encounter;
  ResolverOptions options;
};

Loaded Load(const std::string& file) {
  const std::string path =
      std::string(std::getenv("CDR_SOURCE_DIR")) + "/clients/scenarios/paper/" + file;
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  auto request = api::ParseResolveRequestJson(text.str());
  EXPECT_THAT(request, testing::IsOk()) << path;
  auto encounter = api::EncounterFromProto(request->encounter());
  auto options = api::OptionsFromProto(request->options(), ResolverOptions{});
  EXPECT_THAT(encounter, testing::IsOk());
  EXPECT_THAT(options, testing::IsOk());
  return {*encounter, *options};
}

class ExactResolver : public ::testing::TestWithParam<const char*> {};

TEST_P(ExactResolver, ResolvesThePaperScenarioDeterministicallyAndSafely) {
  Loaded s = Load(GetParam());
  s.options.pc_method = PcMethod::kExact;
  auto r = Resolve(s.encounter, s.options);
  ASSERT_THAT(r, testing::IsOk());
  EXPECT_EQ(r->termination, Termination::kResolved) << GetParam();
  EXPECT_TRUE(r->safe);
  EXPECT_TRUE(r->current_plan.pc.conflict);
  const double delta = s.options.pc_threshold;
  const PcTable& t = r->maneuver.pc;
  ASSERT_EQ(t.pc_upper_bound.size(), s.encounter.intruders.size());
  ASSERT_EQ(t.pc_error_bound.size(), s.encounter.intruders.size());
  for (size_t b = 0; b < t.pc.size(); ++b) {
    for (size_t n = 0; n < t.pc[b].size(); ++n) {
      EXPECT_LT(t.pc_upper_bound[b][n], delta) << b << " " << n;
      EXPECT_DOUBLE_EQ(t.pc_upper_bound[b][n], t.pc[b][n] + t.pc_error_bound[b][n]);
      // The bound is small next to delta: the decision is about the PC.
      EXPECT_LT(t.pc_error_bound[b][n], 0.1 * delta);
    }
  }
  if (std::string(GetParam()) != "h2-1.json") return;  // one repeat keeps the test short
  // No seed, no sampling: another seed gives the same answer and tables.
  ResolverOptions other = s.options;
  other.seed = 12345;
  auto again = Resolve(s.encounter, other);
  ASSERT_THAT(again, testing::IsOk());
  EXPECT_EQ(again->maneuver.modes, r->maneuver.modes);
  EXPECT_EQ(again->stats.pc_checks, r->stats.pc_checks);
  EXPECT_EQ(again->maneuver.pc.pc, t.pc);
  EXPECT_EQ(again->current_plan.pc.pc, r->current_plan.pc.pc);
}

INSTANTIATE_TEST_SUITE_P(PaperScenarios, ExactResolver,
                         ::testing::Values("h1-1.json", "h1-2.json", "h2-1.json", "h2-2.json",
                                           "v-1.json", "v-2.json"));

TEST(ExactResolver, FindsNoSafeManeuverWhereNoneExists) {
  Loaded s = Load("unavoidable.json");
  s.options.pc_method = PcMethod::kExact;
  auto r = Resolve(s.encounter, s.options);
  ASSERT_THAT(r, testing::IsOk());
  EXPECT_EQ(r->termination, Termination::kNoSafeManeuver);
  EXPECT_FALSE(r->safe);
}

// The component budget (ResolverOptions::exact_max_components) trades
// tightness for memory, never safety: what it cuts goes to the error bound, so
// the interval [pc, pc + bound] still holds the PC of the full expansion.
TEST(ExactResolver, ComponentBudgetWidensTheBoundAroundTheSamePc) {
  Loaded s = Load("h1-1.json");
  s.options.pc_method = PcMethod::kExact;
  auto full = Detect(s.encounter, s.options);
  ASSERT_THAT(full, testing::IsOk());
  s.options.exact_max_components = 2000;  // 200 a step at N = 10, B = 1
  auto cut = Detect(s.encounter, s.options);
  ASSERT_THAT(cut, testing::IsOk());
  const PcTable& f = full->current_plan.pc;
  const PcTable& c = cut->current_plan.pc;
  bool wider = false;
  for (size_t n = 0; n < f.pc[0].size(); ++n) {
    EXPECT_GE(c.pc_error_bound[0][n], f.pc_error_bound[0][n]) << n;
    EXPECT_LE(c.pc[0][n], f.pc[0][n] + 1e-12) << n;
    EXPECT_GE(c.pc[0][n] + c.pc_error_bound[0][n], f.pc[0][n] - 1e-12) << n;
    wider = wider || c.pc_error_bound[0][n] > 10 * f.pc_error_bound[0][n];
  }
  EXPECT_TRUE(wider);  // 200 of the ~18k components at the last steps cut real weight
  EXPECT_TRUE(c.conflict);  // the nominal plan still conflicts
}

// The longest horizon the default caps allow (N = 40, where the weight
// pruning alone keeps up to 2^20 components a step, gigabytes in all) stays
// within the budget at every step.
TEST(ExactResolver, LongHorizonStaysWithinTheComponentBudget) {
  Loaded s = Load("h2-1.json");
  s.options.pc_method = PcMethod::kExact;
  s.encounter.horizon_steps = 40;
  s.encounter.ownship.plan.assign(40, 0);
  s.options.exact_max_components = 40 * 500;  // a smaller budget keeps the test fast
  auto prepared = PreparedEncounter::Create(s.encounter, s.options);
  ASSERT_THAT(prepared, testing::IsOk());
  const auto* exact = dynamic_cast<const ExactPcEstimator*>(&prepared->pc());
  ASSERT_NE(exact, nullptr);
  const std::size_t per_step = s.options.exact_max_components / 40;
  for (int n = 1; n <= 40; ++n) EXPECT_LE(static_cast<std::size_t>(exact->components(0, n)), per_step) << n;
  EXPECT_EQ(static_cast<std::size_t>(exact->components(0, 40)), per_step);  // the budget binds
  auto r = Detect(s.encounter, s.options);
  ASSERT_THAT(r, testing::IsOk());
  for (double pc : r->current_plan.pc.pc_upper_bound[0]) EXPECT_TRUE(std::isfinite(pc));
}

TEST(ConfidenceResolver, NeedsEnoughSamplesAndReportsItsBound) {
  Loaded s = Load("h2-1.json");
  s.options.pc_method = PcMethod::kMonteCarloConfidence;
  s.options.confidence_level = 0.95;
  // R = 1000: even zero hits has an upper bound of 3e-3 >= delta: nothing is safe.
  s.options.samples = 1000;
  auto few = Resolve(s.encounter, s.options);
  ASSERT_THAT(few, testing::IsOk());
  EXPECT_EQ(few->termination, Termination::kNoSafeManeuver);
  s.options.samples = kConfidenceDefaultSamples;
  auto r = Resolve(s.encounter, s.options);
  ASSERT_THAT(r, testing::IsOk());
  EXPECT_TRUE(r->current_plan.pc.conflict);
  // Whatever the answer, each plan's conflict flag is "some upper bound >= delta".
  for (const PlanEvaluation* plan : {&r->current_plan, &r->maneuver}) {
    const PcTable& t = plan->pc;
    ASSERT_EQ(t.pc_upper_bound.size(), s.encounter.intruders.size());
    EXPECT_TRUE(t.pc_error_bound.empty());
    bool any = false;
    for (size_t b = 0; b < t.pc.size(); ++b) {
      for (size_t n = 0; n < t.pc[b].size(); ++n) {
        EXPECT_GT(t.pc_upper_bound[b][n], t.pc[b][n]);
        any = any || t.pc_upper_bound[b][n] >= s.options.pc_threshold;
      }
    }
    EXPECT_EQ(t.conflict, any);
  }
  EXPECT_EQ(r->safe, !r->maneuver.pc.conflict);
}

TEST(PcMethodOptions, MapFromTheWireWithTheirDefaults) {
  v1::Options wire;
  auto mc = api::OptionsFromProto(wire, ResolverOptions{});
  ASSERT_THAT(mc, testing::IsOk());
  EXPECT_EQ(mc->pc_method, PcMethod::kMonteCarlo);
  EXPECT_EQ(mc->samples, 1000);
  wire.set_pc_method(v1::PC_METHOD_MONTE_CARLO_CONFIDENCE);
  auto conf = api::OptionsFromProto(wire, ResolverOptions{});
  ASSERT_THAT(conf, testing::IsOk());
  EXPECT_EQ(conf->pc_method, PcMethod::kMonteCarloConfidence);
  EXPECT_EQ(conf->samples, kConfidenceDefaultSamples);  // R = 1000 could never pass
  EXPECT_DOUBLE_EQ(conf->confidence_level, 0.95);
  wire.set_samples(4000);
  wire.set_confidence_level(0.99);
  auto set = api::OptionsFromProto(wire, ResolverOptions{});
  ASSERT_THAT(set, testing::IsOk());
  EXPECT_EQ(set->samples, 4000);
  EXPECT_DOUBLE_EQ(set->confidence_level, 0.99);
  wire.set_confidence_level(1.0);
  EXPECT_THAT(api::OptionsFromProto(wire, ResolverOptions{}),
              testing::StatusIs(absl::StatusCode::kInvalidArgument));
  v1::Options exact;
  exact.set_pc_method(v1::PC_METHOD_EXACT);
  auto e = api::OptionsFromProto(exact, ResolverOptions{});
  ASSERT_THAT(e, testing::IsOk());
  EXPECT_EQ(e->pc_method, PcMethod::kExact);
}

TEST(PcMethodOptions, ResponseCarriesTheBounds) {
  const std::string path =
      std::string(std::getenv("CDR_SOURCE_DIR")) + "/clients/scenarios/paper/unavoidable.json";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  auto request = api::ParseResolveRequestJson(text.str());
  ASSERT_THAT(request, testing::IsOk());
  request->mutable_options()->set_pc_method(v1::PC_METHOD_EXACT);
  auto response = api::ResolveRequestProto(*request);
  ASSERT_THAT(response, testing::IsOk());
  EXPECT_EQ(response->diagnostics().pc_method(), v1::PC_METHOD_EXACT);
  const v1::IntruderPc& pc = response->maneuver().intruders(0);
  ASSERT_EQ(pc.pc_error_bound_size(), pc.pc_size());
  ASSERT_EQ(pc.pc_upper_bound_size(), pc.pc_size());
  for (int n = 0; n < pc.pc_size(); ++n)
    EXPECT_DOUBLE_EQ(pc.pc_upper_bound(n), std::min(1.0, pc.pc(n) + pc.pc_error_bound(n)));
  // The default method adds no bound fields and is named in the answer.
  request->mutable_options()->clear_pc_method();
  auto mc = api::ResolveRequestProto(*request);
  ASSERT_THAT(mc, testing::IsOk());
  EXPECT_EQ(mc->diagnostics().pc_method(), v1::PC_METHOD_MONTE_CARLO);
  EXPECT_EQ(mc->maneuver().intruders(0).pc_upper_bound_size(), 0);
}

}  // namespace
}  // namespace cdr
