// Monte Carlo samples of an intruder's predicted position at steps 1..N, the
// intruder half of Table I. Two exact-in-distribution samplers:
//  * SampleTrajectories: R trajectories of the MJLS (eqs. 4, 6) from the
//    filter density (eq. 8); the sample at step n is a draw from the step-n
//    mixture of eqs. 10-12 without expanding its M^n components.
//  * SampleMixtures: Table I's draw (component by weight, then Gaussian) from
//    given per-step mixtures (an expansion, or a ground station's prediction).
// Draws come from StandardDraws keyed by (seed, intruder index, n, r).
#ifndef CDR_CORE_PREDICTION_INTRUDER_SAMPLES_H_
#define CDR_CORE_PREDICTION_INTRUDER_SAMPLES_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/interrupt.h"
#include "core/model/encounter.h"
#include "core/prediction/mixture_prediction.h"
#include "core/random/standard_draws.h"

namespace cdr {

// Positions (ENU, m) of R samples at steps 1..N, element [(n - 1) * R + r].
struct SampleCloud {
  int samples = 0;
  int steps = 0;
  std::vector<double> x, y, z;
  std::size_t Index(int n, int r) const {
    return static_cast<std::size_t>(n - 1) * samples + r;
  }
  Vector3d At(int n, int r) const {
    const std::size_t i = Index(n, r);
    return Vector3d(x[i], y[i], z[i]);
  }
};

// Every sampler polls `stop` (every 1024 samples, or every step) and returns
// its status (kCancelled / kDeadlineExceeded) once it fires.

// REQUIRES: draws.steps >= horizon; the intruder is valid (core/validation).
absl::StatusOr<SampleCloud> SampleTrajectories(const Intruder& intruder, double step_s,
                                               int horizon, const StandardDraws& draws,
                                               const Interrupt& stop = {});

// The horizon is mixtures.size(). REQUIRES: draws.steps >= mixtures.size().
// When `stop` fires the remaining steps are left zero: check `stop` after.
SampleCloud SampleMixtures(const std::vector<PredictedMixture>& mixtures,
                           const StandardDraws& draws, const Interrupt& stop = {});

// SampleMixtures on Intruder::predicted when given, else SampleTrajectories.
absl::StatusOr<SampleCloud> SampleIntruder(const Intruder& intruder, double step_s,
                                           int horizon, const StandardDraws& draws,
                                           const Interrupt& stop = {});

}  // namespace cdr

#endif  // CDR_CORE_PREDICTION_INTRUDER_SAMPLES_H_
