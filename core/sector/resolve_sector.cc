#include "core/sector/resolve_sector.h"

#include <algorithm>
#include <map>
#include <tuple>

#include "absl/time/clock.h"
#include "core/common/status_macros.h"
#include "core/resolver/resolver.h"
#include "core/sector/sector_encounters.h"

namespace cdr {
namespace {

double SecondsSince(absl::Time t) { return absl::ToDoubleSeconds(absl::Now() - t); }

UnresolvedReason ReasonOf(const SectorAircraft& a, const SectorAircraftResolution& r) {
  if (!a.maneuverable) return UnresolvedReason::kNotManeuverable;
  if (r.termination == Termination::kNoSafeManeuver) return UnresolvedReason::kNoSafeManeuver;
  if (r.termination == Termination::kLimitReached) return UnresolvedReason::kLimitReached;
  return UnresolvedReason::kUnsettled;
}

}  // namespace

const char* UnresolvedReasonName(UnresolvedReason reason) {
  switch (reason) {
    case UnresolvedReason::kNotManeuverable: return "NOT_MANEUVERABLE";
    case UnresolvedReason::kNoSafeManeuver: return "NO_SAFE_MANEUVER";
    case UnresolvedReason::kLimitReached: return "LIMIT_REACHED";
    case UnresolvedReason::kUnsettled: return "UNSETTLED";
  }
  return "UNKNOWN";
}

absl::StatusOr<SectorResolution> ResolveSector(const Sector& sector, const SectorOptions& options) {
  const absl::Time start = absl::Now();
  CDR_RETURN_IF_ERROR(ValidateSector(sector, options));
  const int count = static_cast<int>(sector.aircraft.size());
  SectorResolution out;
  std::vector<bool> committed(count, false);
  SectorPredictions predictions(sector, EncounterOptions(options, count));
  const ResolverOptions resolver = predictions.EncounterOptions(EncounterOptions(options, count));
  CDR_ASSIGN_OR_RETURN(out.before, DetectPairs(sector, options, committed, predictions));
  for (int i = 0; i < count; ++i) predictions.SetTrack(i, out.before.aircraft[i].track);
  out.aircraft.resize(count);
  for (int i = 0; i < count; ++i) out.aircraft[i].plan = sector.aircraft[i].plan;

  Sector work = sector;  // plans updated as aircraft are resolved
  SectorDetection current = out.before;
  while (current.conflicting_pairs > 0 && out.rounds < options.max_rounds) {
    std::vector<int> order;
    for (int i = 0; i < count; ++i)
      if (work.aircraft[i].maneuverable && current.aircraft[i].conflicts > 0) order.push_back(i);
    if (order.empty()) break;  // only non-maneuverable aircraft are left in conflict
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return std::tie(work.aircraft[a].priority, work.aircraft[a].id) <
             std::tie(work.aircraft[b].priority, work.aircraft[b].id);
    });
    ++out.rounds;
    bool changed = false;
    const absl::Time resolve_start = absl::Now();
    for (int k : order) {
      const std::vector<EncounterSource> sources = SectorSources(k, committed, /*plan_slots=*/true);
      const Encounter encounter = BuildEncounter(work, k, sources, predictions.tracks());
      absl::StatusOr<Resolution> resolution;
      if (options.share_predictions) {
        auto prepared = PreparedEncounter::Create(encounter, resolver, predictions.For(k, sources));
        if (!prepared.ok()) return InSectorTerms(prepared.status(), k, sources);
        resolution = Resolve(*prepared, resolver);
      } else {
        resolution = Resolve(encounter, resolver);
      }
      if (!resolution.ok()) return InSectorTerms(resolution.status(), k, sources);
      SectorAircraftResolution& r = out.aircraft[k];
      ++r.resolve_calls;
      ++out.resolve_calls;
      const SearchStats& st = resolution->stats;
      out.search.search_depth = std::max(out.search.search_depth, st.search_depth);
      out.search.paths_enumerated += st.paths_enumerated;
      out.search.paths_rejected_without_pc += st.paths_rejected_without_pc;
      out.search.pc_checks += st.pc_checks;
      out.search.pc_checks_screened += st.pc_checks_screened;
      out.search.nodes += st.nodes;
      r.termination = resolution->termination;
      r.stop_reason = resolution->stop_reason;
      changed = changed || !committed[k] || resolution->maneuver.modes != work.aircraft[k].plan;
      work.aircraft[k].plan = resolution->maneuver.modes;
      predictions.SetTrack(k, std::move(resolution->maneuver.track));
      committed[k] = true;
    }
    out.resolve_s += SecondsSince(resolve_start);
    // Unchanged plans and commitments: `current` still holds, and the next
    // round would make the same calls.
    if (!changed) break;
    CDR_ASSIGN_OR_RETURN(current, DetectPairs(work, options, committed, predictions));
  }
  out.after = std::move(current);

  for (int i = 0; i < count; ++i) {
    SectorAircraftResolution& r = out.aircraft[i];
    const SectorAircraftStatus& s = out.after.aircraft[i];
    r.committed = committed[i];
    r.plan = work.aircraft[i].plan;
    r.maneuvered = r.plan != sector.aircraft[i].plan;
    r.cost = s.plan_cost;
    r.max_pc = s.max_pc;
    r.alert = s.alert;
    if (r.maneuvered) out.total_cost += r.cost;
  }
  std::map<int, std::vector<int>> partners;
  for (const SectorPair& p : out.after.pairs) {
    if (!p.conflict) continue;
    partners[p.first].push_back(p.second);
    partners[p.second].push_back(p.first);
  }
  for (auto& [i, with] : partners) {
    std::sort(with.begin(), with.end());
    out.unresolved.push_back({i, ReasonOf(sector.aircraft[i], out.aircraft[i]), std::move(with)});
  }
  out.wall_s = SecondsSince(start);
  return out;
}

}  // namespace cdr
