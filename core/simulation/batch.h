// Many independent closed-loop runs on a thread pool, and their summary (the
// per-scenario table of docs/validation.md). Runs are written by run index, so the
// records — and every summary figure but the wall times — are a pure function
// of (scenario, options, runs), whatever the thread count.
#ifndef CDR_CORE_SIMULATION_BATCH_H_
#define CDR_CORE_SIMULATION_BATCH_H_

#include <array>
#include <vector>

#include "absl/status/statusor.h"
#include "core/simulation/closed_loop.h"

namespace cdr::simulation {

// Runs 0..runs-1 of SimulateRun on `threads` std::threads (0 = hardware
// threads; never more than runs). Errors: the first failing run's error (by
// run index); kInvalidArgument for runs < 0.
absl::StatusOr<std::vector<RunRecord>> SimulateRuns(const Encounter& scenario,
                                                    const ClosedLoopOptions& options, int runs,
                                                    int threads = 0);

struct RunSummary {
  int runs = 0;
  int runs_alerted = 0;   // runs with at least one alert
  int alerts = 0;         // alerted steps over all runs (= searches)
  std::array<int, 4> resolutions{};  // searches by cdr::Termination
  int losses_of_separation = 0;      // runs with true min ||Lambda rho|| <= 1
  // Distribution of the true min ||Lambda rho|| over runs (nearest rank).
  double min_separation = 0.0;
  double p01_separation = 0.0;
  double median_separation = 0.0;
  // Mean maneuver cost (RunRecord::maneuver_cost) over the runs that alerted;
  // 0 when none did.
  double mean_maneuver_cost = 0.0;
  double mean_steps = 0.0;
  // Wall time of the alerted Resolve calls (s); 0 when there were none.
  double mean_resolution_time_s = 0.0;
  double p99_resolution_time_s = 0.0;
};

// Nearest-rank percentile q in [0, 1] of `values` (sorted in place); 0 when empty.
double Percentile(std::vector<double>* values, double q);

RunSummary Summarise(const std::vector<RunRecord>& records);

}  // namespace cdr::simulation

#endif  // CDR_CORE_SIMULATION_BATCH_H_
