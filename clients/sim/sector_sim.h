// cdr-sim's sector mode (--sector FILE or --sector-aircraft N): the sector
// closed loop of core/simulation/sector_loop.h on a sector file or a
// generated sector, resolution on and off on the same runs, losses of
// separation counted per pair; the report as markdown and JSON
// (docs/validation.md#sector-closed-loop).
#ifndef CDR_CLIENTS_SIM_SECTOR_SIM_H_
#define CDR_CLIENTS_SIM_SECTOR_SIM_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace cdr::sim {

// The flags only sector mode has.
struct SectorSimFlags {
  std::string file;       // --sector: a sector file (ResolveSectorRequest JSON)
  int aircraft = 0;       // --sector-aircraft: > 0 generates a sector (GenerateSector)
  int conflicts = 5;      // --sector-conflicts: its seeded conflicting pairs
  uint64_t sector_seed = 1;  // --sector-seed: the generator's seed
  double side_km = 200;   // --sector-side-km
  bool active() const { return !file.empty() || aircraft > 0; }
};

// Declares the sector flags on cdr-sim's app.
void AddSectorFlags(CLI::App& app, SectorSimFlags* flags);

// The cdr-sim flags sector mode shares with the single-ownship loop.
struct SectorSimCommon {
  int runs = 0;
  int threads = 0;
  uint64_t seed = 0;
  bool on = true, off = true;  // --resolution
  std::string pc_method = "monte-carlo";  // the first of --pc-method
  std::optional<int> samples;
  double confidence_level = 0.95;
  uint64_t max_pc_checks = 0;  // 0 = no limit
  int max_steps = 30;
  int substeps = 10;
  double truth_noise_scale = 1.0;
  std::string markdown, json;  // paths, "-" = stdout; markdown to stdout when neither is "-"
};

// Runs sector mode and writes its report; the process exit code (0 success,
// 2 bad input, 1 any other error, with a message on stderr).
int RunSectorSim(const SectorSimFlags& flags, const SectorSimCommon& common);

}  // namespace cdr::sim

#endif  // CDR_CLIENTS_SIM_SECTOR_SIM_H_
