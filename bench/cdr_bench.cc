// cdr-bench: `cdr-bench table` (default) reproduces the paper's Table IV for
// our scenario files and algorithms; `cdr-bench micro` times the hot paths.
#include <malloc.h>

#include <CLI/CLI.hpp>

#include "bench/bench.h"

int main(int argc, char** argv) {
  // The server's allocator settings (server/main.cc): per-request arrays are
  // reused instead of mapped afresh, as in service.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  CLI::App app{"cdr-bench: search and PC timings (medians of interleaved repeats)"};
  app.require_subcommand(0, 1);
  cdr::bench::TableOptions table;
  table.scenario_dir = CDR_DEFAULT_SCENARIO_DIR;
  cdr::bench::MicroOptions micro;
  CLI::App* table_cmd = app.add_subcommand("table", "Table IV: every scenario x algorithm");
  table_cmd->add_option("--scenarios", table.scenario_dir, "folder with the paper scenario files");
  table_cmd->add_option("--repeats", table.repeats, "timed runs per cell")->check(CLI::PositiveNumber);
  table_cmd->add_option("--max-seconds", table.max_seconds_per_cell,
                        "time budget per cell (at least 3 runs)");
  table_cmd->add_flag("--brute", table.include_brute, "also time brute force");
  table_cmd->add_flag("--json", table.json, "JSON instead of markdown");
  CLI::App* micro_cmd = app.add_subcommand("micro", "PC check and enumeration timings");
  micro_cmd->add_option("--samples", micro.samples, "Monte Carlo samples R")->check(CLI::PositiveNumber);
  micro_cmd->add_flag("--json", micro.json, "JSON instead of markdown");
  cdr::bench::TableOptions methods;
  methods.scenario_dir = CDR_DEFAULT_SCENARIO_DIR;
  methods.repeats = 5;
  CLI::App* methods_cmd =
      app.add_subcommand("pc-methods", "every scenario x PC method (MC, MC bound, EXACT)");
  methods_cmd->add_option("--scenarios", methods.scenario_dir, "folder with the paper scenario files");
  methods_cmd->add_option("--repeats", methods.repeats, "timed runs per cell")
      ->check(CLI::PositiveNumber);
  methods_cmd->add_option("--max-seconds", methods.max_seconds_per_cell,
                          "time budget per cell (at least 3 runs)");
  methods_cmd->add_flag("--json", methods.json, "JSON instead of markdown");
  cdr::bench::ExactWorstOptions worst;
  worst.scenario_dir = CDR_DEFAULT_SCENARIO_DIR;
  CLI::App* worst_cmd = app.add_subcommand(
      "exact-worst", "EXACT resolve time over the test suite's encounters: median and slowest");
  worst_cmd->add_option("--scenarios", worst.scenario_dir, "folder with the paper scenario files");
  worst_cmd->add_option("--random", worst.random_encounters,
                        "random test-suite encounters (tests/core/testing_encounters.h)");
  worst_cmd->add_option("--repeats", worst.repeats, "timed runs per encounter (the median counts)")
      ->check(CLI::PositiveNumber);
  worst_cmd->add_flag("--json", worst.json, "JSON instead of markdown");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (micro_cmd->parsed()) return cdr::bench::RunMicro(micro);
  if (methods_cmd->parsed()) return cdr::bench::RunPcMethods(methods);
  if (worst_cmd->parsed()) return cdr::bench::RunExactWorst(worst);
  return cdr::bench::RunTable(table);
}
