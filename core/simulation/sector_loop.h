// The sector closed loop (docs/validation.md#sector-closed-loop): every
// aircraft of a sector flown with truth noise, ResolveSector at every step,
// losses of separation counted pairwise. The sector twin of closed_loop.h.
//
// The truth. Run r starts from a draw of every aircraft's true state ~
// N(mean, covariance) of its estimate. Each step T a maneuverable aircraft
// flies the first mode of its plan in force with its own process noise
// (SectorAircraft::noise, scaled by truth_process_noise_scale), as the
// single-ownship loop flies its ownship; a non-maneuverable aircraft is not
// under control and flies its intent model instead: its true mode m_0 drawn
// by initial_mode_probabilities (or its filter's weights), then switching by
// its pi every step, with the intent's q (scaled). Both go through
// TruthDynamics at S sub-steps per step; a pair whose true
// ||Lambda rho|| (eq. 1) is below 1 at some sub-step (strictly inside the
// zone, by more than 1e-9: two aircraft on adjacent flight levels exactly
// one vertical radius apart fly the separation minimum, not a loss) is a
// loss of separation (LoS) of that pair, counted once per run.
//
// At each step k = 0 .. max_steps - 1, resolution on: the sector as the
// station sees it — each aircraft's estimate mean = truth + an error drawn
// afresh from its estimate covariance (one standard-normal vector per
// aircraft and step; an intent filter given as components gets the same
// error through each component's covariance), its start mode the mode just
// flown, its plan the plan in force — goes to cdr::ResolveSector, and every
// maneuverable aircraft's plan becomes the one it returns (the resolved
// plan, the least-risk candidate of an unresolved aircraft, or its own plan
// unchanged). Then every aircraft flies one step; a plan shifts by one step
// and is padded with the aircraft's end mode. Resolution off: every aircraft
// flies its nominal plan, the engine is not called. Runs have max_steps steps.
//
// Randomness: every draw is CounterRng(seed, kSimulation, channel, step, run),
// one channel per aircraft and purpose, so a run is a pure function of
// (sector, options, run index), never of thread count; the true initial
// states and acceleration draws do not depend on the resolution, so runs with
// resolution on and off are paired. The engine's seed for run r is drawn the
// same way and held for the run.
#ifndef CDR_CORE_SIMULATION_SECTOR_LOOP_H_
#define CDR_CORE_SIMULATION_SECTOR_LOOP_H_

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "core/sector/sector.h"

namespace cdr::simulation {

struct SectorLoopOptions {
  // true: ResolveSector at every step; false: the nominal plans are flown.
  bool resolution = true;
  // Steps (of T) in a run. The generated sectors seed their conflicts within
  // 0.5-0.9 of the look-ahead, so 2 look-aheads see each one met or avoided.
  int max_steps = 24;
  // Sub-steps per T at which the true separation is sampled (>= 1).
  int substeps = 10;
  uint64_t seed = 0;  // keys every draw of every run
  // The true process noise as a fraction of each aircraft's model q, in [0, 1].
  double truth_process_noise_scale = 1.0;
  // The engine: every ResolveSector call's options (PC method, samples,
  // rounds, limits); resolver.seed is replaced by each run's engine seed.
  SectorOptions sector;
};

// Validates the options (kInvalidArgument naming the field).
absl::Status ValidateSectorLoopOptions(const SectorLoopOptions& options);

struct SectorRunRecord {
  int run = 0;
  int steps = 0;  // steps flown
  // The pairs (i < j, sector indices) that lost separation in the run, by (i, j).
  std::vector<std::pair<int, int>> los_pairs;
  double min_separation = 0.0;  // true min ||Lambda rho|| over pairs and time
  // Resolution on: steps whose ResolveSector started with a pair in conflict,
  // ResolveSector calls, the aircraft-steps that flew a returned plan differing
  // from the one in force, and the aircraft left unresolved summed over steps.
  int alert_steps = 0;
  int resolve_calls = 0;
  int replans = 0;
  int unresolved = 0;
  // Cost (eq. 15) of the mode sequences flown plus the rest of the plans in
  // force at the end, summed over aircraft (0 for nominal CV flight).
  double maneuver_cost = 0.0;
  std::vector<double> resolve_times_s;  // wall time of each ResolveSector call
};

// Runs run `run` of the sector closed loop. Errors: kInvalidArgument for bad
// options or a sector that ValidateSector rejects; an engine error with the
// run and step in its message.
absl::StatusOr<SectorRunRecord> SimulateSectorRun(const Sector& sector,
                                                  const SectorLoopOptions& options, int run);

// Runs 0..runs-1 on `threads` std::threads (0 = hardware threads), the
// records in run order whatever the thread count. Errors: the first failing
// run's error (by run index); kInvalidArgument for runs < 0.
absl::StatusOr<std::vector<SectorRunRecord>> SimulateSectorRuns(const Sector& sector,
                                                                const SectorLoopOptions& options,
                                                                int runs, int threads = 0);

struct SectorRunSummary {
  int runs = 0;
  int los_pairs = 0;         // pairs that lost separation, summed over runs
  int runs_with_los = 0;     // runs with at least one
  int alert_steps = 0;
  int resolve_calls = 0;
  int replans = 0;
  int unresolved = 0;
  double min_separation = 0.0;     // over runs
  double median_separation = 0.0;  // of the runs' minima (nearest rank)
  double mean_maneuver_cost = 0.0;  // per run
  double mean_resolve_time_s = 0.0;  // per ResolveSector call; 0 without
  double p99_resolve_time_s = 0.0;
};

SectorRunSummary SummariseSector(const std::vector<SectorRunRecord>& records);

}  // namespace cdr::simulation

#endif  // CDR_CORE_SIMULATION_SECTOR_LOOP_H_
