// The true motion of the closed loop (docs/design.md#closed-loop): aircraft states propagated by
// the engine's own mode dynamics (core/motion, eqs. 4, 19, 21), Markov mode
// sampling (eqs. 6-7) and the separation metric of the protected zone (eq. 1).
#ifndef CDR_CORE_SIMULATION_TRUTH_H_
#define CDR_CORE_SIMULATION_TRUTH_H_

#include <vector>

#include "core/common/linalg.h"
#include "core/model/encounter.h"
#include "core/motion/mode_dynamics.h"

namespace cdr::simulation {

// One aircraft's true dynamics over a step T split into S sub-steps. The white
// acceleration draw w of a step is held over the step (piecewise-constant
// acceleration, the model behind eqs. 19/21's G), so the state at sub-step j is
// x(jT/S) = F(jT/S) x + u(jT/S) + G(jT/S) w, and at j = S exactly eq. 4's
// x_k = F x_{k-1} + u + G w_k: the truth at step boundaries follows the model
// the engine predicts with; the sub-steps only refine the true minimum.
class TruthDynamics {
 public:
  // REQUIRES: step_s > 0, substeps >= 1.
  TruthDynamics(const std::vector<FlightMode>& modes, double step_s, const ProcessNoise& noise,
                int substeps);

  int substeps() const { return substeps_; }
  int num_modes() const { return static_cast<int>(modes_.size()); }

  // The state at sub-step j (1..S) of a step flown in `mode` from `state`, with
  // the step's standard-normal acceleration draw `w` (east, north, up).
  Vector5d At(const Vector5d& state, int mode, int j, const Vector3d& w) const;

  // The state after the whole step (j = S).
  Vector5d Step(const Vector5d& state, int mode, const Vector3d& w) const {
    return At(state, mode, substeps_, w);
  }

  // Vertical rate of `mode` (m/s): the z velocity, which is not a state (eq. 21).
  double VerticalRate(int mode) const { return modes_[mode].vertical_rate_mps; }

 private:
  std::vector<FlightMode> modes_;
  int substeps_;
  std::vector<ModeDynamics> sub_;  // [mode * S + (j - 1)]
};

// The category that u in [0, 1) falls into under `probabilities` (need not be
// normalised): the first i with u * total < p_0 + ... + p_i. A zero-probability
// category is never chosen. Drives eq. 7 (initial mode) and eq. 6 (switches).
// REQUIRES: non-empty, non-negative, positive total.
int SampleCategory(const std::vector<double>& probabilities, double u);

// Row i of a row-major M x M matrix.
std::vector<double> Row(const std::vector<double>& matrix, int m, int i);

// The zone's gauge of rho = a - b: ||Lambda rho|| for the ellipsoid (eq. 1),
// max(|rho_xy| / l_xy, |rho_z| / l_z) for the cylinder; <= 1 is inside the
// protected zone (a loss of separation).
double ScaledSeparation(const Vector3d& a, const Vector3d& b, const ProtectedZone& zone);

// True when that gauge is increasing, with the velocities (vx, vy) of the
// states and the modes' vertical rates: rho' Lambda^2 rho_dot > 0 for the
// ellipsoid; for the cylinder the rate of its larger part (horizontal or
// vertical; on a tie the faster-growing one).
bool SeparationOpening(const Vector5d& a, double a_vertical_rate_mps, const Vector5d& b,
                       double b_vertical_rate_mps, const ProtectedZone& zone);

}  // namespace cdr::simulation

#endif  // CDR_CORE_SIMULATION_TRUTH_H_
