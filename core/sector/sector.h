// Sector mode: every aircraft of a ground station's picture in one request
// (docs/design.md#sector-mode). These are the input types and their
// validation; detect_sector.h and resolve_sector.h run the single-ownship
// engine over them. Units, frame and mode conventions as core/model/encounter.h.
#ifndef CDR_CORE_SECTOR_SECTOR_H_
#define CDR_CORE_SECTOR_SECTOR_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "core/model/encounter.h"
#include "core/resolver/prepared_encounter.h"

namespace cdr {

// How an aircraft is predicted when it is the *other* side of a pair: its
// multiple-model intent uncertainty, as Intruder models it (eqs. 6-8).
struct IntentModel {
  std::vector<FlightMode> modes;
  // pi_ij, M x M row-major, rows sum to 1.
  std::vector<double> transition_probabilities;
  ProcessNoise noise;
  // The filter density at the current time, used as given (its states should
  // agree with the aircraft's `state`). When empty, it is built from `state`:
  // one component per mode m with weight initial_mode_probabilities[m]
  // (size M, sums to 1).
  std::vector<FilterComponent> filter;
  std::vector<double> initial_mode_probabilities;
};

struct SectorAircraft {
  std::string id;  // non-empty, unique in the sector
  Gaussian state;  // estimate at the current time (step 0)
  // As an ownship (core/model/encounter.h Ownship): the modes it can be
  // given, their process noise, transition costs and mask, start and end
  // mode, and its current plan (steps 1..N, size N).
  std::vector<FlightMode> modes;
  ProcessNoise noise;
  std::vector<double> transition_cost;
  std::vector<bool> allowed_transitions;
  int start_mode = 0;
  int end_mode = 0;
  std::vector<int> plan;
  // false: not under this station's control (non-cooperative, other
  // frequency): never given a maneuver, only ever the other side of a pair.
  bool maneuverable = true;
  // Right of way: aircraft are resolved in increasing priority (ties: id), so
  // the highest priority is resolved last, against the others' fixed plans,
  // and is the least likely to be moved. Any int.
  int priority = 0;
  IntentModel intent;
};

struct Sector {
  std::vector<SectorAircraft> aircraft;
  ProtectedZone zone;
  double step_s = 5.0;
  int horizon_steps = 10;
};

struct SectorOptions {
  // The options of every single-ownship Detect / Resolve call (PC method,
  // samples, threshold, seed, search limits, alerts, screen). Its
  // caps.max_intruders is raised to what the sector needs (2 per other
  // aircraft, resolve_sector.h); the other caps apply to every aircraft.
  ResolverOptions resolver;
  // Rounds of "resolve the aircraft in conflict, re-detect every pair"
  // (resolve_sector.h); at least 1. One round settles a sector whose every
  // resolution succeeds; later rounds retry what a later resolution undid.
  int max_rounds = 3;
  // Most aircraft in a sector (a request beyond it is kInvalidArgument).
  int max_aircraft = 256;
  // Predict each aircraft once per call and share it between the encounters
  // that see it (sector_predictions.h); false: every encounter predicts its
  // intruders itself. Same answers either way; false is the reference.
  bool share_predictions = true;
};

// Checks the options (the resolver's too), the sector-wide fields and every
// aircraft: ids non-empty, unique and within caps.max_id_bytes; each
// aircraft valid as an ownship and its intent valid as an intruder (the
// single-ownship rules, core/validation). Errors: kInvalidArgument naming the
// field, e.g. "sector.aircraft[3].id: duplicate of sector.aircraft[1].id
// (\"A1\")", "sector.aircraft[2].plan: 4 modes, want one per step (6)".
absl::Status ValidateSector(const Sector& sector, const SectorOptions& options);

}  // namespace cdr

#endif  // CDR_CORE_SECTOR_SECTOR_H_
