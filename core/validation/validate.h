// Validation of an encounter before any work starts (docs/design.md#validation). Every error is
// kInvalidArgument with a message "<field path>: <reason>", the path in the
// wire schema's field names (proto/cdr/v1/cdr.proto), e.g.
// "encounter.intruders[1].filter.components[0].state.covariance: not symmetric".
#ifndef CDR_CORE_VALIDATION_VALIDATE_H_
#define CDR_CORE_VALIDATION_VALIDATE_H_

#include <string>

#include <vector>

#include "absl/status/status.h"
#include "core/model/encounter.h"

namespace cdr {

// Physical caps on magnitudes. A request whose numbers are finite but beyond
// these is bad input: no real encounter comes near them, and under them every
// intermediate of the engine stays finite with a wide margin. Worst case under
// all caps (look-ahead 24000 s, standard normals |u| <= 8.6 from
// core/random/counter_rng.h): an intruder sample's velocity grows by at most
// T q |u| ~ 5e6 m/s per step and its position stays below ~1e13 m; divided by
// the smallest zone radius (1 m) that is ~1e13 in the Lambda-scaled frame, whose
// squared distances (~1e27) the Monte Carlo kernel computes in float
// (pc_kernel.h, FLT_MAX ~3.4e38); covariances stay below ~1e27 m^2 in double.
// Tested at the caps through cdr::Resolve (tests/core/validation/caps_safety_test.cc).
//
// Positions and waypoints, m: 10,000 km from the ENU origin (a flat local
// frame is meaningless far earlier).
inline constexpr double kMaxAbsCoordinateM = 1e7;
// Horizontal velocity components vx, vy of every state mean, m/s: above
// orbital speed (7.9 km/s).
inline constexpr double kMaxSpeedMps = 1e4;
// Vertical rate of a flight mode, m/s (climb and descent): as kMaxSpeedMps.
inline constexpr double kMaxVerticalRateMps = 1e4;
// Turn rate of a flight mode, deg/s: half a turn per second.
inline constexpr double kMaxTurnRateDegS = 180;
// Process noise q (horizontal and vertical), m/s^2: ~100 g of white
// acceleration (the paper's q is 5).
inline constexpr double kMaxProcessNoiseMps2 = 1e3;
// Standard deviation of a position (x, y, z), m: covariance diagonal up to
// 1e14 m^2; the same cap as the coordinates.
inline constexpr double kMaxPositionStdDevM = 1e7;
// Standard deviation of a velocity (vx, vy), m/s: covariance diagonal up to
// 1e8 m^2/s^2; the same cap as the speed. An off-diagonal entry is capped at
// the square root of the product of its two diagonal caps (Cauchy-Schwarz).
inline constexpr double kMaxVelocityStdDevMps = 1e4;
// Protected-zone radii (lambda_xy, lambda_z), m: Lambda = 1 / radius scales
// every position, so a tiny radius overflows the scaled frame and a huge one
// flushes it to zero in float.
inline constexpr double kMinZoneRadiusM = 1;
inline constexpr double kMaxZoneRadiusM = 1e7;
// Sampling interval T, s: ten minutes.
inline constexpr double kMaxStepS = 600;
// Look-ahead N T, s: the default horizon cap (40) at the largest step; binds
// only when a server raises --max-horizon-steps.
inline constexpr double kMaxLookAheadS = 24000;
// One ownship transition cost c(i, j), request units: the trellis keeps costs
// in int64 micro-units (core/trellis/trellis.h), so a path of such costs stays
// inside int64 up to 9000 steps (4e16 at the default horizon cap of 40).
inline constexpr double kMaxTransitionCost = 1e9;

// Caps on request size; a value over a cap is an error naming field and cap.
struct EncounterCaps {
  // A ground station sends every aircraft in range: intruders out of reach
  // cost almost nothing (core/screening), so the cap is about message size
  // and the relevant ones, whose cost the deadline bounds.
  int max_intruders = 256;
  int max_horizon_steps = 40;
  int max_modes = 31;
  int max_filter_components = 64;     // per intruder
  int max_predicted_components = 256; // per intruder and step
  // Bytes of an intruder id (echoed once per plan in every answer).
  int max_id_bytes = 64;
  // Positions and waypoints; may be lowered, never raised above
  // kMaxAbsCoordinateM (the lower of the two applies).
  double max_abs_coordinate_m = kMaxAbsCoordinateM;
};

// The whole encounter: finite numbers within the physical caps above,
// symmetric PSD covariances, weights and transition rows summing to 1, mode
// indices in range, the caps, positive step and zone. (Trellis reachability is
// checked by Trellis::Create.)
absl::Status ValidateEncounter(const Encounter& encounter, const EncounterCaps& caps = {});

// Building blocks, also used by the wire conversion for fields it expands.
// A Gaussian: finite, velocity means within kMaxSpeedMps, covariance entries
// within the standard-deviation caps, symmetric positive semi-definite.
// (Positions are checked against EncounterCaps by ValidateEncounter.)
absl::Status ValidateGaussian(const Gaussian& g, const std::string& path);
// The position entries of a mean within the coordinate cap (the lower of
// caps.max_abs_coordinate_m and kMaxAbsCoordinateM); the error names
// `path`.mean.
absl::Status ValidatePosition(const Gaussian& g, const std::string& path,
                              const EncounterCaps& caps);
// A standard deviation of state entry `index` (kX..kZ): finite, non-negative,
// within kMaxPositionStdDevM or kMaxVelocityStdDevMps.
absl::Status ValidateStdDev(double sd, int index, const std::string& path);
// Non-negative, finite, summing to 1 within 1e-6.
absl::Status ValidateProbabilities(const std::vector<double>& p, const std::string& path);
absl::Status ValidateFinite(double v, const std::string& path);

}  // namespace cdr

#endif  // CDR_CORE_VALIDATION_VALIDATE_H_
