#include "api/convert.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "absl/time/clock.h"
#include "api/engine.h"
#include "tests/api/test_requests.h"
#include "tests/testing/status_matchers.h"

namespace cdr::api {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::SmallHeadOnRequest;
using ::cdr::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::Each;
using ::testing::HasSubstr;

TEST(ApiConvert, FillsTheDocumentedEncounterDefaults) {
  v1::ResolveRequest request = SmallHeadOnRequest();
  v1::Encounter& proto = *request.mutable_encounter();
  proto.clear_horizon_steps();
  proto.mutable_ownship()->clear_process_noise();
  proto.mutable_intruders(0)->clear_process_noise();
  auto e = EncounterFromProto(proto);
  ASSERT_THAT(e, IsOk());
  EXPECT_EQ(e->zone.horizontal_m, 5000.0);
  EXPECT_EQ(e->zone.vertical_m, 1000.0);
  EXPECT_EQ(e->step_s, 5.0);
  EXPECT_EQ(e->horizon_steps, 10);
  EXPECT_EQ(e->ownship.noise.horizontal_mps2, 5.0);
  EXPECT_EQ(e->ownship.noise.vertical_mps2, 1.0);
  EXPECT_EQ(e->intruders[0].noise.horizontal_mps2, 5.0);
  EXPECT_EQ(e->intruders[0].noise.vertical_mps2, 1.0);
  EXPECT_EQ(e->ownship.modes.size(), 5u);
  EXPECT_EQ(e->ownship.start_mode, 0);
  EXPECT_EQ(e->ownship.end_mode, 0);
  EXPECT_EQ(e->ownship.plan, std::vector<int>(10, 0));
  EXPECT_TRUE(e->ownship.allowed_transitions.empty());
  EXPECT_FALSE(e->next_waypoint.has_value());
}

TEST(ApiConvert, EndModeDefaultsToStartModeAndPlanToStartModeEverywhere) {
  v1::ResolveRequest request = SmallHeadOnRequest();
  request.mutable_encounter()->mutable_ownship()->set_start_mode(3);
  auto e = EncounterFromProto(request.encounter());
  ASSERT_THAT(e, IsOk());
  EXPECT_EQ(e->ownship.end_mode, 3);
  EXPECT_EQ(e->ownship.plan, std::vector<int>(6, 3));
  request.mutable_encounter()->mutable_ownship()->set_end_mode(0);
  e = EncounterFromProto(request.encounter());
  ASSERT_THAT(e, IsOk());
  EXPECT_EQ(e->ownship.end_mode, 0);
}

TEST(ApiConvert, DefaultCostMatrixIsEq20AndExplicitMatrixIsKept) {
  v1::ResolveRequest request = SmallHeadOnRequest();
  auto e = EncounterFromProto(request.encounter());
  ASSERT_THAT(e, IsOk());
  ASSERT_EQ(e->ownship.transition_cost.size(), 25u);
  EXPECT_EQ(e->ownship.transition_cost[1 * 5 + 4], 3.0);  // c(CT+1, CT-2)
  v1::TransitionCost* tc =
      request.mutable_encounter()->mutable_ownship()->mutable_transition_cost();
  tc->set_turn_weight(10);
  e = EncounterFromProto(request.encounter());
  ASSERT_THAT(e, IsOk());
  EXPECT_EQ(e->ownship.transition_cost[1 * 5 + 4], 30.0);
  for (int k = 0; k < 25; ++k) tc->add_matrix(k);
  e = EncounterFromProto(request.encounter());
  ASSERT_THAT(e, IsOk());
  EXPECT_EQ(e->ownship.transition_cost[1 * 5 + 4], 9.0);
}

// A weight whose costs would pass the cap (kMaxTransitionCost) is named, not
// the matrix entry it would make. The paper's turn rates differ by up to
// 4 deg/s, so 2.5e8 is at the cap and just above it is over.
TEST(ApiConvert, TransitionWeightOverTheCostCapIsNamed) {
  v1::ResolveRequest request = SmallHeadOnRequest();
  v1::TransitionCost* tc =
      request.mutable_encounter()->mutable_ownship()->mutable_transition_cost();
  tc->set_turn_weight(kMaxTransitionCost / 4);
  EXPECT_THAT(EncounterFromProto(request.encounter()), IsOk());
  tc->set_turn_weight(1e200);
  auto e = EncounterFromProto(request.encounter());
  EXPECT_THAT(e, StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(std::string(e.status().message()),
              HasSubstr("encounter.ownship.transition_cost.turn_weight"));
  EXPECT_THAT(std::string(e.status().message()), HasSubstr("over the cap"));
}

TEST(ApiConvert, IntruderStateExpandsToOneComponentPerModeWeightedByMu0) {
  auto e = EncounterFromProto(SmallHeadOnRequest().encounter());
  ASSERT_THAT(e, IsOk());
  const Intruder& in = e->intruders[0];
  EXPECT_EQ(in.id, "HEAD-ON");
  ASSERT_EQ(in.modes.size(), 3u);
  EXPECT_EQ(in.modes[1].name, "CT+1");
  EXPECT_THAT(in.transition_probabilities,
              ElementsAre(0.8, 0.1, 0.1, 0.9, 0.1, 0.0, 0.9, 0.0, 0.1));
  ASSERT_EQ(in.filter.size(), 3u);
  const double weights[] = {0.8, 0.1, 0.1};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(in.filter[i].mode, i);
    EXPECT_EQ(in.filter[i].weight, weights[i]);
    EXPECT_EQ(in.filter[i].state.mean[kX], 14000.0);
    EXPECT_EQ(in.filter[i].state.mean[kVx], -200.0);
    EXPECT_EQ(in.filter[i].state.covariance(kX, kX), 100.0 * 100.0);
    EXPECT_EQ(in.filter[i].state.covariance(kVy, kVy), 9.0);
    EXPECT_EQ(in.filter[i].state.covariance(kX, kVx), 0.0);
  }
  EXPECT_TRUE(in.predicted.empty());
}

TEST(ApiConvert, GivenModesGetUniformMu0AndNeedATransitionMatrix) {
  v1::ResolveRequest request = SmallHeadOnRequest();
  v1::Intruder* in = request.mutable_encounter()->mutable_intruders(0);
  in->add_modes()->set_turn_rate_deg_s(0);
  in->add_modes()->set_turn_rate_deg_s(3);
  EXPECT_THAT(EncounterFromProto(request.encounter()),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("encounter.intruders[0].transition_probabilities: required for M "
                                 "!= 3")));
  for (double p : {0.5, 0.5, 0.5, 0.5}) in->add_transition_probabilities(p);
  auto e = EncounterFromProto(request.encounter());
  ASSERT_THAT(e, IsOk());
  ASSERT_EQ(e->intruders[0].filter.size(), 2u);
  EXPECT_EQ(e->intruders[0].filter[0].weight, 0.5);
  EXPECT_EQ(e->intruders[0].modes[1].name, "CT+3");  // derived from the rates
}

TEST(ApiConvert, FilterAndPredictedEstimatesAreCopied) {
  v1::ResolveRequest request = SmallHeadOnRequest();
  v1::Intruder* in = request.mutable_encounter()->mutable_intruders(0);
  const v1::StateEstimate state = in->state();
  v1::FilterComponent* c = in->mutable_filter()->add_components();
  c->set_mode(2);
  c->set_weight(1.0);
  *c->mutable_state() = state;
  auto e = EncounterFromProto(request.encounter());
  ASSERT_THAT(e, IsOk());
  ASSERT_EQ(e->intruders[0].filter.size(), 1u);
  EXPECT_EQ(e->intruders[0].filter[0].mode, 2);

  for (int n = 0; n < 6; ++n) {
    v1::PredictedComponent* p = in->mutable_predicted()->add_steps()->add_components();
    p->set_weight(1.0);
    *p->mutable_state() = state;
    p->mutable_state()->mutable_mean()->set_x_m(14000 - 1000 * (n + 1));
  }
  e = EncounterFromProto(request.encounter());
  ASSERT_THAT(e, IsOk());
  ASSERT_EQ(e->intruders[0].predicted.size(), 6u);
  EXPECT_EQ(e->intruders[0].predicted[5][0].state.mean[kX], 8000.0);
}

TEST(ApiConvert, FullCovarianceIsReadRowMajor) {
  v1::ResolveRequest request = SmallHeadOnRequest();
  v1::Covariance* cov =
      request.mutable_encounter()->mutable_ownship()->mutable_state()->mutable_covariance();
  for (int k = 0; k < 25; ++k) cov->add_row_major(k / 5 == k % 5 ? 1.0 + k : 0.0);
  cov->set_row_major(1, 0.5);  // (0, 1)
  cov->set_row_major(5, 0.5);  // (1, 0)
  auto e = EncounterFromProto(request.encounter());
  ASSERT_THAT(e, IsOk());
  EXPECT_EQ(e->ownship.state.covariance(0, 1), 0.5);
  EXPECT_EQ(e->ownship.state.covariance(4, 4), 25.0);
}

TEST(ApiConvert, NextWaypointOnlyWhenGiven) {
  v1::ResolveRequest request = SmallHeadOnRequest();
  v1::Position* w = request.mutable_encounter()->mutable_next_waypoint();
  w->set_x_m(1);
  w->set_y_m(2);
  w->set_z_m(3);
  auto e = EncounterFromProto(request.encounter());
  ASSERT_THAT(e, IsOk());
  ASSERT_TRUE(e->next_waypoint.has_value());
  EXPECT_EQ((*e->next_waypoint)[2], 3.0);
}

TEST(ApiConvert, OptionsMapAlgorithmsAndOverrideTheBase) {
  ResolverOptions base;
  base.samples = 77;
  v1::Options proto;
  auto o = OptionsFromProto(proto, base);
  ASSERT_THAT(o, IsOk());
  EXPECT_EQ(o->algorithm, Algorithm::kBestFirst);
  EXPECT_EQ(o->samples, 77);
  EXPECT_EQ(o->limits.deadline, absl::InfiniteFuture());
  proto.set_algorithm(v1::ALGORITHM_CSLVA);
  proto.set_samples(500);
  proto.set_pc_threshold(0.01);
  proto.set_seed(9);
  proto.set_max_search_depth(10);
  proto.set_max_pc_checks(20);
  proto.set_max_nodes(30);
  proto.set_timeout_s(60);
  o = OptionsFromProto(proto, base);
  ASSERT_THAT(o, IsOk());
  EXPECT_EQ(o->algorithm, Algorithm::kCslva);
  EXPECT_EQ(o->samples, 500);
  EXPECT_EQ(o->pc_threshold, 0.01);
  EXPECT_EQ(o->seed, 9u);
  EXPECT_EQ(o->limits.max_search_depth, 10u);
  EXPECT_EQ(o->limits.max_pc_checks, 20u);
  EXPECT_EQ(o->limits.max_nodes, 30u);
  EXPECT_GT(o->limits.deadline, absl::Now() + absl::Seconds(30));
  EXPECT_LT(o->limits.deadline, absl::Now() + absl::Seconds(61));
  for (auto [wire, core] : {std::pair{v1::ALGORITHM_SLVA, Algorithm::kSlva},
                            std::pair{v1::ALGORITHM_BRUTE, Algorithm::kBruteForce},
                            std::pair{v1::ALGORITHM_BEST_FIRST, Algorithm::kBestFirst}}) {
    proto.set_algorithm(wire);
    o = OptionsFromProto(proto, base);
    ASSERT_THAT(o, IsOk());
    EXPECT_EQ(o->algorithm, core);
  }
}

TEST(ApiConvert, BadTimeoutAndAlgorithmAreRejected) {
  v1::Options proto;
  proto.set_timeout_s(-1);
  EXPECT_THAT(OptionsFromProto(proto, {}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("options.timeout_s")));
  proto.set_timeout_s(std::numeric_limits<double>::infinity());
  EXPECT_THAT(OptionsFromProto(proto, {}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("options.timeout_s")));
  proto.clear_timeout_s();
  proto.set_algorithm(static_cast<v1::Algorithm>(99));
  EXPECT_THAT(OptionsFromProto(proto, {}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("options.algorithm")));
}

TEST(ApiConvert, ResponseCarriesTracksIdsNamesAndDiagnostics) {
  v1::ResolveRequest request = SmallHeadOnRequest();
  request.mutable_encounter()->mutable_intruders(0)->clear_id();
  request.mutable_encounter()->mutable_next_waypoint()->set_x_m(50000);
  auto r = ResolveRequestProto(request);
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->termination(), v1::TERMINATION_RESOLVED);
  EXPECT_TRUE(r->safe());
  EXPECT_EQ(r->maneuver().mode_indices_size(), 6);
  EXPECT_EQ(r->maneuver().mode_names_size(), 6);
  EXPECT_EQ(r->maneuver().mode_indices(5), 0u);  // back to the end mode
  const v1::PlanAssessment& current = r->current_plan();
  EXPECT_THAT(current.mode_names(), Each(std::string("CV")));
  EXPECT_EQ(current.cost(), 0.0);
  EXPECT_TRUE(current.conflict());
  EXPECT_GT(current.earliest_conflict_step(), 0u);
  ASSERT_EQ(current.intruders_size(), 1);
  EXPECT_EQ(current.intruders(0).intruder_id(), "B1");
  EXPECT_EQ(current.intruders(0).pc_size(), 6);
  EXPECT_EQ(current.intruders(0).earliest_conflict_step(), current.earliest_conflict_step());
  EXPECT_EQ(current.intruders(0).max_pc(), current.max_pc());
  ASSERT_EQ(current.track_size(), 7);
  EXPECT_EQ(current.track(3).step(), 3u);
  EXPECT_EQ(current.track(3).time_s(), 15.0);
  EXPECT_NEAR(current.track(3).mean().x_m(), 3000.0, 1e-6);
  EXPECT_EQ(current.track(0).std_dev().x_m(), 50.0);
  EXPECT_GT(current.track(6).std_dev().x_m(), 50.0);
  EXPECT_FALSE(r->maneuver().conflict());
  EXPECT_EQ(r->maneuver().track_size(), 7);
  EXPECT_TRUE(r->has_guidance());
  const v1::Diagnostics& d = r->diagnostics();
  // The defaults used are named, never UNSPECIFIED.
  EXPECT_EQ(d.algorithm(), v1::ALGORITHM_BEST_FIRST);
  EXPECT_EQ(d.pc_method(), v1::PC_METHOD_EXACT);
  EXPECT_EQ(d.safety_guarantee(), v1::SAFETY_GUARANTEE_CERTIFIED);
  EXPECT_GT(d.search_depth(), 0u);
  EXPECT_GT(d.pc_checks(), 0u);
  EXPECT_EQ(d.stop_reason(), v1::STOP_REASON_NONE);
  EXPECT_EQ(d.samples(), 0u);  // the exact method draws none
  EXPECT_EQ(d.pc_threshold(), 1e-3);
  EXPECT_GT(d.timing().total_s(), 0.0);
}

TEST(ApiConvert, LimitReachedNamesTheLimitAndIsNotSafe) {
  v1::ResolveRequest request = SmallHeadOnRequest();
  request.mutable_options()->set_max_pc_checks(3);
  auto r = ResolveRequestProto(request);
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->termination(), v1::TERMINATION_LIMIT_REACHED);
  EXPECT_FALSE(r->safe());
  EXPECT_EQ(r->diagnostics().stop_reason(), v1::STOP_REASON_PC_CHECKS);
}

TEST(ApiConvert, NoConflictKeepsThePlanAndDetectAgrees) {
  v1::ResolveRequest request = SmallHeadOnRequest();
  request.mutable_encounter()->mutable_intruders(0)->mutable_state()->mutable_mean()->set_y_m(
      -20000);
  auto r = ResolveRequestProto(request);
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->termination(), v1::TERMINATION_NO_CONFLICT);
  EXPECT_TRUE(r->safe());
  EXPECT_THAT(r->maneuver().mode_indices(), Each(0u));

  v1::DetectRequest detect;
  *detect.mutable_encounter() = SmallHeadOnRequest().encounter();
  auto d = DetectRequestProto(detect);
  ASSERT_THAT(d, IsOk());
  EXPECT_TRUE(d->current_plan().conflict());
  EXPECT_EQ(d->current_plan().intruders(0).intruder_id(), "HEAD-ON");
  EXPECT_EQ(d->diagnostics().pc_checks(), 0u);  // no search
}

TEST(ApiConvert, DiagnosticsNameTheAlgorithmAndPcMethodUsedNeverUnspecified) {
  struct Case {
    v1::Algorithm request_algorithm;
    v1::PcMethod request_method;
    v1::Algorithm used_algorithm;
    v1::PcMethod used_method;
  };
  for (const Case& c :
       {Case{v1::ALGORITHM_UNSPECIFIED, v1::PC_METHOD_UNSPECIFIED, v1::ALGORITHM_BEST_FIRST,
             v1::PC_METHOD_EXACT},
        Case{v1::ALGORITHM_SLVA, v1::PC_METHOD_MONTE_CARLO, v1::ALGORITHM_SLVA,
             v1::PC_METHOD_MONTE_CARLO},
        Case{v1::ALGORITHM_CSLVA, v1::PC_METHOD_EXACT, v1::ALGORITHM_CSLVA, v1::PC_METHOD_EXACT},
        Case{v1::ALGORITHM_UNSPECIFIED, v1::PC_METHOD_MONTE_CARLO_CONFIDENCE,
             v1::ALGORITHM_BEST_FIRST, v1::PC_METHOD_MONTE_CARLO_CONFIDENCE}}) {
    v1::ResolveRequest request = SmallHeadOnRequest();
    request.mutable_options()->set_algorithm(c.request_algorithm);
    request.mutable_options()->set_pc_method(c.request_method);
    v1::DetectRequest detect;
    *detect.mutable_encounter() = request.encounter();
    *detect.mutable_options() = request.options();
    auto r = ResolveRequestProto(request);
    auto d = DetectRequestProto(detect);
    ASSERT_THAT(r, IsOk());
    ASSERT_THAT(d, IsOk());
    for (const v1::Diagnostics* diag : {&r->diagnostics(), &d->diagnostics()}) {
      EXPECT_EQ(diag->algorithm(), c.used_algorithm) << v1::Algorithm_Name(c.request_algorithm);
      EXPECT_EQ(diag->pc_method(), c.used_method) << v1::PcMethod_Name(c.request_method);
      EXPECT_EQ(diag->stop_reason(), v1::STOP_REASON_NONE);
      EXPECT_EQ(diag->confidence_level() > 0,
                c.used_method == v1::PC_METHOD_MONTE_CARLO_CONFIDENCE);
      EXPECT_EQ(diag->safety_guarantee(),
                c.used_method == v1::PC_METHOD_EXACT ? v1::SAFETY_GUARANTEE_CERTIFIED
                : c.used_method == v1::PC_METHOD_MONTE_CARLO
                    ? v1::SAFETY_GUARANTEE_STATISTICAL
                    : v1::SAFETY_GUARANTEE_CONFIDENCE_BOUND);
    }
  }
}

TEST(ApiConvert, PlanThatIsNotATrellisPathHasInfiniteCost) {
  v1::ResolveRequest request = SmallHeadOnRequest();
  for (int n = 0; n < 6; ++n) request.mutable_encounter()->mutable_ownship()->add_plan(1);
  v1::DetectRequest detect;
  *detect.mutable_encounter() = request.encounter();
  auto d = DetectRequestProto(detect);
  ASSERT_THAT(d, IsOk());
  EXPECT_TRUE(std::isinf(d->current_plan().cost()));  // ends in CT+1, not the end mode
  EXPECT_THAT(d->current_plan().mode_names(), Each(std::string("CT+1")));
}

TEST(ApiConvert, MissingEncounterIsRejected) {
  EXPECT_THAT(ResolveRequestProto(v1::ResolveRequest()),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("encounter")));
}

}  // namespace
}  // namespace cdr::api
