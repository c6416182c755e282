#include "core/sector/detect_sector.h"

#include <algorithm>

#include "absl/time/clock.h"
#include "core/common/status_macros.h"
#include "core/resolver/resolver.h"
#include "core/sector/sector_encounters.h"

namespace cdr {
namespace {

// The higher level; on a tie the earlier step.
Alert Higher(const Alert& a, const Alert& b) {
  if (a.level != b.level) return a.level > b.level ? a : b;
  return a.step <= b.step ? a : b;
}

int EarlierStep(int a, int b) {
  if (a == 0) return b;
  if (b == 0) return a;
  return std::min(a, b);
}

PairView ViewOf(const PlanEvaluation& plan, int b, bool other_committed) {
  const PcTable& t = plan.pc;
  PairView v;
  v.pc = t.pc[b];
  if (!t.pc_upper_bound.empty()) v.pc_upper_bound = t.pc_upper_bound[b];
  if (!t.pc_error_bound.empty()) v.pc_error_bound = t.pc_error_bound[b];
  if (!t.pc_pruned_weight.empty()) v.pc_pruned_weight = t.pc_pruned_weight[b];
  v.screened = t.screened[b];
  v.screened_bound = t.screened_bound[b];
  v.earliest_conflict_step = t.earliest_conflict_step[b];
  for (double p : v.pc) v.max_pc = std::max(v.max_pc, p);
  v.conflict = v.earliest_conflict_step != 0;
  v.alert = plan.alerts.intruders[b];
  v.other_committed = other_committed;
  return v;
}

}  // namespace

absl::StatusOr<SectorDetection> DetectPairs(const Sector& sector, const SectorOptions& options,
                                            const std::vector<bool>& committed,
                                            SectorPredictions& predictions) {
  const absl::Time start = absl::Now();
  const int count = static_cast<int>(sector.aircraft.size());
  const ResolverOptions resolver = predictions.EncounterOptions(EncounterOptions(options, count));
  const int made = predictions.cache().made(), reused = predictions.cache().reused();
  // plans[i]: aircraft i's Detect (intruders: SectorSources, one per other aircraft).
  std::vector<PlanEvaluation> plans(count);
  std::vector<std::vector<bool>> screened(count);
  SectorDetection out;
  out.aircraft.resize(count);
  for (int i = 0; i < count; ++i) {
    const std::vector<EncounterSource> sources = SectorSources(i, committed, /*plan_slots=*/false);
    const Encounter encounter = BuildEncounter(sector, i, sources, predictions.tracks());
    absl::StatusOr<DetectionResult> detection;
    if (options.share_predictions) {
      const SharedPrediction shared = predictions.For(i, sources);
      auto prepared = PreparedEncounter::Create(encounter, resolver, shared);
      if (!prepared.ok()) return InSectorTerms(prepared.status(), i, sources);
      detection = Detect(*prepared, resolver);
    } else {
      detection = Detect(encounter, resolver);
    }
    if (!detection.ok()) return InSectorTerms(detection.status(), i, sources);
    out.intruders_screened += detection->intruders_screened;
    plans[i] = std::move(detection->current_plan);
    screened[i] = plans[i].pc.screened;
    out.aircraft[i].track = plans[i].track;
    out.aircraft[i].plan_cost = plans[i].cost;
  }
  out.predictions_made = predictions.cache().made() - made;
  out.predictions_reused = predictions.cache().reused() - reused;
  for (int i = 0; i < count; ++i) {
    for (int j = i + 1; j < count; ++j) {
      SectorPair p;
      p.first = i;
      p.second = j;
      p.first_view = ViewOf(plans[i], ViewSlot(i, j), committed[j]);
      p.second_view = ViewOf(plans[j], ViewSlot(j, i), committed[i]);
      p.conflict = p.first_view.conflict || p.second_view.conflict;
      p.earliest_conflict_step =
          EarlierStep(p.first_view.earliest_conflict_step, p.second_view.earliest_conflict_step);
      p.alert = Higher(p.first_view.alert, p.second_view.alert);
      p.max_pc = std::max(p.first_view.max_pc, p.second_view.max_pc);
      out.pairs_screened += screened[i][ViewSlot(i, j)] && screened[j][ViewSlot(j, i)];
      for (int k : {i, j}) {
        SectorAircraftStatus& s = out.aircraft[k];
        s.alert = Higher(s.alert, p.alert);
        s.max_pc = std::max(s.max_pc, p.max_pc);
        s.conflicts += p.conflict;
      }
      if (p.conflict || p.alert.level != AlertLevel::kNone) {
        out.conflicting_pairs += p.conflict;
        out.pairs.push_back(std::move(p));
      }
    }
  }
  out.wall_s = absl::ToDoubleSeconds(absl::Now() - start);
  return out;
}

absl::StatusOr<SectorDetection> DetectSector(const Sector& sector, const SectorOptions& options) {
  CDR_RETURN_IF_ERROR(ValidateSector(sector, options));
  SectorPredictions predictions(sector, EncounterOptions(options, static_cast<int>(sector.aircraft.size())));
  return DetectPairs(sector, options, std::vector<bool>(sector.aircraft.size(), false), predictions);
}

}  // namespace cdr
