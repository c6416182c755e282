#include "clients/sim/report.h"

#include <algorithm>
#include <cctype>
#include <iterator>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "core/common/json_text.h"
#include "core/search/search.h"

namespace cdr::sim {
namespace {

constexpr Termination kSearchTerminations[] = {Termination::kResolved,
                                               Termination::kNoSafeManeuver,
                                               Termination::kLimitReached};

std::string Fixed(double v, int digits) { return absl::StrFormat("%.*f", digits, v); }

// "on" (one PC method) or "on, exact" (several, same runs); "clairvoyant"; "off".
std::string RowLabel(const ResolverRow& row, bool several_methods) {
  if (row.resolution != simulation::ResolutionMode::kEngine)
    return simulation::ResolutionModeName(row.resolution);
  return several_methods ? absl::StrCat("on, ", row.pc_method) : "on";
}

// Column heading of a resolver in the comparison table.
std::string ShortName(const ResolverRow& row) {
  if (row.resolution == simulation::ResolutionMode::kClairvoyant) return "clairvoyant";
  if (row.resolution == simulation::ResolutionMode::kOff) return "no resolution";
  if (row.pc_method == "monte-carlo") return "MC";
  if (row.pc_method == "exact") return "EXACT";
  return row.pc_method;
}

std::string MarkdownRow(const ScenarioResult& s, const ResolverRow& row, bool several_methods) {
  const simulation::RunSummary& r = row.summary;
  const bool resolved = row.resolution != simulation::ResolutionMode::kOff;
  std::vector<std::string> cells = {s.name, RowLabel(row, several_methods), absl::StrCat(r.runs)};
  if (resolved) {
    cells.push_back(absl::StrCat(r.runs_alerted));
    for (Termination t : kSearchTerminations)
      cells.push_back(absl::StrCat(r.resolutions[static_cast<int>(t)]));
  } else {
    cells.insert(cells.end(), {"–", "–", "–", "–"});
  }
  cells.push_back(absl::StrCat("**", r.losses_of_separation, "**"));
  cells.push_back(Fixed(r.min_separation, 3));
  cells.push_back(Fixed(r.p01_separation, 3));
  cells.push_back(Fixed(r.median_separation, 3));
  if (resolved) {
    cells.push_back(Fixed(r.mean_maneuver_cost, 2));
    cells.push_back(Fixed(r.mean_resolution_time_s * 1e3, 2));
    cells.push_back(Fixed(r.p99_resolution_time_s * 1e3, 2));
  } else {
    cells.insert(cells.end(), {"–", "–", "–"});
  }
  cells.push_back(Fixed(r.mean_steps, 1));
  return absl::StrCat("| ", absl::StrJoin(cells, " | "), " |\n");
}

// "3 (runs 12, 417, 2203)", at most `shown` run indices then "…".
std::string CountWithRuns(const std::vector<int>& runs, size_t shown = 5) {
  if (runs.empty()) return "0";
  std::vector<int> head(runs.begin(), runs.begin() + std::min(shown, runs.size()));
  return absl::StrCat(runs.size(), " (run", runs.size() > 1 ? "s " : " ",
                      absl::StrJoin(head, ", "), runs.size() > shown ? ", …" : "", ")");
}

bool SeveralMethods(const Report& report) { return report.pc_methods.size() > 1; }

std::string JsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  return absl::StrFormat("%.6g", v);
}

std::string RunList(const std::vector<int>& runs) {
  return absl::StrCat("[", absl::StrJoin(runs, ", "), "]");
}

std::string SummaryJson(const ResolverRow& row) {
  const simulation::RunSummary& r = row.summary;
  const bool resolved = row.resolution != simulation::ResolutionMode::kOff;
  std::vector<std::string> f = {
      absl::StrCat("\"runs\": ", r.runs),
      absl::StrCat("\"losses_of_separation\": ", r.losses_of_separation),
      absl::StrCat("\"min_separation\": ", JsonNumber(r.min_separation)),
      absl::StrCat("\"p01_separation\": ", JsonNumber(r.p01_separation)),
      absl::StrCat("\"median_separation\": ", JsonNumber(r.median_separation)),
      absl::StrCat("\"mean_steps\": ", JsonNumber(r.mean_steps))};
  if (resolved) {
    std::vector<std::string> terms;
    for (Termination t : kSearchTerminations)
      terms.push_back(
          absl::StrCat(JsonQuote(TerminationName(t)), ": ", r.resolutions[static_cast<int>(t)]));
    f.push_back(absl::StrCat("\"runs_alerted\": ", r.runs_alerted));
    f.push_back(absl::StrCat("\"alerts\": ", r.alerts));
    f.push_back(absl::StrCat("\"resolutions\": {", absl::StrJoin(terms, ", "), "}"));
    f.push_back(absl::StrCat("\"mean_maneuver_cost\": ", JsonNumber(r.mean_maneuver_cost)));
    f.push_back(
        absl::StrCat("\"mean_resolution_time_s\": ", JsonNumber(r.mean_resolution_time_s)));
    f.push_back(absl::StrCat("\"p99_resolution_time_s\": ", JsonNumber(r.p99_resolution_time_s)));
    f.push_back(absl::StrCat("\"los_runs\": ", RunList(row.los_runs)));
  }
  return absl::StrCat("{", absl::StrJoin(f, ", "), "}");
}

}  // namespace

std::string ScenarioName(const std::string& path) {
  std::string stem = path.substr(path.find_last_of('/') + 1);
  if (const size_t dot = stem.rfind('.'); dot != std::string::npos) stem.resize(dot);
  const bool paper = stem == "h1-1" || stem == "h1-2" || stem == "h2-1" || stem == "h2-2" ||
                     stem == "v-1" || stem == "v-2";
  if (!paper) return stem;
  for (char& c : stem) c = c == '-' ? ':' : static_cast<char>(std::toupper(c));
  return stem;
}

const ResolverRow* ScenarioResult::Find(simulation::ResolutionMode resolution,
                                        const std::string& pc_method) const {
  for (const ResolverRow& row : rows)
    if (row.resolution == resolution &&
        (resolution != simulation::ResolutionMode::kEngine || row.pc_method == pc_method))
      return &row;
  return nullptr;
}

std::optional<double> RiskRatio(const ScenarioResult& s, const std::string& pc_method) {
  const ResolverRow* on = s.Find(simulation::ResolutionMode::kEngine, pc_method);
  const ResolverRow* off = s.Find(simulation::ResolutionMode::kOff);
  if (!on || !off || off->summary.losses_of_separation == 0) return std::nullopt;
  return static_cast<double>(on->summary.losses_of_separation) / off->summary.losses_of_separation;
}

std::vector<int> RunsBeyond(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> out;
  std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

std::string ToMarkdown(const Report& report) {
  const bool several = SeveralMethods(report);
  std::vector<std::string> methods;
  for (const std::string& m : report.pc_methods)
    methods.push_back(m == "monte-carlo" ? "Monte Carlo"
                      : m == "confidence"
                          ? absl::StrFormat("%g%% Clopper–Pearson bound",
                                            100 * report.confidence_level)
                          : m);
  const bool mc_only = report.pc_methods == std::vector<std::string>{"monte-carlo"};
  std::string out = absl::StrFormat(
      "%s: %d runs per scenario, seed %d, estimates `%s`%s%s; engine %s, R = %d, "
      "delta = %g%s; %d threads, wall time %.1f s.\n\n",
      report.replan ? "Closed loop"
                    : "Paper experiment (first resolved plan flown over its horizon, no re-planning)",
      report.runs, report.seed, report.estimates,
      report.estimates == "imm"
          ? absl::StrFormat(" (measurement sd %g m horizontal, %g m vertical)",
                            report.measurement_sd_xy_m, report.measurement_sd_z_m)
          : "",
      report.truth_noise_scale == 1.0
          ? ""
          : absl::StrFormat(", intruders' true process noise %g x their model's q",
                            report.truth_noise_scale),
      report.algorithm, report.samples, report.pc_threshold,
      mc_only ? std::string()
              : absl::StrCat(", PC: ", absl::StrJoin(methods, " and "),
                             several ? " (same runs)" : ""),
      report.threads, report.wall_time_s);
  out +=
      "| scenario | resolution | runs | runs alerted | RESOLVED | NO_SAFE_MANEUVER | "
      "LIMIT_REACHED | LoS | min ‖Λρ‖ | 1st pct | median | mean cost | mean res. ms | "
      "p99 res. ms | mean steps |\n"
      "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const ScenarioResult& s : report.scenarios)
    for (const ResolverRow& row : s.rows) out += MarkdownRow(s, row, several);

  std::string ratios;
  for (const ScenarioResult& s : report.scenarios) {
    const ResolverRow* off = s.Find(simulation::ResolutionMode::kOff);
    if (!off) continue;
    for (const ResolverRow& on : s.rows) {
      if (on.resolution != simulation::ResolutionMode::kEngine) continue;
      const std::optional<double> ratio = RiskRatio(s, on.pc_method);
      ratios += absl::StrCat("| ", s.name, several ? absl::StrCat(", ", on.pc_method) : "", " | ",
                             on.summary.losses_of_separation, " / ", on.summary.runs, " | ",
                             off->summary.losses_of_separation, " / ", off->summary.runs, " | ",
                             ratio ? Fixed(*ratio, 4) : "–", " |\n");
    }
  }
  if (!ratios.empty())
    out += absl::StrCat(
        "\n| scenario | LoS with resolution | LoS without | risk ratio |\n|---|---:|---:|---:|\n",
        ratios);

  // Run by run: every resolver's LoS on the same runs, and the engine's
  // losses the clairvoyant resolver avoided.
  std::string compare;
  std::string heading;
  for (const ScenarioResult& s : report.scenarios) {
    std::vector<const ResolverRow*> engines;
    for (const ResolverRow& row : s.rows)
      if (row.resolution == simulation::ResolutionMode::kEngine) engines.push_back(&row);
    const ResolverRow* clairvoyant = s.Find(simulation::ResolutionMode::kClairvoyant);
    if (engines.empty() || (engines.size() < 2 && !clairvoyant)) continue;
    std::vector<std::string> head = {"scenario", "runs"}, cells = {s.name};
    cells.push_back(absl::StrCat(engines.front()->summary.runs));
    for (const ResolverRow* e : engines) {
      head.push_back(absl::StrCat("LoS ", ShortName(*e)));
      cells.push_back(absl::StrCat(e->summary.losses_of_separation));
    }
    if (clairvoyant) {
      head.push_back("LoS clairvoyant");
      cells.push_back(absl::StrCat("**", clairvoyant->summary.losses_of_separation, "**"));
      for (const ResolverRow* e : engines) {
        head.push_back(absl::StrCat(ShortName(*e), " beyond clairvoyant"));
        cells.push_back(
            absl::StrCat("**", CountWithRuns(RunsBeyond(e->los_runs, clairvoyant->los_runs)),
                         "**"));
      }
    }
    heading = absl::StrCat("| ", absl::StrJoin(head, " | "), " |\n|---|",
                           absl::StrJoin(std::vector<std::string>(head.size() - 1, "---:"), "|"),
                           "|\n");
    compare += absl::StrCat("| ", absl::StrJoin(cells, " | "), " |\n");
  }
  if (!compare.empty()) out += absl::StrCat("\n", heading, compare);
  return out;
}

std::string ToJson(const Report& report) {
  std::vector<std::string> scenarios;
  for (const ScenarioResult& s : report.scenarios) {
    std::vector<std::string> f = {absl::StrCat("\"name\": ", JsonQuote(s.name)),
                                  absl::StrCat("\"file\": ", JsonQuote(s.file))};
    std::vector<std::string> on, beyond, ratios;
    const ResolverRow* clairvoyant = s.Find(simulation::ResolutionMode::kClairvoyant);
    for (const ResolverRow& row : s.rows) {
      if (row.resolution != simulation::ResolutionMode::kEngine) continue;
      on.push_back(absl::StrCat(JsonQuote(row.pc_method), ": ", SummaryJson(row)));
      const std::optional<double> ratio = RiskRatio(s, row.pc_method);
      ratios.push_back(
          absl::StrCat(JsonQuote(row.pc_method), ": ", ratio ? JsonNumber(*ratio) : "null"));
      if (clairvoyant) {
        const std::vector<int> runs = RunsBeyond(row.los_runs, clairvoyant->los_runs);
        beyond.push_back(absl::StrCat(JsonQuote(row.pc_method), ": {\"count\": ", runs.size(),
                                      ", \"runs\": ", RunList(runs), "}"));
      }
    }
    if (!on.empty())
      f.push_back(absl::StrCat("\"resolution_on\": {", absl::StrJoin(on, ", "), "}"));
    if (clairvoyant) f.push_back(absl::StrCat("\"clairvoyant\": ", SummaryJson(*clairvoyant)));
    if (const ResolverRow* off = s.Find(simulation::ResolutionMode::kOff))
      f.push_back(absl::StrCat("\"resolution_off\": ", SummaryJson(*off)));
    if (!beyond.empty())
      f.push_back(
          absl::StrCat("\"losses_beyond_clairvoyant\": {", absl::StrJoin(beyond, ", "), "}"));
    f.push_back(absl::StrCat("\"risk_ratio\": {", absl::StrJoin(ratios, ", "), "}"));
    f.push_back(absl::StrCat("\"wall_time_s\": ", JsonNumber(s.wall_time_s)));
    scenarios.push_back(absl::StrCat("    {", absl::StrJoin(f, ", "), "}"));
  }
  std::vector<std::string> methods;
  for (const std::string& m : report.pc_methods) methods.push_back(JsonQuote(m));
  return absl::StrCat(
      "{\n  \"runs\": ", report.runs, ",\n  \"seed\": ", report.seed,
      ",\n  \"replan\": ", report.replan ? "true" : "false",
      ",\n  \"truth_noise_scale\": ", JsonNumber(report.truth_noise_scale),
      ",\n  \"estimates\": ", JsonQuote(report.estimates),
      ",\n  \"measurement_sd_xy_m\": ", JsonNumber(report.measurement_sd_xy_m),
      ",\n  \"measurement_sd_z_m\": ", JsonNumber(report.measurement_sd_z_m),
      ",\n  \"algorithm\": ", JsonQuote(report.algorithm), ",\n  \"samples\": ", report.samples,
      ",\n  \"pc_threshold\": ", JsonNumber(report.pc_threshold),
      ",\n  \"pc_methods\": [", absl::StrJoin(methods, ", "), "]",
      ",\n  \"confidence_level\": ", JsonNumber(report.confidence_level),
      ",\n  \"threads\": ", report.threads, ",\n  \"wall_time_s\": ", JsonNumber(report.wall_time_s),
      ",\n  \"scenarios\": [\n", absl::StrJoin(scenarios, ",\n"), "\n  ]\n}\n");
}

}  // namespace cdr::sim
