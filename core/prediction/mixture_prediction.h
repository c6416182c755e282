// Exact multiple-model (MJLS) prediction of an intruder as a Gaussian mixture
// per step (eqs. 10-12): every mode sequence i_{k:k+n} is one component with
// weight mu^(i_k) pi_{i_k i_{k+1}} ... and the Kalman-predicted mean and
// covariance along that sequence. The component count grows as M^n; pruning
// bounds it and reports the weight it discarded.
#ifndef CDR_CORE_PREDICTION_MIXTURE_PREDICTION_H_
#define CDR_CORE_PREDICTION_MIXTURE_PREDICTION_H_

#include <cstddef>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/interrupt.h"
#include "core/model/encounter.h"
#include "core/motion/reach.h"

namespace cdr {

struct MixtureComponent {
  int mode = 0;  // the mode the component is in at this step
  double weight = 0.0;
  Gaussian state;
};

// Where pruned weight can be at one step: components of total `weight`
// (dropped at this step or earlier, with all their descendants) whose position
// means lie in `reach`'s cylinder and whose scaled position variance is at
// most its `variance` (reach.h).
struct PrunedPiece {
  double weight = 0.0;
  StepReach reach;
};

// The predicted density of one step: components, plus the total weight that
// pruning removed up to this step (0 for the exact expansion). The weights of
// `components` sum to 1 - discarded_weight. With
// MixturePredictionOptions::pruned_scale set, `pruned` holds at most
// kMaxPrunedPieces pieces whose weights sum to discarded_weight (empty when
// some pruned component's reach has no bound).
struct PredictedMixture {
  std::vector<MixtureComponent> components;
  double discarded_weight = 0.0;
  std::vector<PrunedPiece> pruned;
};

inline constexpr int kMaxPrunedPieces = 64;

struct MixturePredictionOptions {
  // Components with weight below this are dropped at each step (0 = exact).
  double min_weight = 0.0;
  // At most this many components are kept per step, the heaviest (ties: the
  // earlier in expansion order). Exact expansion of 3 modes over N = 10 has
  // 3^11 components at the last step; keep the default for N <= 10.
  std::size_t max_components = 1 << 20;
  // Merge components that are in the same mode with bit-identical mean and
  // covariance (weights added, the first kept): an exact rewrite of the same
  // mixture. Mode sequences often meet: the paper's vertical modes only add
  // T v to z, so 3^11 sequences are 15 distinct Gaussians at N = 10; identical
  // filter components (an intruder given as one `state`) meet after one step.
  bool merge_identical = false;
  // The Lambda scale (ZoneScale) in which to record where pruned weight can
  // be (PredictedMixture::pruned); zero: not recorded.
  Vector3d pruned_scale = Vector3d::Zero();
};

// Predicted mixtures for steps 1..horizon (element n-1 is step n) of an
// intruder given by its filter density (eq. 8). An intruder given directly as
// per-step mixtures (Intruder::predicted) is returned as given.
// Errors: kInvalidArgument for a malformed intruder (no modes, bad matrix
// size, a mode index out of range, fewer predicted steps than the horizon);
// kCancelled / kDeadlineExceeded once `stop` fires (polled every step).
absl::StatusOr<std::vector<PredictedMixture>> PredictMixture(
    const Intruder& intruder, double step_s, int horizon,
    const MixturePredictionOptions& options = {}, const Interrupt& stop = {});

}  // namespace cdr

#endif  // CDR_CORE_PREDICTION_MIXTURE_PREDICTION_H_
