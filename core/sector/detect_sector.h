// Sector detection: the pair PC of every unordered pair of aircraft over the
// horizon, by the single-ownship engine (docs/design.md#sector-mode).
//
// The pair PC of {i, j} has two views. i's view: i flown along its plan (as
// Detect predicts an ownship) against j as an intruder; j's view the same
// with the roles swapped. The pair conflicts when either view does: each
// aircraft's controller sees the other as uncertain, and a pair is safe only
// when it is safe for both. The other side is seen with its intent
// uncertainty (SectorAircraft::intent) unless it is *committed*: an aircraft
// whose plan this station has issued (ResolveSector) is seen predicted along
// that plan. DetectSector commits nobody.
#ifndef CDR_CORE_SECTOR_DETECT_SECTOR_H_
#define CDR_CORE_SECTOR_DETECT_SECTOR_H_

#include <vector>

#include "absl/status/statusor.h"
#include "core/resolver/alert_levels.h"
#include "core/sector/sector.h"
#include "core/sector/sector_predictions.h"

namespace cdr {

// One view of a pair: the PC row of the other aircraft in this aircraft's
// Detect (PcTable and PlanAlerts entries for that intruder).
struct PairView {
  std::vector<double> pc;              // step 1..N
  std::vector<double> pc_upper_bound;  // where the method has one (PcTable), else empty
  std::vector<double> pc_error_bound;  // exact PC only (PcTable), else empty
  std::vector<double> pc_pruned_weight;  // exact PC only (PcTable), else empty
  bool screened = false;               // the relevance screen removed the other
  double screened_bound = 0.0;         // its bound then (may underflow to 0)
  int earliest_conflict_step = 0;      // 0 = none
  double max_pc = 0.0;
  bool conflict = false;
  Alert alert;
  bool other_committed = false;  // the other was seen along its plan
};

struct SectorPair {
  int first = 0, second = 0;  // aircraft indices, first < second
  PairView first_view;        // `first` along its plan against `second`
  PairView second_view;
  bool conflict = false;           // either view
  int earliest_conflict_step = 0;  // the earlier of the views'; 0 = none
  Alert alert;                     // the higher of the views' (earlier step on a tie)
  double max_pc = 0.0;
};

struct SectorAircraftStatus {
  Alert alert;           // its highest over its pairs, both views
  double max_pc = 0.0;   // over its pairs, both views
  int conflicts = 0;     // pairs in conflict it is part of
  double plan_cost = 0.0;  // eq. 15 of its plan; +inf when the plan is no trellis path
  std::vector<Gaussian> track;  // its prediction along its plan, steps 0..N
};

struct SectorDetection {
  // Every pair in conflict or with an alert above NONE, by (first, second).
  // Pairs not listed have no alert and no conflict.
  std::vector<SectorPair> pairs;
  int conflicting_pairs = 0;
  std::vector<SectorAircraftStatus> aircraft;  // in the sector's order
  // Intruders the relevance screen removed, over every aircraft's Detect
  // (one intruder per other aircraft).
  int intruders_screened = 0;
  // Pairs whose both views the relevance screen removed (no prediction made).
  int pairs_screened = 0;
  // Intruder predictions made, and handed out again to another encounter
  // (SectorOptions::share_predictions; 0 without).
  int predictions_made = 0, predictions_reused = 0;
  double wall_s = 0.0;
};

// Detects every pair of `sector` along the aircraft's current plans, nobody
// committed. Same sector and options => identical result (wall time aside).
// Errors: kInvalidArgument naming the field (ValidateSector); kCancelled /
// kDeadlineExceeded when options.resolver.limits stops a Detect.
absl::StatusOr<SectorDetection> DetectSector(const Sector& sector, const SectorOptions& options);

// DetectSector for an already validated sector with some aircraft committed
// (`committed[i]`: seen along its plan, whose prediction is
// predictions.tracks()[i], steps 0..N, as PlanEvaluation::track; other tracks
// may be empty). `predictions` was made for `sector` (its plans may have
// changed since, with the tracks set accordingly). Used by ResolveSector.
absl::StatusOr<SectorDetection> DetectPairs(const Sector& sector, const SectorOptions& options,
                                            const std::vector<bool>& committed,
                                            SectorPredictions& predictions);

}  // namespace cdr

#endif  // CDR_CORE_SECTOR_DETECT_SECTOR_H_
