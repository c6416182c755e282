// `cdr-bench scaling`: how resolve time and PC checks grow with the work —
// intruders B (two relevant, the rest spread at 10-80 km), horizon N and the
// ownship's mode set (the paper's 5 horizontal modes, the 15 COMBINED_3D ones),
// for Monte Carlo and the exact PC; then two checks of the relevance screen
// (B = 2 against 2 + 62 and 2 + 254 intruders out of reach, same answer),
// cold against warm Monte Carlo draws, and the search's worst case (no safe
// maneuver, every plan safe until late: the head-on of unavoidable.json moved
// away step by step), also under a short deadline. Medians of runs
// interleaved across all cells, so machine noise hits all alike.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "api/convert.h"
#include "api/json.h"
#include "bench/bench.h"
#include "clients/plot/scaling_chart.h"
#include "core/random/counter_rng.h"
#include "core/resolver/resolver.h"

namespace cdr::bench {
namespace {

std::vector<int> ParseInts(const std::string& list) {
  std::vector<int> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(std::stoi(item));
  return out;
}

std::vector<std::string> ParseWords(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

// Intruder k of the spread: the relevant B1's model and noise, placed by a
// counter-based draw at 10-80 km (or `far_km` and beyond) at a random bearing,
// flying a random heading at 100-250 m/s.
v1::Intruder SpreadIntruder(const v1::Intruder& model, int k, double min_km, double max_km) {
  CounterRng rng(2024, RandomStream::kSimulation, 77, static_cast<uint64_t>(min_km), k);
  const double d = (min_km + (max_km - min_km) * rng.Uniform()) * 1e3;
  const double bearing = 2 * std::numbers::pi * rng.Uniform();
  const double heading = 2 * std::numbers::pi * rng.Uniform();
  const double speed = 100 + 150 * rng.Uniform();
  v1::Intruder in = model;
  in.set_id("S" + std::to_string(k + 3));
  v1::Kinematics* m = in.mutable_state()->mutable_mean();
  m->set_x_m(d * std::cos(bearing));
  m->set_y_m(d * std::sin(bearing));
  m->set_vx_mps(speed * std::cos(heading));
  m->set_vy_mps(speed * std::sin(heading));
  return in;
}

struct Cell {
  std::string family;  // "spread", "far", "cold", "warm", "worst"
  double distance_km = 0;  // worst: the head-on intruder's start
  double timeout_s = 0;    // > 0: this cell's deadline instead of the bench's
  int horizon = 10;
  std::string modes;   // "5" or "3d"
  PcMethod method = PcMethod::kMonteCarlo;
  int intruders = 0;
  Encounter encounter;
  ResolverOptions options;
  bool new_seed_each_run = false;
  // Results
  bool ran = false;
  std::string error;
  Resolution first;
  std::vector<double> total_s, prediction_s, detection_s, search_s;
  double spent_s = 0;
};

const char* MethodName(PcMethod m) { return m == PcMethod::kExact ? "EXACT" : "MC"; }

std::string PathString(const std::vector<int>& modes) {
  std::string s;
  for (int m : modes) s += static_cast<char>(m < 10 ? '0' + m : 'a' + (m - 10));
  return s;
}

double Ms(const std::vector<double>& v) { return Median(v) * 1e3; }

}  // namespace

int RunScaling(const ScalingOptions& options) {
  const std::string dir = options.scenario_dir;
  auto base = api::LoadResolveRequestFile(dir + "/paper/h2-2.json");
  auto combined = api::LoadResolveRequestFile(dir + "/combined-3d.json");
  auto unavoidable = api::LoadResolveRequestFile(dir + "/paper/unavoidable.json");
  for (const auto* loaded : {&base, &combined, &unavoidable})
    if (!loaded->ok()) {
      std::fprintf(stderr, "cdr-bench: %s\n", std::string(loaded->status().message()).c_str());
      return 2;
    }
  // The two relevant intruders: H2:2's, with a ground station's tracking noise
  // (1 m/s^2) so that every horizon up to 40 steps has a safe maneuver.
  v1::ResolveRequest relevant = *base;
  for (v1::Intruder& in : *relevant.mutable_encounter()->mutable_intruders())
    in.mutable_process_noise()->set_horizontal_mps2(options.intruder_noise);
  const v1::Intruder& model = relevant.encounter().intruders(0);

  ResolverOptions engine;  // the engine's defaults with the bench's caps
  engine.caps.max_intruders = 4096;
  engine.screen.enabled = !options.no_screen;
  engine.screen.per_step = !options.no_step_screen;

  std::vector<Cell> cells;
  const auto add = [&](const std::string& family, int horizon, const std::string& modes,
                       PcMethod method, int b, double min_km, double max_km, bool new_seed) {
    v1::ResolveRequest r = relevant;
    v1::Encounter* e = r.mutable_encounter();
    e->set_horizon_steps(static_cast<uint32_t>(horizon));
    if (modes == "3d") {
      *e->mutable_ownship()->mutable_transition_cost() =
          combined->encounter().ownship().transition_cost();
      e->mutable_ownship()->set_mode_preset(combined->encounter().ownship().mode_preset());
    }
    e->mutable_intruders()->DeleteSubrange(std::min(b, 2), e->intruders_size() - std::min(b, 2));
    for (int k = 0; k + 2 < b; ++k) *e->add_intruders() = SpreadIntruder(model, k, min_km, max_km);
    Cell c;
    c.family = family;
    c.horizon = horizon;
    c.modes = modes;
    c.method = method;
    c.intruders = b;
    c.new_seed_each_run = new_seed;
    auto encounter = api::EncounterFromProto(r.encounter(), engine.caps);
    auto o = api::OptionsFromProto(r.options(), engine);
    if (!encounter.ok() || !o.ok()) {
      c.error = std::string(!encounter.ok() ? encounter.status().message() : o.status().message());
    } else {
      c.encounter = *std::move(encounter);
      c.options = *std::move(o);
      c.options.pc_method = method;
    }
    cells.push_back(std::move(c));
  };
  // The worst case: unavoidable.json's head-on intruder moved out to
  // `km`; from 18 km on every prefix is safe for 6 and more steps.
  const auto add_worst = [&](double km, PcMethod method, double timeout_s) {
    Cell c;
    c.family = "worst";
    c.method = method;
    c.intruders = 1;
    c.distance_km = km;
    c.timeout_s = timeout_s;
    v1::ResolveRequest r = *unavoidable;
    r.mutable_encounter()->mutable_intruders(0)->mutable_state()->mutable_mean()->set_x_m(km * 1e3);
    auto encounter = api::EncounterFromProto(r.encounter(), engine.caps);
    auto o = api::OptionsFromProto(r.options(), engine);
    if (!encounter.ok() || !o.ok()) {
      c.error = std::string(!encounter.ok() ? encounter.status().message() : o.status().message());
    } else {
      c.encounter = *std::move(encounter);
      c.horizon = c.encounter.horizon_steps;
      c.options = *std::move(o);
      c.options.pc_method = method;
    }
    cells.push_back(std::move(c));
  };
  const std::vector<std::string> families = ParseWords(options.families);
  const auto wanted = [&](const char* f) {
    return std::find(families.begin(), families.end(), f) != families.end();
  };
  if (wanted("spread"))
  for (int n : ParseInts(options.horizons))
    for (const std::string& m : ParseWords(options.modes)) {
      // The search's 128-bit path order key holds 4 bits a step for 15 modes:
      // the 3-D set is refused beyond 32 steps, nothing to time.
      if (m == "3d" && 4 * n > 128) continue;
      for (const std::string& method : ParseWords(options.methods))
        for (int b : ParseInts(options.intruders))
          add("spread", n, m, method == "exact" ? PcMethod::kExact : PcMethod::kMonteCarlo, b, 10,
              80, false);
    }
  // The screen's check: 2 relevant alone, and with 62 or 254 out of reach.
  if (wanted("far"))
    for (const std::string& method : ParseWords(options.methods))
      for (int b : {2, 64, 256})
        add("far", 10, "5", method == "exact" ? PcMethod::kExact : PcMethod::kMonteCarlo, b, 60,
            80, false);
  // Cold draws: a new seed every run (nothing cached) against the same seed.
  if (wanted("cold"))
  for (int b : {1, 2, 8})
    for (bool cold : {true, false})
      add(cold ? "cold" : "warm", 10, "5", PcMethod::kMonteCarlo, b, 10, 80, cold);

  if (wanted("worst")) {
    for (const std::string& method : ParseWords(options.methods)) {
      const PcMethod m = method == "exact" ? PcMethod::kExact : PcMethod::kMonteCarlo;
      // Beyond 25.5 km the exact PC finds a safe plan (true PC 9.7e-4 < delta)
      // where Monte Carlo still sees a hit.
      for (double km : {12.0, 16.0, 20.0, 22.0, 24.0, 25.0, 25.5, 26.0}) add_worst(km, m, 0.0);
      // The longest no-safe-maneuver case of each method, cut short by a
      // 0.5 s deadline.
      add_worst(m == PcMethod::kExact ? 25.5 : 26.0, m, 0.5);
    }
  }

  uint64_t seed = 1'000'000;
  for (int round = 0; round < options.repeats; ++round) {
    for (Cell& c : cells) {
      if (!c.error.empty()) continue;
      if (round >= options.min_repeats && c.spent_s > options.max_seconds_per_cell) continue;
      ResolverOptions o = c.options;
      if (c.new_seed_each_run) o.seed = ++seed;
      o.limits.deadline =
          absl::Now() + absl::Seconds(c.timeout_s > 0 ? c.timeout_s : options.timeout_s);
      const double start = NowSeconds();
      auto r = Resolve(c.encounter, o);
      c.spent_s += NowSeconds() - start;
      if (!r.ok()) {
        c.error = std::string(r.status().message());
        continue;
      }
      if (!c.ran) c.first = *r;
      c.ran = true;
      c.total_s.push_back(r->timing.total_s);
      c.prediction_s.push_back(r->timing.prediction_s);
      c.search_s.push_back(r->timing.search_s);
      c.detection_s.push_back(r->timing.detection_s);
    }
  }

  if (options.json) {
    std::printf("{\"rows\": [");
    bool first = true;
    for (const Cell& c : cells) {
      const Resolution& r = c.first;
      std::printf("%s\n  {\"family\": \"%s\", \"horizon\": %d, \"modes\": \"%s\", \"method\": "
                  "\"%s\", \"intruders\": %d, ",
                  first ? "" : ",", c.family.c_str(), c.horizon, c.modes.c_str(),
                  MethodName(c.method), c.intruders);
      first = false;
      if (!c.error.empty() || !c.ran) {
        std::string error = c.error;
        std::replace(error.begin(), error.end(), '"', '\'');
        std::printf("\"error\": \"%s\"}", error.c_str());
        continue;
      }
      if (c.family == "worst")
        std::printf("\"distance_km\": %g, \"timeout_s\": %g, \"max_pc\": %g, ", c.distance_km,
                    c.timeout_s > 0 ? c.timeout_s : options.timeout_s, r.maneuver.pc.max_pc);
      std::printf("\"screened\": %d, \"termination\": \"%s\", \"stop_reason\": \"%s\", "
                  "\"cost\": %g, \"path\": \"%s\", \"pc_checks\": %lu, "
                  "\"pc_checks_screened\": %lu, \"nodes\": %lu, "
                  "\"runs\": %zu, \"median_prediction_ms\": %.4f, \"median_detection_ms\": %.4f, "
                  "\"median_search_ms\": %.4f, "
                  "\"median_total_ms\": %.4f}",
                  r.intruders_screened, TerminationName(r.termination),
                  StopReasonName(r.stop_reason), r.maneuver.cost,
                  PathString(r.maneuver.modes).c_str(),
                  static_cast<unsigned long>(r.stats.pc_checks),
                  static_cast<unsigned long>(r.stats.pc_checks_screened),
                  static_cast<unsigned long>(r.stats.nodes), c.total_s.size(), Ms(c.prediction_s),
                  Ms(c.detection_s), Ms(c.search_s), Ms(c.total_s));
    }
    std::printf("\n]}\n");
  } else {
    const auto has = [&](const char* family) {
      return std::any_of(cells.begin(), cells.end(),
                         [&](const Cell& c) { return c.family == family; });
    };
    if (has("spread"))
      std::printf("| N | modes | PC method | B | screened | relevant | termination | cost | "
                  "PC checks | screened checks | runs | prediction ms | search ms | total ms |\n"
                  "|---:|---|---|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|\n");
    for (const Cell& c : cells) {
      if (c.family != "spread") continue;
      const Resolution& r = c.first;
      std::printf("| %d | %s | %s | %d | ", c.horizon, c.modes == "3d" ? "3-D (15)" : "5",
                  MethodName(c.method), c.intruders);
      if (!c.error.empty() || !c.ran) {
        std::printf("– | – | %s | | | | | | | |\n",
                    c.error.empty() ? "not run" : c.error.c_str());
        continue;
      }
      const char* stop = r.termination == Termination::kLimitReached
                             ? (r.stop_reason == StopReason::kDeadline ? " (deadline)" : " (limit)")
                             : "";
      std::printf("%d | %d | %s%s | %g | %lu | %lu | %zu | %.1f | %.1f | %.1f |\n",
                  r.intruders_screened, c.intruders - r.intruders_screened,
                  TerminationName(r.termination), stop, r.maneuver.cost,
                  static_cast<unsigned long>(r.stats.pc_checks),
                  static_cast<unsigned long>(r.stats.pc_checks_screened), c.total_s.size(),
                  Ms(c.prediction_s), Ms(c.search_s), Ms(c.total_s));
    }
    if (has("far"))
      std::printf("\nOut of reach (N = 10, 5 modes; the intruders beyond the two relevant ones "
                  "at 60-80 km):\n\n| PC method | B | screened | termination | path | PC checks "
                  "| total ms | vs B = 2 | same answer |\n"
                  "|---|---:|---:|---|---|---:|---:|---:|---|\n");
    for (const Cell& c : cells) {
      if (c.family != "far" || !c.ran) continue;
      const Cell* two = nullptr;
      for (const Cell& d : cells)
        if (d.family == "far" && d.method == c.method && d.intruders == 2 && d.ran) two = &d;
      const Resolution& r = c.first;
      const bool same = two != nullptr && two->first.termination == r.termination &&
                        two->first.maneuver.modes == r.maneuver.modes;
      std::printf("| %s | %d | %d | %s | %s | %lu | %.1f | %.2f | %s |\n", MethodName(c.method),
                  c.intruders, r.intruders_screened, TerminationName(r.termination),
                  PathString(r.maneuver.modes).c_str(),
                  static_cast<unsigned long>(r.stats.pc_checks), Ms(c.total_s),
                  two ? Median(c.total_s) / Median(two->total_s) : 0.0, same ? "yes" : "NO");
    }
    if (has("cold"))
      std::printf("\nMonte Carlo draws cold (a new seed every request) and warm (the same "
                  "seed; draws cached), N = 10, spread intruders:\n\n| B | relevant | cold: "
                  "prediction ms | warm: prediction ms | cold: total ms | warm: total ms |\n"
                  "|---:|---:|---:|---:|---:|---:|\n");
    for (const Cell& c : cells) {
      if (c.family != "cold" || !c.ran) continue;
      for (const Cell& w : cells)
        if (w.family == "warm" && w.intruders == c.intruders && w.ran)
          std::printf("| %d | %d | %.2f | %.2f | %.2f | %.2f |\n", c.intruders,
                      c.intruders - c.first.intruders_screened, Ms(c.prediction_s),
                      Ms(w.prediction_s), Ms(c.total_s), Ms(w.total_s));
    }
    if (has("worst"))
      std::printf("\nThe worst case: unavoidable.json (N = 10, 5 modes, one head-on intruder) "
                  "with the intruder moved out, so that every plan stays safe longer before it "
                  "conflicts:\n\n| intruder at km | PC method | deadline s | termination | "
                  "max PC of the answer | PC checks | screened checks | nodes | search ms | "
                  "total ms |\n|---:|---|---:|---|---:|---:|---:|---:|---:|---:|\n");
    for (const Cell& c : cells) {
      if (c.family != "worst" || !c.ran) continue;
      const Resolution& r = c.first;
      std::printf("| %g | %s | %g | %s%s | %.3g | %lu | %lu | %lu | %.1f | %.1f |\n",
                  c.distance_km, MethodName(c.method),
                  c.timeout_s > 0 ? c.timeout_s : options.timeout_s, TerminationName(r.termination),
                  r.stop_reason == StopReason::kDeadline ? " (deadline)" : "", r.maneuver.pc.max_pc,
                  static_cast<unsigned long>(r.stats.pc_checks),
                  static_cast<unsigned long>(r.stats.pc_checks_screened),
                  static_cast<unsigned long>(r.stats.nodes), Ms(c.search_s), Ms(c.total_s));
    }
    std::printf("\nMedians of interleaved runs (at least %d, at most %d; fewer for cells over "
                "%.0f s); each resolve's search deadline %.0f s. Intruder noise %.1f m/s^2. "
                "relevant = B - screened (the relevance screen's verdict).\n",
                options.min_repeats, options.repeats, options.max_seconds_per_cell,
                options.timeout_s, options.intruder_noise);
  }

  if (!options.svg.empty()) {
    // Total time against B, one line per (N, modes, method) of the spread family.
    std::map<std::string, plot::ChartSeries> time, checks;
    std::vector<std::string> order;
    static const char* kColours[] = {"#1f4e9c", "#2ca02c", "#d62728", "#9467bd",
                                     "#ff7f0e", "#17becf", "#8c564b", "#7f7f7f"};
    for (const Cell& c : cells) {
      if (c.family != "spread" || !c.ran) continue;
      const std::string key = std::string(MethodName(c.method)) + ", N = " +
                              std::to_string(c.horizon) + ", " +
                              (c.modes == "3d" ? "3-D modes" : "5 modes");
      if (!time.count(key)) {
        order.push_back(key);
        const int i = static_cast<int>(order.size()) - 1;
        for (auto* m : {&time, &checks}) {
          plot::ChartSeries& s = (*m)[key];
          s.label = key;
          s.colour = kColours[(i / 2) % 8];
          s.dashed = c.method == PcMethod::kExact;
        }
      }
      time[key].points.push_back({static_cast<double>(c.intruders), Ms(c.total_s)});
      checks[key].points.push_back(
          {static_cast<double>(c.intruders), static_cast<double>(c.first.stats.pc_checks)});
    }
    plot::ChartPanel p1{"total resolve time, ms (median, log scale)", {}};
    plot::ChartPanel p2{"PC checks of the search (log scale)", {}};
    for (const std::string& k : order) {
      p1.series.push_back(time[k]);
      p2.series.push_back(checks[k]);
    }
    plot::ScalingChartOptions chart;
    chart.title = "cdr-bench scaling: two relevant intruders, the rest at 10-80 km";
    chart.subtitle = options.svg_subtitle;
    std::ofstream out(options.svg);
    out << plot::RenderScalingChartSvg({p1, p2}, chart);
    if (!out) {
      std::fprintf(stderr, "cdr-bench: cannot write %s\n", options.svg.c_str());
      return 2;
    }
  }
  return 0;
}

}  // namespace cdr::bench
