#include "clients/sim/report.h"

#include <algorithm>
#include <cctype>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "core/search/search.h"

namespace cdr::sim {
namespace {

constexpr Termination kSearchTerminations[] = {Termination::kResolved,
                                               Termination::kNoSafeManeuver,
                                               Termination::kLimitReached};

std::string Fixed(double v, int digits) { return absl::StrFormat("%.*f", digits, v); }

std::string MarkdownRow(const ScenarioResult& s, const char* resolution,
                        const simulation::RunSummary& r) {
  const bool on = std::string(resolution) == "on";
  std::vector<std::string> cells = {s.name, resolution, absl::StrCat(r.runs)};
  if (on) {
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
  if (on) {
    cells.push_back(Fixed(r.mean_maneuver_cost, 2));
    cells.push_back(Fixed(r.mean_resolution_time_s * 1e3, 2));
    cells.push_back(Fixed(r.p99_resolution_time_s * 1e3, 2));
  } else {
    cells.insert(cells.end(), {"–", "–", "–"});
  }
  cells.push_back(Fixed(r.mean_steps, 1));
  return absl::StrCat("| ", absl::StrJoin(cells, " | "), " |\n");
}

std::string JsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  return absl::StrFormat("%.6g", v);
}

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string SummaryJson(const simulation::RunSummary& r, bool on) {
  std::vector<std::string> f = {
      absl::StrCat("\"runs\": ", r.runs),
      absl::StrCat("\"losses_of_separation\": ", r.losses_of_separation),
      absl::StrCat("\"min_separation\": ", JsonNumber(r.min_separation)),
      absl::StrCat("\"p01_separation\": ", JsonNumber(r.p01_separation)),
      absl::StrCat("\"median_separation\": ", JsonNumber(r.median_separation)),
      absl::StrCat("\"mean_steps\": ", JsonNumber(r.mean_steps))};
  if (on) {
    std::vector<std::string> terms;
    for (Termination t : kSearchTerminations)
      terms.push_back(
          absl::StrCat(JsonString(TerminationName(t)), ": ", r.resolutions[static_cast<int>(t)]));
    f.push_back(absl::StrCat("\"runs_alerted\": ", r.runs_alerted));
    f.push_back(absl::StrCat("\"alerts\": ", r.alerts));
    f.push_back(absl::StrCat("\"resolutions\": {", absl::StrJoin(terms, ", "), "}"));
    f.push_back(absl::StrCat("\"mean_maneuver_cost\": ", JsonNumber(r.mean_maneuver_cost)));
    f.push_back(
        absl::StrCat("\"mean_resolution_time_s\": ", JsonNumber(r.mean_resolution_time_s)));
    f.push_back(absl::StrCat("\"p99_resolution_time_s\": ", JsonNumber(r.p99_resolution_time_s)));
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

std::optional<double> RiskRatio(const ScenarioResult& s) {
  if (!s.on || !s.off || s.off->losses_of_separation == 0) return std::nullopt;
  return static_cast<double>(s.on->losses_of_separation) / s.off->losses_of_separation;
}

std::string ToMarkdown(const Report& report) {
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
      report.pc_method == "monte-carlo"
          ? std::string()
          : report.pc_method == "confidence"
                ? absl::StrFormat(", PC: %g%% Clopper–Pearson bound", 100 * report.confidence_level)
                : std::string(", PC: exact"),
      report.threads, report.wall_time_s);
  out +=
      "| scenario | resolution | runs | runs alerted | RESOLVED | NO_SAFE_MANEUVER | "
      "LIMIT_REACHED | LoS | min ‖Λρ‖ | 1st pct | median | mean cost | mean res. ms | "
      "p99 res. ms | mean steps |\n"
      "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const ScenarioResult& s : report.scenarios) {
    if (s.on) out += MarkdownRow(s, "on", *s.on);
    if (s.off) out += MarkdownRow(s, "off", *s.off);
  }
  bool any_pair = false;
  for (const ScenarioResult& s : report.scenarios) any_pair |= s.on && s.off;
  if (any_pair) {
    out += "\n| scenario | LoS with resolution | LoS without | risk ratio |\n|---|---:|---:|---:|\n";
    for (const ScenarioResult& s : report.scenarios) {
      if (!s.on || !s.off) continue;
      const std::optional<double> ratio = RiskRatio(s);
      out += absl::StrCat("| ", s.name, " | ", s.on->losses_of_separation, " / ", s.on->runs,
                          " | ", s.off->losses_of_separation, " / ", s.off->runs, " | ",
                          ratio ? Fixed(*ratio, 4) : "–", " |\n");
    }
  }
  return out;
}

std::string ToJson(const Report& report) {
  std::vector<std::string> scenarios;
  for (const ScenarioResult& s : report.scenarios) {
    std::vector<std::string> f = {absl::StrCat("\"name\": ", JsonString(s.name)),
                                  absl::StrCat("\"file\": ", JsonString(s.file))};
    if (s.on) f.push_back(absl::StrCat("\"resolution_on\": ", SummaryJson(*s.on, true)));
    if (s.off) f.push_back(absl::StrCat("\"resolution_off\": ", SummaryJson(*s.off, false)));
    const std::optional<double> ratio = RiskRatio(s);
    f.push_back(absl::StrCat("\"risk_ratio\": ", ratio ? JsonNumber(*ratio) : "null"));
    f.push_back(absl::StrCat("\"wall_time_s\": ", JsonNumber(s.wall_time_s)));
    scenarios.push_back(absl::StrCat("    {", absl::StrJoin(f, ", "), "}"));
  }
  return absl::StrCat(
      "{\n  \"runs\": ", report.runs, ",\n  \"seed\": ", report.seed,
      ",\n  \"replan\": ", report.replan ? "true" : "false",
      ",\n  \"truth_noise_scale\": ", JsonNumber(report.truth_noise_scale),
      ",\n  \"estimates\": ", JsonString(report.estimates),
      ",\n  \"measurement_sd_xy_m\": ", JsonNumber(report.measurement_sd_xy_m),
      ",\n  \"measurement_sd_z_m\": ", JsonNumber(report.measurement_sd_z_m),
      ",\n  \"algorithm\": ", JsonString(report.algorithm), ",\n  \"samples\": ", report.samples,
      ",\n  \"pc_threshold\": ", JsonNumber(report.pc_threshold),
      ",\n  \"pc_method\": ", JsonString(report.pc_method),
      ",\n  \"confidence_level\": ", JsonNumber(report.confidence_level),
      ",\n  \"threads\": ", report.threads, ",\n  \"wall_time_s\": ", JsonNumber(report.wall_time_s),
      ",\n  \"scenarios\": [\n", absl::StrJoin(scenarios, ",\n"), "\n  ]\n}\n");
}

}  // namespace cdr::sim
