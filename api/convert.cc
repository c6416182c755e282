#include "api/convert.h"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <string>
#include <tuple>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/time/clock.h"
#include "api/defaults.h"
#include "api/geodetic.h"
#include "api/maneuver_words.h"
#include "core/common/format.h"
#include "core/common/status_macros.h"
#include "core/search/search.h"
#include "core/validation/validate.h"

namespace cdr::api {
namespace {

absl::Status Invalid(const std::string& path, const std::string& reason) {
  return absl::InvalidArgumentError(absl::StrCat(path, ": ", reason));
}

// Wire mode indices are uint32; core's are int. Values beyond int's range are
// clamped so that core validation reports them as out of range.
int ModeIndex(uint32_t v) {
  return v > static_cast<uint32_t>(INT_MAX) ? INT_MAX : static_cast<int>(v);
}

// ---------------------------------------------------------------- wire -> core

constexpr std::array<const char*, kStateDim> kKinematicsFields = {"x_m", "vx_mps", "y_m",
                                                                  "vy_mps", "z_m"};

Vector5d VectorFromKinematics(const v1::Kinematics& k) {
  Vector5d v;
  v << k.x_m(), k.vx_mps(), k.y_m(), k.vy_mps(), k.z_m();
  return v;
}

absl::StatusOr<Gaussian> GaussianFromProto(const v1::StateEstimate& s, const std::string& path) {
  // No default position: an aircraft the request does not place is an error,
  // never a stationary aircraft at the origin.
  if (!s.has_mean())
    return Invalid(path + ".mean", "required (the aircraft's position and velocity)");
  Gaussian g;
  g.mean = VectorFromKinematics(s.mean());
  switch (s.uncertainty_case()) {
    case v1::StateEstimate::kStdDev: {
      const Vector5d sd = VectorFromKinematics(s.std_dev());
      for (int i = 0; i < kStateDim; ++i) {
        const std::string p = absl::StrCat(path, ".std_dev.", kKinematicsFields[i]);
        CDR_RETURN_IF_ERROR(ValidateStdDev(sd[i], i, p));  // finite, >= 0, within its cap
      }
      g.covariance = sd.array().square().matrix().asDiagonal();
      break;
    }
    case v1::StateEstimate::kCovariance: {
      const auto& values = s.covariance().row_major();
      if (values.size() != kStateDim * kStateDim)
        return Invalid(path + ".covariance.row_major",
                       absl::StrCat(values.size(), " values, want 25 (5 x 5 row-major over "
                                                   "[x, vx, y, vy, z])"));
      for (int r = 0; r < kStateDim; ++r)
        for (int c = 0; c < kStateDim; ++c) g.covariance(r, c) = values[r * kStateDim + c];
      break;
    }
    case v1::StateEstimate::UNCERTAINTY_NOT_SET:
      break;  // exact state: zero covariance
  }
  return g;
}

absl::StatusOr<std::vector<FlightMode>> ModesFromProto(
    const google::protobuf::RepeatedPtrField<v1::FlightMode>& modes, v1::ModePreset preset,
    v1::ModePreset unspecified, const std::string& path) {
  if (modes.empty()) return PresetModes(preset, unspecified, path + ".mode_preset");
  std::vector<FlightMode> out;
  out.reserve(modes.size());
  for (const v1::FlightMode& m : modes) {
    FlightMode f{m.name(), m.turn_rate_deg_s(), m.vertical_rate_mps()};
    if (f.name.empty()) f.name = DerivedModeName(f);
    out.push_back(std::move(f));
  }
  return out;
}

ProcessNoise NoiseFromProto(const v1::ProcessNoise& q) {
  ProcessNoise out;
  out.horizontal_mps2 = q.has_horizontal_mps2() ? q.horizontal_mps2() : kDefaultHorizontalNoiseMps2;
  out.vertical_mps2 = q.has_vertical_mps2() ? q.vertical_mps2() : kDefaultVerticalNoiseMps2;
  if (q.has_x_mps2()) out.x_mps2 = q.x_mps2();
  if (q.has_y_mps2()) out.y_mps2 = q.y_mps2();
  return out;
}

absl::StatusOr<std::vector<double>> TransitionCostFromProto(const v1::TransitionCost& c,
                                                            const std::vector<FlightMode>& modes,
                                                            const std::string& path) {
  if (!c.matrix().empty()) return std::vector<double>(c.matrix().begin(), c.matrix().end());
  const double turn_weight = c.has_turn_weight() ? c.turn_weight() : kDefaultTurnWeight;
  const double vertical_weight =
      c.has_vertical_weight() ? c.vertical_weight() : kDefaultVerticalWeight;
  // The largest rate differences a weight multiplies (eq. 20 / 22 terms).
  double max_turn_change = 0.0, max_vertical_change = 0.0;
  for (const FlightMode& a : modes) {
    for (const FlightMode& b : modes) {
      max_turn_change = std::max(max_turn_change, std::abs(a.turn_rate_deg_s - b.turn_rate_deg_s));
      max_vertical_change =
          std::max(max_vertical_change, std::abs(a.vertical_rate_mps - b.vertical_rate_mps));
    }
  }
  for (const auto& [w, change, name] :
       {std::tuple{turn_weight, max_turn_change, ".turn_weight"},
        std::tuple{vertical_weight, max_vertical_change, ".vertical_weight"}}) {
    CDR_RETURN_IF_ERROR(ValidateFinite(w, path + name));
    if (w < 0) return Invalid(path + name, "negative weight");
    if (w * change > kMaxTransitionCost)
      return Invalid(path + name,
                     absl::StrCat(ExactNumber(w), " makes a transition cost of ",
                                  ExactNumber(w * change), ", over the cap of ",
                                  ExactNumber(kMaxTransitionCost)));
  }
  return WeightedTransitionCost(modes, turn_weight, vertical_weight);
}

// A geodetic state's vertical rate, when given, must be one that `modes`
// (those of `allowed`) fly: the engine's vertical rate is a mode property.
absl::Status CheckVerticalRate(const v1::GeodeticState& s, const std::vector<FlightMode>& modes,
                               const std::vector<int>& allowed, const std::string& what,
                               const std::string& path) {
  if (!s.has_vertical_rate_fpm()) return absl::OkStatus();
  std::vector<std::string> rates;
  for (int i : allowed) {
    if (i < 0 || i >= static_cast<int>(modes.size())) continue;
    const double fpm = modes[i].vertical_rate_mps / kMpsPerFpm;
    if (std::abs(fpm - s.vertical_rate_fpm()) <= kVerticalRateToleranceFpm)
      return absl::OkStatus();
    rates.push_back(absl::StrCat(modes[i].name, " ", ExactNumber(std::round(fpm))));
  }
  return Invalid(path + ".vertical_rate_fpm",
                 absl::StrCat(ExactNumber(s.vertical_rate_fpm()), " ft/min, but ", what, " (",
                              absl::StrJoin(rates, ", "), " ft/min) within ",
                              ExactNumber(kVerticalRateToleranceFpm),
                              " ft/min: the vertical rate is a mode property; give modes "
                              "that fly it"));
}

absl::StatusOr<Ownship> OwnshipFromProto(const v1::Ownship& p, int horizon,
                                         const std::optional<GeodeticFrame>& frame) {
  const std::string path = "encounter.ownship";
  Ownship own;
  if (p.has_state() && p.has_geodetic_state())
    return Invalid(path + ".geodetic_state", "set together with state; give one of the two");
  if (p.has_geodetic_state()) {
    // The ownship's own position is the frame's default origin: without a
    // frame it has none.
    if (!frame)
      return Invalid(path + ".geodetic_state.position",
                     "required (the aircraft's latitude, longitude, altitude)");
    CDR_ASSIGN_OR_RETURN(own.state, GaussianFromGeodetic(p.geodetic_state(), *frame,
                                                         path + ".geodetic_state"));
  } else if (p.has_state()) {
    CDR_ASSIGN_OR_RETURN(own.state, GaussianFromProto(p.state(), path + ".state"));
  } else {
    return Invalid(path + ".state",
                   "required (or geodetic_state): the request must say where the ownship is");
  }
  CDR_ASSIGN_OR_RETURN(own.modes, ModesFromProto(p.modes(), p.mode_preset(),
                                                 v1::MODE_PRESET_PAPER_HORIZONTAL, path));
  if (p.has_geodetic_state())
    CDR_RETURN_IF_ERROR(CheckVerticalRate(p.geodetic_state(), own.modes,
                                          {ModeIndex(p.start_mode())},
                                          "the start mode does not fly it",
                                          path + ".geodetic_state"));
  own.noise = NoiseFromProto(p.process_noise());
  CDR_ASSIGN_OR_RETURN(own.transition_cost,
                       TransitionCostFromProto(p.transition_cost(), own.modes,
                                               path + ".transition_cost"));
  own.allowed_transitions.assign(p.allowed_transitions().begin(), p.allowed_transitions().end());
  own.start_mode = ModeIndex(p.start_mode());
  own.end_mode = p.has_end_mode() ? ModeIndex(p.end_mode()) : own.start_mode;
  if (p.plan().empty()) {
    own.plan.assign(horizon, own.start_mode);
  } else {
    own.plan.reserve(p.plan().size());
    for (uint32_t m : p.plan()) own.plan.push_back(ModeIndex(m));
  }
  return own;
}

// Modes and transition probabilities of an intruder that is predicted here
// (a `state` or `filter` estimate).
absl::Status IntruderModelFromProto(const v1::Intruder& p, const std::string& path,
                                    Intruder& out) {
  CDR_ASSIGN_OR_RETURN(out.modes, ModesFromProto(p.modes(), p.mode_preset(),
                                                 v1::MODE_PRESET_INTRUDER_HORIZONTAL, path));
  const size_t m = out.modes.size();
  if (!p.transition_probabilities().empty()) {
    out.transition_probabilities.assign(p.transition_probabilities().begin(),
                                        p.transition_probabilities().end());
  } else if (m == 3) {
    out.transition_probabilities = DefaultTransitionProbabilities3();
  } else {
    return Invalid(path + ".transition_probabilities",
                   absl::StrCat("required for M != 3 (the intruder has ", m, " modes)"));
  }
  return absl::OkStatus();
}

absl::StatusOr<Intruder> IntruderFromProto(const v1::Intruder& p, int index,
                                           const EncounterCaps& caps,
                                           const std::optional<GeodeticFrame>& frame) {
  const std::string path = absl::StrCat("encounter.intruders[", index, "]");
  Intruder in;
  in.id = p.id();
  in.noise = NoiseFromProto(p.process_noise());
  switch (p.estimate_case()) {
    case v1::Intruder::kState:
    case v1::Intruder::kGeodeticState: {
      const bool geodetic = p.estimate_case() == v1::Intruder::kGeodeticState;
      const std::string state_path = path + (geodetic ? ".geodetic_state" : ".state");
      if (geodetic && !frame)
        return Invalid(state_path,
                       "needs encounter.reference (or an ownship geodetic_state) for its frame");
      CDR_RETURN_IF_ERROR(IntruderModelFromProto(p, path, in));
      const int m = static_cast<int>(in.modes.size());
      const std::string mu_path = path + ".initial_mode_probabilities";
      std::vector<double> mu0;
      if (p.initial_mode_probabilities().empty()) {
        mu0 = DefaultInitialModeProbabilities(std::max(m, 1));
      } else {
        mu0.assign(p.initial_mode_probabilities().begin(), p.initial_mode_probabilities().end());
        if (static_cast<int>(mu0.size()) != m)
          return Invalid(mu_path, absl::StrCat(mu0.size(), " values, want one per mode (", m, ")"));
      }
      CDR_RETURN_IF_ERROR(ValidateProbabilities(mu0, mu_path));
      Gaussian g;
      if (geodetic) {
        CDR_ASSIGN_OR_RETURN(g, GaussianFromGeodetic(p.geodetic_state(), *frame, state_path));
        std::vector<int> all(m);
        for (int i = 0; i < m; ++i) all[i] = i;
        CDR_RETURN_IF_ERROR(CheckVerticalRate(p.geodetic_state(), in.modes, all,
                                              "none of its modes flies it", state_path));
      } else {
        CDR_ASSIGN_OR_RETURN(g, GaussianFromProto(p.state(), state_path));
      }
      CDR_RETURN_IF_ERROR(ValidateGaussian(g, state_path));
      // Here, while the path is still the request's: expanded, it would be
      // reported as filter.components[i].state.
      CDR_RETURN_IF_ERROR(ValidatePosition(g, state_path, caps));
      for (int i = 0; i < m; ++i) in.filter.push_back(FilterComponent{i, mu0[i], g});
      break;
    }
    case v1::Intruder::kFilter: {
      CDR_RETURN_IF_ERROR(IntruderModelFromProto(p, path, in));
      const auto& comps = p.filter().components();
      in.filter.reserve(comps.size());
      for (int k = 0; k < comps.size(); ++k) {
        FilterComponent c;
        c.mode = ModeIndex(comps[k].mode());
        c.weight = comps[k].weight();
        CDR_ASSIGN_OR_RETURN(c.state,
                             GaussianFromProto(comps[k].state(),
                                               absl::StrCat(path, ".filter.components[", k,
                                                            "].state")));
        in.filter.push_back(std::move(c));
      }
      break;
    }
    case v1::Intruder::kPredicted: {
      const auto& steps = p.predicted().steps();
      in.predicted.reserve(steps.size());
      for (int n = 0; n < steps.size(); ++n) {
        std::vector<PredictedComponent> mixture;
        const auto& comps = steps[n].components();
        mixture.reserve(comps.size());
        for (int k = 0; k < comps.size(); ++k) {
          PredictedComponent c;
          c.weight = comps[k].weight();
          CDR_ASSIGN_OR_RETURN(c.state,
                               GaussianFromProto(comps[k].state(),
                                                 absl::StrCat(path, ".predicted.steps[", n,
                                                              "].components[", k, "].state")));
          mixture.push_back(std::move(c));
        }
        in.predicted.push_back(std::move(mixture));
      }
      if (in.predicted.empty())
        return Invalid(path + ".predicted.steps",
                       "at least one step is needed (one per horizon step)");
      break;
    }
    case v1::Intruder::ESTIMATE_NOT_SET:
      return Invalid(path, "one of state, geodetic_state, filter or predicted is required");
  }
  return in;
}

// ---------------------------------------------------------------- core -> wire

void KinematicsToProto(const Vector5d& v, v1::Kinematics* k) {
  k->set_x_m(v[kX]);
  k->set_vx_mps(v[kVx]);
  k->set_y_m(v[kY]);
  k->set_vy_mps(v[kVy]);
  k->set_z_m(v[kZ]);
}

const std::string& ModeName(const Encounter& e, int mode) {
  static const std::string kUnknown = "?";
  const auto& modes = e.ownship.modes;
  return mode >= 0 && mode < static_cast<int>(modes.size()) ? modes[mode].name : kUnknown;
}

std::string IntruderId(const Encounter& e, size_t b) {
  if (b < e.intruders.size() && !e.intruders[b].id.empty()) return e.intruders[b].id;
  return absl::StrCat("B", b + 1);
}


void TimingToProto(const Timing& t, v1::Timing* out) {
  out->set_prediction_s(t.prediction_s);
  out->set_detection_s(t.detection_s);
  out->set_search_s(t.search_s);
  out->set_total_s(t.total_s);
  out->set_options_s(t.options_s);
}

// Each threshold the request sets replaces base's (core defaults otherwise);
// the order is checked by core's ValidateAlertOptions.
void AlertsFromProto(const v1::AlertThresholds& p, AlertOptions* out) {
  for (const auto& [wire, core] :
       {std::pair{&p.preventive(), &out->preventive}, std::pair{&p.corrective(), &out->corrective},
        std::pair{&p.warning(), &out->warning}}) {
    if (wire->has_min_pc()) core->min_pc = wire->min_pc();
    if (wire->has_max_time_s()) core->max_time_s = wire->max_time_s();
  }
}


v1::PcMethod PcMethodToProto(PcMethod m) {
  switch (m) {
    case PcMethod::kMonteCarlo: return v1::PC_METHOD_MONTE_CARLO;
    case PcMethod::kMonteCarloConfidence: return v1::PC_METHOD_MONTE_CARLO_CONFIDENCE;
    case PcMethod::kExact: return v1::PC_METHOD_EXACT;
  }
  return v1::PC_METHOD_UNSPECIFIED;
}

v1::Algorithm AlgorithmToProto(Algorithm a) {
  switch (a) {
    case Algorithm::kBestFirst: return v1::ALGORITHM_BEST_FIRST;
    case Algorithm::kCslva: return v1::ALGORITHM_CSLVA;
    case Algorithm::kSlva: return v1::ALGORITHM_SLVA;
    case Algorithm::kBruteForce: return v1::ALGORITHM_BRUTE;
  }
  return v1::ALGORITHM_UNSPECIFIED;
}



}  // namespace

v1::Termination TerminationToProto(Termination t) {
  switch (t) {
    case Termination::kNoConflict: return v1::TERMINATION_NO_CONFLICT;
    case Termination::kResolved: return v1::TERMINATION_RESOLVED;
    case Termination::kNoSafeManeuver: return v1::TERMINATION_NO_SAFE_MANEUVER;
    case Termination::kLimitReached: return v1::TERMINATION_LIMIT_REACHED;
  }
  return v1::TERMINATION_UNSPECIFIED;
}

v1::AlertLevel AlertLevelToProto(AlertLevel level) {
  switch (level) {
    case AlertLevel::kNone: return v1::ALERT_LEVEL_NONE;
    case AlertLevel::kPreventive: return v1::ALERT_LEVEL_PREVENTIVE;
    case AlertLevel::kCorrective: return v1::ALERT_LEVEL_CORRECTIVE;
    case AlertLevel::kWarning: return v1::ALERT_LEVEL_WARNING;
  }
  return v1::ALERT_LEVEL_UNSPECIFIED;
}

v1::StopReason StopReasonToProto(StopReason r) {
  switch (r) {
    case StopReason::kNone: return v1::STOP_REASON_NONE;
    case StopReason::kSearchDepth: return v1::STOP_REASON_SEARCH_DEPTH;
    case StopReason::kPcChecks: return v1::STOP_REASON_PC_CHECKS;
    case StopReason::kNodes: return v1::STOP_REASON_NODES;
    case StopReason::kDeadline: return v1::STOP_REASON_DEADLINE;
    case StopReason::kCancelled: return v1::STOP_REASON_CANCELLED;
  }
  return v1::STOP_REASON_UNSPECIFIED;
}

// The options in force, defaults filled in: every enum names what was used.
void EchoOptions(const ResolverOptions& options, v1::Diagnostics* d) {
  d->set_algorithm(AlgorithmToProto(options.algorithm));
  d->set_stop_reason(v1::STOP_REASON_NONE);
  d->set_pc_method(PcMethodToProto(options.pc_method));
  // Samples only where they were drawn (the exact method draws none).
  if (options.pc_method != PcMethod::kExact)
    d->set_samples(static_cast<uint32_t>(options.samples));
  d->set_pc_threshold(options.pc_threshold);
  if (options.pc_method == PcMethod::kMonteCarloConfidence)
    d->set_confidence_level(options.confidence_level);
  d->set_seed(options.seed);
  switch (options.pc_method) {
    case PcMethod::kExact: d->set_safety_guarantee(v1::SAFETY_GUARANTEE_CERTIFIED); break;
    case PcMethod::kMonteCarlo: d->set_safety_guarantee(v1::SAFETY_GUARANTEE_STATISTICAL); break;
    case PcMethod::kMonteCarloConfidence:
      d->set_safety_guarantee(v1::SAFETY_GUARANTEE_CONFIDENCE_BOUND);
      break;
  }
}

void TrackToProto(const std::vector<Gaussian>& track, double step_s, const GeodeticFrame* frame,
                  google::protobuf::RepeatedPtrField<v1::TrackPoint>* out) {
  for (size_t n = 0; n < track.size(); ++n) {
    v1::TrackPoint* p = out->Add();
    p->set_step(static_cast<uint32_t>(n));
    p->set_time_s(static_cast<double>(n) * step_s);
    KinematicsToProto(track[n].mean, p->mutable_mean());
    KinematicsToProto(track[n].covariance.diagonal().cwiseMax(0.0).cwiseSqrt(),
                      p->mutable_std_dev());
    if (frame != nullptr) {
      const Vector5d& x = track[n].mean;
      *p->mutable_position_geodetic() =
          GeodeticPointFromPosition(Vector3d(x[kX], x[kY], x[kZ]), *frame);
    }
  }
}

absl::StatusOr<Encounter> EncounterFromProto(const v1::Encounter& proto,
                                             const EncounterCaps& caps) {
  Encounter e;
  const v1::ProtectedZone& zone = proto.zone();
  if (zone.preset() != v1::SEPARATION_PRESET_UNSPECIFIED) {
    for (const auto& [set, name] : {std::pair{zone.has_horizontal_m(), "horizontal_m"},
                                    std::pair{zone.has_vertical_m(), "vertical_m"}})
      if (set)
        return Invalid(absl::StrCat("encounter.zone.", name),
                       absl::StrCat("set together with preset ",
                                    v1::SeparationPreset_Name(zone.preset()),
                                    "; give either the preset or the radii"));
    CDR_ASSIGN_OR_RETURN(e.zone, SeparationPresetZone(zone.preset(), "encounter.zone.preset"));
  } else {
    e.zone.horizontal_m = zone.has_horizontal_m() ? zone.horizontal_m() : kDefaultZoneHorizontalM;
    e.zone.vertical_m = zone.has_vertical_m() ? zone.vertical_m() : kDefaultZoneVerticalM;
  }
  switch (zone.shape()) {
    case v1::ZONE_SHAPE_UNSPECIFIED:
    case v1::ZONE_SHAPE_ELLIPSOID: e.zone.shape = ZoneShape::kEllipsoid; break;
    case v1::ZONE_SHAPE_CYLINDER: e.zone.shape = ZoneShape::kCylinder; break;
    default:
      return Invalid("encounter.zone.shape",
                     absl::StrCat("unknown zone shape ", static_cast<int>(zone.shape())));
  }
  e.step_s = proto.has_step_s() ? proto.step_s() : kDefaultStepS;
  if (proto.has_horizon_steps()) {
    // Checked here because the default plan is allocated per step.
    if (proto.horizon_steps() > static_cast<uint32_t>(std::max(caps.max_horizon_steps, 0)))
      return Invalid("encounter.horizon_steps", absl::StrCat(proto.horizon_steps(),
                                                             " exceeds the cap of ",
                                                             caps.max_horizon_steps));
    e.horizon_steps = static_cast<int>(proto.horizon_steps());
  } else {
    e.horizon_steps = kDefaultHorizonSteps;
  }
  CDR_ASSIGN_OR_RETURN(const std::optional<GeodeticFrame> frame, GeodeticFrameFromProto(proto));
  CDR_ASSIGN_OR_RETURN(e.ownship, OwnshipFromProto(proto.ownship(), e.horizon_steps, frame));
  if (proto.intruders_size() > caps.max_intruders)
    return Invalid("encounter.intruders", absl::StrCat(proto.intruders_size(),
                                                       " intruders exceed the cap of ",
                                                       caps.max_intruders));
  e.intruders.reserve(proto.intruders_size());
  for (int b = 0; b < proto.intruders_size(); ++b) {
    CDR_ASSIGN_OR_RETURN(Intruder in, IntruderFromProto(proto.intruders(b), b, caps, frame));
    e.intruders.push_back(std::move(in));
  }
  if (proto.has_next_waypoint() && proto.has_next_waypoint_geodetic())
    return Invalid("encounter.next_waypoint_geodetic",
                   "set together with next_waypoint; give one of the two");
  if (proto.has_next_waypoint()) {
    const v1::Position& w = proto.next_waypoint();
    e.next_waypoint = Vector3d(w.x_m(), w.y_m(), w.z_m());
  }
  if (proto.has_next_waypoint_geodetic()) {
    const std::string path = "encounter.next_waypoint_geodetic";
    if (!frame)
      return Invalid(path, "needs encounter.reference (or an ownship geodetic_state) for its frame");
    CDR_ASSIGN_OR_RETURN(e.next_waypoint,
                         PositionFromGeodetic(proto.next_waypoint_geodetic(), *frame, path));
  }
  return e;
}

absl::StatusOr<ResolverOptions> OptionsFromProto(const v1::Options& proto,
                                                 const ResolverOptions& base) {
  ResolverOptions o = base;
  switch (proto.algorithm()) {
    case v1::ALGORITHM_UNSPECIFIED:
    case v1::ALGORITHM_BEST_FIRST: o.algorithm = Algorithm::kBestFirst; break;
    case v1::ALGORITHM_CSLVA: o.algorithm = Algorithm::kCslva; break;
    case v1::ALGORITHM_SLVA: o.algorithm = Algorithm::kSlva; break;
    case v1::ALGORITHM_BRUTE: o.algorithm = Algorithm::kBruteForce; break;
    default:
      return Invalid("options.algorithm",
                     absl::StrCat("unknown algorithm ", static_cast<int>(proto.algorithm())));
  }
  if (proto.has_samples()) {
    if (proto.samples() > static_cast<uint32_t>(std::max(base.max_samples, 0)))
      return Invalid("options.samples", absl::StrCat(proto.samples(), " is not in 1..",
                                                     base.max_samples, " (the cap)"));
    o.samples = static_cast<int>(proto.samples());
  }
  if (proto.has_pc_threshold()) o.pc_threshold = proto.pc_threshold();
  switch (proto.pc_method()) {
    case v1::PC_METHOD_UNSPECIFIED:  // the default: certified answers
    case v1::PC_METHOD_EXACT: o.pc_method = PcMethod::kExact; break;
    case v1::PC_METHOD_MONTE_CARLO: o.pc_method = PcMethod::kMonteCarlo; break;
    case v1::PC_METHOD_MONTE_CARLO_CONFIDENCE:
      o.pc_method = PcMethod::kMonteCarloConfidence;
      // R = 1000 cannot pass even zero hits at 95 %: a larger default.
      if (!proto.has_samples()) o.samples = std::min(kConfidenceDefaultSamples, base.max_samples);
      break;
    default:
      return Invalid("options.pc_method",
                     absl::StrCat("unknown PC method ", static_cast<int>(proto.pc_method())));
  }
  if (proto.has_confidence_level()) {
    if (!(proto.confidence_level() > 0 && proto.confidence_level() < 1))
      return Invalid("options.confidence_level",
                     absl::StrCat(ExactNumber(proto.confidence_level()), " is not in (0, 1)"));
    o.confidence_level = proto.confidence_level();
  }
  o.seed = proto.seed();
  // A request may tighten base's limits, never loosen them.
  if (proto.has_max_search_depth())
    o.limits.max_search_depth = std::min(proto.max_search_depth(), base.limits.max_search_depth);
  if (proto.has_max_pc_checks())
    o.limits.max_pc_checks = std::min(proto.max_pc_checks(), base.limits.max_pc_checks);
  if (proto.has_max_nodes())
    o.limits.max_nodes = std::min(proto.max_nodes(), base.limits.max_nodes);
  if (proto.has_timeout_s()) {
    const double t = proto.timeout_s();
    if (!std::isfinite(t)) return Invalid("options.timeout_s", "not a finite number");
    if (t < 0) return Invalid("options.timeout_s", "negative timeout");
    o.limits.deadline = std::min(base.limits.deadline, absl::Now() + absl::Seconds(t));
  }
  o.maneuver_options = proto.maneuver_options();
  if (proto.has_maneuver_options_max_pc_checks())
    o.maneuver_options_max_pc_checks = std::min(proto.maneuver_options_max_pc_checks(),
                                                base.limits.max_pc_checks);
  AlertsFromProto(proto.alerts(), &o.alerts);
  CDR_RETURN_IF_ERROR(ValidateOptions(o));
  return o;
}

v1::PlanAssessment PlanToProto(const PlanEvaluation& plan, const Encounter& encounter,
                               const GeodeticFrame* frame) {
  v1::PlanAssessment out;
  for (int m : plan.modes) {
    out.add_mode_indices(static_cast<uint32_t>(m));
    out.add_mode_names(ModeName(encounter, m));
  }
  out.set_cost(plan.cost);
  out.set_conflict(plan.pc.conflict);
  out.set_max_pc(plan.pc.max_pc);
  out.set_earliest_conflict_step(static_cast<uint32_t>(plan.pc.earliest_conflict_step_any));
  for (size_t b = 0; b < plan.pc.pc.size(); ++b) {
    v1::IntruderPc* in = out.add_intruders();
    in->set_intruder_id(IntruderId(encounter, b));
    double max_pc = 0.0;
    for (double pc : plan.pc.pc[b]) {
      in->add_pc(pc);
      max_pc = std::max(max_pc, pc);
    }
    in->set_max_pc(max_pc);
    if (b < plan.pc.pc_upper_bound.size())
      for (double u : plan.pc.pc_upper_bound[b]) in->add_pc_upper_bound(u);
    if (b < plan.pc.pc_error_bound.size())
      for (double e : plan.pc.pc_error_bound[b]) in->add_pc_error_bound(e);
    if (b < plan.pc.pc_pruned_weight.size())
      for (double w : plan.pc.pc_pruned_weight[b]) in->add_pc_pruned_weight(w);
    if (b < plan.pc.screened.size() && plan.pc.screened[b])
      in->set_screened_pc_bound(plan.pc.screened_bound[b]);
    if (b < plan.pc.earliest_conflict_step.size())
      in->set_earliest_conflict_step(static_cast<uint32_t>(plan.pc.earliest_conflict_step[b]));
    if (b < plan.alerts.intruders.size()) {
      const Alert& a = plan.alerts.intruders[b];
      in->set_alert_level(AlertLevelToProto(a.level));
      in->set_alert_time_s(a.step * encounter.step_s);
    }
  }
  if (plan.alerts.intruders.size() == plan.pc.pc.size()) {
    out.set_alert_level(AlertLevelToProto(plan.alerts.overall.level));
    out.set_alert_time_s(plan.alerts.overall.step * encounter.step_s);
  }
  TrackToProto(plan.track, encounter.step_s, frame, out.mutable_track());
  DescribeManeuver(plan, encounter, frame, &out);
  return out;
}

v1::ResolveResponse ResolutionToProto(const Resolution& r, const Encounter& encounter,
                                      const ResolverOptions& options,
                                      const GeodeticFrame* frame) {
  v1::ResolveResponse out;
  out.set_termination(TerminationToProto(r.termination));
  out.set_safe(r.safe);
  *out.mutable_maneuver() = PlanToProto(r.maneuver, encounter, frame);
  *out.mutable_current_plan() = PlanToProto(r.current_plan, encounter, frame);
  if (r.guidance) {
    v1::Guidance* g = out.mutable_guidance();
    g->set_bearing_deg(r.guidance->bearing_deg);
    g->set_distance_m(r.guidance->distance_m);
    g->set_vertical_offset_m(r.guidance->vertical_offset_m);
  }
  v1::Diagnostics* d = out.mutable_diagnostics();
  EchoOptions(options, d);
  d->set_algorithm(AlgorithmToProto(r.algorithm));
  d->set_search_depth(r.stats.search_depth);
  d->set_paths_enumerated(r.stats.paths_enumerated);
  d->set_paths_rejected_without_pc(r.stats.paths_rejected_without_pc);
  d->set_pc_checks(r.stats.pc_checks);
  d->set_pc_checks_screened(r.stats.pc_checks_screened);
  d->set_nodes(r.stats.nodes);
  d->set_intruders_screened(static_cast<uint32_t>(r.intruders_screened));
  if (r.termination == Termination::kLimitReached)
    d->set_stop_reason(StopReasonToProto(r.stop_reason));
  TimingToProto(r.timing, d->mutable_timing());
  d->set_options_pc_checks(r.maneuver_options_stats.pc_checks);
  d->set_options_nodes(r.maneuver_options_stats.nodes);
  for (const ManeuverOption& o : r.maneuver_options) {
    v1::ManeuverOption* p = out.add_maneuver_options();
    p->set_first_mode(static_cast<uint32_t>(o.first_mode));
    p->set_first_mode_name(ModeName(encounter, o.first_mode));
    p->set_termination(TerminationToProto(o.termination));
    const bool safe = o.termination == Termination::kResolved;
    p->set_safe(safe);
    if (safe) *p->mutable_plan() = PlanToProto(o.plan, encounter, frame);
    if (o.termination == Termination::kLimitReached) p->set_unsafe_below_cost(o.unsafe_below_cost);
  }
  return out;
}

v1::DetectResponse DetectionToProto(const DetectionResult& detection, const Encounter& encounter,
                                    const ResolverOptions& options, const GeodeticFrame* frame) {
  v1::DetectResponse out;
  *out.mutable_current_plan() = PlanToProto(detection.current_plan, encounter, frame);
  v1::Diagnostics* d = out.mutable_diagnostics();
  EchoOptions(options, d);
  d->set_intruders_screened(static_cast<uint32_t>(detection.intruders_screened));
  TimingToProto(detection.timing, d->mutable_timing());
  return out;
}

}  // namespace cdr::api
