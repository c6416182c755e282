// Input validation (docs/design.md#validation): every bad-input class is kInvalidArgument
// naming the field path, through ValidateEncounter and PreparedEncounter.
#include "core/validation/validate.h"

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/resolver/prepared_encounter.h"
#include "core/trellis/trellis.h"
#include "tests/core/testing_encounters.h"
#include "tests/testing/status_matchers.h"

namespace cdr {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::StatusIs;
using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Two intruders: one from its filter, one given as a per-step prediction.
Encounter Valid() {
  Encounter e = testing::BasicEncounter(6);
  e.next_waypoint = Vector3d(50000, 0, 3000);
  e.ownship.allowed_transitions = testing::NoDirectReversalMask(e.ownship.modes);
  Intruder given;
  given.id = "given";
  for (int n = 0; n < 6; ++n) {
    Gaussian a, b;
    a.mean = testing::StateVector(20000 - 1000 * n, 0, 500, 0, 3000);
    a.covariance = testing::DiagonalCovariance(100, 0, 0);
    b.mean = a.mean;
    b.mean[kY] += 800;
    b.covariance = a.covariance;
    given.predicted.push_back({{0.6, a}, {0.4, b}});
  }
  e.intruders.push_back(given);
  return e;
}

struct BadCase {
  std::string what;
  std::function<void(Encounter&)> mutate;
  std::string field;   // the field path the message must name
  std::string reason;  // and a word of the reason
};

std::vector<BadCase> BadCases() {
  return {
      // Non-finite numbers.
      {"ownship mean NaN", [](Encounter& e) { e.ownship.state.mean[kVx] = kNaN; },
       "encounter.ownship.state.mean", "finite"},
      {"ownship covariance inf", [](Encounter& e) { e.ownship.state.covariance(2, 2) = kInf; },
       "encounter.ownship.state.covariance", "finite"},
      {"intruder mean inf", [](Encounter& e) { e.intruders[0].filter[1].state.mean[kX] = -kInf; },
       "encounter.intruders[0].filter.components[1].state.mean", "finite"},
      {"predicted covariance NaN",
       [](Encounter& e) { e.intruders[1].predicted[3][1].state.covariance(0, 0) = kNaN; },
       "encounter.intruders[1].predicted.steps[3].components[1].state.covariance", "finite"},
      {"step NaN", [](Encounter& e) { e.step_s = kNaN; }, "encounter.step_s", "finite"},
      {"zone inf", [](Encounter& e) { e.zone.vertical_m = kInf; }, "encounter.zone.vertical_m", "finite"},
      {"turn rate NaN", [](Encounter& e) { e.ownship.modes[2].turn_rate_deg_s = kNaN; },
       "encounter.ownship.modes[2].turn_rate_deg_s", "finite"},
      {"intruder vertical rate inf", [](Encounter& e) { e.intruders[0].modes[1].vertical_rate_mps = kInf; },
       "encounter.intruders[0].modes[1].vertical_rate_mps", "finite"},
      {"cost NaN", [](Encounter& e) { e.ownship.transition_cost[7] = kNaN; },
       "encounter.ownship.transition_cost.matrix[7]", "finite"},
      {"noise NaN", [](Encounter& e) { e.intruders[0].noise.horizontal_mps2 = kNaN; },
       "encounter.intruders[0].process_noise.horizontal_mps2", "finite"},
      {"ownship noise negative", [](Encounter& e) { e.ownship.noise.vertical_mps2 = -1; },
       "encounter.ownship.process_noise.vertical_mps2", "negative"},
      {"waypoint NaN", [](Encounter& e) { e.next_waypoint = Vector3d(1, kNaN, 2); },
       "encounter.next_waypoint", "finite"},
      {"filter weight NaN", [](Encounter& e) { e.intruders[0].filter[0].weight = kNaN; },
       "encounter.intruders[0].filter.components[].weight", "finite"},
      // Covariances that are not symmetric positive semi-definite.
      {"ownship asymmetric",
       [](Encounter& e) { e.ownship.state.covariance(kX, kVx) = 5.0; },
       "encounter.ownship.state.covariance", "symmetric"},
      {"intruder asymmetric",
       [](Encounter& e) { e.intruders[0].filter[2].state.covariance(kVy, kY) = -1.0; },
       "encounter.intruders[0].filter.components[2].state.covariance", "symmetric"},
      {"ownship negative variance", [](Encounter& e) { e.ownship.state.covariance(kVy, kVy) = -1.0; },
       "encounter.ownship.state.covariance", "positive semi-definite"},
      {"intruder indefinite",
       [](Encounter& e) {
         // Symmetric, positive diagonal, but correlation 2: eigenvalue < 0.
         Matrix5d& p = e.intruders[0].filter[0].state.covariance;
         p(kX, kY) = p(kY, kX) = 2 * std::sqrt(p(kX, kX) * p(kY, kY));
       },
       "encounter.intruders[0].filter.components[0].state.covariance", "positive semi-definite"},
      {"predicted indefinite",
       [](Encounter& e) { e.intruders[1].predicted[0][0].state.covariance(kZ, kZ) = -4.0; },
       "encounter.intruders[1].predicted.steps[0].components[0].state.covariance", "positive semi-definite"},
      // Weights and transition rows that do not sum to 1.
      {"filter weights 0.95", [](Encounter& e) { e.intruders[0].filter[2].weight = 0.05; },
       "encounter.intruders[0].filter.components[].weight", "sum"},
      {"filter weight negative",
       [](Encounter& e) {
         e.intruders[0].filter[1].weight = -0.1;
         e.intruders[0].filter[2].weight = 0.3;
       },
       "encounter.intruders[0].filter.components[].weight", "negative"},
      {"predicted weights 1.1", [](Encounter& e) { e.intruders[1].predicted[5][0].weight = 0.7; },
       "encounter.intruders[1].predicted.steps[5].components[].weight", "sum"},
      {"transition row 1 sums to 0.9", [](Encounter& e) { e.intruders[0].transition_probabilities[4] = 0.0; },
       "encounter.intruders[0].transition_probabilities[row 1]", "sum"},
      {"transition row 2 negative",
       [](Encounter& e) {
         e.intruders[0].transition_probabilities[6] = 1.2;
         e.intruders[0].transition_probabilities[7] = -0.3;
       },
       "encounter.intruders[0].transition_probabilities[row 2]", "negative"},
      {"transition matrix size", [](Encounter& e) { e.intruders[0].transition_probabilities.pop_back(); },
       "encounter.intruders[0].transition_probabilities", "M x M"},
      // Unknown mode indices.
      {"filter mode 3 of 3", [](Encounter& e) { e.intruders[0].filter[2].mode = 3; },
       "encounter.intruders[0].filter.components[2].mode", "mode index 3"},
      {"filter mode -1", [](Encounter& e) { e.intruders[0].filter[0].mode = -1; },
       "encounter.intruders[0].filter.components[0].mode", "mode index -1"},
      {"plan mode 5 of 5", [](Encounter& e) { e.ownship.plan[4] = 5; }, "encounter.ownship.plan[4]",
       "mode index 5"},
      {"start mode", [](Encounter& e) { e.ownship.start_mode = 7; }, "encounter.ownship.start_mode",
       "mode index 7"},
      {"end mode", [](Encounter& e) { e.ownship.end_mode = -2; }, "encounter.ownship.end_mode",
       "mode index -2"},
      {"plan length", [](Encounter& e) { e.ownship.plan.pop_back(); }, "encounter.ownship.plan", "6"},
      // Caps: horizon, intruders, modes, components.
      {"horizon 41",
       [](Encounter& e) {
         e.horizon_steps = 41;
         e.ownship.plan.assign(41, 0);
       },
       "encounter.horizon_steps", "cap of 40"},
      {"horizon 0", [](Encounter& e) { e.horizon_steps = 0; }, "encounter.horizon_steps", "at least 1"},
      {"257 intruders",
       [](Encounter& e) {
         while (e.intruders.size() < 257) e.intruders.push_back(e.intruders[0]);
       },
       "encounter.intruders", "cap of 256"},
      {"32 ownship modes",
       [](Encounter& e) {
         e.ownship.modes.assign(32, FlightMode{"CV", 0, 0});
         e.ownship.transition_cost.assign(32 * 32, 0.0);
         e.ownship.allowed_transitions.clear();
       },
       "encounter.ownship.modes", "cap of 31"},
      {"32 intruder modes",
       [](Encounter& e) {
         Intruder& in = e.intruders[0];
         in.modes.assign(32, FlightMode{"CV", 0, 0});
         in.transition_probabilities.assign(32 * 32, 0.0);
         for (int i = 0; i < 32; ++i) in.transition_probabilities[i * 32] = 1.0;
       },
       "encounter.intruders[0].modes", "cap of 31"},
      {"65 filter components",
       [](Encounter& e) {
         Intruder& in = e.intruders[0];
         const FilterComponent c = in.filter[0];
         in.filter.assign(65, c);
         for (auto& f : in.filter) f.weight = 1.0 / 65;
       },
       "encounter.intruders[0].filter.components", "cap of 64"},
      {"position beyond the coordinate cap", [](Encounter& e) { e.intruders[0].filter[0].state.mean[kY] = 2e7; },
       "encounter.intruders[0].filter.components[0].state.mean", "beyond"},
      // Sizes and other ranges.
      {"cost matrix size", [](Encounter& e) { e.ownship.transition_cost.resize(24); },
       "encounter.ownship.transition_cost.matrix", "M x M"},
      {"negative cost", [](Encounter& e) { e.ownship.transition_cost[3] = -1.0; },
       "encounter.ownship.transition_cost.matrix[3]", "negative"},
      {"mask size", [](Encounter& e) { e.ownship.allowed_transitions.resize(20); },
       "encounter.ownship.allowed_transitions", "M x M"},
      {"no ownship modes", [](Encounter& e) { e.ownship.modes.clear(); }, "encounter.ownship.modes",
       "at least one"},
      {"no filter", [](Encounter& e) { e.intruders[0].filter.clear(); },
       "encounter.intruders[0].filter.components", "at least one"},
      {"too few predicted steps", [](Encounter& e) { e.intruders[1].predicted.resize(5); },
       "encounter.intruders[1].predicted.steps", "horizon"},
      {"empty predicted step", [](Encounter& e) { e.intruders[1].predicted[2].clear(); },
       "encounter.intruders[1].predicted.steps[2].components", "at least one"},
      {"zero zone", [](Encounter& e) { e.zone.horizontal_m = 0; }, "encounter.zone.horizontal_m", "positive"},
      {"negative step", [](Encounter& e) { e.step_s = -5; }, "encounter.step_s", "seconds"},
      {"turn rate 200", [](Encounter& e) { e.ownship.modes[1].turn_rate_deg_s = 200; },
       "encounter.ownship.modes[1].turn_rate_deg_s", "180"},
  };
}

TEST(ValidateEncounter, AcceptsTheValidEncounter) {
  EXPECT_THAT(ValidateEncounter(Valid()), IsOk());
  EXPECT_THAT(PreparedEncounter::Create(Valid(), {}), IsOk());
}

TEST(ValidateEncounter, EveryBadInputClassIsInvalidArgumentNamingTheField) {
  for (const BadCase& c : BadCases()) {
    Encounter e = Valid();
    c.mutate(e);
    EXPECT_THAT(ValidateEncounter(e),
                StatusIs(absl::StatusCode::kInvalidArgument, AllOf(HasSubstr(c.field), HasSubstr(c.reason))))
        << c.what;
    // The same error before any work starts.
    EXPECT_THAT(PreparedEncounter::Create(e, {}),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(c.field)))
        << c.what;
  }
}

TEST(ValidateEncounter, CapsAreConfigurable) {
  EncounterCaps caps;
  caps.max_intruders = 1;
  EXPECT_THAT(ValidateEncounter(Valid(), caps),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("encounter.intruders")));
  caps = {};
  caps.max_horizon_steps = 5;
  EXPECT_THAT(ValidateEncounter(Valid(), caps),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("encounter.horizon_steps")));
  caps = {};
  caps.max_modes = 4;
  EXPECT_THAT(ValidateEncounter(Valid(), caps),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("encounter.ownship.modes")));
  caps = {};
  caps.max_predicted_components = 1;
  EXPECT_THAT(ValidateEncounter(Valid(), caps),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("encounter.intruders[1].predicted.steps[0]")));
  // Sample count cap (options).
  ResolverOptions options;
  options.samples = 100'001;  // over the default cap of 100'000
  EXPECT_THAT(PreparedEncounter::Create(Valid(), options),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("options.samples")));
  options.max_samples = 50;
  options.samples = 51;
  EXPECT_THAT(PreparedEncounter::Create(Valid(), options),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("options.samples")));
  options.samples = 50;
  EXPECT_THAT(PreparedEncounter::Create(Valid(), options), IsOk());
}

TEST(ValidateEncounter, ToleratesRoundingButNotRealErrors) {
  Encounter e = Valid();
  // Weights off by 1e-9 (rounding in the filter) are accepted.
  e.intruders[0].filter[0].weight += 1e-9;
  // Symmetric to 1e-12 relative.
  e.ownship.state.covariance(kX, kY) = 1e-10;
  e.ownship.state.covariance(kY, kX) = 0.0;
  // PSD with a zero eigenvalue (z not uncertain) is fine.
  e.ownship.state.covariance(kZ, kZ) = 0.0;
  EXPECT_THAT(ValidateEncounter(e), IsOk());
  e.intruders[0].filter[0].weight += 1e-4;
  EXPECT_THAT(ValidateEncounter(e), StatusIs(absl::StatusCode::kInvalidArgument));
}

TEST(ValidateEncounter, UnreachableEndModeIsRejectedNamingTheEndMode) {
  Encounter e = Valid();
  // Paper mask, end in R2 (mode 4): reachable from CV. Forbid every way into
  // mode 4: then no path can end there.
  e.ownship.end_mode = 4;
  e.ownship.plan.back() = 4;
  ASSERT_THAT(PreparedEncounter::Create(e, {}), IsOk());
  for (int i = 0; i < 5; ++i) e.ownship.allowed_transitions[i * 5 + 4] = false;
  EXPECT_THAT(ValidateEncounter(e), IsOk()) << "reachability is the trellis' check";
  EXPECT_THAT(PreparedEncounter::Create(e, {}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("end_mode")));
  // Horizon too short: with the paper mask, L1 -> R1 needs a CV step between.
  Encounter short_e = Valid();
  short_e.ownship.start_mode = 1;
  short_e.ownship.end_mode = 2;
  short_e.horizon_steps = 1;
  short_e.ownship.plan = {2};
  short_e.intruders.pop_back();
  EXPECT_THAT(PreparedEncounter::Create(short_e, {}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("end_mode")));
  EXPECT_THAT(Trellis::Create(5, 1, 1, 2, short_e.ownship.transition_cost, short_e.ownship.allowed_transitions),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("end_mode")));
  EXPECT_THAT(Trellis::Create(5, 2, 1, 2, short_e.ownship.transition_cost, short_e.ownship.allowed_transitions),
              IsOk());
}

// Like every validation error, the trellis' reachability error (passed
// through by PreparedEncounter::Create) names the full wire path (validate.h).
TEST(PreparedEncounter, UnreachableEndModeErrorNamesTheFullFieldPath) {
  Encounter e = Valid();
  e.ownship.end_mode = 4;
  e.ownship.plan.back() = 4;
  for (int i = 0; i < 5; ++i) e.ownship.allowed_transitions[i * 5 + 4] = false;
  EXPECT_THAT(PreparedEncounter::Create(e, {}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("encounter.ownship.end_mode")));
}

// The physical magnitude caps of validate.h, one row per capped field: the
// value at the cap is accepted, the next double above it and a huge finite
// value of the kind proto_request_fuzzer found (1e300, 1e200, 1e150: every
// number finite, the predicted positions overflowing to inf/NaN) are rejected
// naming the field and the cap.
struct CapCase {
  std::string what;
  std::function<void(Encounter&, double)> set;
  double cap;
  double huge;
  std::string field;
};

// Symmetric entry (i, j) of a covariance, with both diagonals at their caps so
// that an off-diagonal at its cap is still positive semi-definite.
void SetOffDiagonal(Matrix5d& p, int i, int j, double v) {
  p(i, i) = std::pow(i == kVx || i == kVy ? kMaxVelocityStdDevMps : kMaxPositionStdDevM, 2);
  p(j, j) = std::pow(j == kVx || j == kVy ? kMaxVelocityStdDevMps : kMaxPositionStdDevM, 2);
  p(i, j) = p(j, i) = v;
}

std::vector<CapCase> CapCases() {
  const double pos_var = kMaxPositionStdDevM * kMaxPositionStdDevM;
  const double vel_var = kMaxVelocityStdDevMps * kMaxVelocityStdDevMps;
  return {
      {"ownship position", [](Encounter& e, double v) { e.ownship.state.mean[kX] = v; },
       kMaxAbsCoordinateM, 1e300, "encounter.ownship.state.mean"},
      {"ownship velocity", [](Encounter& e, double v) { e.ownship.state.mean[kVx] = v; },
       kMaxSpeedMps, 1e200, "encounter.ownship.state.mean"},
      {"filter velocity", [](Encounter& e, double v) { e.intruders[0].filter[1].state.mean[kVy] = -v; },
       kMaxSpeedMps, 1e200, "encounter.intruders[0].filter.components[1].state.mean"},
      {"predicted velocity",
       [](Encounter& e, double v) { e.intruders[1].predicted[2][0].state.mean[kVx] = v; },
       kMaxSpeedMps, 1e200, "encounter.intruders[1].predicted.steps[2].components[0].state.mean"},
      {"ownship position variance", [](Encounter& e, double v) { e.ownship.state.covariance(kX, kX) = v; },
       pos_var, 1e300, "encounter.ownship.state.covariance"},
      {"ownship velocity variance", [](Encounter& e, double v) { e.ownship.state.covariance(kVy, kVy) = v; },
       vel_var, 1e300, "encounter.ownship.state.covariance"},
      {"filter velocity variance",
       [](Encounter& e, double v) { e.intruders[0].filter[2].state.covariance(kVx, kVx) = v; },
       vel_var, 1e300, "encounter.intruders[0].filter.components[2].state.covariance"},
      {"predicted z variance",
       [](Encounter& e, double v) { e.intruders[1].predicted[5][1].state.covariance(kZ, kZ) = v; },
       pos_var, 1e300, "encounter.intruders[1].predicted.steps[5].components[1].state.covariance"},
      {"position-velocity covariance",
       [](Encounter& e, double v) { SetOffDiagonal(e.ownship.state.covariance, kX, kVx, v); },
       kMaxPositionStdDevM * kMaxVelocityStdDevMps, 1e300, "encounter.ownship.state.covariance"},
      {"filter x-y covariance",
       [](Encounter& e, double v) { SetOffDiagonal(e.intruders[0].filter[0].state.covariance, kX, kY, -v); },
       pos_var, 1e300, "encounter.intruders[0].filter.components[0].state.covariance"},
      {"ownship q horizontal", [](Encounter& e, double v) { e.ownship.noise.horizontal_mps2 = v; },
       kMaxProcessNoiseMps2, 1e150, "encounter.ownship.process_noise.horizontal_mps2"},
      {"intruder q vertical", [](Encounter& e, double v) { e.intruders[0].noise.vertical_mps2 = v; },
       kMaxProcessNoiseMps2, 1e150, "encounter.intruders[0].process_noise.vertical_mps2"},
      {"predicted intruder q", [](Encounter& e, double v) { e.intruders[1].noise.horizontal_mps2 = v; },
       kMaxProcessNoiseMps2, 1e150, "encounter.intruders[1].process_noise.horizontal_mps2"},
      {"ownship vertical rate", [](Encounter& e, double v) { e.ownship.modes[3].vertical_rate_mps = v; },
       kMaxVerticalRateMps, 1e200, "encounter.ownship.modes[3].vertical_rate_mps"},
      {"intruder vertical rate", [](Encounter& e, double v) { e.intruders[0].modes[2].vertical_rate_mps = -v; },
       kMaxVerticalRateMps, 1e200, "encounter.intruders[0].modes[2].vertical_rate_mps"},
      {"intruder turn rate", [](Encounter& e, double v) { e.intruders[0].modes[1].turn_rate_deg_s = v; },
       kMaxTurnRateDegS, 1e300, "encounter.intruders[0].modes[1].turn_rate_deg_s"},
      {"step", [](Encounter& e, double v) { e.step_s = v; }, kMaxStepS, 1e300, "encounter.step_s"},
      {"zone horizontal", [](Encounter& e, double v) { e.zone.horizontal_m = v; }, kMaxZoneRadiusM,
       1e300, "encounter.zone.horizontal_m"},
      {"zone vertical", [](Encounter& e, double v) { e.zone.vertical_m = v; }, kMaxZoneRadiusM, 1e300,
       "encounter.zone.vertical_m"},
      {"transition cost", [](Encounter& e, double v) { e.ownship.transition_cost[7] = v; },
       kMaxTransitionCost, 1e300, "encounter.ownship.transition_cost.matrix[7]"},
      {"waypoint", [](Encounter& e, double v) { e.next_waypoint = Vector3d(0, -v, 0); },
       kMaxAbsCoordinateM, 1e300, "encounter.next_waypoint"},
  };
}

TEST(ValidateEncounter, HugeFiniteMagnitudesAreRejectedAtTheirCaps) {
  for (const CapCase& c : CapCases()) {
    Encounter at_cap = Valid();
    c.set(at_cap, c.cap);
    EXPECT_THAT(ValidateEncounter(at_cap), IsOk()) << c.what << " at the cap " << c.cap;
    for (const double v : {std::nextafter(c.cap, kInf), c.huge}) {
      Encounter e = Valid();
      c.set(e, v);
      EXPECT_THAT(ValidateEncounter(e), StatusIs(absl::StatusCode::kInvalidArgument,
                                                 AllOf(HasSubstr(c.field + ": "), HasSubstr("cap"))))
          << c.what << " = " << v;
      EXPECT_THAT(PreparedEncounter::Create(e, {}),
                  StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(c.field + ": ")))
          << c.what << " = " << v;
    }
  }
}

TEST(ValidateEncounter, TinyZoneRadiiAreRejected) {
  for (const double v : {std::nextafter(kMinZoneRadiusM, 0.0), 1e-300}) {
    Encounter e = Valid();
    e.zone.horizontal_m = v;
    EXPECT_THAT(ValidateEncounter(e), StatusIs(absl::StatusCode::kInvalidArgument,
                                               AllOf(HasSubstr("encounter.zone.horizontal_m: "),
                                                     HasSubstr("cap"))));
    e = Valid();
    e.zone.vertical_m = v;
    EXPECT_THAT(ValidateEncounter(e), StatusIs(absl::StatusCode::kInvalidArgument,
                                               HasSubstr("encounter.zone.vertical_m: ")));
  }
  Encounter e = Valid();
  e.zone = {kMinZoneRadiusM, kMinZoneRadiusM};
  EXPECT_THAT(ValidateEncounter(e), IsOk());
}

TEST(ValidateEncounter, LookAheadIsCappedEvenWhenTheHorizonCapIsRaised) {
  EncounterCaps caps;
  caps.max_horizon_steps = 1000;
  Encounter e = Valid();
  e.intruders.pop_back();  // the given prediction has only 6 steps
  e.step_s = kMaxStepS;
  e.horizon_steps = static_cast<int>(kMaxLookAheadS / kMaxStepS);
  e.ownship.plan.assign(e.horizon_steps, 0);
  EXPECT_THAT(ValidateEncounter(e, caps), IsOk());
  e.horizon_steps += 1;
  e.ownship.plan.assign(e.horizon_steps, 0);
  EXPECT_THAT(ValidateEncounter(e, caps),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       AllOf(HasSubstr("encounter.horizon_steps: "), HasSubstr("cap of 24000 s"))));
}

TEST(ValidateEncounter, CoordinateCapMayBeLoweredButNotRaised) {
  EncounterCaps caps;
  caps.max_abs_coordinate_m = 1e300;
  Encounter e = Valid();
  e.ownship.state.mean[kY] = 2 * kMaxAbsCoordinateM;
  EXPECT_THAT(ValidateEncounter(e, caps),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("encounter.ownship.state.mean: ")));
  caps.max_abs_coordinate_m = 1e3;
  EXPECT_THAT(ValidateEncounter(Valid(), caps),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("cap of 1000 m")));
}

TEST(ValidateBuildingBlocks, StandardDeviationsAreCappedPerEntry) {
  EXPECT_THAT(ValidateStdDev(kMaxPositionStdDevM, kX, "s.x_m"), IsOk());
  EXPECT_THAT(ValidateStdDev(kMaxVelocityStdDevMps, kVy, "s.vy_mps"), IsOk());
  EXPECT_THAT(ValidateStdDev(0.0, kZ, "s.z_m"), IsOk());
  EXPECT_THAT(ValidateStdDev(kMaxPositionStdDevM, kVx, "s.vx_mps"),
              StatusIs(absl::StatusCode::kInvalidArgument, AllOf(HasSubstr("s.vx_mps: "), HasSubstr("cap"))));
  EXPECT_THAT(ValidateStdDev(1e150, kZ, "s.z_m"),
              StatusIs(absl::StatusCode::kInvalidArgument, AllOf(HasSubstr("s.z_m: "), HasSubstr("cap"))));
  EXPECT_THAT(ValidateStdDev(-1.0, kX, "s.x_m"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("negative")));
  EXPECT_THAT(ValidateStdDev(kInf, kX, "s.x_m"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("finite")));
}

TEST(ValidateBuildingBlocks, NameThePathTheyAreGiven) {
  EXPECT_THAT(ValidateFinite(kNaN, "a.b"), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("a.b")));
  EXPECT_THAT(ValidateFinite(1.0, "a.b"), IsOk());
  EXPECT_THAT(ValidateProbabilities({0.5, 0.25}, "w"), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("w")));
  EXPECT_THAT(ValidateProbabilities({0.5, 0.5}, "w"), IsOk());
  Gaussian g;
  g.covariance(0, 0) = -1;
  EXPECT_THAT(ValidateGaussian(g, "x.state"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("x.state.covariance")));
}

}  // namespace
}  // namespace cdr
