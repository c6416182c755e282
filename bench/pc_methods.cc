// `cdr-bench pc-methods`: every paper scenario resolved (best-first) with each
// PC method — the paper's Monte Carlo test (R from the file), the Monte Carlo
// confidence bound (R = 10000, 95 %) and the exact PC — with the decision,
// cost, PC checks, time per PC and total time; medians of interleaved runs.
#include <cstdio>
#include <fstream>
#include <sstream>

#include "api/convert.h"
#include "api/json.h"
#include "bench/bench.h"
#include "core/resolver/resolver.h"

namespace cdr::bench {
namespace {

constexpr const char* kFiles[][2] = {
    {"H1:1", "h1-1.json"}, {"H1:2", "h1-2.json"}, {"H2:1", "h2-1.json"},        {"H2:2", "h2-2.json"},
    {"V:1", "v-1.json"},   {"V:2", "v-2.json"},   {"unavoidable", "unavoidable.json"},
};

struct Method {
  const char* name;
  PcMethod method;
  int samples;  // 0: the file's
};
constexpr Method kMethods[] = {
    {"MC", PcMethod::kMonteCarlo, 0},
    {"MC 95% bound", PcMethod::kMonteCarloConfidence, kConfidenceDefaultSamples},
    {"EXACT", PcMethod::kExact, 0},
};

double MaxUpper(const PcTable& t) {
  double m = -1.0;
  for (const auto& row : t.pc_upper_bound)
    for (double u : row) m = std::max(m, u);
  return m;
}

}  // namespace

int RunPcMethods(const TableOptions& options) {
  struct Row {
    std::string id;
    Encounter encounter;
    ResolverOptions base;
    Resolution first[3];
    std::vector<double> search_s[3], total_s[3], detect_per_pc_s[3];
    double spent_s[3] = {0, 0, 0};
  };
  std::vector<Row> rows;
  for (const auto& f : kFiles) {
    const std::string path = options.scenario_dir + "/" + f[1];
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    auto request = api::ParseResolveRequestJson(text.str());
    if (!in || !request.ok()) {
      std::fprintf(stderr, "cdr-bench: cannot read %s\n", path.c_str());
      return 2;
    }
    auto encounter = api::EncounterFromProto(request->encounter());
    auto base = api::OptionsFromProto(request->options(), ResolverOptions{});
    if (!encounter.ok() || !base.ok()) {
      std::fprintf(stderr, "cdr-bench: %s: bad request\n", path.c_str());
      return 2;
    }
    rows.push_back({f[0], *std::move(encounter), *std::move(base), {}, {}, {}, {}});
  }
  for (int round = 0; round < options.repeats; ++round) {
    for (Row& row : rows) {
      for (int m = 0; m < 3; ++m) {
        if (round >= 3 && row.spent_s[m] > options.max_seconds_per_cell) continue;
        ResolverOptions o = row.base;
        o.pc_method = kMethods[m].method;
        if (kMethods[m].samples > 0) o.samples = kMethods[m].samples;
        const double start = NowSeconds();
        auto r = Resolve(row.encounter, o);
        row.spent_s[m] += NowSeconds() - start;
        if (!r.ok()) {
          std::fprintf(stderr, "cdr-bench: %s %s: %s\n", row.id.c_str(), kMethods[m].name,
                       std::string(r.status().message()).c_str());
          return 1;
        }
        if (round == 0) row.first[m] = *r;
        row.search_s[m].push_back(r->timing.search_s);
        row.total_s[m].push_back(r->timing.total_s);
        // The current plan's table: every (intruder, step) PC in full.
        const double checks = static_cast<double>(row.encounter.intruders.size()) *
                              row.encounter.horizon_steps;
        row.detect_per_pc_s[m].push_back(r->timing.detection_s / checks);
      }
    }
  }
  std::printf("| scenario | PC method | R | termination | cost | path | max PC | max upper bound | "
              "search depth | PC checks | runs | us per PC (full) | search ms | total ms |\n");
  std::printf("|---|---|---:|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (Row& row : rows) {
    for (int m = 0; m < 3; ++m) {
      const Resolution& r = row.first[m];
      const int samples = kMethods[m].method == PcMethod::kExact
                              ? 0
                              : (kMethods[m].samples > 0 ? kMethods[m].samples : row.base.samples);
      const double upper = MaxUpper(r.maneuver.pc);
      char upper_text[32] = "–";
      if (upper >= 0) std::snprintf(upper_text, sizeof upper_text, "%.3g", upper);
      std::string path;
      for (int mode : r.maneuver.modes) path += std::to_string(mode);
      std::printf("| %s | %s | %s | %s | %g | %s | %.3g | %s | %lu | %lu | %zu | %.2f | %.3f | "
                  "%.3f |\n",
                  row.id.c_str(), kMethods[m].name,
                  samples ? std::to_string(samples).c_str() : "–", TerminationName(r.termination),
                  r.maneuver.cost, path.c_str(), r.maneuver.pc.max_pc, upper_text,
                  static_cast<unsigned long>(r.stats.search_depth),
                  static_cast<unsigned long>(r.stats.pc_checks), row.search_s[m].size(),
                  Median(row.detect_per_pc_s[m]) * 1e6, Median(row.search_s[m]) * 1e3,
                  Median(row.total_s[m]) * 1e3);
    }
  }
  std::printf("\nmax PC / max upper bound: over the maneuver's steps and intruders (upper "
              "bound: EXACT pc + error bound, MC 95%%: Clopper–Pearson). us per PC (full): the "
              "current plan's PC table per (intruder, step), no early stop. Search and total: "
              "wall-time medians of interleaved runs.\n");
  return 0;
}

}  // namespace cdr::bench
