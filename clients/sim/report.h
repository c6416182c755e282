// cdr-sim's reports: the per-scenario closed-loop table as markdown and JSON
// (docs/validation.md), and the run-by-run comparison of resolvers flown on
// the same runs. Pure formatting of RunSummary values and LoS run lists.
#ifndef CDR_CLIENTS_SIM_REPORT_H_
#define CDR_CLIENTS_SIM_REPORT_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/simulation/batch.h"
#include "core/simulation/closed_loop.h"

namespace cdr::sim {

// One resolver flown over a scenario's runs.
struct ResolverRow {
  simulation::ResolutionMode resolution = simulation::ResolutionMode::kEngine;
  std::string pc_method;  // kEngine: the engine's PC method ("monte-carlo", ...); else empty
  simulation::RunSummary summary;
  std::vector<int> los_runs;  // indices of the runs that lost separation, increasing
};

// One scenario's results: every resolver on the same runs (same seeds, same
// intruder truths), in the order flown: the engine per PC method, the
// clairvoyant resolver, no resolution.
struct ScenarioResult {
  std::string name;  // e.g. "H1:1"
  std::string file;
  std::vector<ResolverRow> rows;
  double wall_time_s = 0.0;

  // The row of `resolution` (and, for kEngine, `pc_method`); nullptr if not flown.
  const ResolverRow* Find(simulation::ResolutionMode resolution,
                          const std::string& pc_method = "") const;
};

struct Report {
  uint64_t seed = 0;
  int runs = 0;
  int threads = 0;
  bool replan = true;     // false: the paper's experiment (ClosedLoopOptions::replan)
  double truth_noise_scale = 1.0;  // ClosedLoopOptions::truth_process_noise_scale
  std::string estimates;  // "truth" or "imm"
  int samples = 0;        // the engine's R (of the first PC method)
  double pc_threshold = 0.0;
  std::string algorithm;
  // The engine's PC methods ("monte-carlo", "confidence", "exact"), each
  // flown on the same runs, and for "confidence" its level.
  std::vector<std::string> pc_methods = {"monte-carlo"};
  double confidence_level = 0.0;
  double measurement_sd_xy_m = 0.0, measurement_sd_z_m = 0.0;  // imm only
  std::vector<ScenarioResult> scenarios;
  double wall_time_s = 0.0;
};

// "H1:1" for "clients/scenarios/paper/h1-1.json"; other files: their stem.
std::string ScenarioName(const std::string& path);

// LoS with the engine's `pc_method` / LoS without resolution; nullopt when
// either row is missing or there was no LoS without resolution.
std::optional<double> RiskRatio(const ScenarioResult& s, const std::string& pc_method);

// Runs in `a` and not in `b` (both increasing): e.g. the engine's losses
// that the clairvoyant resolver avoided.
std::vector<int> RunsBeyond(const std::vector<int>& a, const std::vector<int>& b);

std::string ToMarkdown(const Report& report);
std::string ToJson(const Report& report);

}  // namespace cdr::sim

#endif  // CDR_CLIENTS_SIM_REPORT_H_
