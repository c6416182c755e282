#include "core/probability/exact_pc.h"

#include <algorithm>
#include <numeric>

#include "absl/strings/str_cat.h"

namespace cdr {

absl::StatusOr<std::unique_ptr<ExactPcEstimator>> ExactPcEstimator::Create(
    const std::vector<std::vector<PredictedMixture>>& mixtures, const ProtectedZone& zone,
    int steps, const ExactPcOptions& options) {
  if (!(zone.horizontal_m > 0) || !(zone.vertical_m > 0))
    return absl::InvalidArgumentError("protected zone radii must be positive");
  std::unique_ptr<ExactPcEstimator> e(new ExactPcEstimator());
  e->num_intruders_ = static_cast<int>(mixtures.size());
  e->steps_ = steps;
  e->options_ = options;
  e->scale_ = Vector3d(1.0 / zone.horizontal_m, 1.0 / zone.horizontal_m, 1.0 / zone.vertical_m);
  const Matrix3d lambda = e->scale_.asDiagonal();
  for (size_t b = 0; b < mixtures.size(); ++b) {
    if (static_cast<int>(mixtures[b].size()) < steps)
      return absl::InvalidArgumentError(absl::StrCat("intruder ", b, ": ", mixtures[b].size(),
                                                     " predicted steps, need ", steps));
    for (int n = 1; n <= steps; ++n) {
      const PredictedMixture& mix = mixtures[b][n - 1];
      std::vector<size_t> order(mix.components.size());
      std::iota(order.begin(), order.end(), size_t{0});
      std::stable_sort(order.begin(), order.end(), [&](size_t i, size_t j) {
        return mix.components[i].weight > mix.components[j].weight;
      });
      Block block{e->weight_.size(), 0, std::max(0.0, mix.discarded_weight)};
      for (size_t i : order) {
        const MixtureComponent& c = mix.components[i];
        if (!(c.weight >= 0.0))
          return absl::InvalidArgumentError(absl::StrCat("intruder ", b, ": negative weight"));
        if (c.weight == 0.0) continue;
        e->weight_.push_back(c.weight);
        e->mean_.push_back(PositionOf(c.state.mean).cwiseProduct(e->scale_));
        e->cov_.push_back(lambda * PositionCovarianceOf(c.state.covariance) * lambda);
      }
      block.end = e->weight_.size();
      e->blocks_.push_back(block);
    }
  }
  return e;
}

int ExactPcEstimator::components(int intruder, int step) const {
  const Block& block = BlockAt(intruder, step);
  return static_cast<int>(block.end - block.begin);
}

PcResult ExactPcEstimator::Evaluate(int intruder, int step, const OwnshipPosition& own,
                                    double stop_above_pc) const {
  const Block& block = BlockAt(intruder, step);
  const Vector3d own_mean = own.mean.cwiseProduct(scale_);
  const Matrix3d own_factor = scale_.asDiagonal() * own.factor;
  const Matrix3d own_cov = own_factor * own_factor.transpose();
  const double stop = std::max(options_.threshold, std::min(stop_above_pc, 1.0));
  double pc = 0.0, error = block.discarded_weight;
  PcResult result;
  for (std::size_t i = block.begin; i < block.end; ++i) {
    const Vector3d m = own_mean - mean_[i];
    const Matrix3d s = own_cov + cov_[i];  // eq. 13: P_A + P_B
    const double w = weight_[i];
    const double tail = UnitBallTailBound(m, s);
    if (tail <= options_.skip_below) {
      error += w * tail;
      continue;
    }
    const BallProbability p = UnitBallProbability(m, s, 3, options_.series);
    pc += w * p.probability;
    error += w * p.error_bound;
    if (pc >= stop && pc > stop_above_pc && i + 1 < block.end) {
      result.exact = false;  // the rest is unknown: up to its whole weight
      for (std::size_t k = i + 1; k < block.end; ++k) error += weight_[k];
      break;
    }
  }
  result.pc = std::min(pc, 1.0);
  result.error_bound = error;
  result.upper_bound = std::min(1.0, pc + error);
  result.conflict = pc + error >= options_.threshold;
  return result;
}

}  // namespace cdr
