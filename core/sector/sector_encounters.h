// The single-ownship encounters sector mode is made of: one aircraft as the
// ownship along its plan, some others as intruders, each seen either with its
// intent uncertainty or predicted along its plan (docs/design.md#sector-mode),
// and error messages of those encounters put back into sector field paths.
#ifndef CDR_CORE_SECTOR_SECTOR_ENCOUNTERS_H_
#define CDR_CORE_SECTOR_SECTOR_ENCOUNTERS_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "core/model/encounter.h"
#include "core/resolver/prepared_encounter.h"
#include "core/sector/sector.h"

namespace cdr {

// How the other aircraft of a pair is predicted.
enum class OtherView {
  kIntent,  // its multiple-model intent uncertainty (SectorAircraft::intent)
  kPlan,    // one Gaussian per step: its own prediction along its plan
};

// One intruder of a sector encounter: which aircraft, seen how.
struct EncounterSource {
  int aircraft = 0;
  OtherView view = OtherView::kIntent;
};

Ownship AsOwnship(const SectorAircraft& a);
// The aircraft as an intruder with its intent uncertainty (the filter built
// from `state` and initial_mode_probabilities when intent.filter is empty).
Intruder IntentIntruder(const SectorAircraft& a);
// The aircraft as an intruder known to fly its plan: at step n the single
// component `track[n]` (track: steps 0..N, as PlanEvaluation::track).
Intruder PlannedIntruder(const std::string& id, const std::vector<Gaussian>& track);

// The intruders of aircraft k's encounters: first one slot per other
// aircraft j in sector order (index j, or j - 1 past k) holding j as the pair
// PC sees it (its plan when committed[j], else its intent); then, with
// `plan_slots` (resolution), one slot per other aircraft along its plan.
// Detection and resolution share the first slots, so the Monte Carlo draws
// (keyed by intruder index) of a view are the same in the Resolve that chose
// a plan and in the Detect that checks it, and the two agree exactly.
std::vector<EncounterSource> SectorSources(int k, const std::vector<bool>& committed,
                                           bool plan_slots);
// The slot of aircraft j's pair-PC view in aircraft k's encounter.
inline int ViewSlot(int k, int j) { return j < k ? j : j - 1; }

// Aircraft `own` as the ownship, the `sources` as intruders in that order.
// `tracks[j]` (steps 0..N) must be given for every source seen kPlan.
Encounter BuildEncounter(const Sector& sector, int own, const std::vector<EncounterSource>& sources,
                         const std::vector<std::vector<Gaussian>>& tracks);

// The resolver options of a sector encounter: options.resolver with
// caps.max_intruders raised to two per other aircraft.
ResolverOptions EncounterOptions(const SectorOptions& options, int aircraft);

// An error of the encounter BuildEncounter(sector, own, sources, ...) in
// sector terms: "encounter.ownship" becomes "sector.aircraft[own]",
// "encounter.intruders[b]" the source's "sector.aircraft[j].intent" (or
// ".plan" for kPlan), other "encounter." fields "sector."; a message naming
// no field gets the ownship's path in front. Only kInvalidArgument is
// rewritten; other codes (cancellation, deadline) pass through unchanged.
absl::Status InSectorTerms(const absl::Status& status, int own,
                           const std::vector<EncounterSource>& sources);

// "sector.aircraft[i]".
std::string AircraftPath(int i);

}  // namespace cdr

#endif  // CDR_CORE_SECTOR_SECTOR_ENCOUNTERS_H_
