// `cdr-bench exact-worst`: the certified (EXACT) resolve time over the
// encounters the test suite uses — every scenario file, and the random
// encounters of the algorithm-equivalence tests (tests/core/testing_encounters.h,
// the same generator and seed) — with the median, 90th percentile and the
// slowest case named. Each encounter's time is the median of its repeats.
#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "api/convert.h"
#include "api/json.h"
#include "bench/bench.h"
#include "core/resolver/resolver.h"
#include "tests/core/testing_encounters.h"

namespace cdr::bench {
namespace {

constexpr const char* kFiles[] = {"h1-1.json", "h1-2.json", "h2-1.json", "h2-2.json", "v-1.json",
                                  "v-2.json",  "unavoidable.json", "../combined-3d.json"};

struct Case {
  std::string name;
  Encounter encounter;
  ResolverOptions options;
  double total_s = 0.0, search_s = 0.0;
  Resolution result;
};

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

}  // namespace

int RunExactWorst(const ExactWorstOptions& options) {
  std::vector<Case> cases;
  for (const char* f : kFiles) {
    const std::string path = options.scenario_dir + "/" + f;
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
    cases.push_back({f, *encounter, *base});
  }
  std::mt19937_64 rng(20240611);  // tests/core/search/search_equivalence_test.cc's seed
  for (int i = 0; i < options.random_encounters;) {
    testing::RandomEncounterInfo info;
    Encounter e = testing::RandomConflictEncounter(rng, &info);
    ResolverOptions o;
    if (!PreparedEncounter::Create(e, o).ok()) continue;  // unreachable end mode
    cases.push_back({"random " + std::to_string(i) + " (" + info.kind + ")", e, o});
    ++i;
  }
  std::vector<double> totals;
  for (Case& c : cases) {
    c.options.pc_method = PcMethod::kExact;
    std::vector<double> total, search;
    for (int r = 0; r < options.repeats; ++r) {
      auto res = Resolve(c.encounter, c.options);
      if (!res.ok()) {
        std::fprintf(stderr, "cdr-bench: %s: %s\n", c.name.c_str(),
                     std::string(res.status().message()).c_str());
        return 1;
      }
      total.push_back(res->timing.total_s);
      search.push_back(res->timing.search_s);
      if (r == 0) c.result = *res;
    }
    c.total_s = Median(total);
    c.search_s = Median(search);
    totals.push_back(c.total_s);
  }
  const auto slowest = std::max_element(cases.begin(), cases.end(), [](const Case& a, const Case& b) {
    return a.total_s < b.total_s;
  });
  if (options.json) {
    std::printf("{\"encounters\": %zu, \"repeats\": %d, \"median_ms\": %.4f, \"p90_ms\": %.4f, "
                "\"max_ms\": %.4f, \"slowest\": \"%s\", \"slowest_search_ms\": %.4f, "
                "\"slowest_pc_checks\": %llu, \"slowest_termination\": \"%s\"}\n",
                cases.size(), options.repeats, Percentile(totals, 0.5) * 1e3,
                Percentile(totals, 0.9) * 1e3, slowest->total_s * 1e3, slowest->name.c_str(),
                slowest->search_s * 1e3,
                static_cast<unsigned long long>(slowest->result.stats.pc_checks),
                TerminationName(slowest->result.termination));
    return 0;
  }
  std::printf("| encounters | median ms | p90 ms | slowest ms | slowest | its search ms | its PC "
              "checks | its termination |\n|---:|---:|---:|---:|---|---:|---:|---|\n");
  std::printf("| %zu | %.2f | %.2f | %.2f | %s | %.2f | %llu | %s |\n", cases.size(),
              Percentile(totals, 0.5) * 1e3, Percentile(totals, 0.9) * 1e3, slowest->total_s * 1e3,
              slowest->name.c_str(), slowest->search_s * 1e3,
              static_cast<unsigned long long>(slowest->result.stats.pc_checks),
              TerminationName(slowest->result.termination));
  std::printf("\nEXACT resolve (best-first), total time per encounter (prediction, detection, "
              "search), the median of %d repeats each; the scenario files and %d random "
              "encounters of the test suite's generator.\n",
              options.repeats, options.random_encounters);
  return 0;
}

}  // namespace cdr::bench
