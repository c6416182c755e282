#include "clients/sim/trace_report.h"

#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "core/search/search.h"

namespace cdr::sim {
namespace {

std::string ModeName(const std::vector<FlightMode>& modes, int m) {
  if (m < 0 || m >= static_cast<int>(modes.size())) return absl::StrCat(m);
  return modes[m].name.empty() ? absl::StrCat(m) : modes[m].name;
}

// "–" for a part not flown (inf) or not computed (NaN).
std::string Separation(double v) {
  return std::isfinite(v) ? absl::StrFormat("%.3f", v) : "–";
}

}  // namespace

std::string RunTraceToMarkdown(const Encounter& scenario, const std::string& title,
                               const simulation::RunRecord& record) {
  std::string out = absl::StrFormat(
      "%s: %d steps, LoS %s, true min ‖Λρ‖ %.3f at t = %.1f s (intruder %d), maneuver cost "
      "%.2f.\n\n",
      title, record.steps, record.loss_of_separation ? "yes" : "no", record.min_separation,
      record.min_separation_time_s, record.min_separation_intruder + 1, record.maneuver_cost);
  if (!record.trace) return out;
  out +=
      "| k | t (s) | answer | plan in force (first mode flown) | max PC | max PC bound | "
      "conflict step | plan as is: true min over its N steps | after them | "
      "true min ‖Λρ‖ over (k, k+1] | intruder modes flown |\n"
      "|---:|---:|---|---|---:|---:|---:|---:|---:|---:|---|\n";
  for (const simulation::StepTrace& s : record.trace->steps) {
    std::vector<std::string> plan, intruders;
    for (int m : s.plan) plan.push_back(ModeName(scenario.ownship.modes, m));
    for (size_t b = 0; b < s.intruder_modes.size(); ++b)
      intruders.push_back(ModeName(scenario.intruders[b].modes, s.intruder_modes[b]));
    out += absl::StrFormat("| %d | %.0f | %s | %s | %.3g | %.3g | %d | %s | %s | %.3f | %s |\n",
                           s.step, s.step * scenario.step_s, TerminationName(s.termination),
                           absl::StrJoin(plan, " "), s.max_pc, s.max_pc_upper_bound,
                           s.conflict_step, Separation(s.plan_true_min_within),
                           Separation(s.plan_true_min_after), s.true_min_separation,
                           absl::StrJoin(intruders, ", "));
  }
  return out;
}

}  // namespace cdr::sim
