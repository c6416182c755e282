// Table IV of our own: each paper scenario x algorithm, medians of repeated
// runs interleaved across algorithms (so machine noise hits all alike), with
// the paper's figures beside ours.
#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>

#include "api/convert.h"
#include "api/json.h"
#include "bench/bench.h"
#include "core/resolver/resolver.h"

namespace cdr::bench {
namespace {

struct PaperRow {
  const char* id;
  const char* file;
  double cslva_s;  // paper Table IV, CSLVA computation time
  double speedup;  // paper Table IV, SLVA / CSLVA
  // Only best-first: the list algorithms would enumerate millions of paths.
  bool best_first_only = false;
};
constexpr PaperRow kScenarios[] = {
    {"H1:1", "h1-1.json", 2.50, 4.83}, {"H1:2", "h1-2.json", 8.38, 4.61},
    {"H2:1", "h2-1.json", 1.29, 4.41}, {"H2:2", "h2-2.json", 1.80, 3.11},
    {"V:1", "v-1.json", 1.59, 1.12},   {"V:2", "v-2.json", 3.51, 1.57},
    {"unavoidable", "unavoidable.json", 0, 0},
    {"combined-3d", "../combined-3d.json", 0, 0, true},  // the 15 COMBINED_3D modes
};

struct Cell {
  Resolution first;  // the first run's answer (stats are deterministic)
  std::vector<double> search_s, total_s;
  double spent_s = 0;
};

std::string PathString(const std::vector<int>& modes) {
  std::string s;
  // One character per step: 0-9, then a-z for modes 10-35 (combined sets).
  for (int m : modes) s += static_cast<char>(m < 10 ? '0' + m : 'a' + (m - 10));
  return s;
}

}  // namespace

int RunTable(const TableOptions& options) {
  std::vector<Algorithm> algorithms = {Algorithm::kSlva, Algorithm::kCslva,
                                       Algorithm::kBestFirst};
  if (options.include_brute) algorithms.insert(algorithms.begin(), Algorithm::kBruteForce);
  struct Scenario {
    const PaperRow* paper;
    Encounter encounter;
    ResolverOptions base;
    std::map<Algorithm, Cell> cells;
  };
  std::vector<Scenario> scenarios;
  for (const PaperRow& row : kScenarios) {
    const std::string path = options.scenario_dir + "/" + row.file;
    auto request = api::LoadResolveRequestFile(path);
    if (!request.ok()) {
      std::fprintf(stderr, "cdr-bench: %s\n", std::string(request.status().message()).c_str());
      return 2;
    }
    auto encounter = api::EncounterFromProto(request->encounter());
    auto base = api::OptionsFromProto(request->options(), ResolverOptions{});
    if (!encounter.ok() || !base.ok()) {
      std::fprintf(stderr, "cdr-bench: %s: %s\n", path.c_str(),
                   std::string((encounter.ok() ? base.status() : encounter.status()).message())
                       .c_str());
      return 2;
    }
    scenarios.push_back({&row, *std::move(encounter), *std::move(base), {}});
  }

  // Interleaved repeats: round r runs every (scenario, algorithm) once.
  for (int round = 0; round < options.repeats; ++round) {
    for (Scenario& s : scenarios) {
      for (Algorithm a : algorithms) {
        if (s.paper->best_first_only && a != Algorithm::kBestFirst) continue;
        Cell& cell = s.cells[a];
        if (round >= 3 && cell.spent_s > options.max_seconds_per_cell) continue;
        ResolverOptions o = s.base;
        o.algorithm = a;
        const double start = NowSeconds();
        auto r = Resolve(s.encounter, o);
        cell.spent_s += NowSeconds() - start;
        if (!r.ok()) {
          std::fprintf(stderr, "cdr-bench: %s %s: %s\n", s.paper->id, AlgorithmName(a),
                       std::string(r.status().message()).c_str());
          return 1;
        }
        if (round == 0) cell.first = *r;
        cell.search_s.push_back(r->timing.search_s);
        cell.total_s.push_back(r->timing.total_s);
      }
    }
  }

  if (options.json) {
    std::printf("{\"rows\": [");
    bool first_row = true;
    for (Scenario& s : scenarios) {
      for (Algorithm a : algorithms) {
        if (s.paper->best_first_only && a != Algorithm::kBestFirst) continue;
        const Cell& c = s.cells[a];
        const Resolution& r = c.first;
        std::printf("%s\n  {\"scenario\": \"%s\", \"algorithm\": \"%s\", \"termination\": \"%s\", "
                    "\"cost\": %g, \"path\": \"%s\", \"search_depth\": %lu, \"pc_checks\": %lu, "
                    "\"paths_rejected_without_pc\": %lu, \"nodes\": %lu, \"runs\": %zu, "
                    "\"median_search_ms\": %.4f, \"median_total_ms\": %.4f}",
                    first_row ? "" : ",", s.paper->id, AlgorithmName(a),
                    TerminationName(r.termination), r.maneuver.cost,
                    PathString(r.maneuver.modes).c_str(),
                    static_cast<unsigned long>(r.stats.search_depth),
                    static_cast<unsigned long>(r.stats.pc_checks),
                    static_cast<unsigned long>(r.stats.paths_rejected_without_pc),
                    static_cast<unsigned long>(r.stats.nodes), c.search_s.size(),
                    Median(c.search_s) * 1e3, Median(c.total_s) * 1e3);
        first_row = false;
      }
    }
    std::printf("\n]}\n");
    return 0;
  }

  std::printf("| scenario | algorithm | termination | cost | path | search depth | PC checks | "
              "rejected w/o PC | nodes | runs | search ms (median) | total ms (median) |\n");
  std::printf("|---|---|---|---:|---|---:|---:|---:|---:|---:|---:|---:|\n");
  for (Scenario& s : scenarios) {
    for (Algorithm a : algorithms) {
      if (s.paper->best_first_only && a != Algorithm::kBestFirst) continue;
      const Cell& c = s.cells[a];
      const Resolution& r = c.first;
      std::printf("| %s | %s | %s | %g | %s | %lu | %lu | %lu | %lu | %zu | %.3f | %.3f |\n",
                  s.paper->id, AlgorithmName(a), TerminationName(r.termination), r.maneuver.cost,
                  PathString(r.maneuver.modes).c_str(),
                  static_cast<unsigned long>(r.stats.search_depth),
                  static_cast<unsigned long>(r.stats.pc_checks),
                  static_cast<unsigned long>(r.stats.paths_rejected_without_pc),
                  static_cast<unsigned long>(r.stats.nodes), c.search_s.size(),
                  Median(c.search_s) * 1e3, Median(c.total_s) * 1e3);
    }
  }
  std::printf("\n| scenario | slva/cslva time (ours) | SLVA/CSLVA time (paper) | slva/cslva PC checks | "
              "cslva ms | paper CSLVA ms | paper/ours | best-first ms | cslva/best-first |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (Scenario& s : scenarios) {
    if (s.paper->best_first_only) continue;
    const double slva = Median(s.cells[Algorithm::kSlva].search_s);
    const double cslva = Median(s.cells[Algorithm::kCslva].search_s);
    const double best = Median(s.cells[Algorithm::kBestFirst].search_s);
    const double paper_ms = s.paper->cslva_s * 1e3;
    const double check_ratio =
        static_cast<double>(s.cells[Algorithm::kSlva].first.stats.pc_checks) /
        static_cast<double>(std::max<uint64_t>(1, s.cells[Algorithm::kCslva].first.stats.pc_checks));
    if (paper_ms > 0) {
      std::printf("| %s | %.2f | %.2f | %.1f | %.3f | %.0f | %.0f | %.3f | %.2f |\n", s.paper->id,
                  slva / cslva, s.paper->speedup, check_ratio, cslva * 1e3, paper_ms,
                  paper_ms / (cslva * 1e3), best * 1e3, cslva / best);
    } else {
      std::printf("| %s | %.2f | – | %.0f | %.3f | – | – | %.3f | %.0f |\n", s.paper->id,
                  slva / cslva, check_ratio, cslva * 1e3, best * 1e3, cslva / best);
    }
  }
  std::printf("\nTimes are search wall time (total adds validation, prediction with warm draw "
              "cache, and the PC tables of both plans); medians of interleaved runs.\n");
  return 0;
}

}  // namespace cdr::bench
