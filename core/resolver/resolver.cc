#include "core/resolver/resolver.h"

#include <cmath>
#include <numbers>

#include "core/common/status_macros.h"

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

}  // namespace

absl::StatusOr<DetectionResult> Detect(const Encounter& encounter,
                                       const ResolverOptions& options) {
  const absl::Time start = absl::Now();
  CDR_ASSIGN_OR_RETURN(PreparedEncounter prepared, PreparedEncounter::Create(encounter, options));
  DetectionResult out;
  out.timing.prediction_s = SecondsSince(start);
  const absl::Time detect_start = absl::Now();
  CDR_ASSIGN_OR_RETURN(out.current_plan, prepared.Evaluate(encounter.ownship.plan));
  out.timing.detection_s = SecondsSince(detect_start);
  out.timing.total_s = SecondsSince(start);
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
  CDR_ASSIGN_OR_RETURN(out.current_plan, prepared.Evaluate(prepared.encounter().ownship.plan));
  out.timing.detection_s = SecondsSince(start);
  if (!out.current_plan.pc.conflict) {
    out.termination = Termination::kNoConflict;
    out.maneuver = out.current_plan;
    out.safe = true;
  } else {
    const absl::Time search_start = absl::Now();
    CDR_ASSIGN_OR_RETURN(SearchResult search,
                         Search(prepared.problem(), options.algorithm, options.limits));
    out.timing.search_s = SecondsSince(search_start);
    out.termination = search.termination;
    out.stop_reason = search.stop_reason;
    out.stats = search.stats;
    out.safe = search.safe;
    CDR_ASSIGN_OR_RETURN(out.maneuver, prepared.Evaluate(search.path));
  }
  if (prepared.encounter().next_waypoint)
    out.guidance = GuidanceTo(*prepared.encounter().next_waypoint, out.maneuver.track.back());
  out.timing.total_s = SecondsSince(start);
  return out;
}

}  // namespace cdr
