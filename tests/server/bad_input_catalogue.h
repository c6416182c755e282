// The bad-input classes of docs/design.md#validation as data: each entry turns a valid request
// (tests/api/test_requests.h's SmallHeadOnRequest, N = 6, one intruder) into
// one bad request of a class, and names the field path and the reason the
// error message must contain. Used by the over-the-wire tests (gRPC and REST,
// tests/server/bad_input_wire_test.cc); the in-process entry point has its
// own cases in tests/api/bad_input_test.cc.
#ifndef CDR_TESTS_SERVER_BAD_INPUT_CATALOGUE_H_
#define CDR_TESTS_SERVER_BAD_INPUT_CATALOGUE_H_

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "cdr/v1/cdr.pb.h"
#include "tests/api/test_requests.h"

namespace cdr::server_test {

struct BadInput {
  std::string name;   // the bad-input class and the case
  std::function<void(v1::ResolveRequest&)> spoil;
  std::string field;  // the message names this field path
  std::string reason; // ... and says this
};

namespace bad_input_detail {

inline v1::Ownship* Own(v1::ResolveRequest& r) { return r.mutable_encounter()->mutable_ownship(); }
inline v1::Intruder* In0(v1::ResolveRequest& r) {
  return r.mutable_encounter()->mutable_intruders(0);
}
// diag(d) with (0, 1) = a and (1, 0) = b, as the 25 row-major values.
inline void SetCovariance(v1::StateEstimate* s, double d, double a, double b) {
  v1::Covariance* c = s->mutable_covariance();
  c->clear_row_major();
  for (int k = 0; k < 25; ++k) c->add_row_major(k / 5 == k % 5 ? d : 0.0);
  c->set_row_major(1, a);
  c->set_row_major(5, b);
}
// Intruder 0 as a two-component filter (modes CV and CT+1, weights 0.5).
inline void UseFilter(v1::ResolveRequest& r) {
  v1::Intruder* in = In0(r);
  const v1::StateEstimate state = in->state();
  for (int mode : {0, 1}) {
    v1::FilterComponent* c = in->mutable_filter()->add_components();
    c->set_mode(mode);
    c->set_weight(0.5);
    *c->mutable_state() = state;
  }
}

}  // namespace bad_input_detail

// The base request every entry spoils (valid: RESOLVED in a few ms).
inline v1::ResolveRequest CatalogueBaseRequest() { return testing::SmallHeadOnRequest(); }

// Every bad-input class that a well-formed message can carry, for a server
// with the default caps (intruders 64, horizon 40, modes 31, samples 100000,
// search depth 10^7).
inline std::vector<BadInput> BadInputCatalogue() {
  using namespace bad_input_detail;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  return {
      {"non-finite: NaN ownship position", [](auto& r) { Own(r)->mutable_state()->mutable_mean()->set_x_m(kNaN); },
       "encounter.ownship.state.mean", "not finite"},
      {"non-finite: infinite intruder velocity std-dev",
       [](auto& r) { In0(r)->mutable_state()->mutable_std_dev()->set_vx_mps(kInf); },
       "encounter.intruders[0].state.std_dev.vx_mps", "not a finite number"},
      {"non-finite: NaN step", [](auto& r) { r.mutable_encounter()->set_step_s(kNaN); },
       "encounter.step_s", ""},
      {"non-finite: -inf process noise",
       [](auto& r) { Own(r)->mutable_process_noise()->set_horizontal_mps2(-kInf); },
       "encounter.ownship.process_noise.horizontal_mps2", ""},
      {"magnitude: intruder velocity 1e200 m/s",
       [](auto& r) { In0(r)->mutable_state()->mutable_mean()->set_vx_mps(1e200); },
       "encounter.intruders[0].state.mean", "exceeds the cap"},
      {"magnitude: intruder process noise 1e150 m/s^2",
       [](auto& r) { In0(r)->mutable_process_noise()->set_horizontal_mps2(1e150); },
       "encounter.intruders[0].process_noise.horizontal_mps2", "exceeds the cap"},
      {"covariance: asymmetric",
       [](auto& r) { SetCovariance(In0(r)->mutable_state(), 100.0, 1.0, 2.0); },
       "encounter.intruders[0].state.covariance", "not symmetric"},
      {"covariance: not positive semi-definite",
       [](auto& r) { SetCovariance(Own(r)->mutable_state(), 1.0, 5.0, 5.0); },
       "encounter.ownship.state.covariance", "not positive semi-definite"},
      {"covariance: negative variance",
       [](auto& r) { SetCovariance(In0(r)->mutable_state(), -1.0, 0.0, 0.0); },
       "encounter.intruders[0].state.covariance", "not positive semi-definite"},
      {"covariance: 26 values",
       [](auto& r) {
         SetCovariance(Own(r)->mutable_state(), 1.0, 0.0, 0.0);
         Own(r)->mutable_state()->mutable_covariance()->add_row_major(1.0);
       },
       "encounter.ownship.state.covariance.row_major", "want 25"},
      {"weights: filter weights sum to 1.1",
       [](auto& r) {
         UseFilter(r);
         In0(r)->mutable_filter()->mutable_components(1)->set_weight(0.6);
       },
       "encounter.intruders[0].filter.components", "must sum to 1"},
      {"weights: initial mode probabilities sum to 0.9",
       [](auto& r) {
         for (double p : {0.5, 0.2, 0.2}) In0(r)->add_initial_mode_probabilities(p);
       },
       "encounter.intruders[0].initial_mode_probabilities", "must sum to 1"},
      {"weights: predicted step weights sum to 0.9",
       [](auto& r) {
         const v1::StateEstimate state = In0(r)->state();  // each component placed
         for (int n = 0; n < 6; ++n) {
           auto* c = In0(r)->mutable_predicted()->add_steps()->add_components();
           c->set_weight(n == 4 ? 0.9 : 1.0);
           *c->mutable_state() = state;
         }
       },
       "encounter.intruders[0].predicted.steps[4].components", "must sum to 1"},
      {"transition row sums to 1.1",
       [](auto& r) {
         for (double p : {0.8, 0.1, 0.1, 0.9, 0.2, 0.0, 0.9, 0.0, 0.1})
           In0(r)->add_transition_probabilities(p);
       },
       "encounter.intruders[0].transition_probabilities[row 1]", "must sum to 1"},
      {"mode index: filter component mode 3 of 3 modes",
       [](auto& r) {
         UseFilter(r);
         In0(r)->mutable_filter()->mutable_components(1)->set_mode(3);
       },
       "encounter.intruders[0].filter.components[1].mode", "not in 0..2"},
      {"mode index: plan mode 5 of 5 modes",
       [](auto& r) {
         for (uint32_t m : {0, 0, 5, 0, 0, 0}) Own(r)->add_plan(m);
       },
       "encounter.ownship.plan[2]", "not in 0..4"},
      {"mode index: start mode 4e9", [](auto& r) { Own(r)->set_start_mode(4'000'000'000u); },
       "encounter.ownship.start_mode", ""},
      {"unreachable end mode",
       [](auto& r) {
         for (int i = 0; i < 5; ++i)
           for (int j = 0; j < 5; ++j) Own(r)->add_allowed_transitions(i == j);
         Own(r)->set_end_mode(1);
       },
       "ownship.end_mode", "cannot be reached"},
      {"cap: horizon 41 over 40", [](auto& r) { r.mutable_encounter()->set_horizon_steps(41); },
       "encounter.horizon_steps", "cap of 40"},
      {"cap: horizon 4e9 (must not allocate)",
       [](auto& r) { r.mutable_encounter()->set_horizon_steps(4'000'000'000u); },
       "encounter.horizon_steps", "cap"},
      {"cap: samples 100001 over 100000", [](auto& r) { r.mutable_options()->set_samples(100'001); },
       "options.samples", "cap"},
      {"cap: 257 intruders over 256",
       [](auto& r) {
         for (int b = 1; b <= 256; ++b)
           *r.mutable_encounter()->add_intruders() = r.encounter().intruders(0);
       },
       "encounter.intruders", "cap of 256"},
      {"cap: 32 ownship modes over 31",
       [](auto& r) {
         for (int m = 0; m < 32; ++m) Own(r)->add_modes();
       },
       "encounter.ownship.modes", "cap of 31"},
      {"cap: search depth over 10^7",
       [](auto& r) { r.mutable_options()->set_max_search_depth(10'000'001); },
       "options.max_search_depth", "cap"},
      {"magnitude: step 600.0001 s (the value is not rounded)",
       [](auto& r) { r.mutable_encounter()->set_step_s(600.0001); }, "encounter.step_s",
       "600.0001 must be in (0, 600]"},
      {"magnitude: intruder given as a state 2e7 m from the origin",
       [](auto& r) { In0(r)->mutable_state()->mutable_mean()->set_y_m(2e7); },
       "encounter.intruders[0].state.mean", "20000000 m is beyond the cap"},
      {"cap: intruder id of 65 bytes over 64",
       [](auto& r) { In0(r)->set_id(std::string(65, 'x')); }, "encounter.intruders[0].id",
       "65 bytes exceed the cap of 64"},
      {"memory: 64 intruders x 100000 samples x 40 steps",
       [](auto& r) {
         for (int b = 1; b < 64; ++b)
           *r.mutable_encounter()->add_intruders() = r.encounter().intruders(0);
         r.mutable_encounter()->set_horizon_steps(40);
         Own(r)->clear_plan();
         r.mutable_options()->set_pc_method(v1::PC_METHOD_MONTE_CARLO);  // R is what costs
         r.mutable_options()->set_samples(100'000);
       },
       "options.samples", "per-request memory budget"},
      {"empty: no encounter", [](auto& r) { r.clear_encounter(); }, "encounter", "required"},
      {"empty: no ownship state", [](auto& r) { Own(r)->clear_state(); },
       "encounter.ownship.state", "required"},
      {"empty: intruder state without a mean", [](auto& r) { In0(r)->mutable_state()->clear_mean(); },
       "encounter.intruders[0].state.mean", "required"},
      {"empty: intruder without an estimate", [](auto& r) { In0(r)->clear_state(); },
       "encounter.intruders[0]", "one of state, geodetic_state, filter or predicted is required"},
      {"empty: filter without components",
       [](auto& r) {
         In0(r)->clear_state();
         In0(r)->mutable_filter();
       },
       "encounter.intruders[0].filter", ""},
  };
}

}  // namespace cdr::server_test

#endif  // CDR_TESTS_SERVER_BAD_INPUT_CATALOGUE_H_
