#include "clients/cli/report.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/string_view.h"
#include "clients/cli/table.h"

namespace cdr::cli {
namespace {

using Align = TextTable::Align;

std::string FormatCost(double cost) {
  if (!std::isfinite(cost)) return "inf (not a trellis path)";
  return absl::StrFormat("%g", cost);
}

std::string Ms(double seconds) { return absl::StrFormat("%.3f", seconds * 1e3); }

// "CT+2 steps 1-3, CV steps 4-10": the plan as runs of equal modes.
std::string ModeRuns(const v1::PlanAssessment& plan) {
  std::vector<std::string> runs;
  const int n = plan.mode_names_size();
  for (int begin = 0; begin < n;) {
    int end = begin;
    while (end + 1 < n && plan.mode_indices(end + 1) == plan.mode_indices(begin)) ++end;
    runs.push_back(begin == end ? absl::StrCat(plan.mode_names(begin), " step ", begin + 1)
                                : absl::StrCat(plan.mode_names(begin), " steps ", begin + 1, "-",
                                               end + 1));
    begin = end + 1;
  }
  return runs.empty() ? "(empty)" : absl::StrJoin(runs, ", ");
}

// An enum value's name without its enum's prefix, as the report prints it:
// "RESOLVED" for TERMINATION_RESOLVED.
std::string Unprefixed(const std::string& name, absl::string_view prefix) {
  return absl::StartsWith(name, prefix) ? name.substr(prefix.size()) : name;
}

std::string AlertName(v1::AlertLevel level) {
  return Unprefixed(v1::AlertLevel_Name(level), "ALERT_LEVEL_");
}
std::string TerminationName(v1::Termination t) {
  return Unprefixed(v1::Termination_Name(t), "TERMINATION_");
}
std::string StopReasonName(v1::StopReason r) {
  return Unprefixed(v1::StopReason_Name(r), "STOP_REASON_");
}

// "alert CORRECTIVE at 35 s (B1)" or "alert NONE".
std::string AlertLine(const v1::PlanAssessment& plan) {
  std::string out = absl::StrCat("alert ", AlertName(plan.alert_level()));
  if (plan.alert_time_s() > 0) {
    std::vector<std::string> ids;
    for (const v1::IntruderPc& in : plan.intruders())
      if (in.alert_level() == plan.alert_level()) ids.push_back(in.intruder_id());
    absl::StrAppend(&out, " from ", absl::StrFormat("%g", plan.alert_time_s()), " s (",
                    absl::StrJoin(ids, ", "), ")");
  }
  return out;
}

// Three significant digits: a max PC of 8.6e-4 must not read as delta = 0.001.
std::string FormatMaxPc(double pc) { return absl::StrFormat("%.3g", pc); }

// "cost 4, max PC 0.043, conflict from step 8\n  alert ...".
std::string PlanSummary(const v1::PlanAssessment& plan) {
  std::string out = absl::StrCat("cost ", FormatCost(plan.cost()), ", max PC ",
                                 FormatMaxPc(plan.max_pc()), ", ");
  if (plan.conflict())
    absl::StrAppend(&out, "CONFLICT from step ", plan.earliest_conflict_step());
  else
    absl::StrAppend(&out, "no conflict");
  absl::StrAppend(&out, "\n  ", AlertLine(plan));
  return out;
}

// The plan in a controller's words (PlanAssessment.instruction) and its
// segments, each with its steps, times and the predicted track angle and
// altitude at its end:
//   in words: turn left 2°/s for 30 s, then straight
//   segment                  steps  from (s)  for (s)  end track  end altitude
//   turn left 2°/s for 30 s  1-6           0       30  030°       30000 ft / 9144 m
std::string WordsBlock(const v1::PlanAssessment& plan, const std::string& label) {
  if (plan.segments().empty()) return "";
  TextTable t;
  t.AddColumn("segment", Align::kLeft);
  t.AddColumn("steps", Align::kLeft);
  t.AddColumn("from (s)", Align::kRight);
  t.AddColumn("for (s)", Align::kRight);
  t.AddColumn("end track", Align::kLeft);
  t.AddColumn("end altitude", Align::kLeft);
  for (const v1::ManeuverSegment& s : plan.segments()) {
    t.AddRow({s.words(),
              s.first_step() == s.last_step()
                  ? absl::StrCat(s.first_step())
                  : absl::StrCat(s.first_step(), "-", s.last_step()),
              absl::StrFormat("%g", s.start_time_s()), absl::StrFormat("%g", s.duration_s()),
              absl::StrFormat("%03.0f°", std::round(s.end_heading_deg()) == 360
                                             ? 0.0
                                             : std::round(s.end_heading_deg())),
              absl::StrFormat("%.0f ft / %.0f m", s.end_altitude_ft(), s.end_altitude_m())});
  }
  return absl::StrCat(label, plan.instruction(), "\n", t.Render("  "));
}

// "maneuver options (cheapest safe plan per first maneuver)" table.
std::string OptionsBlock(const v1::ResolveResponse& r) {
  TextTable t;
  t.AddColumn("first mode", Align::kLeft);
  t.AddColumn("outcome", Align::kLeft);
  t.AddColumn("cost", Align::kRight);
  t.AddColumn("max PC", Align::kRight);
  t.AddColumn("alert", Align::kLeft);
  t.AddColumn("plan", Align::kLeft);
  t.AddColumn("in words", Align::kLeft);
  for (const v1::ManeuverOption& o : r.maneuver_options()) {
    const std::string first = absl::StrCat(o.first_mode(), " ", o.first_mode_name());
    const std::string termination = TerminationName(o.termination());
    if (o.safe()) {
      t.AddRow({first, termination + ": safe", FormatCost(o.plan().cost()),
                FormatPc(o.plan().max_pc(), false), AlertName(o.plan().alert_level()),
                ModeRuns(o.plan()), o.plan().instruction()});
    } else {
      t.AddRow({first,
                o.termination() == v1::TERMINATION_LIMIT_REACHED
                    ? absl::StrCat(termination, ": none safe below cost ",
                                   absl::StrFormat("%g", o.unsafe_below_cost()))
                    : termination + ": none safe",
                "", "", "", "", ""});
    }
  }
  return absl::StrCat("Maneuver options (cheapest safe plan per first maneuver):\n",
                      t.Render("  "), "\n");
}

// True when the PC method filled the bound columns (MONTE_CARLO_CONFIDENCE,
// EXACT): then the conflict test is upper bound >= threshold.
bool HasBounds(const v1::PlanAssessment& plan) {
  return std::any_of(plan.intruders().begin(), plan.intruders().end(),
                     [](const v1::IntruderPc& in) { return in.pc_upper_bound_size() > 0; });
}

// The cell of step n (1..N) of a per-step bound column, in scientific
// notation with `digits` decimals: "" where the step has none.
std::string BoundCell(const google::protobuf::RepeatedField<double>& values, int n, int digits) {
  return n >= 1 && n <= values.size() ? absl::StrFormat("%.*e", digits, values[n - 1]) : "";
}

// Step x (mode, ownship position, PC of each intruder, and its upper and
// error bound when the PC method has them), steps 0..N.
std::string PlanTable(const v1::PlanAssessment& plan, double threshold) {
  TextTable t;
  t.AddColumn("step", Align::kRight);
  t.AddColumn("t (s)", Align::kRight);
  t.AddColumn("mode", Align::kLeft);
  t.AddColumn("x (m)", Align::kRight);
  t.AddColumn("y (m)", Align::kRight);
  t.AddColumn("z (m)", Align::kRight);
  for (const v1::IntruderPc& in : plan.intruders()) {
    t.AddColumn(in.intruder_id(), Align::kRight);
    if (in.pc_upper_bound_size() > 0) t.AddColumn(in.intruder_id() + " upper", Align::kRight);
    if (in.pc_error_bound_size() > 0) t.AddColumn(in.intruder_id() + " error", Align::kRight);
  }
  const int steps = std::max(plan.mode_indices_size(), plan.track_size() - 1);
  for (int n = 0; n <= steps; ++n) {
    std::vector<std::string> row{absl::StrCat(n)};
    if (n < plan.track_size()) {
      const v1::TrackPoint& p = plan.track(n);
      row.push_back(absl::StrFormat("%g", p.time_s()));
      row.push_back(n == 0 ? "start" : n <= plan.mode_names_size() ? plan.mode_names(n - 1) : "");
      row.push_back(absl::StrFormat("%.0f", p.mean().x_m()));
      row.push_back(absl::StrFormat("%.0f", p.mean().y_m()));
      row.push_back(absl::StrFormat("%.0f", p.mean().z_m()));
    } else {
      row.insert(row.end(), {"", n <= plan.mode_names_size() ? plan.mode_names(n - 1) : "", "",
                             "", ""});
    }
    for (const v1::IntruderPc& in : plan.intruders()) {
      if (n == 0 || n > in.pc_size()) {
        row.push_back("");
      } else {
        const double pc = in.pc(n - 1);
        const bool conflict = pc >= threshold;
        row.push_back(FormatPc(pc, conflict) + (conflict ? "" : " "));  // digits aligned
      }
      if (in.pc_upper_bound_size() > 0) {
        const std::string cell = BoundCell(in.pc_upper_bound(), n, 2);
        const bool conflict = !cell.empty() && in.pc_upper_bound(n - 1) >= threshold;
        row.push_back(cell.empty() ? "" : cell + (conflict ? "*" : " "));
      }
      if (in.pc_error_bound_size() > 0) row.push_back(BoundCell(in.pc_error_bound(), n, 1));
    }
    t.AddRow(std::move(row));
  }
  return t.Render("  ");
}

std::string TerminationLine(const v1::ResolveResponse& r) {
  const std::string name = TerminationName(r.termination());
  switch (r.termination()) {
    case v1::TERMINATION_NO_CONFLICT:
      return name + " - the current plan is conflict-free; keep it";
    case v1::TERMINATION_RESOLVED:
      return name + " - the cheapest conflict-free maneuver was found";
    case v1::TERMINATION_NO_SAFE_MANEUVER:
      return name + " - every maneuver conflicts; the least-risk candidate is shown, UNSAFE";
    case v1::TERMINATION_LIMIT_REACHED:
      return absl::StrCat(name, " (", StopReasonName(r.diagnostics().stop_reason()),
                          ") - the search stopped early; the least-risk candidate is shown, "
                          "UNSAFE");
    default:
      return name;
  }
}

// "  key ........ value" lines under a title.
class KeyValues {
 public:
  explicit KeyValues(std::string title) : out_(std::move(title) + "\n") {}
  void Add(const std::string& key, const std::string& value) {
    absl::StrAppend(&out_, absl::StrFormat("  %-27s %s\n", key, value));
  }
  const std::string& str() const { return out_; }

 private:
  std::string out_;
};

std::string DiagnosticsBlock(const v1::Diagnostics& d, bool searched) {
  KeyValues kv("Diagnostics");
  if (searched) {
    kv.Add("algorithm", Unprefixed(v1::Algorithm_Name(d.algorithm()), "ALGORITHM_"));
    kv.Add("search depth", absl::StrCat(d.search_depth()));
    kv.Add("paths enumerated", absl::StrCat(d.paths_enumerated()));
    kv.Add("paths rejected without PC", absl::StrCat(d.paths_rejected_without_pc()));
    kv.Add("PC checks", absl::StrCat(d.pc_checks()));
    if (d.pc_checks_screened() > 0)
      kv.Add("PC checks screened", absl::StrCat(d.pc_checks_screened()));
    kv.Add("nodes", absl::StrCat(d.nodes()));
    if (d.stop_reason() != v1::STOP_REASON_NONE)
      kv.Add("stop reason", StopReasonName(d.stop_reason()));
  }
  if (d.options_nodes() > 0)
    kv.Add("options PC checks / nodes",
           absl::StrCat(d.options_pc_checks(), " / ", d.options_nodes()));
  std::string method = Unprefixed(v1::PcMethod_Name(d.pc_method()), "PC_METHOD_");
  if (d.pc_method() == v1::PC_METHOD_MONTE_CARLO_CONFIDENCE)
    absl::StrAppend(&method, " at level ", absl::StrFormat("%g", d.confidence_level()));
  if (d.intruders_screened() > 0)
    kv.Add("intruders screened", absl::StrCat(d.intruders_screened()));
  kv.Add("PC method", method);
  switch (d.safety_guarantee()) {
    case v1::SAFETY_GUARANTEE_CERTIFIED:
      kv.Add("safety guarantee", "certified (upper bound of the exact PC)");
      break;
    case v1::SAFETY_GUARANTEE_STATISTICAL:
      kv.Add("safety guarantee", "statistical (Monte Carlo estimate)");
      break;
    case v1::SAFETY_GUARANTEE_CONFIDENCE_BOUND:
      kv.Add("safety guarantee", "confidence bound (Monte Carlo upper bound)");
      break;
    default: break;
  }
  if (d.samples() > 0) {
    kv.Add("samples R", absl::StrCat(d.samples()));
    kv.Add("seed", absl::StrCat(d.seed()));
  }
  kv.Add("PC threshold", absl::StrFormat("%g", d.pc_threshold()));
  const v1::Timing& t = d.timing();
  std::string timing = absl::StrCat("prediction ", Ms(t.prediction_s()), ", detection ",
                                    Ms(t.detection_s()));
  if (searched) absl::StrAppend(&timing, ", search ", Ms(t.search_s()));
  if (t.options_s() > 0) absl::StrAppend(&timing, ", options ", Ms(t.options_s()));
  absl::StrAppend(&timing, ", total ", Ms(t.total_s()));
  kv.Add("wall time (ms)", timing);
  return kv.str();
}

std::string Legend(const v1::PlanAssessment& plan, double threshold) {
  if (!HasBounds(plan)) return absl::StrFormat("  (* = PC >= %g)\n", threshold);
  const bool errors =
      std::any_of(plan.intruders().begin(), plan.intruders().end(),
                  [](const v1::IntruderPc& in) { return in.pc_error_bound_size() > 0; });
  return absl::StrFormat("  (* = PC or its upper bound >= %g; conflict = upper bound >= %g%s)\n",
                         threshold, threshold, errors ? "; error: |true PC - PC| <= error" : "");
}

// Said in so many words: a request without intruders is valid, and its
// "no conflict" rests on nothing having been given to avoid.
std::string NoIntrudersNote(const v1::PlanAssessment& plan) {
  return plan.intruders().empty()
             ? "Note: the request has no intruders; nothing was checked against traffic.\n\n"
             : "";
}

}  // namespace

std::string FormatPc(double pc, bool conflict) {
  return absl::StrFormat("%.3f", pc) + (conflict ? "*" : "");
}

std::string ResolveReport(const v1::ResolveResponse& r) {
  const double threshold = r.diagnostics().pc_threshold();
  const bool searched = r.termination() != v1::TERMINATION_NO_CONFLICT;
  std::string out = absl::StrCat("Termination: ", TerminationLine(r), "\n\n",
                                 NoIntrudersNote(r.current_plan()));

  const v1::PlanAssessment& m = r.maneuver();
  absl::StrAppend(&out, "Maneuver: ", searched ? ModeRuns(m) : "keep the current plan",
                  "\n  cost ", FormatCost(m.cost()), ", max PC ", FormatMaxPc(m.max_pc()),
                  ", ", r.safe() ? "safe" : "NOT SAFE", "\n", WordsBlock(m, "  in words: "), "\n");

  absl::StrAppend(&out, "Current plan: ", ModeRuns(r.current_plan()), "\n  ",
                  PlanSummary(r.current_plan()), "\n", Legend(r.current_plan(), threshold),
                  PlanTable(r.current_plan(), threshold), "\n");
  const bool same_plan =
      m.mode_indices().size() == r.current_plan().mode_indices().size() &&
      std::equal(m.mode_indices().begin(), m.mode_indices().end(),
                 r.current_plan().mode_indices().begin());
  if (searched && same_plan) {
    absl::StrAppend(&out, "New plan: the current plan\n\n");
  } else if (searched) {
    absl::StrAppend(&out, "New plan: ", ModeRuns(m), "\n  ", PlanSummary(m), "\n",
                    Legend(m, threshold), PlanTable(m, threshold), "\n");
  }
  if (!r.maneuver_options().empty()) absl::StrAppend(&out, OptionsBlock(r));
  absl::StrAppend(&out, DiagnosticsBlock(r.diagnostics(), searched));
  if (r.has_guidance()) {
    const v1::Guidance& g = r.guidance();
    absl::StrAppend(&out, "\nGuidance to the next waypoint (from the step-N position): bearing ",
                    absl::StrFormat("%.1f", g.bearing_deg()), " deg, distance ",
                    absl::StrFormat("%.0f", g.distance_m()), " m, vertical offset ",
                    absl::StrFormat("%+.0f", g.vertical_offset_m()), " m\n");
  }
  return out;
}

std::string DetectReport(const v1::DetectResponse& r) {
  const double threshold = r.diagnostics().pc_threshold();
  const v1::PlanAssessment& plan = r.current_plan();
  std::string out = absl::StrCat(
      "Detection: ",
      plan.conflict() ? absl::StrCat("CONFLICT from step ", plan.earliest_conflict_step())
                      : "no conflict on the current plan",
      "\n\n", NoIntrudersNote(plan));
  absl::StrAppend(&out, "Current plan: ", ModeRuns(plan), "\n  ", PlanSummary(plan), "\n",
                  Legend(plan, threshold), PlanTable(plan, threshold), "\n");
  if (!plan.segments().empty())
    absl::StrAppend(&out, WordsBlock(plan, "Current plan in words: "), "\n");
  absl::StrAppend(&out, DiagnosticsBlock(r.diagnostics(), /*searched=*/false));
  return out;
}

}  // namespace cdr::cli
