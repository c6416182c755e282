// The interacting multiple model (IMM) filter of one intruder: its flight modes
// (eqs. 4, 19, 21) with Markov switching (eq. 6), run on noisy position
// measurements z_k = (x, y, z) + v_k, v_k ~ N(0, R) (eq. 5 with H selecting the
// position). Its output is the mixture estimate of eq. 8 — per mode the
// mode-conditioned mean and covariance and the mode probability mu_k|k — in
// the form the engine takes (Intruder::filter).
//
// One cycle (Bar-Shalom, Li & Kirubarajan, "Estimation with Applications to
// Tracking and Navigation", §11.6.6): Predict() mixes the mode-conditioned
// estimates with the mixing probabilities mu_i|j = pi_ij mu_i / c_j and runs
// each mode's Kalman prediction from its mixed estimate; Update(z) runs each
// mode's Kalman update and reweights mu_j by its measurement likelihood.
// With one mode and pi = [1] it is exactly the Kalman filter of that mode.
#ifndef CDR_CORE_TRACKING_IMM_FILTER_H_
#define CDR_CORE_TRACKING_IMM_FILTER_H_

#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/common/linalg.h"
#include "core/model/encounter.h"
#include "core/motion/mode_dynamics.h"

namespace cdr::tracking {

// The filter's motion model: the intruder's modes, pi and q, and T.
struct ImmModel {
  std::vector<FlightMode> modes;
  std::vector<double> transition_probabilities;  // pi_ij, M x M row-major, rows sum to 1
  ProcessNoise noise;
  double step_s = 5.0;
  // Position measurement noise R = diag(sd_xy^2, sd_xy^2, sd_z^2), metres.
  // Positive (a zero sd with a zero state variance would make S singular).
  double measurement_sd_xy_m = 50.0;
  double measurement_sd_z_m = 30.0;
};

class ImmFilter {
 public:
  // A filter whose estimate at the current time is `initial`: one component
  // per mode, in any order, weights summing to 1 (e.g. the scenario's prior,
  // or the engine's Intruder::filter). Modes without a component start with
  // probability 0 and the mean/covariance of the heaviest component.
  // Errors: kInvalidArgument for an empty mode set, a pi that is not M x M
  // with rows summing to 1, a non-positive measurement sd or step, a
  // component with an unknown mode or a negative weight, weights not summing to 1.
  static absl::StatusOr<ImmFilter> Create(const ImmModel& model,
                                          const std::vector<FilterComponent>& initial);

  // Advances the estimate by one step T (IMM mixing + mode-matched Kalman
  // prediction). The mode probabilities become the predicted c_j = sum_i pi_ij mu_i.
  void Predict();

  // Incorporates one position measurement (ENU, m) taken at the current time.
  void Update(const Vector3d& measurement);

  // The mixture estimate (eq. 8): component j = mode j, weight mu_j,
  // mode-conditioned mean and covariance. Weights sum to 1.
  std::vector<FilterComponent> Estimate() const;

  // The moment-matched single Gaussian of the mixture (for consistency checks).
  Gaussian Combined() const;

  const std::vector<double>& mode_probabilities() const { return mu_; }

 private:
  ImmFilter() = default;
  std::vector<ModeDynamics> dynamics_;
  std::vector<double> pi_;  // M x M
  Matrix3d measurement_covariance_ = Matrix3d::Identity();
  std::vector<double> mu_;
  std::vector<Gaussian> states_;
};

}  // namespace cdr::tracking

#endif  // CDR_CORE_TRACKING_IMM_FILTER_H_
