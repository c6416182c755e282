// `cdr-bench sector`: sector mode's wall times on generated sectors (200 km
// square, core/sector/generate_sector.h): detection and resolution of 100 and
// 200 aircraft with 8 seeded conflicting pairs, then how the times grow with
// the aircraft count (8 pairs) and with the seeded pairs (100 aircraft).
// Every cell runs the same seeds; medians over seeds x repeats.
#include <cstdio>
#include <utility>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench.h"
#include "core/sector/detect_sector.h"
#include "core/sector/generate_sector.h"
#include "core/sector/resolve_sector.h"

namespace cdr::bench {
namespace {

std::vector<int> Ints(const std::string& list) {
  std::vector<int> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(std::stoi(item));
  return out;
}

struct SectorCell {
  std::string group;  // "headline", "aircraft", "pairs"
  int aircraft = 0;
  int pairs = 0;
  std::vector<double> detect_s, resolve_s;
  std::vector<double> before, after, unresolved, rounds, resolve_calls, screened_pairs;
  std::string error;
};

const char* MethodWord(PcMethod m) {
  switch (m) {
    case PcMethod::kExact: return "exact";
    case PcMethod::kMonteCarlo: return "mc";
    case PcMethod::kMonteCarloConfidence: return "confidence";
  }
  return "?";
}

void Run(SectorCell& c, const SectorBenchOptions& o) {
  for (int seed = 1; seed <= o.seeds && c.error.empty(); ++seed) {
    SectorGeneratorOptions g;
    g.seed = static_cast<uint64_t>(seed);
    g.aircraft = c.aircraft;
    g.conflicting_pairs = c.pairs;
    const Sector sector = GenerateSector(g);
    SectorOptions so;
    so.max_aircraft = std::max(so.max_aircraft, c.aircraft);
    so.resolver.pc_method = o.method;
    so.share_predictions = !o.no_share;
    // One untimed run first: the process's heap and the draw cache warm, as
    // in a running server.
    if (seed == 1 && !DetectSector(sector, so).ok()) {
      c.error = "detection failed";
      return;
    }
    for (int r = 0; r < o.repeats; ++r) {
      double t0 = NowSeconds();
      auto d = DetectSector(sector, so);
      double t1 = NowSeconds();
      if (!d.ok()) {
        c.error = std::string(d.status().message());
        return;
      }
      c.detect_s.push_back(t1 - t0);
      if (o.detect_only) {
        if (r == 0) {
          c.before.push_back(d->conflicting_pairs);
          c.screened_pairs.push_back(d->pairs_screened);
        }
        continue;
      }
      t0 = NowSeconds();
      auto s = ResolveSector(sector, so);
      t1 = NowSeconds();
      if (!s.ok()) {
        c.error = std::string(s.status().message());
        return;
      }
      c.resolve_s.push_back(t1 - t0);
      if (r == 0) {
        c.before.push_back(s->before.conflicting_pairs);
        c.after.push_back(s->after.conflicting_pairs);
        c.unresolved.push_back(static_cast<double>(s->unresolved.size()));
        c.rounds.push_back(s->rounds);
        c.resolve_calls.push_back(s->resolve_calls);
        c.screened_pairs.push_back(d->pairs_screened);
      }
    }
  }
}

double Sum(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s;
}

}  // namespace

int RunSector(const SectorBenchOptions& o) {
  std::vector<SectorCell> cells;
  const auto add = [&](const char* group, int aircraft, int pairs) {
    SectorCell c;
    c.group = group;
    c.aircraft = aircraft;
    c.pairs = pairs;
    cells.push_back(std::move(c));
  };
  for (int n : Ints(o.headline)) add("headline", n, 8);
  for (int n : Ints(o.aircraft)) add("aircraft", n, 8);
  for (int p : Ints(o.pairs)) add("pairs", 100, p);
  for (SectorCell& c : cells) Run(c, o);
  if (o.json) {
    std::printf("{\"method\": \"%s\", \"seeds\": %d, \"repeats\": %d, \"rows\": [", MethodWord(o.method),
                o.seeds, o.repeats);
    for (size_t i = 0; i < cells.size(); ++i) {
      const SectorCell& c = cells[i];
      std::printf("%s\n  {\"group\": \"%s\", \"aircraft\": %d, \"seeded_pairs\": %d, ", i ? "," : "",
                  c.group.c_str(), c.aircraft, c.pairs);
      if (!c.error.empty()) {
        std::printf("\"error\": \"%s\"}", c.error.c_str());
        continue;
      }
      std::printf(
          "\"detect_ms\": %.3f, \"resolve_ms\": %.3f, \"conflicting_pairs_before\": %g, "
          "\"conflicting_pairs_after\": %g, \"unresolved_aircraft\": %g, \"rounds\": %g, "
          "\"resolve_calls\": %g, \"pairs_screened\": %g, \"runs\": %zu}",
          1e3 * Median(c.detect_s), 1e3 * Median(c.resolve_s), Sum(c.before), Sum(c.after),
          Sum(c.unresolved), Median(c.rounds), Median(c.resolve_calls), Median(c.screened_pairs),
          c.detect_s.size());
    }
    std::printf("\n]}\n");
    return 0;
  }
  std::printf("Sector mode, PC method %s, 200 km square, N = 12 x 10 s, 5 NM / 1000 ft; "
              "medians of %d seeds x %d runs\n\n",
              MethodWord(o.method), o.seeds, o.repeats);
  std::printf("| group | aircraft | seeded pairs | detect ms | resolve ms | pairs in conflict "
              "before / after (all seeds) | unresolved aircraft | rounds | Resolve calls | pairs "
              "screened |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (const SectorCell& c : cells) {
    if (!c.error.empty()) {
      std::printf("| %s | %d | %d | error: %s |\n", c.group.c_str(), c.aircraft, c.pairs,
                  c.error.c_str());
      continue;
    }
    std::printf("| %s | %d | %d | %.1f | %.1f | %g / %g | %g | %g | %g | %g |\n", c.group.c_str(),
                c.aircraft, c.pairs, 1e3 * Median(c.detect_s), 1e3 * Median(c.resolve_s),
                Sum(c.before), Sum(c.after), Sum(c.unresolved), Median(c.rounds),
                Median(c.resolve_calls), Median(c.screened_pairs));
  }
  return 0;
}

}  // namespace cdr::bench
