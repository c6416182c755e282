#include "clients/cli/sector_report.h"

#include <cmath>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "clients/cli/report.h"
#include "clients/cli/table.h"

namespace cdr::cli {
namespace {

using Align = TextTable::Align;

std::string Unprefixed(const std::string& name, absl::string_view prefix) {
  return absl::StartsWith(name, prefix) ? name.substr(prefix.size()) : name;
}
std::string AlertName(v1::AlertLevel l) {
  return Unprefixed(v1::AlertLevel_Name(l), "ALERT_LEVEL_");
}
std::string Ms(double s) { return absl::StrFormat("%.1f ms", s * 1e3); }
std::string Cost(double c) { return std::isfinite(c) ? absl::StrFormat("%g", c) : "inf"; }
std::string Step(uint32_t step) { return step == 0 ? "-" : absl::StrCat(step); }

// Pairs in conflict or alerting, one row each.
std::string PairsTable(const v1::SectorDetection& d) {
  if (d.pairs().empty()) return "  (no pair in conflict or alerting)\n";
  TextTable t;
  t.AddColumn("first", Align::kLeft);
  t.AddColumn("second", Align::kLeft);
  t.AddColumn("conflict", Align::kLeft);
  t.AddColumn("step", Align::kRight);
  t.AddColumn("alert", Align::kLeft);
  t.AddColumn("max PC", Align::kRight);
  t.AddColumn("first's view", Align::kRight);
  t.AddColumn("second's view", Align::kRight);
  for (const v1::SectorPair& p : d.pairs())
    t.AddRow({p.first_id(), p.second_id(), p.conflict() ? "yes" : "no",
              Step(p.earliest_conflict_step()), AlertName(p.alert_level()),
              FormatPc(p.max_pc(), p.conflict()),
              FormatPc(p.first_view().max_pc(), p.first_view().earliest_conflict_step() != 0),
              FormatPc(p.second_view().max_pc(), p.second_view().earliest_conflict_step() != 0)});
  return t.Render("  ");
}

std::string Totals(const v1::SectorDetection& d) {
  const int n = d.aircraft_size();
  return absl::StrFormat(
      "%d aircraft, %d pairs: %d in conflict, %d alerting or in conflict listed; %d pairs "
      "screened out; predictions %d made, %d reused; %s",
      n, n * (n - 1) / 2, d.conflicting_pairs(), d.pairs_size(), d.pairs_screened(),
      d.predictions_made(), d.predictions_reused(), Ms(d.wall_s()));
}

std::string OptionsLine(const v1::Diagnostics& g) {
  std::string out =
      absl::StrCat("PC method ", Unprefixed(v1::PcMethod_Name(g.pc_method()), "PC_METHOD_"));
  if (g.samples() > 0) absl::StrAppend(&out, ", samples ", g.samples());
  absl::StrAppend(&out, ", threshold ", absl::StrFormat("%g", g.pc_threshold()), ", seed ",
                  g.seed());
  return out;
}

}  // namespace

std::string DetectSectorReport(const v1::DetectSectorResponse& r) {
  const v1::SectorDetection& d = r.detection();
  std::string out = absl::StrCat("Sector detection: ", Totals(d), "\n\nPairs\n", PairsTable(d));
  TextTable t;
  t.AddColumn("aircraft", Align::kLeft);
  t.AddColumn("alert", Align::kLeft);
  t.AddColumn("conflicts", Align::kRight);
  t.AddColumn("max PC", Align::kRight);
  int rows = 0;
  for (const v1::SectorAircraftStatus& a : d.aircraft()) {
    if (a.alert_level() <= v1::ALERT_LEVEL_NONE && a.conflicts() == 0) continue;
    t.AddRow({a.id(), AlertName(a.alert_level()), absl::StrCat(a.conflicts()),
              FormatPc(a.max_pc(), a.conflicts() > 0)});
    ++rows;
  }
  absl::StrAppend(&out, "\nAircraft alerting\n",
                  rows > 0 ? t.Render("  ") : "  (none)\n", "\nDiagnostics: ",
                  OptionsLine(r.diagnostics()), "\n");
  return out;
}

std::string ResolveSectorReport(const v1::ResolveSectorResponse& r) {
  const bool settled = r.unresolved().empty();
  std::string out = absl::StrFormat(
      "Sector resolution: %s\n  pairs in conflict: %d before, %d after; rounds %d; Resolve "
      "calls %d; total cost %s; %s\n",
      settled ? "every pair conflict-free"
              : absl::StrCat(r.unresolved_size(), " aircraft UNRESOLVED"),
      r.before().conflicting_pairs(), r.after().conflicting_pairs(), r.rounds(),
      r.resolve_calls(), Cost(r.total_cost()), Ms(r.diagnostics().timing().total_s()));
  TextTable t;
  t.AddColumn("aircraft", Align::kLeft);
  t.AddColumn("termination", Align::kLeft);
  t.AddColumn("cost", Align::kRight);
  t.AddColumn("max PC after", Align::kRight);
  t.AddColumn("alert", Align::kLeft);
  t.AddColumn("maneuver", Align::kLeft);
  int rows = 0;
  for (const v1::SectorAircraftResolution& a : r.aircraft()) {
    if (!a.maneuvered()) continue;
    t.AddRow({a.id(), Unprefixed(v1::Termination_Name(a.termination()), "TERMINATION_"),
              Cost(a.maneuver().cost()), FormatPc(a.max_pc(), a.maneuver().conflict()),
              AlertName(a.alert_level()), a.maneuver().instruction()});
    ++rows;
  }
  absl::StrAppend(&out, "\nManeuvers\n", rows > 0 ? t.Render("  ") : "  (none)\n");
  if (!settled) {
    TextTable u;
    u.AddColumn("aircraft", Align::kLeft);
    u.AddColumn("reason", Align::kLeft);
    u.AddColumn("in conflict with", Align::kLeft);
    for (const v1::UnresolvedAircraft& a : r.unresolved()) {
      std::string with;
      for (const std::string& id : a.conflicts_with()) absl::StrAppend(&with, with.empty() ? "" : ", ", id);
      u.AddRow({a.id(), Unprefixed(v1::UnresolvedReason_Name(a.reason()), "UNRESOLVED_REASON_"),
                with});
    }
    absl::StrAppend(&out, "\nUnresolved\n", u.Render("  "));
  }
  absl::StrAppend(&out, "\nBefore: ", Totals(r.before()), "\n", PairsTable(r.before()),
                  "\nAfter: ", Totals(r.after()), "\n", PairsTable(r.after()));
  const v1::Diagnostics& g = r.diagnostics();
  absl::StrAppend(&out, "\nDiagnostics: ", OptionsLine(g), "; PC checks ", g.pc_checks(),
                  ", nodes ", g.nodes(), "; search ", Ms(g.timing().search_s()), ", detection ",
                  Ms(g.timing().detection_s()), "\n");
  return out;
}

}  // namespace cdr::cli
