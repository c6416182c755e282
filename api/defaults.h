// The paper's presets and the wire schema's documented defaults (proto
// cdr/v1/cdr.proto, docs/design.md#paper-defaults, paper §IV). Everything the conversion fills in
// when a request leaves a field out is defined here, in one place.
#ifndef CDR_API_DEFAULTS_H_
#define CDR_API_DEFAULTS_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "cdr/v1/cdr.pb.h"
#include "core/model/encounter.h"

namespace cdr::api {

// Defaults for fields the request may omit.
inline constexpr double kDefaultHorizontalNoiseMps2 = 5.0;  // q, horizontal (paper)
inline constexpr double kDefaultVerticalNoiseMps2 = 1.0;    // q, vertical (paper)
inline constexpr double kDefaultZoneHorizontalM = 5000.0;   // lambda_xy (paper)
inline constexpr double kDefaultZoneVerticalM = 1000.0;     // lambda_z (paper)
inline constexpr double kDefaultStepS = 5.0;                // T (paper)
inline constexpr int kDefaultHorizonSteps = 10;             // N (paper)
inline constexpr double kDefaultTurnWeight = 1.0;           // cost per deg/s (eq. 20)
inline constexpr double kDefaultVerticalWeight = 1.0;       // cost per m/s (eq. 22)

// The mode set of a preset (v1::ModePreset, MODE_PRESET_ + the name below), in
// the documented order (indices 0..M-1):
//  PAPER_HORIZONTAL    CV, CT+1, CT-1, CT+2, CT-2 (turn rates in deg/s)
//  PAPER_VERTICAL      CH, CC+10, CD-10, CC+20, CD-20 (vertical rates in m/s)
//  INTRUDER_HORIZONTAL CV, CT+1, CT-1
//  INTRUDER_VERTICAL   CH, CC+10, CD-10
//  COMBINED_3D         each PAPER_HORIZONTAL turn rate t (0, +1, -1, +2, -2) with
//                      each vertical rate v (0, +10, -10), index 3 t + v: CV,
//                      CC+10, CD-10, CT+1, CT+1/CC+10, CT+1/CD-10, CT-1, ...
// MODE_PRESET_UNSPECIFIED resolves to `unspecified` (the caller's role default:
// MODE_PRESET_PAPER_HORIZONTAL for the ownship, MODE_PRESET_INTRUDER_HORIZONTAL
// for intruders).
// Errors: kInvalidArgument naming `path` for a value outside the enum.
absl::StatusOr<std::vector<FlightMode>> PresetModes(v1::ModePreset preset,
                                                    v1::ModePreset unspecified,
                                                    const std::string& path);

// Exact unit conversions (international nautical mile and foot).
inline constexpr double kMetresPerNauticalMile = 1852.0;
inline constexpr double kMetresPerFoot = 0.3048;

// The protected zone of a named separation preset: SEPARATION_PRESET_PAPER
// 5000 m / 1000 m, SEPARATION_PRESET_EN_ROUTE 5 NM / 1000 ft,
// SEPARATION_PRESET_DO365_WELL_CLEAR 4000 ft / 450 ft, SEPARATION_PRESET_NMAC
// 500 ft / 100 ft, converted exactly.
// Errors: kInvalidArgument naming `path` for UNSPECIFIED or a value outside the enum.
absl::StatusOr<ProtectedZone> SeparationPresetZone(v1::SeparationPreset preset,
                                                   const std::string& path);

// A display name derived from the rates, for modes given without one:
// "CV" when both rates are 0, else "CT+1.5", "CC+10", "CD-10", or both
// joined by '/' ("CT+1/CC+10").
std::string DerivedModeName(const FlightMode& mode);

// The paper's intruder mode probabilities mu_0 (eq. 7): (0.8, 0.1, 0.1) for
// 3 modes, else uniform over `num_modes`. REQUIRES: num_modes >= 1.
std::vector<double> DefaultInitialModeProbabilities(int num_modes);

// The paper's intruder transition matrix pi (eq. 6), 3 x 3 row-major: rows
// (0.8, 0.1, 0.1), (0.9, 0.1, 0), (0.9, 0, 0.1). There is no default for
// other mode counts: the conversion rejects M != 3 without an explicit matrix.
std::vector<double> DefaultTransitionProbabilities3();

// The default ownship transition costs (eqs. 20, 22), M x M row-major:
// c(i, j) = turn_weight |w_j - w_i| (deg/s) + vertical_weight |v_j - v_i| (m/s).
std::vector<double> WeightedTransitionCost(const std::vector<FlightMode>& modes,
                                           double turn_weight, double vertical_weight);

}  // namespace cdr::api

#endif  // CDR_API_DEFAULTS_H_
