// Validation of an encounter before any work starts (SPEC §7). Every error is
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

// Caps on request size; a value over a cap is an error naming field and cap.
struct EncounterCaps {
  int max_intruders = 64;
  int max_horizon_steps = 40;
  int max_modes = 31;
  int max_filter_components = 64;     // per intruder
  int max_predicted_components = 256; // per intruder and step
  double max_abs_coordinate_m = 1e7;  // positions and waypoints
};

// The whole encounter: finite numbers, symmetric PSD covariances, weights and
// transition rows summing to 1, mode indices in range, the caps, positive
// step and zone. (Trellis reachability is checked by Trellis::Create.)
absl::Status ValidateEncounter(const Encounter& encounter, const EncounterCaps& caps = {});

// Building blocks, also used by the wire conversion for fields it expands.
absl::Status ValidateGaussian(const Gaussian& g, const std::string& path);
// Non-negative, finite, summing to 1 within 1e-6.
absl::Status ValidateProbabilities(const std::vector<double>& p, const std::string& path);
absl::Status ValidateFinite(double v, const std::string& path);

}  // namespace cdr

#endif  // CDR_CORE_VALIDATION_VALIDATE_H_
