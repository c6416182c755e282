// The engine's entry points: conflict detection on the current plan (eq. 14)
// and conflict resolution (eqs. 15-16) with the chosen search algorithm.
#ifndef CDR_CORE_RESOLVER_RESOLVER_H_
#define CDR_CORE_RESOLVER_RESOLVER_H_

#include <optional>
#include <vector>

#include "absl/status/statusor.h"
#include "core/resolver/prepared_encounter.h"

namespace cdr {

struct Timing {
  double prediction_s = 0.0;  // validation, trellis, intruder sampling, PC set-up
  double detection_s = 0.0;   // full PC table of the current plan
  double search_s = 0.0;      // the trellis search
  double options_s = 0.0;     // the maneuver-options search and its plans' PC tables
  double total_s = 0.0;
};

// The cheapest safe plan that starts with one first maneuver (the mode at
// step 1), from core/search/maneuver_options.h.
struct ManeuverOption {
  int first_mode = 0;
  // kResolved: `plan` is that plan with its evidence. kNoSafeManeuver: every
  // plan starting with this mode conflicts. kLimitReached: a search limit
  // stopped before this mode was settled. `plan` is empty unless kResolved.
  Termination termination = Termination::kNoSafeManeuver;
  PlanEvaluation plan;
  // kLimitReached: every plan with this first mode cheaper than this (request
  // units) conflicts.
  double unsafe_below_cost = 0.0;
};

// Bearing (degrees clockwise from north, [0, 360)) and horizontal distance
// from the predicted ownship position at step N to the next waypoint
// ("recalculate guidance", Table III last line).
struct Guidance {
  double bearing_deg = 0.0;
  double distance_m = 0.0;
  double vertical_offset_m = 0.0;  // waypoint z minus predicted z
};

struct DetectionResult {
  PlanEvaluation current_plan;
  int intruders_screened = 0;  // by the relevance screen (PreparedEncounter::screen)
  Timing timing;
};

struct Resolution {
  Termination termination = Termination::kNoConflict;
  StopReason stop_reason = StopReason::kNone;
  Algorithm algorithm = Algorithm::kBestFirst;
  // The maneuver: for kResolved the answer, for kNoConflict the current plan,
  // otherwise the least-risk candidate of the search (search.h), or the
  // current plan when that is a trellis path with a lower max PC; marked
  // unsafe (safe = false).
  PlanEvaluation maneuver;
  bool safe = false;
  PlanEvaluation current_plan;
  SearchStats stats;
  int intruders_screened = 0;  // by the relevance screen (PreparedEncounter::screen)
  std::optional<Guidance> guidance;
  Timing timing;
  // Only with ResolverOptions::maneuver_options: one entry per first mode the
  // trellis allows, in increasing mode order, and the search's counters.
  std::vector<ManeuverOption> maneuver_options;
  SearchStats maneuver_options_stats;
};

// Detects a conflict on the ownship's current plan.
// Errors: kInvalidArgument for a malformed encounter or options;
// kCancelled / kDeadlineExceeded when options.limits stops the preparation.
absl::StatusOr<DetectionResult> Detect(const Encounter& encounter,
                                       const ResolverOptions& options);
// Detect on an already prepared encounter (prediction_s is then 0).
absl::StatusOr<DetectionResult> Detect(const PreparedEncounter& prepared,
                                       const ResolverOptions& options);

// Finds the cheapest ownship mode sequence whose predicted PC stays below
// `options.pc_threshold` for every intruder and step (paper eqs. 15-16).
// Same encounter and options => identical Resolution (timing aside).
// With a deadline (options.limits.deadline) the answer is due by then: the
// search stops a margin early (ten PC tables, 100 ms and a twentieth of the
// time left, at most a quarter of it) to leave time for the least-risk
// candidate, the maneuver's evidence and the response, so a search cut short
// still answers LIMIT_REACHED with the best plan it found, in time.
// Errors: kInvalidArgument for a malformed encounter; kCancelled /
// kDeadlineExceeded when options.limits stops the preparation (a search they
// stop ends kLimitReached instead, with the least-risk candidate). "No conflict", "no
// safe maneuver" and "limit reached" are outcomes in Resolution::termination,
// not errors.
absl::StatusOr<Resolution> Resolve(const Encounter& encounter, const ResolverOptions& options);

// Resolve on an already prepared encounter (prediction_s is then 0).
absl::StatusOr<Resolution> Resolve(const PreparedEncounter& prepared,
                                   const ResolverOptions& options);

}  // namespace cdr

#endif  // CDR_CORE_RESOLVER_RESOLVER_H_
