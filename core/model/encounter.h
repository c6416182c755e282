// The encounter: everything a resolution needs, fully specified (no defaults
// left to fill). Conversions from the wire format (api/) fill in the paper's
// defaults; core validates (core/validation) and never guesses.
//
// Frame: local East-North-Up, metres, seconds; state layout in common/linalg.h.
// Mode indices are 0-based everywhere (the paper's m^(1) is mode 0).
#ifndef CDR_CORE_MODEL_ENCOUNTER_H_
#define CDR_CORE_MODEL_ENCOUNTER_H_

#include <optional>
#include <string>
#include <vector>

#include "core/common/linalg.h"

namespace cdr {

// A flight mode = horizontal turn rate x vertical rate (paper §II-B, eqs. 19, 21).
// CV: turn_rate_deg_s = 0; CT: positive = counter-clockwise (left) turn, as in
// eq. 19. CH: vertical_rate_mps = 0; CC/CD: positive climbs.
struct FlightMode {
  std::string name;
  double turn_rate_deg_s = 0.0;
  double vertical_rate_mps = 0.0;
};

// Standard deviations q of the white acceleration noise, Q = q^2 I (eqs. 19, 21).
struct ProcessNoise {
  ProcessNoise() = default;
  ProcessNoise(double horizontal, double vertical)
      : horizontal_mps2(horizontal), vertical_mps2(vertical) {}
  double horizontal_mps2 = 5.0;  // both horizontal axes (paper, horizontal scenarios)
  double vertical_mps2 = 1.0;    // paper, vertical scenarios
  // Per-axis overrides of horizontal_mps2 for east (x) and north (y): y = 0
  // states the paper's vertical-plane model (eq. 21) exactly.
  std::optional<double> x_mps2, y_mps2;
  double x() const { return x_mps2.value_or(horizontal_mps2); }
  double y() const { return y_mps2.value_or(horizontal_mps2); }
  // Every axis scaled by `s` (the overrides too).
  ProcessNoise Scaled(double s) const {
    ProcessNoise out(horizontal_mps2 * s, vertical_mps2 * s);
    if (x_mps2) out.x_mps2 = *x_mps2 * s;
    if (y_mps2) out.y_mps2 = *y_mps2 * s;
    return out;
  }
};

// A Gaussian over the kinematic state.
struct Gaussian {
  Vector5d mean = Vector5d::Zero();
  Matrix5d covariance = Matrix5d::Zero();
};

// One component of an intruder's multiple-model filter density (eq. 8):
// mode probability mu^(i), state estimate and covariance conditioned on mode i.
struct FilterComponent {
  int mode = 0;
  double weight = 0.0;
  Gaussian state;
};

// One component of a predicted mixture at a given step.
struct PredictedComponent {
  double weight = 0.0;
  Gaussian state;
};

struct Ownship {
  Gaussian state;                  // estimate at the current time (step 0)
  std::vector<FlightMode> modes;   // the trellis states, M of them
  ProcessNoise noise;
  // Transition costs c(i, j), M x M row-major, in the request's cost unit
  // (eq. 15, 20, 22). Finite and non-negative.
  std::vector<double> transition_cost;
  // Allowed transitions, M x M row-major; empty = all allowed (paper Fig. 1
  // forbids left <-> right except via CV).
  std::vector<bool> allowed_transitions;
  int start_mode = 0;  // mode at step 0
  int end_mode = 0;    // mode required at step N
  // Current plan: the mode at steps 1..N (size N).
  std::vector<int> plan;
};

struct Intruder {
  std::string id;
  std::vector<FlightMode> modes;
  // Mode transition probabilities pi_ij (eq. 6), M x M row-major, rows sum to 1.
  std::vector<double> transition_probabilities;
  ProcessNoise noise;
  // The MM filter density at the current time (eq. 8); used when `predicted`
  // is empty. The mode of each component indexes `modes`.
  std::vector<FilterComponent> filter;
  // Alternative for ground stations that run their own predictor: the
  // predicted mixture at steps 1..N (size N). When non-empty, `filter`,
  // `modes` and `transition_probabilities` are not used.
  std::vector<std::vector<PredictedComponent>> predicted;
};

// The protected zone's shape in the Lambda-scaled frame, Lambda = diag(1/l_xy,
// 1/l_xy, 1/l_z): the paper's ellipsoid ||Lambda rho|| <= 1 (eq. 1), or a
// DO-365-style cylinder |rho_xy| <= l_xy and |rho_z| <= l_z (a disc of radius
// l_xy times a slab of half-height l_z; it contains the ellipsoid and lies in
// the ball of radius sqrt(2) of the scaled frame).
enum class ZoneShape { kEllipsoid, kCylinder };

// The protected zone: radii l_xy (horizontal) and l_z (vertical) and a shape.
struct ProtectedZone {
  double horizontal_m = 5000.0;
  double vertical_m = 1000.0;
  ZoneShape shape = ZoneShape::kEllipsoid;
};

// The radius of the ball around the origin of the Lambda-scaled frame that
// holds the zone: 1 for the ellipsoid, sqrt(2) for the cylinder. Screens that
// bound the distance to the zone use it (a cylinder screened against its
// circumscribed ball stays rigorous).
inline double ZoneOuterRadius(ZoneShape shape) {
  return shape == ZoneShape::kCylinder ? 1.4142135623730951 : 1.0;
}

struct Encounter {
  Ownship ownship;
  std::vector<Intruder> intruders;
  ProtectedZone zone;
  double step_s = 5.0;    // sampling interval T
  int horizon_steps = 10; // look-ahead N
  // Next waypoint (ENU position, m), for "recalculate guidance" (Table III).
  std::optional<Vector3d> next_waypoint;
};

}  // namespace cdr

#endif  // CDR_CORE_MODEL_ENCOUNTER_H_
