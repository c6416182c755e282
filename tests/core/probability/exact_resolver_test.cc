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

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "api/convert.h"
#include "api/engine.h"
#include "api/json.h"
#include "core/probability/binomial_bound.h"
#include "core/probability/exact_pc.h"
#include "core/resolver/prepared_encounter.h"
#include "core/resolver/resolver.h"
#include "tests/core/probability/ball_reference.h"
#include "tests/core/testing_encounters.h"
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
      EXPECT_LE(t.pc_upper_bound[b][n], (t.pc[b][n] + t.pc_error_bound[b][n]) * (1 + 1e-12));
      // The stated accuracy: 1 % of the PC, or a ten-thousandth of delta;
      // nothing pruned.
      EXPECT_LE(t.pc_error_bound[b][n], std::max(1e-2 * t.pc[b][n], 1e-4 * delta)) << b << " " << n;
      EXPECT_EQ(t.pc_pruned_weight[b][n], 0.0) << b << " " << n;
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
  bool wider = false, located = false;
  for (size_t n = 0; n < f.pc[0].size(); ++n) {
    // Both brackets hold the full expansion's PC: they overlap.
    EXPECT_LE(c.pc[0][n] - c.pc_error_bound[0][n], f.pc[0][n] + f.pc_error_bound[0][n]) << n;
    EXPECT_GE(c.pc_upper_bound[0][n], f.pc[0][n] - f.pc_error_bound[0][n]) << n;
    // What the budget cut is reported; its part of the bound is at most the
    // cut weight, and less where the cut components cannot reach the ownship.
    EXPECT_LE(c.pc_upper_bound[0][n] - c.pc[0][n], c.pc_error_bound[0][n] * (1 + 1e-12)) << n;
    EXPECT_EQ(f.pc_pruned_weight[0][n], 0.0) << n;
    wider = wider || c.pc_pruned_weight[0][n] > 1e-6;
    located = located || (c.pc_pruned_weight[0][n] > 1e-6 &&
                          c.pc_upper_bound[0][n] - c.pc[0][n] < 0.5 * c.pc_pruned_weight[0][n]);
  }
  EXPECT_TRUE(wider);  // 200 of the ~8k merged components at the last steps cut real weight
  EXPECT_TRUE(located);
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

// Defect 2 of the certified-PC work: with standard deviations of 0.01 m and no
// process noise, an ownship flying through the intruder got PC 0 +- 1 at every
// step in the zone: the conflict held, but max PC was 0 and the alert NONE.
TEST(ExactResolver, NearPointCovariancesGiveACollisionAPcOfOneAndAnAlert) {
  Encounter e = testing::BasicEncounter(6);
  e.ownship.state.covariance = testing::DiagonalCovariance(0.01, 0.01, 0.0);
  e.ownship.noise = {0.0, 0.0};
  Gaussian b;
  b.mean = testing::StateVector(4000, -200, 0, 0, 3000);  // meets the ownship at 10 s
  b.covariance = testing::DiagonalCovariance(0.01, 0.01, 0.0);
  e.intruders = {testing::PaperIntruder(b, 0.0, 0.0)};
  ResolverOptions options;
  options.pc_method = PcMethod::kExact;
  auto r = Detect(e, options);
  ASSERT_THAT(r, testing::IsOk());
  const PlanEvaluation& plan = r->current_plan;
  EXPECT_TRUE(plan.pc.conflict);
  EXPECT_GT(plan.pc.max_pc, 0.99);
  EXPECT_NE(plan.alerts.overall.level, AlertLevel::kNone);
  // Far from the zone (step 6: 8 km apart) the PC is 0 with certainty.
  EXPECT_LE(plan.pc.pc_upper_bound[0][5], 1e-12);
}

// Defect 4: mixture weight pruning (components under 1e-8 dropped, their
// weight added to the bound) put up to 1e-5 of slack into every bound at N =
// 10, deciding near-threshold checks. Now nothing is pruned below the
// component budget and the bound is the stated accuracy, on every paper
// scenario and step.
TEST(ExactResolver, NothingIsPrunedAndTheBoundIsTheStatedAccuracy) {
  for (const char* file : {"h1-1.json", "h1-2.json", "h2-1.json", "h2-2.json", "v-1.json",
                           "v-2.json"}) {
    Loaded s = Load(file);
    s.options.pc_method = PcMethod::kExact;
    auto r = Detect(s.encounter, s.options);
    ASSERT_THAT(r, testing::IsOk());
    const PcTable& t = r->current_plan.pc;
    for (size_t b = 0; b < t.pc.size(); ++b) {
      for (size_t n = 0; n < t.pc[b].size(); ++n) {
        EXPECT_EQ(t.pc_pruned_weight[b][n], 0.0) << file << " " << b << " " << n;
        EXPECT_LE(t.pc_error_bound[b][n], std::max(1e-2 * t.pc[b][n], 1e-4 * s.options.pc_threshold))
            << file << " " << b << " " << n;
      }
    }
  }
}

// Alert levels read the quantity the conflict test of the bounded methods
// reads, the upper bound, not the point PC. At the smallest R that can decide
// (2995), 0 hits has a 95 % bound just below delta = 1e-3 but above the
// preventive level's 1e-4: a far intruder, PC 0 at each step, no conflict,
// alert PREVENTIVE.
TEST(ConfidenceResolver, AlertLevelsReadTheQuantityTheConflictTestReads) {
  Encounter e = testing::BasicEncounter(6);
  e.intruders[0].filter[0].state.mean[kX] = 60000.0;  // far: no sample ever hits
  for (auto& c : e.intruders[0].filter) c.state.mean[kX] = 60000.0;
  ResolverOptions options;
  options.pc_method = PcMethod::kMonteCarloConfidence;
  options.samples = ConfidenceMinSamples(options.pc_threshold, options.confidence_level);
  options.screen.enabled = false;  // the far intruder is evaluated, not screened out
  auto r = Detect(e, options);
  ASSERT_THAT(r, testing::IsOk());
  const PlanEvaluation& plan = r->current_plan;
  EXPECT_FALSE(plan.pc.conflict);
  EXPECT_EQ(plan.pc.max_pc, 0.0);
  EXPECT_LT(plan.pc.pc_upper_bound[0][0], options.pc_threshold);
  EXPECT_GE(plan.pc.pc_upper_bound[0][0], options.alerts.preventive.min_pc);
  EXPECT_EQ(plan.alerts.intruders[0].level, AlertLevel::kPreventive);  // bound >= 1e-4
  EXPECT_EQ(plan.alerts.overall.step, 1);
}

// Per-axis process noise states the paper's vertical model (eq. 21, plane Oxz)
// exactly: with x and z noise only, an exact-zero y spread. One intruder mode,
// a deterministic start and ownship: after n steps of T the relative position
// is x ~ N(mx, qx^2 (n^3 T^4 / 3 + ...)) by the white-noise-acceleration
// recursion (summed by hand below), z ~ N(mz, n (qz T^2 / 2)^2), y = 0, and
// PC = int phi_x(x) [Phi((h(x) - mz) / sz) - Phi((-h(x) - mz) / sz)] dx with
// h(x) = lz sqrt(1 - (x / lxy)^2).
TEST(ExactResolver, PerAxisNoiseMatchesTheHandDerivedVerticalPlanePc) {
  Encounter e;
  e.step_s = 5.0;
  e.horizon_steps = 4;
  e.zone = {5000.0, 1000.0};
  e.ownship.state.mean = testing::StateVector(0, 0, 0, 0, 0);
  e.ownship.modes = {{"CH", 0.0, 0.0}};
  e.ownship.noise = {0.0, 0.0};
  e.ownship.transition_cost = {0.0};
  e.ownship.plan.assign(4, 0);
  Intruder in;
  in.id = "B";
  in.modes = {{"CH", 0.0, 0.0}};
  in.transition_probabilities = {1.0};
  const double qx = 20.0, qz = 30.0;
  in.noise = {qx, qz};  // x from horizontal_mps2
  in.noise.y_mps2 = 0.0;
  Gaussian g;
  g.mean = testing::StateVector(4000.0, 0.0, 0.0, 0.0, 700.0);
  in.filter = {{0, 1.0, g}};
  e.intruders = {in};
  ResolverOptions options;
  options.pc_method = PcMethod::kExact;
  auto r = Detect(e, options);
  ASSERT_THAT(r, testing::IsOk());
  const double t = e.step_s;
  // [x, vx] covariance by P <- F P F' + G G' qx^2, F = [1 T; 0 1], G = [T^2/2; T].
  double pxx = 0, pxv = 0, pvv = 0;
  for (int n = 1; n <= 4; ++n) {
    const double nxx = pxx + 2 * t * pxv + t * t * pvv + std::pow(t * t / 2, 2) * qx * qx;
    const double nxv = pxv + t * pvv + (t * t / 2) * t * qx * qx;
    const double nvv = pvv + t * t * qx * qx;
    pxx = nxx, pxv = nxv, pvv = nvv;
    const double sx = std::sqrt(pxx), sz = std::sqrt(n * std::pow(t * t / 2 * qz, 2));
    const auto f = [&](double x) {
      const double u = x / 5000.0;
      if (std::abs(u) >= 1) return 0.0;
      const double h = 1000.0 * std::sqrt(1 - u * u);
      const double dens = std::exp(-0.5 * std::pow((x - 4000.0) / sx, 2)) /
                          (sx * std::sqrt(2 * 3.141592653589793));
      return dens * (testing::NormalCdf((h - 700.0) / sz) - testing::NormalCdf((-h - 700.0) / sz));
    };
    const double truth = testing::Integrate(f, 4000.0 - 12 * sx, std::min(5000.0, 4000.0 + 12 * sx), 400);
    const double pc = r->current_plan.pc.pc[0][n - 1];
    const double err = r->current_plan.pc.pc_error_bound[0][n - 1];
    EXPECT_NEAR(pc, truth, err + 1e-9 * truth) << "step " << n;
    EXPECT_GT(truth, 1e-3) << "step " << n;  // a value that matters
  }
  // The old model (y noise = horizontal noise) spreads y too: another PC.
  e.intruders[0].noise.y_mps2.reset();
  auto spread = Detect(e, options);
  ASSERT_THAT(spread, testing::IsOk());
  EXPECT_LT(spread->current_plan.pc.pc[0][3], 0.99 * r->current_plan.pc.pc[0][3]);
}

TEST(ConfidenceResolver, NeedsEnoughSamplesAndReportsItsBound) {
  Loaded s = Load("h2-1.json");
  s.options.pc_method = PcMethod::kMonteCarloConfidence;
  s.options.confidence_level = 0.95;
  // R = 1000: even zero hits has an upper bound of 3e-3 >= delta: nothing could
  // be safe, so the request is refused naming the field and the smallest R.
  s.options.samples = 1000;
  auto few = Resolve(s.encounter, s.options);
  EXPECT_EQ(few.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(few.status().message()),
              ::testing::AllOf(::testing::StartsWith("options.samples: 1000 "),
                               ::testing::HasSubstr("smallest R that can decide is 2995")));
  EXPECT_EQ(Detect(s.encounter, s.options).status().code(), absl::StatusCode::kInvalidArgument);
  s.options.samples = 2995;
  EXPECT_THAT(Detect(s.encounter, s.options), testing::IsOk());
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
  auto unset = api::OptionsFromProto(wire, ResolverOptions{});
  ASSERT_THAT(unset, testing::IsOk());
  EXPECT_EQ(unset->pc_method, PcMethod::kExact);  // the certified method by default
  wire.set_pc_method(v1::PC_METHOD_MONTE_CARLO);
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
  wire.set_samples(5000);  // at 0.99 the smallest R that can decide is 4603
  wire.set_confidence_level(0.99);
  auto set = api::OptionsFromProto(wire, ResolverOptions{});
  ASSERT_THAT(set, testing::IsOk());
  EXPECT_EQ(set->samples, 5000);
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
  ASSERT_EQ(pc.pc_pruned_weight_size(), pc.pc_size());
  for (int n = 0; n < pc.pc_size(); ++n)
    EXPECT_LE(pc.pc_upper_bound(n), std::min(1.0, pc.pc(n) + pc.pc_error_bound(n)) * (1 + 1e-12));
  EXPECT_EQ(response->diagnostics().safety_guarantee(), v1::SAFETY_GUARANTEE_CERTIFIED);
  // No method given: the same (certified) answer, named in the response.
  request->mutable_options()->clear_pc_method();
  auto unset = api::ResolveRequestProto(*request);
  ASSERT_THAT(unset, testing::IsOk());
  EXPECT_EQ(unset->diagnostics().pc_method(), v1::PC_METHOD_EXACT);
  EXPECT_EQ(unset->maneuver().intruders(0).pc_upper_bound_size(), pc.pc_size());
  // The paper's Monte Carlo adds no bound fields and says its guarantee.
  request->mutable_options()->set_pc_method(v1::PC_METHOD_MONTE_CARLO);
  auto mc = api::ResolveRequestProto(*request);
  ASSERT_THAT(mc, testing::IsOk());
  EXPECT_EQ(mc->diagnostics().pc_method(), v1::PC_METHOD_MONTE_CARLO);
  EXPECT_EQ(mc->diagnostics().safety_guarantee(), v1::SAFETY_GUARANTEE_STATISTICAL);
  EXPECT_EQ(mc->maneuver().intruders(0).pc_upper_bound_size(), 0);
}

}  // namespace
}  // namespace cdr
