#include "core/resolver/resolver.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/common/status_macros.h"
#include "core/search/maneuver_options.h"

namespace cdr {
namespace {

double SecondsSince(absl::Time start) { return absl::ToDoubleSeconds(absl::Now() - start); }

Guidance GuidanceTo(const Vector3d& waypoint, const Gaussian& final_state) {
  Guidance g;
  const double dx = waypoint[0] - final_state.mean[kX];  // east
  const double dy = waypoint[1] - final_state.mean[kY];  // north
  g.distance_m = std::hypot(dx, dy);
  double bearing = std::atan2(dx, dy) * 180.0 / std::numbers::pi;  // clockwise from north
  if (bearing < 0) bearing += 360.0;
  g.bearing_deg = bearing;
  g.vertical_offset_m = waypoint[2] - final_state.mean[kZ];
  return g;
}

// A plan's evaluation with its alert levels; exact PCs past `full_values_until`
// only to the decision (PreparedEncounter::Evaluate).
absl::StatusOr<PlanEvaluation> EvaluateWithAlerts(
    const PreparedEncounter& prepared, const std::vector<int>& modes,
    const ResolverOptions& options, absl::Time full_values_until = absl::InfiniteFuture()) {
  CDR_ASSIGN_OR_RETURN(PlanEvaluation plan, prepared.Evaluate(modes, full_values_until));
  // Alert levels read the quantity the conflict test reads: the upper bound
  // where the method has one (exact PC, confidence bound), else the estimate.
  const auto& alert_pc = plan.pc.pc_upper_bound.empty() ? plan.pc.pc : plan.pc.pc_upper_bound;
  plan.alerts = ClassifyPlanAlerts(alert_pc, prepared.encounter().step_s, options.alerts);
  return plan;
}

// A stopped search still owes an answer: the least-risk candidate and the
// maneuver's PC table, and the response still has to reach the caller. Against
// a deadline the search therefore stops a margin early — ten full tables (the
// current plan's table, `table`, measures one), 100 ms and a twentieth of the
// time left (a loaded machine's scheduling), at most a quarter of it — and the
// candidate's evaluation stops with half the margin, and at least two tables,
// left for the maneuver's table and the response; past that point the table's
// exact PCs are refined only to the decision (still rigorous brackets).
SearchLimits AnswerInTime(const SearchLimits& limits, absl::Duration table) {
  SearchLimits out = limits;
  if (limits.deadline == absl::InfiniteFuture()) return out;
  const absl::Duration left = std::max(absl::ZeroDuration(), limits.deadline - absl::Now());
  const absl::Duration margin =
      std::min(left / 4, 10 * table + absl::Milliseconds(100) + left / 20);
  const absl::Duration reserve = std::min(margin, std::max(margin / 2, 2 * table));
  out.deadline = limits.deadline - margin;
  out.answer_deadline = std::min(limits.answer_deadline, limits.deadline - reserve);
  return out;
}

absl::Status AddManeuverOptions(const PreparedEncounter& prepared, const ResolverOptions& options,
                                Resolution* out) {
  SearchLimits limits = options.limits;
  limits.max_pc_checks = std::min(limits.max_pc_checks, options.maneuver_options_max_pc_checks);
  const ManeuverOptionsResult found = SearchManeuverOptions(prepared.problem(), limits);
  out->maneuver_options_stats = found.stats;
  for (const FirstModeOption& f : found.options) {
    ManeuverOption o;
    o.first_mode = f.first_mode;
    o.termination = f.termination;
    o.unsafe_below_cost = FromCost(f.unsafe_below_cost);
    if (f.termination == Termination::kResolved) {
      CDR_ASSIGN_OR_RETURN(o.plan, EvaluateWithAlerts(prepared, f.path, options,
                                                      options.limits.answer_deadline));
    }
    out->maneuver_options.push_back(std::move(o));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<DetectionResult> Detect(const Encounter& encounter,
                                       const ResolverOptions& options) {
  const absl::Time start = absl::Now();
  CDR_ASSIGN_OR_RETURN(PreparedEncounter prepared, PreparedEncounter::Create(encounter, options));
  const double prediction_s = SecondsSince(start);
  CDR_ASSIGN_OR_RETURN(DetectionResult out, Detect(prepared, options));
  out.timing.prediction_s = prediction_s;
  out.timing.total_s = SecondsSince(start);
  return out;
}

absl::StatusOr<DetectionResult> Detect(const PreparedEncounter& prepared,
                                       const ResolverOptions& options) {
  const absl::Time start = absl::Now();
  DetectionResult out;
  out.intruders_screened = prepared.screen().screened;
  CDR_ASSIGN_OR_RETURN(out.current_plan,
                       EvaluateWithAlerts(prepared, prepared.encounter().ownship.plan, options));
  out.timing.detection_s = SecondsSince(start);
  out.timing.total_s = out.timing.detection_s;
  return out;
}

absl::StatusOr<Resolution> Resolve(const Encounter& encounter, const ResolverOptions& options) {
  const absl::Time start = absl::Now();
  CDR_ASSIGN_OR_RETURN(PreparedEncounter prepared, PreparedEncounter::Create(encounter, options));
  const double prediction_s = SecondsSince(start);
  CDR_ASSIGN_OR_RETURN(Resolution out, Resolve(prepared, options));
  out.timing.prediction_s = prediction_s;
  out.timing.total_s = SecondsSince(start);
  return out;
}

absl::StatusOr<Resolution> Resolve(const PreparedEncounter& prepared,
                                   const ResolverOptions& options) {
  const absl::Time start = absl::Now();
  Resolution out;
  out.algorithm = options.algorithm;
  out.intruders_screened = prepared.screen().screened;
  CDR_ASSIGN_OR_RETURN(out.current_plan,
                       EvaluateWithAlerts(prepared, prepared.encounter().ownship.plan, options));
  out.timing.detection_s = SecondsSince(start);
  ResolverOptions in_time = options;
  in_time.limits = AnswerInTime(options.limits, absl::Now() - start);
  if (!out.current_plan.pc.conflict) {
    out.termination = Termination::kNoConflict;
    out.maneuver = out.current_plan;
    out.safe = true;
  } else {
    const absl::Time search_start = absl::Now();
    CDR_ASSIGN_OR_RETURN(SearchResult search,
                         Search(prepared.problem(), options.algorithm, in_time.limits));
    out.timing.search_s = SecondsSince(search_start);
    out.termination = search.termination;
    out.stop_reason = search.stop_reason;
    out.stats = search.stats;
    out.safe = search.safe;
    CDR_ASSIGN_OR_RETURN(out.maneuver, EvaluateWithAlerts(prepared, search.path, options,
                                                          in_time.limits.answer_deadline));
    // No safe plan: the plan in force, when it is a trellis path with a lower
    // max PC, is the less risky one to fly.
    if (!out.safe && std::isfinite(out.current_plan.cost) &&
        out.current_plan.pc.max_pc < out.maneuver.pc.max_pc)
      out.maneuver = out.current_plan;
  }
  if (options.maneuver_options) {
    const absl::Time options_start = absl::Now();
    CDR_RETURN_IF_ERROR(AddManeuverOptions(prepared, in_time, &out));
    out.timing.options_s = SecondsSince(options_start);
  }
  if (prepared.encounter().next_waypoint)
    out.guidance = GuidanceTo(*prepared.encounter().next_waypoint, out.maneuver.track.back());
  out.timing.total_s = SecondsSince(start);
  return out;
}

}  // namespace cdr
