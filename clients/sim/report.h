// cdr-sim's reports: the per-scenario closed-loop table as aligned text,
// markdown and JSON (docs/validation.md). Pure formatting of RunSummary values.
#ifndef CDR_CLIENTS_SIM_REPORT_H_
#define CDR_CLIENTS_SIM_REPORT_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/simulation/batch.h"

namespace cdr::sim {

// One scenario's results: with resolution on and/or off (same runs).
struct ScenarioResult {
  std::string name;  // e.g. "H1:1"
  std::string file;
  std::optional<simulation::RunSummary> on, off;
  double wall_time_s = 0.0;
};

struct Report {
  uint64_t seed = 0;
  int runs = 0;
  int threads = 0;
  bool replan = true;     // false: the paper's experiment (ClosedLoopOptions::replan)
  double truth_noise_scale = 1.0;  // ClosedLoopOptions::truth_process_noise_scale
  std::string estimates;  // "truth" or "imm"
  int samples = 0;        // the engine's R
  double pc_threshold = 0.0;
  std::string algorithm;
  // The engine's PC method ("monte-carlo", "confidence", "exact") and, for
  // "confidence", its level.
  std::string pc_method = "monte-carlo";
  double confidence_level = 0.0;
  double measurement_sd_xy_m = 0.0, measurement_sd_z_m = 0.0;  // imm only
  std::vector<ScenarioResult> scenarios;
  double wall_time_s = 0.0;
};

// "H1:1" for "clients/scenarios/paper/h1-1.json"; other files: their stem.
std::string ScenarioName(const std::string& path);

// LoS with / LoS without resolution; nullopt when either side is missing or
// there was no LoS without resolution.
std::optional<double> RiskRatio(const ScenarioResult& s);

std::string ToMarkdown(const Report& report);
std::string ToJson(const Report& report);

}  // namespace cdr::sim

#endif  // CDR_CLIENTS_SIM_REPORT_H_
