// Discrete-time dynamics of one flight mode over one sample interval T:
//   x_k = F x_{k-1} + u + G w_k,  w_k ~ N(0, I_3)   (eqs. 4, 19, 21)
// F: the constant-turn matrix of eq. 19 on (x, vx, y, vy), identity on z;
// u: z advances by T * v (eq. 21); G: the white-noise-acceleration gain of
// eqs. 19/21 scaled by q (so Q = G G' is G q^2 I G' in the paper's notation).
#ifndef CDR_CORE_MOTION_MODE_DYNAMICS_H_
#define CDR_CORE_MOTION_MODE_DYNAMICS_H_

#include <vector>

#include "core/common/linalg.h"
#include "core/model/encounter.h"

namespace cdr {

struct ModeDynamics {
  Matrix5d transition = Matrix5d::Identity();  // F
  Vector5d input = Vector5d::Zero();           // u
  NoiseGain noise_gain = NoiseGain::Zero();    // G scaled by q (per axis)
  Matrix5d process_covariance = Matrix5d::Zero();  // Q = G G'
};

// Dynamics of `mode` over `step_s` seconds. Takes CT's omega -> 0 limit
// smoothly (series expansion, no division by zero): a turn rate of 0 gives
// exactly the constant-velocity model.
ModeDynamics DiscretizeMode(const FlightMode& mode, double step_s,
                            const ProcessNoise& noise);

// DiscretizeMode for each mode of a set, in order.
std::vector<ModeDynamics> DiscretizeModes(const std::vector<FlightMode>& modes,
                                          double step_s, const ProcessNoise& noise);

// Kalman prediction of a Gaussian through one step: (F m + u, F P F' + Q),
// the covariance symmetrised.
Gaussian Propagate(const Gaussian& g, const ModeDynamics& dynamics);

}  // namespace cdr

#endif  // CDR_CORE_MOTION_MODE_DYNAMICS_H_
