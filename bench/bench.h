// Shared pieces of cdr-bench: timing helpers and the two reports.
#ifndef CDR_BENCH_BENCH_H_
#define CDR_BENCH_BENCH_H_

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "core/resolver/prepared_encounter.h"

namespace cdr::bench {

inline double NowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

inline double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct TableOptions {
  std::string scenario_dir;
  int repeats = 15;              // timed runs per (scenario, algorithm), interleaved
  double max_seconds_per_cell = 3.0;  // fewer repeats for slow cells (at least 3)
  bool include_brute = false;
  bool json = false;
};

// Runs every paper scenario with every algorithm; prints the markdown table
// (or JSON). Returns a process exit code.
int RunTable(const TableOptions& options);

// Every paper scenario resolved (best-first) with each PC method: MC as in
// the file, MC with the 95 % confidence bound at R = 10000, and EXACT.
int RunPcMethods(const TableOptions& options);

struct ExactWorstOptions {
  std::string scenario_dir;
  int random_encounters = 220;  // as tests/core/search/search_equivalence_test.cc
  int repeats = 3;
  bool json = false;
};

// EXACT Resolve (best-first) on every scenario file and on the random
// encounters the test suite draws: median, 90th percentile and slowest
// resolve time, the slowest named. Returns a process exit code.
int RunExactWorst(const ExactWorstOptions& options);

struct MicroOptions {
  int samples = 1000;
  bool json = false;
};

// PC-check kernel and estimator timings, and list-enumeration time per path
// on the full 5-mode, N = 10 trellis. Returns a process exit code.
int RunMicro(const MicroOptions& options);

struct ScalingOptions {
  std::string scenario_dir;       // clients/scenarios (paper/h2-2.json, combined-3d.json)
  std::string intruders = "1,2,4,8,16,32,64";
  std::string horizons = "10,20,40";
  std::string modes = "5,3d";     // 5: the paper's horizontal modes; 3d: COMBINED_3D
  std::string methods = "monte-carlo,exact";  // --pc-method
  // spread: the table; far: the screen's check; cold: cold against warm draws;
  // worst: the search's worst case (no safe maneuver, late conflicts).
  std::string families = "spread,far,cold,worst";
  double intruder_noise = 1.0;    // m/s^2, every intruder's horizontal process noise
  int repeats = 5;                // interleaved rounds
  int min_repeats = 3;            // runs of a cell however slow
  double max_seconds_per_cell = 20.0;
  double timeout_s = 10.0;        // search deadline of each resolve
  bool no_screen = false;         // the relevance screen off (to compare)
  bool no_step_screen = false;    // only its per-step part off (exact PC)
  bool json = false;
  std::string svg;                // also write the chart here
  std::string svg_subtitle;
};

// Resolve time and PC checks against intruders, horizon and mode set; the
// relevance screen's check; cold and warm draws. Returns a process exit code.
int RunScaling(const ScalingOptions& options);

struct SectorBenchOptions {
  std::string headline = "100,200";  // aircraft, 8 seeded pairs each
  std::string aircraft = "25,50,100,200";  // growth with aircraft (8 pairs)
  std::string pairs = "0,4,8,16";          // growth with seeded pairs (100 aircraft)
  int seeds = 3;    // generated sectors per cell
  int repeats = 3;  // runs of each sector
  PcMethod method = PcMethod::kExact;  // the API's default
  bool detect_only = false;
  bool no_share = false;  // SectorOptions::share_predictions off (the reference path)
  bool json = false;
};

// Sector detection and resolution times on generated sectors (bench/sector.cc).
int RunSector(const SectorBenchOptions& options);

}  // namespace cdr::bench

#endif  // CDR_BENCH_BENCH_H_
