// Exact PC (docs/design.md#exact-pc): PC^(b)_n = sum_j w_j P(||Lambda (x_A,n - x_B,n^(j))|| <= 1)
// over the intruder's predicted mixture components j (eqs. 10-13: per component
// the difference is Gaussian with covariance P_A + P_B^(j)), each term by
// Ruben's series (gaussian_ball.h) with a rigorous error bound. The reported
// bound adds, honestly:
//   - the mixture weight pruning discarded (PredictedMixture::discarded_weight:
//     those components could lie anywhere, so each contributes at most its weight);
//   - for each component skipped because it is far away, w_j times the
//     half-space bound Phi((1 - ||m||) / sigma_u) of UnitBallTailBound;
//   - for each computed component, w_j times its series remainder bound.
// So the true PC lies in [pc - rounding, pc + error_bound], and the conflict
// test is pc + error_bound >= delta: "no conflict" holds whatever the numerics.
// Cost per Evaluate: one 3x3 covariance sum and a tail bound per component, and
// a series (tens of terms for the paper's covariances; more for thin or
// strongly anisotropic ones) for each component within reach. Measured on the
// paper scenarios (~18k components at step 10): 1.6-24 ms per full check, about
// 10^4 times Monte Carlo's — a verification option, not the service default.
#ifndef CDR_CORE_PROBABILITY_EXACT_PC_H_
#define CDR_CORE_PROBABILITY_EXACT_PC_H_

#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "core/prediction/mixture_prediction.h"
#include "core/probability/gaussian_ball.h"
#include "core/probability/pc_estimator.h"

namespace cdr {

struct ExactPcOptions {
  double threshold = 1e-3;  // delta of eq. 14, tested as pc + error_bound >= delta
  // A component whose half-space bound is at most this is not computed; w_j
  // times the bound goes to the error bound (so at most this much in total).
  double skip_below = 1e-9;
  GaussianBallOptions series;  // per-component series tolerance and caps
};

class ExactPcEstimator final : public PcEstimator {
 public:
  // `mixtures[b][n - 1]` is intruder b's predicted mixture at step n (from
  // PredictMixture), covering at least `steps` steps.
  // Errors: kInvalidArgument for a non-positive zone, too few steps, or a
  // negative weight.
  static absl::StatusOr<std::unique_ptr<ExactPcEstimator>> Create(
      const std::vector<std::vector<PredictedMixture>>& mixtures, const ProtectedZone& zone,
      int steps, const ExactPcOptions& options);

  int num_intruders() const override { return num_intruders_; }
  int num_steps() const override { return steps_; }
  // pc, error_bound and upper_bound = pc + error_bound are always set. With
  // stop_above_pc < 1 the sum may stop (exact = false) once pc alone reaches
  // both delta and stop_above_pc; pc is then a lower bound.
  using PcEstimator::Evaluate;
  PcResult Evaluate(int intruder, int step, const OwnshipPosition& own,
                    double stop_above_pc) const override;
  // Components kept at a step (after pruning), for diagnostics.
  int components(int intruder, int step) const;

 private:
  ExactPcEstimator() = default;
  struct Block {  // one (intruder, step): components [begin, end), heaviest first
    std::size_t begin, end;
    double discarded_weight;
  };
  const Block& BlockAt(int intruder, int step) const {
    return blocks_[static_cast<std::size_t>(intruder) * steps_ + (step - 1)];
  }
  int num_intruders_ = 0, steps_ = 0;
  Vector3d scale_;
  ExactPcOptions options_;
  std::vector<Block> blocks_;
  // Components, Lambda-scaled: position mean and covariance, weight.
  std::vector<Vector3d> mean_;
  std::vector<Matrix3d> cov_;
  std::vector<double> weight_;
};

}  // namespace cdr

#endif  // CDR_CORE_PROBABILITY_EXACT_PC_H_
