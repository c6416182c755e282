// Sector resolution: plans for the maneuverable aircraft in conflict such that
// every pair of returned plans is conflict-free under the pair PC
// (detect_sector.h), by the single-ownship Resolve (docs/design.md#sector-mode).
//
// The scheme, deterministic: a round takes the maneuverable aircraft that
// are part of a pair in conflict, in increasing priority (ties: id), and
// resolves each with Resolve against every other aircraft j: j as the pair
// PC sees it (along its plan when committed, i.e. resolved before: its plan
// is issued; else with its intent uncertainty) *and* j predicted along its
// current plan. The second entry is j's view of this aircraft once it is
// committed: the pair PC then sees this aircraft along its new plan, and the
// PC of two Gaussians does not depend on which one is the ownship (in
// distribution; Monte Carlo draws differ). The intruder layout is the one
// detection uses (sector_encounters.h SectorSources). Each aircraft resolved
// is committed with Resolve's maneuver (the least-risk candidate when no safe
// plan exists). Then every pair is detected again with the new plans; rounds
// repeat while a pair conflicts, up to SectorOptions::max_rounds, or until a
// round changes no plan and commits nobody new (the next would repeat it).
// The result is consistent under the pair PC, not a sector-wide cost optimum.
#ifndef CDR_CORE_SECTOR_RESOLVE_SECTOR_H_
#define CDR_CORE_SECTOR_RESOLVE_SECTOR_H_

#include <vector>

#include "absl/status/statusor.h"
#include "core/search/search.h"
#include "core/sector/detect_sector.h"
#include "core/sector/sector.h"

namespace cdr {

struct SectorAircraftResolution {
  // true: resolved by the sector in some round (its plan is now issued);
  // false: never in conflict, or not maneuverable (its plan is unchanged).
  bool committed = false;
  // Of its last Resolve; kNoConflict when never resolved.
  Termination termination = Termination::kNoConflict;
  StopReason stop_reason = StopReason::kNone;
  std::vector<int> plan;        // the returned plan, steps 1..N
  bool maneuvered = false;      // `plan` differs from the request's plan
  double cost = 0.0;            // eq. 15 of `plan`; +inf when no trellis path
  double max_pc = 0.0;          // over its pairs after resolution, both views
  Alert alert;                  // its highest alert after resolution
  int resolve_calls = 0;
};

enum class UnresolvedReason {
  kNotManeuverable,  // not maneuverable: only the other side could move
  kNoSafeManeuver,   // its last Resolve proved no plan safe against the others
  kLimitReached,     // its last Resolve stopped at a search limit first
  // Its last Resolve found a safe plan, but after the last round a pair of it
  // still conflicts (a later resolution changed the picture, or Monte Carlo
  // views of the same two plans disagree at the threshold).
  kUnsettled,
};

const char* UnresolvedReasonName(UnresolvedReason reason);  // "NOT_MANEUVERABLE", ...

// An aircraft of a pair still in conflict after the last round.
struct UnresolvedAircraft {
  int aircraft = 0;
  UnresolvedReason reason = UnresolvedReason::kUnsettled;
  std::vector<int> conflicts_with;  // the other aircraft of its pairs in conflict
};

struct SectorResolution {
  std::vector<SectorAircraftResolution> aircraft;  // in the sector's order
  SectorDetection before;  // request plans, nobody committed (DetectSector)
  SectorDetection after;   // returned plans, the resolved aircraft committed
  int rounds = 0;
  int resolve_calls = 0;
  // The Resolve calls' search counters, summed (search_depth: the largest).
  SearchStats search;
  double total_cost = 0.0;  // sum of `cost` over the maneuvered aircraft
  // Empty exactly when after.conflicting_pairs == 0: a pair left in conflict
  // is never a silent success.
  std::vector<UnresolvedAircraft> unresolved;
  double resolve_s = 0.0;  // wall time of the Resolve calls
  double wall_s = 0.0;     // the whole call
};

// Same sector and options => identical result (wall times aside).
// Errors: kInvalidArgument naming the field (ValidateSector); kCancelled /
// kDeadlineExceeded when options.resolver.limits stops a call. Unresolved
// aircraft are an outcome (SectorResolution::unresolved), not an error.
absl::StatusOr<SectorResolution> ResolveSector(const Sector& sector, const SectorOptions& options);

}  // namespace cdr

#endif  // CDR_CORE_SECTOR_RESOLVE_SECTOR_H_
