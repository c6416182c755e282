// `cdr-bench pc-methods`: every scenario file resolved (best-first) with each
// PC method — the paper's Monte Carlo test (R from the file), the Monte Carlo
// confidence bound (R = 10000, 95 %) and the certified exact PC — with the
// decision, cost, PC checks, the cost of one full PC value (the current plan's
// table per entry) and of one search check, and the times; medians of
// interleaved runs, so every ratio is measured side by side. The DO-365
// scenario runs twice: with its cylinder and with the ellipsoid of the same
// radii.
#include <cstdio>
#include <string>
#include <vector>

#include "api/convert.h"
#include "api/json.h"
#include "bench/bench.h"
#include "core/resolver/resolver.h"

namespace cdr::bench {
namespace {

constexpr const char* kFiles[][2] = {
    {"H1:1", "h1-1.json"},   {"H1:2", "h1-2.json"},
    {"H2:1", "h2-1.json"},   {"H2:2", "h2-2.json"},
    {"V:1", "v-1.json"},     {"V:2", "v-2.json"},
    {"unavoidable", "unavoidable.json"}, {"combined-3d", "../combined-3d.json"},
    {"do365 cylinder", "../do365/head-on-cylinder.json"},
    {"do365 ellipsoid", "../do365/head-on-cylinder.json"},  // the same, shape cleared
};

struct Method {
  const char* name;
  const char* key;  // JSON key
  PcMethod method;
  int samples;  // 0: the file's
};
constexpr Method kMethods[] = {
    {"MC", "monte_carlo", PcMethod::kMonteCarlo, 0},
    {"MC 95% bound", "monte_carlo_confidence", PcMethod::kMonteCarloConfidence,
     kConfidenceDefaultSamples},
    {"EXACT", "exact", PcMethod::kExact, 0},
};
constexpr int kMethodCount = 3;

double MaxUpper(const PcTable& t) {
  double m = -1.0;
  for (const auto& row : t.pc_upper_bound)
    for (double u : row) m = std::max(m, u);
  return m;
}

struct Cell {
  Resolution first;
  std::vector<double> search_s, total_s, prediction_s, per_full_pc_s, per_search_check_s;
  double spent_s = 0.0;
};

struct Row {
  std::string id;
  Encounter encounter;
  ResolverOptions base;
  Cell cells[kMethodCount];
};

std::string PathText(const std::vector<int>& modes) {
  std::string path;
  for (int mode : modes) path += std::to_string(mode);
  return path;
}

}  // namespace

int RunPcMethods(const TableOptions& options) {
  std::vector<Row> rows;
  for (const auto& f : kFiles) {
    const std::string path = options.scenario_dir + "/" + f[1];
    auto request = api::LoadResolveRequestFile(path);
    if (!request.ok()) {
      std::fprintf(stderr, "cdr-bench: %s\n", std::string(request.status().message()).c_str());
      return 2;
    }
    auto encounter = api::EncounterFromProto(request->encounter());
    auto base = api::OptionsFromProto(request->options(), ResolverOptions{});
    if (!encounter.ok() || !base.ok()) {
      std::fprintf(stderr, "cdr-bench: %s: bad request\n", path.c_str());
      return 2;
    }
    Row row;
    row.id = f[0];
    row.encounter = *std::move(encounter);
    if (row.id.ends_with(" ellipsoid")) row.encounter.zone.shape = ZoneShape::kEllipsoid;
    row.base = *std::move(base);
    rows.push_back(std::move(row));
  }
  for (int round = 0; round < options.repeats; ++round) {
    for (Row& row : rows) {
      for (int m = 0; m < kMethodCount; ++m) {
        Cell& cell = row.cells[m];
        if (round >= 3 && cell.spent_s > options.max_seconds_per_cell) continue;
        ResolverOptions o = row.base;
        o.pc_method = kMethods[m].method;
        if (kMethods[m].samples > 0) o.samples = kMethods[m].samples;
        const double start = NowSeconds();
        auto r = Resolve(row.encounter, o);
        cell.spent_s += NowSeconds() - start;
        if (!r.ok()) {
          std::fprintf(stderr, "cdr-bench: %s %s: %s\n", row.id.c_str(), kMethods[m].name,
                       std::string(r.status().message()).c_str());
          return 1;
        }
        if (round == 0) cell.first = *r;
        cell.search_s.push_back(r->timing.search_s);
        cell.total_s.push_back(r->timing.total_s);
        cell.prediction_s.push_back(r->timing.prediction_s);
        // The current plan's table: every (intruder, step) PC in full.
        const double entries = static_cast<double>(row.encounter.intruders.size()) *
                               row.encounter.horizon_steps;
        cell.per_full_pc_s.push_back(r->timing.detection_s / entries);
        if (r->stats.pc_checks > 0)
          cell.per_search_check_s.push_back(r->timing.search_s /
                                            static_cast<double>(r->stats.pc_checks));
      }
    }
  }
  if (options.json) {
    std::printf("{\n  \"repeats\": %d,\n  \"rows\": [\n", options.repeats);
    for (size_t i = 0; i < rows.size(); ++i) {
      const Row& row = rows[i];
      std::printf("    {\"scenario\": \"%s\"", row.id.c_str());
      const double mc_full = Median(row.cells[0].per_full_pc_s);
      for (int m = 0; m < kMethodCount; ++m) {
        const Cell& c = row.cells[m];
        const Resolution& r = c.first;
        std::printf(
            ",\n     \"%s\": {\"termination\": \"%s\", \"cost\": %g, \"path\": \"%s\", "
            "\"max_pc\": %.6g, \"max_upper_bound\": %.6g, \"search_depth\": %llu, "
            "\"pc_checks\": %llu, \"runs\": %zu, \"us_per_full_pc\": %.4f, "
            "\"full_pc_vs_monte_carlo\": %.3f, \"us_per_search_check\": %.4f, "
            "\"search_ms\": %.4f, \"prediction_ms\": %.4f, \"total_ms\": %.4f}",
            kMethods[m].key, TerminationName(r.termination), r.maneuver.cost,
            PathText(r.maneuver.modes).c_str(), r.maneuver.pc.max_pc, MaxUpper(r.maneuver.pc),
            static_cast<unsigned long long>(r.stats.search_depth),
            static_cast<unsigned long long>(r.stats.pc_checks), c.search_s.size(),
            Median(c.per_full_pc_s) * 1e6, Median(c.per_full_pc_s) / mc_full,
            Median(c.per_search_check_s) * 1e6, Median(c.search_s) * 1e3,
            Median(c.prediction_s) * 1e3, Median(c.total_s) * 1e3);
      }
      std::printf("}%s\n", i + 1 < rows.size() ? "," : "");
    }
    std::printf("  ]\n}\n");
    return 0;
  }
  std::printf("| scenario | PC method | R | termination | cost | path | max PC | max upper bound | "
              "search depth | PC checks | runs | us per PC (full) | vs MC | us per search check | "
              "search ms | prediction ms | total ms |\n");
  std::printf("|---|---|---:|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& row : rows) {
    const double mc_full = Median(row.cells[0].per_full_pc_s);
    for (int m = 0; m < kMethodCount; ++m) {
      const Cell& c = row.cells[m];
      const Resolution& r = c.first;
      const int samples = kMethods[m].method == PcMethod::kExact
                              ? 0
                              : (kMethods[m].samples > 0 ? kMethods[m].samples : row.base.samples);
      const double upper = MaxUpper(r.maneuver.pc);
      char upper_text[32] = "–";
      if (upper >= 0) std::snprintf(upper_text, sizeof upper_text, "%.3g", upper);
      std::printf("| %s | %s | %s | %s | %g | %s | %.3g | %s | %llu | %llu | %zu | %.2f | %.1fx | "
                  "%.2f | %.3f | %.3f | %.3f |\n",
                  row.id.c_str(), kMethods[m].name,
                  samples ? std::to_string(samples).c_str() : "–", TerminationName(r.termination),
                  r.maneuver.cost, PathText(r.maneuver.modes).c_str(), r.maneuver.pc.max_pc,
                  upper_text, static_cast<unsigned long long>(r.stats.search_depth),
                  static_cast<unsigned long long>(r.stats.pc_checks), c.search_s.size(),
                  Median(c.per_full_pc_s) * 1e6, Median(c.per_full_pc_s) / mc_full,
                  Median(c.per_search_check_s) * 1e6, Median(c.search_s) * 1e3,
                  Median(c.prediction_s) * 1e3, Median(c.total_s) * 1e3);
    }
  }
  std::printf("\nmax PC / max upper bound: over the maneuver's steps and intruders (upper "
              "bound: EXACT certified, MC 95%%: Clopper–Pearson). us per PC (full): the current "
              "plan's PC table per (intruder, step), each value to the method's stated accuracy; "
              "vs MC: that over the Monte Carlo figure of the same run. us per search check: "
              "search time over its PC checks. Times: wall-time medians of interleaved runs.\n");
  return 0;
}

}  // namespace cdr::bench
