// What one sector call will cost before any of it is computed, for admission
// control (core/resolver/request_cost.h is the single-ownship model): a pure
// function of sizes, never values, so it is safe on a sector not yet
// validated, and O(aircraft) to compute.
//
// A first estimate: each aircraft's prediction is priced once as the other
// side of a pair (RequestCost of a one-intruder encounter, the exact PC's
// component share that of an encounter with every other aircraft relevant),
// times the copies the call's PredictionCache can hold of it (two draw streams
// per view; detection has one view, each resolution round adds the plan
// view); the answers' PC tables of every encounter (one row per other
// aircraft); and one search at a time (resolution only). With the exact PC
// the cache can hold more than this when encounters with different numbers of
// relevant intruders give one aircraft different component budgets.
#ifndef CDR_CORE_SECTOR_SECTOR_COST_H_
#define CDR_CORE_SECTOR_SECTOR_COST_H_

#include "core/resolver/request_cost.h"
#include "core/sector/sector.h"

namespace cdr {

// `resolve`: ResolveSector (the search and the rounds' plan views counted),
// else DetectSector. prediction_fields names the sector's fields, e.g.
// "sector.aircraft 100 x options.samples 1000 x sector.horizon_steps 12 (x 8 copies)".
RequestCost EstimateSectorCost(const Sector& sector, const SectorOptions& options, bool resolve);

}  // namespace cdr

#endif  // CDR_CORE_SECTOR_SECTOR_COST_H_
