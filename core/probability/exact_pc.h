// Certified PC: PC^(b)_n = sum_j w_j P(||Lambda (x_A,n - x_B,n^(j))|| <= 1) over
// the intruder's predicted mixture components j (eqs. 10-13: per component the
// difference is Gaussian with covariance P_A + P_B^(j)), computed as a rigorous
// bracket [lower, upper] that holds whatever the numerics (docs/design.md#exact-pc).
//
// Each (intruder, step) is prepared once per request: components scaled by
// Lambda, identical position distributions merged, a k-d tree over their means
// (component_tree.h). An evaluation refines a bracket of the whole sum, always
// the widest open piece first: a tree node is bounded as a whole by the
// half-space bound of its nearest point, a leaf's components are integrated
// one by one (gaussian_ball.h: a rigorous bracket per component), and
// integrated leaves are tightened further only when still needed. Far parts of
// the mixture therefore cost one bound per tree node, and work goes where the
// answer is decided.
//
// Conflict test (eq. 14/16): the upper bound reaches delta. The evaluation
// stops as soon as it is decided (lower >= delta, or upper < delta), so a plan
// called conflict-free is certainly below delta; a check whose bracket cannot
// be narrowed below delta is called a conflict. The decision never depends on
// how much of the value was asked for: a full value (stop_above_pc >= 1)
// continues the same refinement to the stated accuracy.
// Pruned mixture weight (MixturePredictionOptions, a component budget) is
// reported apart; the upper bound adds, per piece of it (PredictedMixture::
// pruned: a cylinder holding its means, a variance bound), the half-space
// bound of that piece at the ownship — the whole weight only where the
// prediction did not say where it is.
// A cylinder zone is served by exact_cylinder_pc.h (same contract).
#ifndef CDR_CORE_PROBABILITY_EXACT_PC_H_
#define CDR_CORE_PROBABILITY_EXACT_PC_H_

#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "core/prediction/mixture_prediction.h"
#include "core/probability/component_tree.h"
#include "core/probability/exact_cylinder_pc.h"
#include "core/probability/gaussian_ball.h"
#include "core/probability/pc_estimator.h"

namespace cdr {

struct ExactPcOptions {
  double threshold = 1e-3;  // delta of eq. 14, tested as upper bound >= delta
  // A full value (stop_above_pc >= kFullValue) is refined until upper - lower
  // <= max(value_rel_tolerance * pc, value_abs_tolerance * threshold): PCs to
  // 1 %, and PCs below a ten-thousandth of delta (1e-7 at the default delta;
  // no alert level or decision reads them) to that absolute width.
  double value_rel_tolerance = 1e-2;
  double value_abs_tolerance = 1e-4;  // a fraction of `threshold`
  // Values for ranking conflicts (kRankingValue, or below stop_above_pc):
  // upper - lower <= ranking_rel_tolerance * pc.
  double ranking_rel_tolerance = 1e-2;
  int leaf_size = 64;              // components per k-d tree leaf
  // Per-component integration, first pass: each component to 1e-4 of its
  // value; a leaf that still decides the answer is integrated again at
  // 1e-3 of that, twice at most.
  BallBracketOptions component{.abs_tolerance = 1e-15, .rel_tolerance = 1e-4};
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
  // pc, error_bound, upper_bound and pruned_weight are always set; conflict is
  // upper bound >= delta. With stop_above_pc >= 1 the value meets the stated
  // accuracy (exact = true). Otherwise the evaluation stops once the decision
  // is made and, for a conflict, once the lower bound exceeds stop_above_pc;
  // then exact = false and pc is the lower bound.
  using PcEstimator::Evaluate;
  PcResult Evaluate(int intruder, int step, const OwnshipPosition& own,
                    double stop_above_pc) const override;
  // Merged components kept at a step, for diagnostics and tests.
  int components(int intruder, int step) const;

 private:
  ExactPcEstimator() = default;
  struct Block {  // one (intruder, step)
    ComponentTree tree;
    double pruned_weight;
    std::vector<PrunedPiece> pruned;  // where it can be; empty: anywhere
  };
  // An upper bound of the pruned weight's PC at the ownship's (scaled) mean
  // with the given variance bound: the half-space bound of each piece's
  // cylinder, or the whole weight when nothing says where it is.
  double PrunedBound(const Block& block, const Vector3d& own_scaled,
                     double own_max_variance) const;
  const Block& BlockAt(int intruder, int step) const {
    return blocks_[static_cast<std::size_t>(intruder) * steps_ + (step - 1)];
  }
  int num_intruders_ = 0, steps_ = 0;
  // The cylinder zone's estimator (exact_cylinder_pc.h); null for the
  // ellipsoid, which the members here serve.
  std::shared_ptr<const ExactCylinderPc> cylinder_;
  Vector3d scale_;
  ExactPcOptions options_;
  std::vector<Block> blocks_;
};

}  // namespace cdr

#endif  // CDR_CORE_PROBABILITY_EXACT_PC_H_
