#include "api/sector.h"

#include <algorithm>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "api/convert.h"
#include "core/common/status_macros.h"
#include "core/sector/detect_sector.h"
#include "core/sector/resolve_sector.h"
#include "core/sector/sector_encounters.h"
#include "core/validation/validate.h"

namespace cdr::api {
namespace {

absl::Status Invalid(const std::string& path, const std::string& reason) {
  return absl::InvalidArgumentError(absl::StrCat(path, ": ", reason));
}

const char* EstimateField(v1::SectorAircraft::EstimateCase c) {
  switch (c) {
    case v1::SectorAircraft::kState: return "state";
    case v1::SectorAircraft::kFilter: return "filter";
    case v1::SectorAircraft::kGeodeticState: return "geodetic_state";
    case v1::SectorAircraft::ESTIMATE_NOT_SET: break;
  }
  return "state";
}

// An error of aircraft i's one-intruder encounter (the aircraft as the
// ownship against its own intent) in the request's field names.
absl::Status InRequestTerms(const absl::Status& s, int i, v1::SectorAircraft::EstimateCase c) {
  if (s.code() != absl::StatusCode::kInvalidArgument) return s;
  const std::string path = AircraftPath(i);
  // The ownship's state is the aircraft's estimate (a filter's first
  // component stands in for its moment-matched Gaussian while checking).
  const std::string own_state = c == v1::SectorAircraft::kFilter
                                    ? path + ".filter.components[0].state"
                                    : absl::StrCat(path, ".", EstimateField(c));
  std::string m(s.message());
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"encounter.ownship.state", own_state},
           {"encounter.ownship.geodetic_state", path + ".geodetic_state"},
           {"encounter.ownship", path + ".flight"},
           {"encounter.intruders[0].state", path + ".state"},
           {"encounter.intruders[0].filter", path + ".filter"},
           {"encounter.intruders[0].geodetic_state", path + ".geodetic_state"},
           {"encounter.intruders[0]", path + ".intent"},
           {"encounter.", "sector."}})
    m = absl::StrReplaceAll(m, {{from, to}});
  return absl::InvalidArgumentError(m);
}

// The moment-matched Gaussian of a filter mixture (weights as given).
Gaussian Collapse(const std::vector<FilterComponent>& filter) {
  Gaussian g;
  double total = 0;
  for (const FilterComponent& c : filter) total += c.weight;
  if (!(total > 0)) return filter.empty() ? g : filter.front().state;
  for (const FilterComponent& c : filter) g.mean += (c.weight / total) * c.state.mean;
  for (const FilterComponent& c : filter) {
    const Vector5d d = c.state.mean - g.mean;
    g.covariance += (c.weight / total) * (c.state.covariance + d * d.transpose());
  }
  return g;
}

absl::StatusOr<SectorAircraft> AircraftFromProto(const v1::SectorAircraft& p, int i,
                                                 const v1::Sector& sector,
                                                 const EncounterCaps& caps) {
  const std::string path = AircraftPath(i);
  const auto estimate = p.estimate_case();
  const std::string unset = "leave unset: the aircraft's estimate is " + path +
                            ".state (or .filter, .geodetic_state)";
  if (p.flight().has_state()) return Invalid(path + ".flight.state", unset);
  if (p.flight().has_geodetic_state()) return Invalid(path + ".flight.geodetic_state", unset);
  if (!p.intent().id().empty())
    return Invalid(path + ".intent.id", "leave unset: the aircraft's id is " + path + ".id");
  if (p.intent().estimate_case() != v1::Intruder::ESTIMATE_NOT_SET)
    return Invalid(path + ".intent", unset + " (intent has no estimate of its own)");
  if (p.flight().modes().empty() && p.flight().mode_preset() == v1::MODE_PRESET_UNSPECIFIED)
    return Invalid(path + ".flight.modes",
                   "required (or flight.mode_preset): the modes this station may give the "
                   "aircraft, which its plan indexes");
  v1::Encounter e;
  *e.mutable_zone() = sector.zone();
  if (sector.has_step_s()) e.set_step_s(sector.step_s());
  if (sector.has_horizon_steps()) e.set_horizon_steps(sector.horizon_steps());
  if (sector.has_reference()) *e.mutable_reference() = sector.reference();
  v1::Ownship* own = e.mutable_ownship();
  *own = p.flight();
  v1::Intruder* intent = e.add_intruders();
  *intent = p.intent();
  switch (estimate) {
    case v1::SectorAircraft::kState:
      *own->mutable_state() = p.state();
      *intent->mutable_state() = p.state();
      break;
    case v1::SectorAircraft::kFilter:
      if (p.filter().components().empty())
        return Invalid(path + ".filter.components", "at least one component is needed");
      *own->mutable_state() = p.filter().components(0).state();
      *intent->mutable_filter() = p.filter();
      break;
    case v1::SectorAircraft::kGeodeticState:
      if (!sector.has_reference())
        return Invalid(path + ".geodetic_state",
                       "needs sector.reference (the ENU frame's origin, one for the sector)");
      *own->mutable_geodetic_state() = p.geodetic_state();
      *intent->mutable_geodetic_state() = p.geodetic_state();
      break;
    case v1::SectorAircraft::ESTIMATE_NOT_SET:
      return Invalid(path + ".state",
                     "required (or filter, geodetic_state): the request must say where the "
                     "aircraft is");
  }
  absl::StatusOr<Encounter> converted = EncounterFromProto(e, caps);
  if (!converted.ok()) return InRequestTerms(converted.status(), i, estimate);
  if (absl::Status s = ValidateEncounter(*converted, caps); !s.ok())
    return InRequestTerms(s, i, estimate);
  const Ownship& o = converted->ownship;
  const Intruder& in = converted->intruders[0];
  SectorAircraft a;
  a.id = p.id();
  a.state = estimate == v1::SectorAircraft::kFilter ? Collapse(in.filter) : o.state;
  a.modes = o.modes;
  a.noise = o.noise;
  a.transition_cost = o.transition_cost;
  a.allowed_transitions = o.allowed_transitions;
  a.start_mode = o.start_mode;
  a.end_mode = o.end_mode;
  a.plan = o.plan;
  a.maneuverable = !p.has_maneuverable() || p.maneuverable();
  a.priority = p.priority();
  a.intent.modes = in.modes;
  a.intent.transition_probabilities = in.transition_probabilities;
  a.intent.noise = in.noise;
  a.intent.filter = in.filter;
  return a;
}

absl::StatusOr<ConvertedSectorRequest> Convert(const v1::Sector& proto, const v1::Options& options,
                                               const ResolverOptions& base, int max_aircraft) {
  if (proto.aircraft_size() > max_aircraft)
    return Invalid("sector.aircraft", absl::StrCat(proto.aircraft_size(),
                                                   " aircraft exceed the cap of ", max_aircraft));
  ConvertedSectorRequest out;
  CDR_ASSIGN_OR_RETURN(out.options.resolver, OptionsFromProto(options, base));
  out.options.max_aircraft = max_aircraft;
  // The zone, step and horizon as an encounter's (defaults, presets, caps).
  v1::Encounter shared;
  *shared.mutable_zone() = proto.zone();
  if (proto.has_step_s()) shared.set_step_s(proto.step_s());
  if (proto.has_horizon_steps()) shared.set_horizon_steps(proto.horizon_steps());
  shared.mutable_ownship()->mutable_state()->mutable_mean();
  if (proto.has_reference()) *shared.mutable_reference() = proto.reference();
  absl::StatusOr<Encounter> fields = EncounterFromProto(shared, out.options.resolver.caps);
  if (!fields.ok()) return InRequestTerms(fields.status(), 0, v1::SectorAircraft::kState);
  out.sector.zone = fields->zone;
  out.sector.step_s = fields->step_s;
  out.sector.horizon_steps = fields->horizon_steps;
  CDR_ASSIGN_OR_RETURN(out.frame, GeodeticFrameFromProto(shared));
  out.sector.aircraft.reserve(proto.aircraft_size());
  for (int i = 0; i < proto.aircraft_size(); ++i) {
    CDR_ASSIGN_OR_RETURN(SectorAircraft a, AircraftFromProto(proto.aircraft(i), i, proto,
                                                             out.options.resolver.caps));
    out.sector.aircraft.push_back(std::move(a));
  }
  return out;
}

// ---------------------------------------------------------------- core -> wire

v1::IntruderPc ViewToProto(const PairView& v, const std::string& other_id, double step_s) {
  v1::IntruderPc out;
  out.set_intruder_id(other_id);
  for (double pc : v.pc) out.add_pc(pc);
  for (double u : v.pc_upper_bound) out.add_pc_upper_bound(u);
  for (double e : v.pc_error_bound) out.add_pc_error_bound(e);
  for (double w : v.pc_pruned_weight) out.add_pc_pruned_weight(w);
  out.set_earliest_conflict_step(static_cast<uint32_t>(v.earliest_conflict_step));
  out.set_max_pc(v.max_pc);
  out.set_alert_level(AlertLevelToProto(v.alert.level));
  out.set_alert_time_s(v.alert.step * step_s);
  if (v.screened) out.set_screened_pc_bound(v.screened_bound);
  return out;
}

void DetectionToProto(const SectorDetection& d, const Sector& sector, const GeodeticFrame* frame,
                      v1::SectorDetection* out) {
  const auto& ac = sector.aircraft;
  for (const SectorPair& p : d.pairs) {
    v1::SectorPair* w = out->add_pairs();
    w->set_first_id(ac[p.first].id);
    w->set_second_id(ac[p.second].id);
    *w->mutable_first_view() = ViewToProto(p.first_view, ac[p.second].id, sector.step_s);
    *w->mutable_second_view() = ViewToProto(p.second_view, ac[p.first].id, sector.step_s);
    w->set_conflict(p.conflict);
    w->set_earliest_conflict_step(static_cast<uint32_t>(p.earliest_conflict_step));
    w->set_alert_level(AlertLevelToProto(p.alert.level));
    w->set_alert_time_s(p.alert.step * sector.step_s);
    w->set_max_pc(p.max_pc);
  }
  out->set_conflicting_pairs(static_cast<uint32_t>(d.conflicting_pairs));
  for (size_t i = 0; i < d.aircraft.size(); ++i) {
    const SectorAircraftStatus& s = d.aircraft[i];
    v1::SectorAircraftStatus* w = out->add_aircraft();
    w->set_id(ac[i].id);
    w->set_alert_level(AlertLevelToProto(s.alert.level));
    w->set_alert_time_s(s.alert.step * sector.step_s);
    w->set_max_pc(s.max_pc);
    w->set_conflicts(static_cast<uint32_t>(s.conflicts));
    w->set_plan_cost(s.plan_cost);
    TrackToProto(s.track, sector.step_s, frame, w->mutable_track());
  }
  out->set_intruders_screened(static_cast<uint32_t>(d.intruders_screened));
  out->set_pairs_screened(static_cast<uint32_t>(d.pairs_screened));
  out->set_predictions_made(static_cast<uint32_t>(d.predictions_made));
  out->set_predictions_reused(static_cast<uint32_t>(d.predictions_reused));
  out->set_wall_s(d.wall_s);
}

// Aircraft i's returned plan as Resolve returns a maneuver: its track and
// cost from `after`, its intruders its own views of the pairs listed there.
v1::PlanAssessment ManeuverToProto(const Sector& sector, int i, const std::vector<int>& plan,
                                   const SectorDetection& after, const GeodeticFrame* frame) {
  const SectorAircraft& a = sector.aircraft[i];
  Encounter e;  // what PlanToProto reads: mode names, ids, step, horizon
  e.ownship = AsOwnship(a);
  e.ownship.plan = plan;
  e.step_s = sector.step_s;
  e.horizon_steps = sector.horizon_steps;
  e.zone = sector.zone;
  PlanEvaluation eval;
  eval.modes = plan;
  eval.cost = after.aircraft[i].plan_cost;
  eval.track = after.aircraft[i].track;
  for (const SectorPair& p : after.pairs) {
    if (p.first != i && p.second != i) continue;
    const bool first = p.first == i;
    const PairView& v = first ? p.first_view : p.second_view;
    Intruder other;
    other.id = sector.aircraft[first ? p.second : p.first].id;
    e.intruders.push_back(std::move(other));
    eval.pc.pc.push_back(v.pc);
    if (!v.pc_upper_bound.empty()) eval.pc.pc_upper_bound.push_back(v.pc_upper_bound);
    eval.pc.screened.push_back(v.screened);
    eval.pc.screened_bound.push_back(v.screened_bound);
    eval.pc.earliest_conflict_step.push_back(v.earliest_conflict_step);
    if (v.earliest_conflict_step != 0 &&
        (eval.pc.earliest_conflict_step_any == 0 ||
         v.earliest_conflict_step < eval.pc.earliest_conflict_step_any))
      eval.pc.earliest_conflict_step_any = v.earliest_conflict_step;
    eval.pc.max_pc = std::max(eval.pc.max_pc, v.max_pc);
    eval.pc.conflict = eval.pc.conflict || v.conflict;
    eval.alerts.intruders.push_back(v.alert);
    const Alert& o = eval.alerts.overall;
    if (v.alert.level > o.level || (v.alert.level == o.level && v.alert.step < o.step &&
                                    v.alert.level != AlertLevel::kNone))
      eval.alerts.overall = v.alert;
  }
  // Upper bounds only when every row has them (the method's, not a mix).
  if (eval.pc.pc_upper_bound.size() != eval.pc.pc.size()) eval.pc.pc_upper_bound.clear();
  return PlanToProto(eval, e, frame);
}

v1::UnresolvedReason ReasonToProto(UnresolvedReason r) {
  switch (r) {
    case UnresolvedReason::kNotManeuverable: return v1::UNRESOLVED_REASON_NOT_MANEUVERABLE;
    case UnresolvedReason::kNoSafeManeuver: return v1::UNRESOLVED_REASON_NO_SAFE_MANEUVER;
    case UnresolvedReason::kLimitReached: return v1::UNRESOLVED_REASON_LIMIT_REACHED;
    case UnresolvedReason::kUnsettled: return v1::UNRESOLVED_REASON_UNSETTLED;
  }
  return v1::UNRESOLVED_REASON_UNSPECIFIED;
}

// ---------------------------------------------------------------- SectorToProto

void KinematicsOf(const Vector5d& v, v1::Kinematics* k) {
  k->set_x_m(v[kX]);
  k->set_vx_mps(v[kVx]);
  k->set_y_m(v[kY]);
  k->set_vy_mps(v[kVy]);
  k->set_z_m(v[kZ]);
}

void StateToProto(const Gaussian& g, v1::StateEstimate* out) {
  KinematicsOf(g.mean, out->mutable_mean());
  const Matrix5d off = g.covariance - Matrix5d(g.covariance.diagonal().asDiagonal());
  if (off.isZero(0.0)) {
    if (!g.covariance.isZero(0.0))
      KinematicsOf(g.covariance.diagonal().cwiseMax(0.0).cwiseSqrt(), out->mutable_std_dev());
    return;
  }
  for (int r = 0; r < kStateDim; ++r)
    for (int c = 0; c < kStateDim; ++c) out->mutable_covariance()->add_row_major(g.covariance(r, c));
}

void ModesToProto(const std::vector<FlightMode>& modes,
                  google::protobuf::RepeatedPtrField<v1::FlightMode>* out) {
  for (const FlightMode& m : modes) {
    v1::FlightMode* w = out->Add();
    w->set_name(m.name);
    w->set_turn_rate_deg_s(m.turn_rate_deg_s);
    w->set_vertical_rate_mps(m.vertical_rate_mps);
  }
}

void NoiseToProto(const ProcessNoise& q, v1::ProcessNoise* out) {
  out->set_horizontal_mps2(q.horizontal_mps2);
  out->set_vertical_mps2(q.vertical_mps2);
  if (q.x_mps2) out->set_x_mps2(*q.x_mps2);
  if (q.y_mps2) out->set_y_mps2(*q.y_mps2);
}

}  // namespace

absl::StatusOr<ConvertedSectorRequest> ConvertDetectSectorRequest(
    const v1::DetectSectorRequest& request, const ResolverOptions& base, int max_aircraft) {
  if (!request.has_sector()) return Invalid("sector", "required");
  CDR_ASSIGN_OR_RETURN(ConvertedSectorRequest out,
                       Convert(request.sector(), request.options(), base, max_aircraft));
  CDR_RETURN_IF_ERROR(ValidateSector(out.sector, out.options));
  return out;
}

absl::StatusOr<ConvertedSectorRequest> ConvertResolveSectorRequest(
    const v1::ResolveSectorRequest& request, const ResolverOptions& base, int max_aircraft) {
  if (!request.has_sector()) return Invalid("sector", "required");
  CDR_ASSIGN_OR_RETURN(ConvertedSectorRequest out,
                       Convert(request.sector(), request.options(), base, max_aircraft));
  if (request.has_max_rounds()) {
    if (request.max_rounds() < 1 || request.max_rounds() > 100)
      return Invalid("max_rounds", absl::StrCat(request.max_rounds(), " is not in 1..100"));
    out.options.max_rounds = static_cast<int>(request.max_rounds());
  }
  CDR_RETURN_IF_ERROR(ValidateSector(out.sector, out.options));
  return out;
}

absl::StatusOr<v1::DetectSectorResponse> RunDetectSector(const ConvertedSectorRequest& request) {
  CDR_ASSIGN_OR_RETURN(const SectorDetection d, DetectSector(request.sector, request.options));
  v1::DetectSectorResponse out;
  const GeodeticFrame* frame = request.frame ? &*request.frame : nullptr;
  DetectionToProto(d, request.sector, frame, out.mutable_detection());
  v1::Diagnostics* diag = out.mutable_diagnostics();
  EchoOptions(request.options.resolver, diag);
  diag->set_intruders_screened(static_cast<uint32_t>(d.intruders_screened));
  diag->mutable_timing()->set_detection_s(d.wall_s);
  diag->mutable_timing()->set_total_s(d.wall_s);
  return out;
}

absl::StatusOr<v1::ResolveSectorResponse> RunResolveSector(const ConvertedSectorRequest& request) {
  CDR_ASSIGN_OR_RETURN(const SectorResolution r, ResolveSector(request.sector, request.options));
  const Sector& sector = request.sector;
  const GeodeticFrame* frame = request.frame ? &*request.frame : nullptr;
  v1::ResolveSectorResponse out;
  v1::StopReason stop = v1::STOP_REASON_NONE;
  for (size_t i = 0; i < r.aircraft.size(); ++i) {
    const SectorAircraftResolution& a = r.aircraft[i];
    v1::SectorAircraftResolution* w = out.add_aircraft();
    w->set_id(sector.aircraft[i].id);
    w->set_committed(a.committed);
    w->set_termination(TerminationToProto(a.termination));
    const bool limited = a.termination == Termination::kLimitReached;
    w->set_stop_reason(limited ? StopReasonToProto(a.stop_reason) : v1::STOP_REASON_NONE);
    if (limited && stop == v1::STOP_REASON_NONE) stop = w->stop_reason();
    w->set_maneuvered(a.maneuvered);
    *w->mutable_maneuver() = ManeuverToProto(sector, static_cast<int>(i), a.plan, r.after, frame);
    w->set_max_pc(a.max_pc);
    w->set_alert_level(AlertLevelToProto(a.alert.level));
    w->set_alert_time_s(a.alert.step * sector.step_s);
    w->set_resolve_calls(static_cast<uint32_t>(a.resolve_calls));
  }
  DetectionToProto(r.before, sector, frame, out.mutable_before());
  DetectionToProto(r.after, sector, frame, out.mutable_after());
  out.set_rounds(static_cast<uint32_t>(r.rounds));
  out.set_resolve_calls(static_cast<uint32_t>(r.resolve_calls));
  out.set_total_cost(r.total_cost);
  for (const UnresolvedAircraft& u : r.unresolved) {
    v1::UnresolvedAircraft* w = out.add_unresolved();
    w->set_id(sector.aircraft[u.aircraft].id);
    w->set_reason(ReasonToProto(u.reason));
    for (int j : u.conflicts_with) w->add_conflicts_with(sector.aircraft[j].id);
  }
  v1::Diagnostics* d = out.mutable_diagnostics();
  EchoOptions(request.options.resolver, d);
  d->set_stop_reason(stop);
  d->set_search_depth(r.search.search_depth);
  d->set_paths_enumerated(r.search.paths_enumerated);
  d->set_paths_rejected_without_pc(r.search.paths_rejected_without_pc);
  d->set_pc_checks(r.search.pc_checks);
  d->set_pc_checks_screened(r.search.pc_checks_screened);
  d->set_nodes(r.search.nodes);
  d->set_intruders_screened(static_cast<uint32_t>(r.before.intruders_screened));
  d->mutable_timing()->set_detection_s(r.before.wall_s + r.after.wall_s);
  d->mutable_timing()->set_search_s(r.resolve_s);
  d->mutable_timing()->set_total_s(r.wall_s);
  return out;
}

absl::StatusOr<v1::DetectSectorResponse> DetectSectorRequestProto(
    const v1::DetectSectorRequest& request, const ResolverOptions& base, int max_aircraft) {
  CDR_ASSIGN_OR_RETURN(const ConvertedSectorRequest c,
                       ConvertDetectSectorRequest(request, base, max_aircraft));
  return RunDetectSector(c);
}

absl::StatusOr<v1::ResolveSectorResponse> ResolveSectorRequestProto(
    const v1::ResolveSectorRequest& request, const ResolverOptions& base, int max_aircraft) {
  CDR_ASSIGN_OR_RETURN(const ConvertedSectorRequest c,
                       ConvertResolveSectorRequest(request, base, max_aircraft));
  return RunResolveSector(c);
}

v1::Sector SectorToProto(const Sector& sector) {
  v1::Sector out;
  out.mutable_zone()->set_horizontal_m(sector.zone.horizontal_m);
  out.mutable_zone()->set_vertical_m(sector.zone.vertical_m);
  if (sector.zone.shape == ZoneShape::kCylinder) out.mutable_zone()->set_shape(v1::ZONE_SHAPE_CYLINDER);
  out.set_step_s(sector.step_s);
  out.set_horizon_steps(static_cast<uint32_t>(sector.horizon_steps));
  for (const SectorAircraft& a : sector.aircraft) {
    v1::SectorAircraft* w = out.add_aircraft();
    w->set_id(a.id);
    if (a.intent.filter.empty()) {
      StateToProto(a.state, w->mutable_state());
    } else {  // the intent's filter as given (its Gaussian collapses to the state)
      for (const FilterComponent& c : a.intent.filter) {
        v1::FilterComponent* f = w->mutable_filter()->add_components();
        f->set_mode(static_cast<uint32_t>(c.mode));
        f->set_weight(c.weight);
        StateToProto(c.state, f->mutable_state());
      }
    }
    v1::Ownship* f = w->mutable_flight();
    ModesToProto(a.modes, f->mutable_modes());
    NoiseToProto(a.noise, f->mutable_process_noise());
    for (double c : a.transition_cost) f->mutable_transition_cost()->add_matrix(c);
    for (bool b : a.allowed_transitions) f->add_allowed_transitions(b);
    f->set_start_mode(static_cast<uint32_t>(a.start_mode));
    f->set_end_mode(static_cast<uint32_t>(a.end_mode));
    for (int m : a.plan) f->add_plan(static_cast<uint32_t>(m));
    v1::Intruder* in = w->mutable_intent();
    ModesToProto(a.intent.modes, in->mutable_modes());
    for (double p : a.intent.transition_probabilities) in->add_transition_probabilities(p);
    if (a.intent.filter.empty())
      for (double p : a.intent.initial_mode_probabilities) in->add_initial_mode_probabilities(p);
    NoiseToProto(a.intent.noise, in->mutable_process_noise());
    if (!a.maneuverable) w->set_maneuverable(false);
    w->set_priority(a.priority);
  }
  return out;
}

}  // namespace cdr::api
