// The physical caps of core/validation/validate.h are safe, not guessed: an
// encounter with every magnitude at its cap (the largest accepted values)
// passes validation and goes through the whole engine (cdr::Detect and
// cdr::Resolve with each PC method) to a finite, well-formed answer, and the
// float intermediates of the Monte Carlo kernel stay inside float range.
#include <cfloat>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "absl/time/clock.h"
#include "core/resolver/resolver.h"
#include "core/validation/validate.h"
#include "tests/core/testing_encounters.h"
#include "tests/testing/status_matchers.h"

namespace cdr {
namespace {

using ::cdr::testing::IsOk;

constexpr double kPosVar = kMaxPositionStdDevM * kMaxPositionStdDevM;
constexpr double kVelVar = kMaxVelocityStdDevMps * kMaxVelocityStdDevMps;

// Covariance with every diagonal entry at its cap and position-velocity
// correlation `rho` on each horizontal axis (positive semi-definite for |rho| <= 1).
Matrix5d CovarianceAtCaps(double rho) {
  Matrix5d p = Matrix5d::Zero();
  p(kX, kX) = p(kY, kY) = p(kZ, kZ) = kPosVar;
  p(kVx, kVx) = p(kVy, kVy) = kVelVar;
  p(kX, kVx) = p(kVx, kX) = p(kY, kVy) = p(kVy, kY) = rho * std::sqrt(kPosVar * kVelVar);
  return p;
}

// Every magnitude at its cap: look-ahead N T = kMaxLookAheadS at the largest
// step, the smallest zone (the largest Lambda), positions, speeds, turn and
// vertical rates, q, covariances and costs at their caps, one intruder from
// its filter and one given as a per-step prediction.
Encounter EncounterAtCaps(int horizon, double step_s, ProtectedZone zone) {
  Encounter e;
  e.step_s = step_s;
  e.horizon_steps = horizon;
  e.zone = zone;
  const double c = kMaxAbsCoordinateM, v = kMaxSpeedMps, w = kMaxTurnRateDegS,
               h = kMaxVerticalRateMps, q = kMaxProcessNoiseMps2;
  Ownship& own = e.ownship;
  own.state.mean = testing::StateVector(c, v, -c, v, c);
  own.state.covariance = CovarianceAtCaps(0.9);
  own.modes = {{"CV", 0, 0}, {"L", w, h}, {"R", -w, -h}, {"CC", 0, h}, {"CD", 0, -h}};
  own.noise = {q, q};
  const int m = static_cast<int>(own.modes.size());
  own.transition_cost.assign(m * m, kMaxTransitionCost);
  for (int i = 0; i < m; ++i) own.transition_cost[i * m + i] = 0.0;
  own.start_mode = 0;
  own.end_mode = 0;
  for (int n = 0; n < horizon; ++n) own.plan.push_back(n + 1 == horizon ? 0 : 1 + n % 4);

  Gaussian b;
  b.mean = testing::StateVector(-c, -v, c, -v, -c);
  b.covariance = CovarianceAtCaps(-0.9);
  Intruder filtered = testing::PaperIntruder(b, q, q);
  filtered.id = "filtered";
  filtered.modes = {{"CV", 0, 0}, {"L", w, h}, {"R", -w, -h}};
  e.intruders.push_back(filtered);

  Intruder given;
  given.id = "given";
  given.noise = {q, q};
  for (int n = 0; n < horizon; ++n) {
    PredictedComponent near{0.5, Gaussian{testing::StateVector(c, v, c, -v, c), CovarianceAtCaps(0.5)}};
    PredictedComponent far{0.5, Gaussian{testing::StateVector(-c, v, -c, v, -c), CovarianceAtCaps(0)}};
    given.predicted.push_back({near, far});
  }
  e.intruders.push_back(given);
  e.next_waypoint = Vector3d(c, -c, c);
  return e;
}

// Values at the caps that still describe a conflict: positions and speeds at
// their caps, the intruder's estimate on top of the ownship's, the largest
// zone, covariance diagonals at their caps, no process noise, T = 1 s.
Encounter ConflictAtCaps(int horizon) {
  Encounter e = EncounterAtCaps(horizon, 1.0, {kMaxZoneRadiusM, kMaxZoneRadiusM});
  e.ownship.noise = {0.0, 0.0};
  e.ownship.state.covariance = CovarianceAtCaps(0.0);
  e.intruders.pop_back();
  Intruder& in = e.intruders[0];
  in.noise = {0.0, 0.0};
  for (FilterComponent& c : in.filter) {
    c.state.mean = e.ownship.state.mean;
    c.state.covariance = CovarianceAtCaps(0.0);
  }
  return e;
}

ResolverOptions Options(PcMethod method, int samples) {
  ResolverOptions o;
  o.pc_method = method;
  o.samples = samples;
  if (method == PcMethod::kMonteCarloConfidence) o.confidence_level = 0.95;
  o.limits.max_pc_checks = 2'000;
  o.limits.max_nodes = 20'000;
  o.limits.deadline = absl::Now() + absl::Seconds(20);  // a bound on the run, never reached here
  return o;
}

bool Finite(const Gaussian& g) { return g.mean.allFinite() && g.covariance.allFinite(); }

// A plan assessment is well formed: N modes, the track at steps 0..N finite,
// every PC (and bound) a finite probability.
void ExpectWellFormed(const PlanEvaluation& plan, const Encounter& e, const char* what) {
  EXPECT_EQ(plan.modes.size(), static_cast<size_t>(e.horizon_steps)) << what;
  ASSERT_EQ(plan.track.size(), static_cast<size_t>(e.horizon_steps + 1)) << what;
  for (const Gaussian& g : plan.track) EXPECT_TRUE(Finite(g)) << what;
  EXPECT_TRUE(plan.pc.max_pc >= 0.0 && plan.pc.max_pc <= 1.0) << what << " " << plan.pc.max_pc;
  ASSERT_EQ(plan.pc.pc.size(), e.intruders.size()) << what;
  for (const auto& table : {plan.pc.pc, plan.pc.pc_upper_bound})
    for (const std::vector<double>& row : table)
      for (const double pc : row) EXPECT_TRUE(pc >= 0.0 && pc <= 1.0) << what << " " << pc;
  for (const std::vector<double>& row : plan.pc.pc_error_bound)
    for (const double err : row) EXPECT_TRUE(std::isfinite(err) && err >= 0.0) << what << " " << err;
}

// Detect and Resolve succeed with well-formed plans; returns the termination.
Termination ExpectFiniteAnswers(const Encounter& e, const ResolverOptions& options,
                                const char* what) {
  const absl::StatusOr<DetectionResult> detected = Detect(e, options);
  EXPECT_THAT(detected, IsOk()) << what;
  if (!detected.ok()) return Termination::kNoConflict;
  ExpectWellFormed(detected->current_plan, e, what);
  EXPECT_TRUE(std::isfinite(detected->current_plan.cost)) << what;

  const absl::StatusOr<Resolution> resolved = Resolve(e, options);
  EXPECT_THAT(resolved, IsOk()) << what;
  if (!resolved.ok()) return Termination::kNoConflict;
  EXPECT_EQ(resolved->safe, resolved->termination == Termination::kNoConflict ||
                                resolved->termination == Termination::kResolved)
      << what;
  ExpectWellFormed(resolved->current_plan, e, what);
  ExpectWellFormed(resolved->maneuver, e, what);
  EXPECT_TRUE(std::isfinite(resolved->maneuver.cost)) << what;
  EXPECT_TRUE(resolved->guidance.has_value() && std::isfinite(resolved->guidance->bearing_deg) &&
              std::isfinite(resolved->guidance->distance_m) &&
              std::isfinite(resolved->guidance->vertical_offset_m))
      << what;
  return resolved->termination;
}

TEST(CapsSafety, EncounterAtEveryCapIsValid) {
  const Encounter e = EncounterAtCaps(40, kMaxStepS, {kMinZoneRadiusM, kMinZoneRadiusM});
  ASSERT_EQ(e.horizon_steps * e.step_s, kMaxLookAheadS);
  EXPECT_THAT(ValidateEncounter(e), IsOk());
  EXPECT_THAT(ValidateEncounter(EncounterAtCaps(40, kMaxStepS, {kMaxZoneRadiusM, kMaxZoneRadiusM})),
              IsOk());
}

// The Monte Carlo kernel works in float on Lambda-scaled positions relative to
// a per-step reference (core/probability/monte_carlo_pc.cc): the largest
// scaled offset between any two samples, squared and summed over three axes,
// must stay inside float range.
TEST(CapsSafety, MonteCarloSamplesAtTheCapsStayInsideFloatRange) {
  const Encounter e = EncounterAtCaps(40, kMaxStepS, {kMinZoneRadiusM, kMinZoneRadiusM});
  const absl::StatusOr<PreparedEncounter> prepared =
      PreparedEncounter::Create(e, Options(PcMethod::kMonteCarlo, 1000));
  ASSERT_THAT(prepared, IsOk());
  ASSERT_EQ(prepared->clouds().size(), e.intruders.size());
  double largest = 0.0;
  for (const SampleCloud& cloud : prepared->clouds())
    for (const std::vector<double>* axis : {&cloud.x, &cloud.y, &cloud.z})
      for (const double p : *axis) {
        ASSERT_TRUE(std::isfinite(p));
        largest = std::max(largest, std::abs(p) / kMinZoneRadiusM);
      }
  // Ownship offsets are bounded the same way (its track, below); 2x for the
  // difference of two points, 3 axes, and a factor 1e6 of margin.
  const absl::StatusOr<PlanEvaluation> plan = prepared->Evaluate(e.ownship.plan);
  ASSERT_THAT(plan, IsOk());
  for (const Gaussian& g : plan->track) {
    ASSERT_TRUE(Finite(g));
    for (int k : {kX, kY, kZ})
      largest = std::max(largest, (std::abs(g.mean[k]) + 9 * std::sqrt(g.covariance(k, k))) /
                                      kMinZoneRadiusM);
  }
  EXPECT_LT(3 * (2 * largest) * (2 * largest), FLT_MAX / 1e6) << "largest scaled offset " << largest;
}

TEST(CapsSafety, WholeEngineAtTheCapsGivesFiniteAnswersWithEveryPcMethod) {
  for (const ProtectedZone zone : {ProtectedZone{kMinZoneRadiusM, kMinZoneRadiusM},
                                   ProtectedZone{kMaxZoneRadiusM, kMaxZoneRadiusM}}) {
    const Encounter e = EncounterAtCaps(40, kMaxStepS, zone);
    ExpectFiniteAnswers(e, Options(PcMethod::kMonteCarlo, 1000), "Monte Carlo, N = 40");
    ExpectFiniteAnswers(e, Options(PcMethod::kMonteCarloConfidence, 3000), "confidence, N = 40");
    // The exact mixture expansion grows as 3^n: at N = 40 it would hold up to
    // max_components per step; N = 10 at the largest step (6000 s) instead.
    const Encounter short_e = EncounterAtCaps(10, kMaxStepS, zone);
    ExpectFiniteAnswers(short_e, Options(PcMethod::kExact, 1000), "exact, N = 10");
  }
  // A conflict at the caps makes the search run (every plan conflicts here).
  const Encounter conflict = ConflictAtCaps(10);
  for (const PcMethod method :
       {PcMethod::kMonteCarlo, PcMethod::kMonteCarloConfidence, PcMethod::kExact})
    EXPECT_NE(ExpectFiniteAnswers(conflict, Options(method, 3000), "conflict at the caps"),
              Termination::kNoConflict)
        << static_cast<int>(method);
}

// With values at the caps that still describe a conflict, the Monte Carlo PC counts real hits and agrees with the exact PC: the large
// magnitudes are computed, not lost to inf/NaN (which counts no hits).
TEST(CapsSafety, MonteCarloAgreesWithExactPcAtTheCaps) {
  const Encounter e = ConflictAtCaps(3);
  const int samples = 20'000;
  const absl::StatusOr<DetectionResult> mc = Detect(e, Options(PcMethod::kMonteCarlo, samples));
  const absl::StatusOr<DetectionResult> exact = Detect(e, Options(PcMethod::kExact, samples));
  ASSERT_THAT(mc, IsOk());
  ASSERT_THAT(exact, IsOk());
  for (int n = 0; n < e.horizon_steps; ++n) {
    const double p = exact->current_plan.pc.pc[0][n];
    const double err = exact->current_plan.pc.pc_error_bound[0][n];
    EXPECT_GT(p, 0.01) << "step " << n + 1;  // a real conflict probability
    const double sigma = std::sqrt(p * (1 - p) / samples);
    EXPECT_NEAR(mc->current_plan.pc.pc[0][n], p, 6 * sigma + err) << "step " << n + 1;
  }
}

}  // namespace
}  // namespace cdr
