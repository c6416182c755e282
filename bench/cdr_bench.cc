// cdr-bench: `cdr-bench table` (default) reproduces the paper's Table IV for
// our scenario files and algorithms; `cdr-bench micro` times the hot paths;
// `cdr-bench pc-methods` compares the PC methods; `cdr-bench exact-worst` finds
// EXACT's slowest encounters; `cdr-bench scaling` measures how the work grows
// with intruders, horizon and modes; `cdr-bench sector` times sector mode.
#include <malloc.h>

#include <algorithm>

#include <CLI/CLI.hpp>

#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "bench/bench.h"
#include "clients/flags/deprecated_flags.h"

namespace {

// The old PC-method words ("mc,exact") in the dialect's ("monte-carlo,exact").
std::vector<std::string> PcMethodFlag(const std::string& old_list) {
  std::vector<std::string> words = absl::StrSplit(old_list, ',', absl::SkipWhitespace());
  for (std::string& w : words)
    if (w == "mc") w = "monte-carlo";
  return {"--pc-method", absl::StrJoin(words, ",")};
}

}  // namespace

int main(int argc, char** argv) {
  // The server's allocator settings (server/main.cc): per-request arrays are
  // reused instead of mapped afresh, as in service.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  cdr::flags::RewrittenArgv args(argc, argv,
                                 {{"--scenarios", "--scenario-dir"},
                                  {"--max-seconds", "--cell-budget-s"},
                                  {"--timeout", "--timeout-s"},
                                  {"--methods", "--pc-method", PcMethodFlag},
                                  {"--method", "--pc-method", PcMethodFlag},
                                  {"--seeds", "--sectors"}},
                                 "cdr-bench");
  argc = args.argc();
  argv = args.argv();
  CLI::App app{"cdr-bench: search and PC timings (medians of interleaved repeats)"};
  app.option_defaults()->always_capture_default();  // --help prints every default
  app.set_version_flag("--version", "cdr-bench " CDR_VERSION,
                       "print \"cdr-bench VERSION\" and exit");
  app.require_subcommand(0, 1);
  cdr::bench::TableOptions table;
  table.scenario_dir = CDR_DEFAULT_SCENARIO_DIR;
  cdr::bench::MicroOptions micro;
  CLI::App* table_cmd = app.add_subcommand("table", "Table IV: every scenario x algorithm");
  table_cmd->add_option("--scenario-dir", table.scenario_dir, "folder with the paper scenario files");
  table_cmd->add_option("--repeats", table.repeats, "timed runs per cell")->check(CLI::PositiveNumber);
  table_cmd->add_option("--cell-budget-s", table.max_seconds_per_cell,
                        "time budget per cell, seconds (at least 3 runs)");
  table_cmd->add_flag("--brute", table.include_brute, "also time brute force");
  table_cmd->add_flag("--json", table.json, "print JSON on stdout instead of markdown");
  CLI::App* micro_cmd = app.add_subcommand("micro", "PC check and enumeration timings");
  micro_cmd->add_option("--samples", micro.samples, "Monte Carlo samples R")->check(CLI::PositiveNumber);
  micro_cmd->add_flag("--json", micro.json, "print JSON on stdout instead of markdown");
  cdr::bench::TableOptions methods;
  methods.scenario_dir = CDR_DEFAULT_SCENARIO_DIR;
  methods.repeats = 5;
  CLI::App* methods_cmd =
      app.add_subcommand("pc-methods", "every scenario x PC method (MC, MC bound, EXACT)");
  methods_cmd->add_option("--scenario-dir", methods.scenario_dir, "folder with the paper scenario files");
  methods_cmd->add_option("--repeats", methods.repeats, "timed runs per cell")
      ->check(CLI::PositiveNumber);
  methods_cmd->add_option("--cell-budget-s", methods.max_seconds_per_cell,
                          "time budget per cell, seconds (at least 3 runs)");
  methods_cmd->add_flag("--json", methods.json, "print JSON on stdout instead of markdown");
  cdr::bench::ExactWorstOptions worst;
  worst.scenario_dir = CDR_DEFAULT_SCENARIO_DIR;
  CLI::App* worst_cmd = app.add_subcommand(
      "exact-worst", "EXACT resolve time over the test suite's encounters: median and slowest");
  worst_cmd->add_option("--scenario-dir", worst.scenario_dir, "folder with the paper scenario files");
  worst_cmd->add_option("--random", worst.random_encounters,
                        "random test-suite encounters (tests/core/testing_encounters.h)");
  worst_cmd->add_option("--repeats", worst.repeats, "timed runs per encounter (the median counts)")
      ->check(CLI::PositiveNumber);
  worst_cmd->add_flag("--json", worst.json, "print JSON on stdout instead of markdown");
  cdr::bench::ScalingOptions scaling;
  scaling.scenario_dir = CDR_DEFAULT_SCENARIO_DIR "/..";
  CLI::App* scaling_cmd = app.add_subcommand(
      "scaling", "resolve time and PC checks against intruders, horizon and modes");
  scaling_cmd->add_option("--scenario-dir", scaling.scenario_dir,
                          "folder with paper/h2-2.json and combined-3d.json");
  scaling_cmd->add_option("--intruders", scaling.intruders, "intruder counts B, comma-separated");
  scaling_cmd->add_option("--horizons", scaling.horizons, "horizons N, comma-separated");
  scaling_cmd->add_option("--modes", scaling.modes, "mode sets: 5 (paper), 3d (COMBINED_3D)");
  scaling_cmd->add_option("--pc-method", scaling.methods, "PC methods, comma-separated: monte-carlo, exact");
  scaling_cmd->add_option("--families", scaling.families,
                          "parts to run: spread (the table), far (out of reach), cold (draws), worst (no safe maneuver)");
  scaling_cmd->add_option("--intruder-noise", scaling.intruder_noise,
                          "intruders' horizontal process noise, m/s^2");
  scaling_cmd->add_option("--repeats", scaling.repeats, "interleaved rounds")
      ->check(CLI::PositiveNumber);
  scaling_cmd->add_option("--min-repeats", scaling.min_repeats, "runs of a cell however slow")
      ->check(CLI::PositiveNumber);
  scaling_cmd->add_option("--cell-budget-s", scaling.max_seconds_per_cell,
                          "time budget per cell beyond --min-repeats runs, seconds");
  scaling_cmd->add_option("--timeout-s", scaling.timeout_s, "search deadline of each resolve, seconds");
  scaling_cmd->add_flag("--no-screen", scaling.no_screen, "turn the relevance screen off");
  scaling_cmd->add_flag("--no-step-screen", scaling.no_step_screen,
                        "turn only the screen inside the search off (EXACT)");
  scaling_cmd->add_flag("--json", scaling.json, "print JSON on stdout instead of markdown");
  scaling_cmd->add_option("--svg", scaling.svg, "also write the chart (SVG) here");
  scaling_cmd->add_option("--svg-subtitle", scaling.svg_subtitle, "the chart's subtitle");
  cdr::bench::SectorBenchOptions sector;
  CLI::App* sector_cmd = app.add_subcommand(
      "sector", "sector mode: detect and resolve times against aircraft and conflicting pairs");
  sector_cmd->add_option("--headline", sector.headline, "aircraft counts with 8 seeded pairs");
  sector_cmd->add_option("--aircraft", sector.aircraft, "aircraft counts of the growth rows (8 pairs)");
  sector_cmd->add_option("--pairs", sector.pairs, "seeded pair counts of the growth rows (100 aircraft)");
  sector_cmd->add_option("--sectors", sector.seeds, "generated sectors per cell")->check(CLI::PositiveNumber);
  sector_cmd->add_option("--repeats", sector.repeats, "runs of each sector")->check(CLI::PositiveNumber);
  std::string sector_method = "exact";
  sector_cmd->add_option("--pc-method", sector_method, "PC method: exact (default), monte-carlo")
      ->check(CLI::IsMember({"exact", "monte-carlo"}));
  sector_cmd->add_flag("--detect-only", sector.detect_only, "time detection only");
  sector_cmd->add_flag("--no-share", sector.no_share,
                       "predict every intruder in every encounter (the reference path)");
  sector_cmd->add_flag("--json", sector.json, "print JSON on stdout instead of markdown");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (micro_cmd->parsed()) return cdr::bench::RunMicro(micro);
  if (methods_cmd->parsed()) return cdr::bench::RunPcMethods(methods);
  if (scaling_cmd->parsed()) {
    scaling.min_repeats = std::min(scaling.min_repeats, scaling.repeats);
    return cdr::bench::RunScaling(scaling);
  }
  if (sector_cmd->parsed()) {
    sector.method = sector_method == "monte-carlo" ? cdr::PcMethod::kMonteCarlo : cdr::PcMethod::kExact;
    return cdr::bench::RunSector(sector);
  }
  if (worst_cmd->parsed()) return cdr::bench::RunExactWorst(worst);
  return cdr::bench::RunTable(table);
}
