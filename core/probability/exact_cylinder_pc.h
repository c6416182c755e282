// The certified PC of exact_pc.h for the cylinder zone (encounter.h): PC^(b)_n
// = sum_j w_j P(|rho_xy| <= 1, |rho_z| <= 1) over the predicted components in
// the Lambda-scaled frame, as a rigorous bracket. Same preparation (a k-d tree
// per (intruder, step), ComponentTree), same refinement order (the widest open
// piece first), same decision and accuracy rules as ExactPcEstimator; what
// differs is the geometry:
//  * a tree node is bounded as a whole by the disc's half-plane and the slab's
//    bounds at its nearest point: the components' means lie at least the box's
//    horizontal distance D_h and vertical distance D_z away, so each
//    component's PC is at most Phi(-(max(D_h, D_z) - 1) / sigma), sigma^2 the
//    largest variance below plus the ownship's;
//  * a leaf's components are integrated one by one (gaussian_cylinder.h);
//  * the pruned weight's pieces are bounded the same way from their reach.
// There are no whole-node brackets (exact_pc.cc's Taylor, moment and
// log-concave ones are made for the ball): a node near the ownship is split
// down to its leaves. Internal to core/probability: ExactPcEstimator
// dispatches to it for a cylinder zone.
#ifndef CDR_CORE_PROBABILITY_EXACT_CYLINDER_PC_H_
#define CDR_CORE_PROBABILITY_EXACT_CYLINDER_PC_H_

#include <vector>

#include "core/prediction/mixture_prediction.h"
#include "core/probability/component_tree.h"
#include "core/probability/pc_estimator.h"

namespace cdr {

struct ExactPcOptions;

class ExactCylinderPc {
 public:
  // `mixtures` and `steps` as ExactPcEstimator::Create's, already checked;
  // `scale` the diagonal of Lambda.
  ExactCylinderPc(const std::vector<std::vector<PredictedMixture>>& mixtures,
                  const Vector3d& scale, int steps, const ExactPcOptions& options);

  // ExactPcEstimator::Evaluate's contract, for the cylinder.
  PcResult Evaluate(int intruder, int step, const OwnshipPosition& own, double stop_above_pc,
                    const ExactPcOptions& options) const;
  int components(int intruder, int step) const {
    return static_cast<int>(BlockAt(intruder, step).tree.size());
  }

 private:
  struct Block {
    ComponentTree tree;
    double pruned_weight;
    std::vector<PrunedPiece> pruned;
  };
  const Block& BlockAt(int intruder, int step) const {
    return blocks_[static_cast<std::size_t>(intruder) * steps_ + (step - 1)];
  }
  double PrunedBound(const Block& block, const Vector3d& own_scaled, double own_max_variance) const;

  int steps_ = 0;
  Vector3d scale_;
  std::vector<Block> blocks_;
};

}  // namespace cdr

#endif  // CDR_CORE_PROBABILITY_EXACT_CYLINDER_PC_H_
