// What one sector call will cost before any of it is computed, for admission
// control (core/resolver/request_cost.h is the single-ownship model): a pure
// function of sizes, never values, so it is safe on a sector not yet
// validated, and O(aircraft) to compute.
//
// A first estimate, not a strict bound: each aircraft's prediction priced
// by RequestCost of a one-intruder encounter (the exact PC's component share
// that of an encounter with every other aircraft relevant), once for its
// intent view and, with resolution, half as much again for plan views; each
// encounter's answer and PC tables (a row per other aircraft); one search at
// a time (resolution only). Calibrated on the bundled sectors with Monte
// Carlo (docs/benchmarks.md#sector-memory). With the exact PC, encounters
// with different numbers of relevant intruders give one aircraft different
// component budgets, and the call's PredictionCache holds each: the estimate
// can be low there.
#ifndef CDR_CORE_SECTOR_SECTOR_COST_H_
#define CDR_CORE_SECTOR_SECTOR_COST_H_

#include "core/resolver/request_cost.h"
#include "core/sector/sector.h"

namespace cdr {

// `resolve`: ResolveSector (the search and the rounds' plan views counted),
// else DetectSector. prediction_fields names the sector's fields, e.g.
// "sector.aircraft 100 x options.samples 1000 x sector.horizon_steps 12 (x 1.5)".
RequestCost EstimateSectorCost(const Sector& sector, const SectorOptions& options, bool resolve);

}  // namespace cdr

#endif  // CDR_CORE_SECTOR_SECTOR_COST_H_
