#include "core/screening/relevance_screen.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cdr {
namespace {

// P(chi^2_6 >= x) = e^{-x/2} (1 + x/2 + x^2/8), rounded up, in
// [smallest normal double, 1].
double ChiSquare6Tail(double x) {
  constexpr double kTiny = std::numeric_limits<double>::min();
  if (!(x > 0.0)) return 1.0;
  // e^{-x/2} (1 + x/2 + x^2/8) < e^{-x/4} for x >= 40, and e^{-500} < kTiny.
  if (x > 2000.0) return kTiny;
  const double h = 0.5 * x;
  const double log_tail = -h + std::log1p(h + 0.5 * h * h);
  if (!(log_tail > std::log(kTiny))) return kTiny;
  return std::clamp(std::exp(log_tail) * (1.0 + 1e-9), kTiny, 1.0);
}

}  // namespace

double StepBound(const StepReach& own, const StepReach& intruder, const Vector3d& scale,
                 ZoneShape shape) {
  const double gap_h = HorizontalGap(own, intruder);
  const double gap_z = std::max({0.0, intruder.z_lo - own.z_hi, own.z_lo - intruder.z_hi});
  const double gh = gap_h * std::min(scale[0], scale[1]), gz = gap_z * scale[2];
  // The ellipsoid needs the deviation to close the distance to the unit ball;
  // the cylinder needs it to close the horizontal gap to the disc and the
  // vertical gap to the slab, both at once.
  const double t =
      shape == ZoneShape::kCylinder
          ? std::hypot(std::max(0.0, gh - 1.0 - kScreenMargin),
                       std::max(0.0, gz - 1.0 - kScreenMargin)) * (1.0 - 1e-12)
          : std::sqrt(gh * gh + gz * gz) * (1.0 - 1e-12) - 1.0 - kScreenMargin;
  const double variance = own.variance + intruder.variance;
  if (!(t > 0.0) || !std::isfinite(t)) return 1.0;
  if (!(variance > 0.0)) return std::numeric_limits<double>::min();  // no spread: no reach
  return ChiSquare6Tail(t * t / variance);
}

Vector3d ZoneScale(const ProtectedZone& zone) {
  return Vector3d(1.0 / zone.horizontal_m, 1.0 / zone.horizontal_m, 1.0 / zone.vertical_m);
}

std::vector<StepReach> OwnshipReach(const Encounter& encounter,
                                    const std::vector<ModeDynamics>& ownship_dynamics) {
  return ReachOf(encounter.ownship.state, ownship_dynamics, encounter.horizon_steps,
                 ZoneScale(encounter.zone));
}

IntruderPieces PiecesOf(const Intruder& intruder, double step_s, int steps,
                        const Vector3d& scale) {
  IntruderPieces out;
  out.steps.resize(static_cast<std::size_t>(std::max(steps, 0)));
  if (!intruder.predicted.empty()) {
    if (static_cast<int>(intruder.predicted.size()) < steps) {
      out.bounded = false;
      return out;
    }
    for (int n = 1; n <= steps; ++n)
      for (const PredictedComponent& c : intruder.predicted[n - 1])
        if (c.weight > 0.0) out.steps[n - 1].push_back(PointReach(c.state, scale));
    return out;
  }
  const std::vector<ModeDynamics> dynamics = DiscretizeModes(intruder.modes, step_s, intruder.noise);
  // The reach ignores the component's mode: components with the same
  // Gaussian (an intruder given as one state) share one.
  std::vector<const Gaussian*> done;
  for (const FilterComponent& c : intruder.filter) {
    if (!(c.weight > 0.0)) continue;
    if (std::any_of(done.begin(), done.end(), [&](const Gaussian* g) {
          return g->mean == c.state.mean && g->covariance == c.state.covariance;
        }))
      continue;
    done.push_back(&c.state);
    const std::vector<StepReach> reach = ReachOf(c.state, dynamics, steps, scale);
    if (static_cast<int>(reach.size()) != steps) {
      out.bounded = false;
      return out;
    }
    for (int n = 1; n <= steps; ++n) out.steps[n - 1].push_back(reach[n - 1]);
  }
  return out;
}

IntruderScreen ScreenPieces(const std::vector<StepReach>& own, const IntruderPieces& pieces,
                            int steps, const Vector3d& scale, ZoneShape shape, double epsilon) {
  IntruderScreen s;
  s.step_bound.assign(static_cast<std::size_t>(steps), 0.0);
  const bool bounded = static_cast<int>(own.size()) == steps && pieces.bounded;
  // bound_n = the largest over the intruder's pieces at step n; reach[n - 1]
  // encloses them.
  bool every_step = bounded;
  if (bounded) {
    s.reach.assign(static_cast<std::size_t>(steps), StepReach{});
    for (int n = 1; n <= steps; ++n) {
      const std::vector<StepReach>& at = pieces.steps[n - 1];
      every_step = every_step && !at.empty();
      for (size_t k = 0; k < at.size(); ++k) {
        s.step_bound[n - 1] = std::max(s.step_bound[n - 1], StepBound(own[n - 1], at[k], scale, shape));
        s.reach[n - 1] = k ? Enclose(s.reach[n - 1], at[k]) : at[k];
      }
    }
  }
  if (!every_step) s.reach.clear();
  if (!bounded) std::fill(s.step_bound.begin(), s.step_bound.end(), 1.0);
  s.bound = s.step_bound.empty() ? 0.0
                                 : *std::max_element(s.step_bound.begin(), s.step_bound.end());
  s.screened = bounded && !s.step_bound.empty() && s.bound <= epsilon;
  return s;
}

RelevanceScreen ScreenIntruders(const Encounter& encounter,
                                const std::vector<ModeDynamics>& ownship_dynamics,
                                double epsilon) {
  const int steps = encounter.horizon_steps;
  const Vector3d scale = ZoneScale(encounter.zone);
  const std::vector<StepReach> own = OwnshipReach(encounter, ownship_dynamics);
  RelevanceScreen out;
  for (size_t b = 0; b < encounter.intruders.size(); ++b) {
    IntruderScreen s = ScreenPieces(
        own, PiecesOf(encounter.intruders[b], encounter.step_s, steps, scale), steps, scale,
        encounter.zone.shape, epsilon);
    if (s.screened) ++out.screened;
    else out.relevant.push_back(static_cast<int>(b));
    out.intruders.push_back(std::move(s));
  }
  return out;
}

}  // namespace cdr
