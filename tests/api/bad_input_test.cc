// Every class of docs/design.md#validation is rejected with kInvalidArgument naming the
// field path, on the request entry point the server and CLI use.
#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "api/engine.h"
#include "tests/api/test_requests.h"
#include "tests/testing/status_matchers.h"

namespace cdr::api {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::SmallHeadOnRequest;
using ::cdr::testing::StatusIs;
using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Asserts that Resolve (and Detect, same fields) rejects `request` naming `path`.
void ExpectRejected(const v1::ResolveRequest& request, const std::string& path,
                    const std::string& reason = "") {
  EXPECT_THAT(ResolveRequestProto(request),
              StatusIs(absl::StatusCode::kInvalidArgument, AllOf(HasSubstr(path),
                                                                 HasSubstr(reason))));
  v1::DetectRequest detect;
  *detect.mutable_encounter() = request.encounter();
  *detect.mutable_options() = request.options();
  EXPECT_THAT(DetectRequestProto(detect),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(path)));
}

v1::Ownship* Own(v1::ResolveRequest& r) { return r.mutable_encounter()->mutable_ownship(); }
v1::Intruder* Intruder0(v1::ResolveRequest& r) {
  return r.mutable_encounter()->mutable_intruders(0);
}

// Turns intruder 0 into a two-component filter estimate (modes CV and CT+1).
void UseFilter(v1::ResolveRequest& r) {
  v1::Intruder* in = Intruder0(r);
  const v1::StateEstimate state = in->state();
  for (int mode : {0, 1}) {
    v1::FilterComponent* c = in->mutable_filter()->add_components();
    c->set_mode(mode);
    c->set_weight(0.5);
    *c->mutable_state() = state;
  }
}

// A full covariance 25-vector: diag(d) with (0, 1) = a and (1, 0) = b.
void SetCovariance(v1::StateEstimate* s, double d, double a, double b) {
  v1::Covariance* c = s->mutable_covariance();
  c->clear_row_major();
  for (int k = 0; k < 25; ++k) c->add_row_major(k / 5 == k % 5 ? d : 0.0);
  c->set_row_major(1, a);
  c->set_row_major(5, b);
}

TEST(ApiBadInput, TheBaseRequestIsValid) {
  ASSERT_THAT(ResolveRequestProto(SmallHeadOnRequest()), IsOk());
}

TEST(ApiBadInput, NonFiniteNumbersAreRejected) {
  auto r = SmallHeadOnRequest();
  Own(r)->mutable_state()->mutable_mean()->set_x_m(kNaN);
  ExpectRejected(r, "encounter.ownship.state.mean", "not finite");

  r = SmallHeadOnRequest();
  Intruder0(r)->mutable_state()->mutable_std_dev()->set_vx_mps(
      std::numeric_limits<double>::infinity());
  ExpectRejected(r, "encounter.intruders[0].state.std_dev.vx_mps", "not a finite number");

  r = SmallHeadOnRequest();
  r.mutable_encounter()->set_step_s(kNaN);
  ExpectRejected(r, "encounter.step_s");

  r = SmallHeadOnRequest();
  Own(r)->mutable_process_noise()->set_horizontal_mps2(kNaN);
  ExpectRejected(r, "encounter.ownship.process_noise.horizontal_mps2");
}

TEST(ApiBadInput, AsymmetricCovarianceIsRejected) {
  auto r = SmallHeadOnRequest();
  *r.mutable_encounter()->add_intruders() = r.encounter().intruders(0);
  v1::Intruder* in = r.mutable_encounter()->mutable_intruders(1);
  const v1::StateEstimate state = in->state();
  v1::FilterComponent* c = in->mutable_filter()->add_components();
  c->set_weight(1.0);
  *c->mutable_state() = state;
  SetCovariance(c->mutable_state(), 100.0, 1.0, 2.0);
  ExpectRejected(r, "encounter.intruders[1].filter.components[0].state.covariance",
                 "not symmetric");
}

TEST(ApiBadInput, CovarianceThatIsNotPositiveSemiDefiniteIsRejected) {
  auto r = SmallHeadOnRequest();
  SetCovariance(Own(r)->mutable_state(), 1.0, 5.0, 5.0);  // [[1, 5], [5, 1]]: eigenvalue -4
  ExpectRejected(r, "encounter.ownship.state.covariance", "not positive semi-definite");

  r = SmallHeadOnRequest();
  SetCovariance(Intruder0(r)->mutable_state(), -1.0, 0.0, 0.0);
  ExpectRejected(r, "encounter.intruders[0].state.covariance", "not positive semi-definite");
}

TEST(ApiBadInput, CovarianceWithWrongSizeIsRejected) {
  auto r = SmallHeadOnRequest();
  Own(r)->mutable_state()->mutable_covariance()->add_row_major(1.0);
  ExpectRejected(r, "encounter.ownship.state.covariance.row_major", "want 25");
}

TEST(ApiBadInput, WeightsThatDoNotSumToOneAreRejected) {
  auto r = SmallHeadOnRequest();
  UseFilter(r);
  Intruder0(r)->mutable_filter()->mutable_components(1)->set_weight(0.6);
  ExpectRejected(r, "encounter.intruders[0].filter.components", "must sum to 1");

  r = SmallHeadOnRequest();
  for (double p : {0.5, 0.2, 0.2}) Intruder0(r)->add_initial_mode_probabilities(p);
  ExpectRejected(r, "encounter.intruders[0].initial_mode_probabilities", "must sum to 1");

  r = SmallHeadOnRequest();
  const v1::StateEstimate state = Intruder0(r)->state();  // each component placed
  for (int n = 0; n < 6; ++n) {
    v1::PredictedComponent* c =
        Intruder0(r)->mutable_predicted()->add_steps()->add_components();
    c->set_weight(n == 4 ? 0.9 : 1.0);
    *c->mutable_state() = state;
  }
  ExpectRejected(r, "encounter.intruders[0].predicted.steps[4].components", "must sum to 1");
}

TEST(ApiBadInput, TransitionRowThatDoesNotSumToOneIsRejected) {
  auto r = SmallHeadOnRequest();
  for (double p : {0.8, 0.1, 0.1, 0.9, 0.2, 0.0, 0.9, 0.0, 0.1})
    Intruder0(r)->add_transition_probabilities(p);
  ExpectRejected(r, "encounter.intruders[0].transition_probabilities[row 1]", "must sum to 1");
}

TEST(ApiBadInput, UnknownModeIndicesAreRejected) {
  auto r = SmallHeadOnRequest();
  UseFilter(r);
  Intruder0(r)->mutable_filter()->mutable_components(1)->set_mode(3);
  ExpectRejected(r, "encounter.intruders[0].filter.components[1].mode", "not in 0..2");

  r = SmallHeadOnRequest();
  for (uint32_t m : {0, 0, 5, 0, 0, 0}) Own(r)->add_plan(m);
  ExpectRejected(r, "encounter.ownship.plan[2]", "not in 0..4");

  r = SmallHeadOnRequest();
  Own(r)->set_start_mode(4'000'000'000u);
  ExpectRejected(r, "encounter.ownship.start_mode");
}

TEST(ApiBadInput, HorizonOverTheCapIsRejected) {
  auto r = SmallHeadOnRequest();
  r.mutable_encounter()->set_horizon_steps(41);
  ExpectRejected(r, "encounter.horizon_steps", "cap of 40");
  r.mutable_encounter()->set_horizon_steps(4'000'000'000u);  // must not allocate a plan
  ExpectRejected(r, "encounter.horizon_steps", "cap");
}

TEST(ApiBadInput, SamplesOverTheCapAreRejected) {
  auto r = SmallHeadOnRequest();
  r.mutable_options()->set_samples(100'001);
  ExpectRejected(r, "options.samples", "cap");
  r.mutable_options()->set_samples(0);
  ExpectRejected(r, "options.samples");
}

TEST(ApiBadInput, IntruderCountOverTheCapIsRejected) {
  auto r = SmallHeadOnRequest();
  for (int b = 1; b <= 256; ++b)
    *r.mutable_encounter()->add_intruders() = r.encounter().intruders(0);
  ASSERT_EQ(r.encounter().intruders_size(), 257);
  ExpectRejected(r, "encounter.intruders", "cap of 256");
}

TEST(ApiBadInput, UnreachableEndModeIsRejected) {
  auto r = SmallHeadOnRequest();
  // Only self-transitions: from CV (start) the end mode CT+1 cannot be reached.
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) Own(r)->add_allowed_transitions(i == j);
  Own(r)->set_end_mode(1);
  ExpectRejected(r, "ownship.end_mode", "cannot be reached");
}

TEST(ApiBadInput, IntruderWithoutEstimateIsRejected) {
  auto r = SmallHeadOnRequest();
  Intruder0(r)->clear_state();
  ExpectRejected(r, "encounter.intruders[0]: one of state, geodetic_state, filter or predicted is required");
}

}  // namespace
}  // namespace cdr::api
