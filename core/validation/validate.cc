#include "core/validation/validate.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <Eigen/Eigenvalues>

#include "absl/strings/str_cat.h"
#include "core/common/format.h"
#include "core/common/status_macros.h"

namespace cdr {
namespace {

absl::Status Invalid(const std::string& path, const std::string& reason) {
  return absl::InvalidArgumentError(absl::StrCat(path, ": ", reason));
}

// Wire names and units of the kinematic state entries (cdr.v1.Kinematics).
constexpr const char* kEntryNames[kStateDim] = {"x_m", "vx_mps", "y_m", "vy_mps", "z_m"};
bool IsVelocity(int index) { return index == kVx || index == kVy; }
double StdDevCap(int index) {
  return IsVelocity(index) ? kMaxVelocityStdDevMps : kMaxPositionStdDevM;
}

// "<what> <value> <unit> exceeds the cap of <cap> <unit>" when |value| > cap.
absl::Status CheckCap(double value, double cap, const char* unit, const std::string& path,
                      const std::string& what = "") {
  if (std::abs(value) <= cap) return absl::OkStatus();
  return Invalid(path, absl::StrCat(what, ExactNumber(value), " ", unit, " exceeds the cap of ",
                                    ExactNumber(cap), " ", unit));
}

// Velocity means within kMaxSpeedMps; covariance entries within the product
// of the standard-deviation caps of their row and column.
// (The messages are built only for a value over its cap: this runs for every
// Gaussian of every intruder.)
absl::Status ValidateMagnitudes(const Gaussian& g, const std::string& path) {
  for (int i : {kVx, kVy})
    if (!(std::abs(g.mean[i]) <= kMaxSpeedMps))
      return CheckCap(g.mean[i], kMaxSpeedMps, "m/s", path + ".mean",
                      absl::StrCat("entry ", i, " (", kEntryNames[i], "): "));
  static constexpr const char* kUnits[3] = {"m^2", "m^2/s", "m^2/s^2"};
  for (int i = 0; i < kStateDim; ++i)
    for (int j = 0; j < kStateDim; ++j)
      if (!(std::abs(g.covariance(i, j)) <= StdDevCap(i) * StdDevCap(j)))
        return CheckCap(g.covariance(i, j), StdDevCap(i) * StdDevCap(j),
                        kUnits[IsVelocity(i) + IsVelocity(j)], path + ".covariance",
                        absl::StrCat("entry (", i, ",", j, "): "));
  return absl::OkStatus();
}

absl::Status ValidateModes(const std::vector<FlightMode>& modes, const std::string& path,
                           const EncounterCaps& caps) {
  if (modes.empty()) return Invalid(path, "at least one mode is needed");
  if (static_cast<int>(modes.size()) > caps.max_modes)
    return Invalid(path, absl::StrCat(modes.size(), " modes exceed the cap of ", caps.max_modes));
  for (size_t i = 0; i < modes.size(); ++i) {
    const std::string p = absl::StrCat(path, "[", i, "]");
    CDR_RETURN_IF_ERROR(ValidateFinite(modes[i].turn_rate_deg_s, p + ".turn_rate_deg_s"));
    CDR_RETURN_IF_ERROR(ValidateFinite(modes[i].vertical_rate_mps, p + ".vertical_rate_mps"));
    CDR_RETURN_IF_ERROR(CheckCap(modes[i].turn_rate_deg_s, kMaxTurnRateDegS, "deg/s",
                                 p + ".turn_rate_deg_s", "magnitude "));
    CDR_RETURN_IF_ERROR(CheckCap(modes[i].vertical_rate_mps, kMaxVerticalRateMps, "m/s",
                                 p + ".vertical_rate_mps", "magnitude "));
  }
  return absl::OkStatus();
}

absl::Status ValidateNoise(const ProcessNoise& q, const std::string& path) {
  CDR_RETURN_IF_ERROR(ValidateFinite(q.horizontal_mps2, path + ".horizontal_mps2"));
  CDR_RETURN_IF_ERROR(ValidateFinite(q.vertical_mps2, path + ".vertical_mps2"));
  if (q.horizontal_mps2 < 0) return Invalid(path + ".horizontal_mps2", "negative");
  if (q.vertical_mps2 < 0) return Invalid(path + ".vertical_mps2", "negative");
  CDR_RETURN_IF_ERROR(
      CheckCap(q.horizontal_mps2, kMaxProcessNoiseMps2, "m/s^2", path + ".horizontal_mps2"));
  CDR_RETURN_IF_ERROR(
      CheckCap(q.vertical_mps2, kMaxProcessNoiseMps2, "m/s^2", path + ".vertical_mps2"));
  for (const auto& [axis, name] : {std::pair{q.x_mps2, ".x_mps2"}, std::pair{q.y_mps2, ".y_mps2"}}) {
    if (!axis) continue;
    CDR_RETURN_IF_ERROR(ValidateFinite(*axis, path + name));
    if (*axis < 0) return Invalid(path + name, "negative");
    CDR_RETURN_IF_ERROR(CheckCap(*axis, kMaxProcessNoiseMps2, "m/s^2", path + name));
  }
  return absl::OkStatus();
}

absl::Status ValidateMode(int mode, int num_modes, const std::string& path) {
  if (mode < 0 || mode >= num_modes)
    return Invalid(path, absl::StrCat("mode index ", mode, " is not in 0..", num_modes - 1));
  return absl::OkStatus();
}

absl::Status ValidateOwnship(const Ownship& own, int horizon, const EncounterCaps& caps) {
  const std::string path = "encounter.ownship";
  CDR_RETURN_IF_ERROR(ValidateGaussian(own.state, path + ".state"));
  CDR_RETURN_IF_ERROR(ValidatePosition(own.state, path + ".state", caps));
  CDR_RETURN_IF_ERROR(ValidateModes(own.modes, path + ".modes", caps));
  CDR_RETURN_IF_ERROR(ValidateNoise(own.noise, path + ".process_noise"));
  const int m = static_cast<int>(own.modes.size());
  const size_t mm = static_cast<size_t>(m) * m;
  if (own.transition_cost.size() != mm)
    return Invalid(path + ".transition_cost.matrix",
                   absl::StrCat(own.transition_cost.size(), " values, want M x M = ", mm));
  for (size_t k = 0; k < mm; ++k) {
    const std::string p = absl::StrCat(path, ".transition_cost.matrix[", k, "]");
    CDR_RETURN_IF_ERROR(ValidateFinite(own.transition_cost[k], p));
    if (own.transition_cost[k] < 0) return Invalid(p, "negative cost");
    if (own.transition_cost[k] > kMaxTransitionCost)
      return Invalid(p, absl::StrCat("cost ", ExactNumber(own.transition_cost[k]),
                                     " exceeds the cap of ", ExactNumber(kMaxTransitionCost)));
  }
  if (!own.allowed_transitions.empty() && own.allowed_transitions.size() != mm)
    return Invalid(path + ".allowed_transitions",
                   absl::StrCat(own.allowed_transitions.size(), " values, want M x M = ", mm));
  CDR_RETURN_IF_ERROR(ValidateMode(own.start_mode, m, path + ".start_mode"));
  CDR_RETURN_IF_ERROR(ValidateMode(own.end_mode, m, path + ".end_mode"));
  if (static_cast<int>(own.plan.size()) != horizon)
    return Invalid(path + ".plan",
                   absl::StrCat(own.plan.size(), " modes, want one per step (", horizon, ")"));
  for (size_t n = 0; n < own.plan.size(); ++n)
    CDR_RETURN_IF_ERROR(ValidateMode(own.plan[n], m, absl::StrCat(path, ".plan[", n, "]")));
  return absl::OkStatus();
}

absl::Status ValidateIntruder(const Intruder& in, int index, int horizon,
                              const EncounterCaps& caps) {
  const std::string path = absl::StrCat("encounter.intruders[", index, "]");
  if (in.id.size() > static_cast<size_t>(std::max(caps.max_id_bytes, 0)))
    return Invalid(path + ".id", absl::StrCat(in.id.size(), " bytes exceed the cap of ",
                                              caps.max_id_bytes));
  CDR_RETURN_IF_ERROR(ValidateNoise(in.noise, path + ".process_noise"));
  if (!in.predicted.empty()) {
    if (static_cast<int>(in.predicted.size()) < horizon)
      return Invalid(path + ".predicted.steps",
                     absl::StrCat(in.predicted.size(), " steps, the horizon needs ", horizon));
    for (size_t n = 0; n < in.predicted.size(); ++n) {
      const std::string sp = absl::StrCat(path, ".predicted.steps[", n, "].components");
      const auto& comps = in.predicted[n];
      if (comps.empty()) return Invalid(sp, "at least one component is needed");
      if (static_cast<int>(comps.size()) > caps.max_predicted_components)
        return Invalid(sp, absl::StrCat(comps.size(), " components exceed the cap of ",
                                        caps.max_predicted_components));
      std::vector<double> w;
      for (size_t k = 0; k < comps.size(); ++k) {
        const std::string cp = absl::StrCat(sp, "[", k, "]");
        CDR_RETURN_IF_ERROR(ValidateGaussian(comps[k].state, cp + ".state"));
        CDR_RETURN_IF_ERROR(ValidatePosition(comps[k].state, cp + ".state", caps));
        w.push_back(comps[k].weight);
      }
      CDR_RETURN_IF_ERROR(ValidateProbabilities(w, sp + "[].weight"));
    }
    return absl::OkStatus();
  }
  CDR_RETURN_IF_ERROR(ValidateModes(in.modes, path + ".modes", caps));
  const int m = static_cast<int>(in.modes.size());
  if (in.transition_probabilities.size() != static_cast<size_t>(m) * m)
    return Invalid(path + ".transition_probabilities",
                   absl::StrCat(in.transition_probabilities.size(), " values, want M x M = ", m * m));
  for (int i = 0; i < m; ++i) {
    std::vector<double> row(in.transition_probabilities.begin() + i * m,
                            in.transition_probabilities.begin() + (i + 1) * m);
    CDR_RETURN_IF_ERROR(ValidateProbabilities(row, absl::StrCat(path, ".transition_probabilities[row ", i, "]")));
  }
  const std::string fp = path + ".filter.components";
  if (in.filter.empty()) return Invalid(fp, "at least one component is needed");
  if (static_cast<int>(in.filter.size()) > caps.max_filter_components)
    return Invalid(fp, absl::StrCat(in.filter.size(), " components exceed the cap of ",
                                    caps.max_filter_components));
  std::vector<double> w;
  for (size_t k = 0; k < in.filter.size(); ++k) {
    const std::string cp = absl::StrCat(fp, "[", k, "]");
    CDR_RETURN_IF_ERROR(ValidateMode(in.filter[k].mode, m, cp + ".mode"));
    // An intruder given as one state has that Gaussian in every component:
    // checked once.
    const Gaussian& g = in.filter[k].state;
    const bool repeat = k > 0 && g.mean == in.filter[k - 1].state.mean &&
                        g.covariance == in.filter[k - 1].state.covariance;
    if (!repeat) {
      CDR_RETURN_IF_ERROR(ValidateGaussian(g, cp + ".state"));
      CDR_RETURN_IF_ERROR(ValidatePosition(g, cp + ".state", caps));
    }
    w.push_back(in.filter[k].weight);
  }
  return ValidateProbabilities(w, fp + "[].weight");
}

}  // namespace

absl::Status ValidatePosition(const Gaussian& g, const std::string& path,
                              const EncounterCaps& caps) {
  const double cap = std::min(caps.max_abs_coordinate_m, kMaxAbsCoordinateM);
  for (int k : {kX, kY, kZ})
    if (std::abs(g.mean[k]) > cap)
      return Invalid(path + ".mean",
                     absl::StrCat("entry ", k, " (", kEntryNames[k], "): ", ExactNumber(g.mean[k]),
                                  " m is beyond the cap of ", ExactNumber(cap),
                                  " m from the origin"));
  return absl::OkStatus();
}

absl::Status ValidateFinite(double v, const std::string& path) {
  if (!std::isfinite(v)) return Invalid(path, "not a finite number");
  return absl::OkStatus();
}

absl::Status ValidateStdDev(double sd, int index, const std::string& path) {
  CDR_RETURN_IF_ERROR(ValidateFinite(sd, path));
  if (sd < 0) return Invalid(path, "negative standard deviation");
  return CheckCap(sd, StdDevCap(index), IsVelocity(index) ? "m/s" : "m", path);
}

absl::Status ValidateProbabilities(const std::vector<double>& p, const std::string& path) {
  double sum = 0.0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (!std::isfinite(p[i])) return Invalid(path, absl::StrCat("entry ", i, " is not finite"));
    if (p[i] < 0) return Invalid(path, absl::StrCat("entry ", i, " is negative"));
    sum += p[i];
  }
  if (std::abs(sum - 1.0) > 1e-6)
    return Invalid(path, absl::StrCat("sums to ", ExactNumber(sum), ", must sum to 1"));
  return absl::OkStatus();
}

absl::Status ValidateGaussian(const Gaussian& g, const std::string& path) {
  for (int i = 0; i < kStateDim; ++i)
    if (!std::isfinite(g.mean[i]))
      return Invalid(absl::StrCat(path, ".mean"), absl::StrCat("entry ", i, " is not finite"));
  const Matrix5d& p = g.covariance;
  const std::string cp = absl::StrCat(path, ".covariance");
  for (int i = 0; i < kStateDim; ++i)
    for (int j = 0; j < kStateDim; ++j)
      if (!std::isfinite(p(i, j)))
        return Invalid(cp, absl::StrCat("entry (", i, ",", j, ") is not finite"));
  CDR_RETURN_IF_ERROR(ValidateMagnitudes(g, path));
  const double scale = std::max(1.0, p.cwiseAbs().maxCoeff());
  for (int i = 0; i < kStateDim; ++i)
    for (int j = i + 1; j < kStateDim; ++j)
      if (std::abs(p(i, j) - p(j, i)) > 1e-9 * scale)
        return Invalid(cp, absl::StrCat("not symmetric at (", i, ",", j, ")"));
  const Eigen::SelfAdjointEigenSolver<Matrix5d> eig(p, Eigen::EigenvaluesOnly);
  if (eig.eigenvalues().minCoeff() < -1e-9 * scale)
    return Invalid(cp, absl::StrCat("not positive semi-definite (eigenvalue ",
                                    ExactNumber(eig.eigenvalues().minCoeff()), ")"));
  return absl::OkStatus();
}

absl::Status ValidateEncounter(const Encounter& e, const EncounterCaps& caps) {
  CDR_RETURN_IF_ERROR(ValidateFinite(e.step_s, "encounter.step_s"));
  if (e.step_s <= 0 || e.step_s > kMaxStepS)
    return Invalid("encounter.step_s", absl::StrCat(ExactNumber(e.step_s), " must be in (0, ", ExactNumber(kMaxStepS),
                                                    "] seconds (the cap)"));
  if (e.horizon_steps < 1) return Invalid("encounter.horizon_steps", "must be at least 1");
  if (e.horizon_steps > caps.max_horizon_steps)
    return Invalid("encounter.horizon_steps", absl::StrCat(e.horizon_steps, " exceeds the cap of ",
                                                          caps.max_horizon_steps));
  if (e.horizon_steps * e.step_s > kMaxLookAheadS)
    return Invalid("encounter.horizon_steps",
                   absl::StrCat(e.horizon_steps, " steps of ", ExactNumber(e.step_s), " s look ",
                                ExactNumber(e.horizon_steps * e.step_s),
                                " s ahead, over the cap of ", ExactNumber(kMaxLookAheadS), " s"));
  for (const auto& [radius, name] : {std::pair{e.zone.horizontal_m, "encounter.zone.horizontal_m"},
                                     std::pair{e.zone.vertical_m, "encounter.zone.vertical_m"}}) {
    CDR_RETURN_IF_ERROR(ValidateFinite(radius, name));
    if (radius <= 0) return Invalid(name, "must be positive");
    if (radius < kMinZoneRadiusM || radius > kMaxZoneRadiusM)
      return Invalid(name, absl::StrCat(ExactNumber(radius), " m is not in [", ExactNumber(kMinZoneRadiusM),
                                        ", ", ExactNumber(kMaxZoneRadiusM), "] m (the caps)"));
  }
  if (e.zone.shape != ZoneShape::kEllipsoid && e.zone.shape != ZoneShape::kCylinder)
    return Invalid("encounter.zone.shape",
                   absl::StrCat("unknown zone shape ", static_cast<int>(e.zone.shape)));
  CDR_RETURN_IF_ERROR(ValidateOwnship(e.ownship, e.horizon_steps, caps));
  if (static_cast<int>(e.intruders.size()) > caps.max_intruders)
    return Invalid("encounter.intruders", absl::StrCat(e.intruders.size(), " intruders exceed the cap of ",
                                                       caps.max_intruders));
  for (size_t b = 0; b < e.intruders.size(); ++b)
    CDR_RETURN_IF_ERROR(ValidateIntruder(e.intruders[b], static_cast<int>(b), e.horizon_steps, caps));
  if (e.next_waypoint) {
    for (int k = 0; k < 3; ++k) {
      CDR_RETURN_IF_ERROR(ValidateFinite((*e.next_waypoint)[k], "encounter.next_waypoint"));
      const double cap = std::min(caps.max_abs_coordinate_m, kMaxAbsCoordinateM);
      if (std::abs((*e.next_waypoint)[k]) > cap)
        return Invalid("encounter.next_waypoint",
                       absl::StrCat("entry ", k, ": beyond the coordinate cap of ", ExactNumber(cap), " m"));
    }
  }
  return absl::OkStatus();
}

}  // namespace cdr
