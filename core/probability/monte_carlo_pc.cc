#include "core/probability/monte_carlo_pc.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "core/probability/pc_kernel.h"

namespace cdr {

OwnshipPosition OwnshipPositionOf(const Gaussian& state) {
  OwnshipPosition own;
  own.mean = PositionOf(state.mean);
  own.factor = LowerFactorPsd<3>(PositionCovarianceOf(state.covariance));
  return own;
}

absl::StatusOr<std::unique_ptr<MonteCarloPcEstimator>> MonteCarloPcEstimator::Create(
    const std::vector<SampleCloud>& clouds,
    const std::vector<std::shared_ptr<const StandardDraws>>& ownship_draws,
    const ProtectedZone& zone, int steps, const MonteCarloPcOptions& options) {
  if (clouds.size() != ownship_draws.size())
    return absl::InvalidArgumentError("one ownship draw set per intruder is needed");
  if (!(zone.horizontal_m > 0) || !(zone.vertical_m > 0))
    return absl::InvalidArgumentError("protected zone radii must be positive");
  std::unique_ptr<MonteCarloPcEstimator> e(new MonteCarloPcEstimator());
  e->num_intruders_ = static_cast<int>(clouds.size());
  e->steps_ = steps;
  e->samples_ = clouds.empty() ? 0 : clouds[0].samples;
  e->padded_ = (static_cast<std::size_t>(e->samples_) + 15) / 16 * 16;
  e->scale_ = Vector3d(1.0 / zone.horizontal_m, 1.0 / zone.horizontal_m, 1.0 / zone.vertical_m);
  e->threshold_ = options.threshold;
  e->threshold_hits_ = static_cast<int>(std::ceil(options.threshold * e->samples_));
  while (e->threshold_hits_ > 0 &&
         static_cast<double>(e->threshold_hits_ - 1) / e->samples_ >= options.threshold)
    --e->threshold_hits_;
  while (static_cast<double>(e->threshold_hits_) / std::max(e->samples_, 1) < options.threshold)
    ++e->threshold_hits_;
  const std::size_t total = e->padded_ * clouds.size() * steps;
  for (auto* v : {&e->bx_, &e->by_, &e->bz_, &e->u0_, &e->u1_, &e->u2_}) v->assign(total, 0.0f);
  // Padding samples sit far outside the unit ball with zero ownship noise.
  constexpr float kFar = 1e6f;

  for (int b = 0; b < e->num_intruders_; ++b) {
    const SampleCloud& cloud = clouds[b];
    const StandardDraws& draws = *ownship_draws[b];
    if (cloud.samples != e->samples_ || cloud.steps < steps || draws.samples != e->samples_ ||
        draws.steps < steps)
      return absl::InvalidArgumentError(absl::StrCat("intruder ", b, ": sample sizes differ"));
    for (int n = 1; n <= steps; ++n) {
      Block block;
      block.offset = (static_cast<std::size_t>(b) * steps + (n - 1)) * e->padded_;
      Vector3d sum = Vector3d::Zero();
      for (int r = 0; r < e->samples_; ++r) sum += cloud.At(n, r).cwiseProduct(e->scale_);
      block.reference = e->samples_ > 0 ? Vector3d(sum / e->samples_) : Vector3d::Zero();
      block.box_min = Vector3d::Constant(std::numeric_limits<double>::infinity());
      block.box_max = -block.box_min;
      block.max_normal_norm = 0.0;
      for (int r = 0; r < e->samples_; ++r) {
        const Vector3d p = cloud.At(n, r).cwiseProduct(e->scale_) - block.reference;
        const std::size_t i = block.offset + r;
        e->bx_[i] = static_cast<float>(p[0]);
        e->by_[i] = static_cast<float>(p[1]);
        e->bz_[i] = static_cast<float>(p[2]);
        const Vector3d pf(e->bx_[i], e->by_[i], e->bz_[i]);
        block.box_min = block.box_min.cwiseMin(pf);
        block.box_max = block.box_max.cwiseMax(pf);
        const std::size_t d = draws.Index(n, r);
        e->u0_[i] = draws.ownship_normal[0][d];
        e->u1_[i] = draws.ownship_normal[1][d];
        e->u2_[i] = draws.ownship_normal[2][d];
        const double norm = std::sqrt(double(e->u0_[i]) * e->u0_[i] +
                                      double(e->u1_[i]) * e->u1_[i] +
                                      double(e->u2_[i]) * e->u2_[i]);
        block.max_normal_norm = std::max(block.max_normal_norm, norm);
      }
      for (std::size_t r = e->samples_; r < e->padded_; ++r) {
        e->bx_[block.offset + r] = kFar;
        e->by_[block.offset + r] = kFar;
        e->bz_[block.offset + r] = kFar;
      }
      e->blocks_.push_back(block);
    }
  }
  return e;
}

int MonteCarloPcEstimator::CountHitsAt(int intruder, int step, const OwnshipPosition& own,
                                       int stop_at) const {
  const Block& block = BlockAt(intruder, step);
  const Vector3d c = own.mean.cwiseProduct(scale_) - block.reference;
  const Matrix3d l = scale_.asDiagonal() * own.factor;
  // No hit is possible when the ball of radius 1 + ||L||_F max||u|| around c
  // misses the samples' bounding box (||L u|| <= ||L||_F ||u||). The margin
  // covers float rounding in the kernel.
  const Vector3d gap = (block.box_min - c).cwiseMax(c - block.box_max).cwiseMax(0.0);
  const double reach = 1.0 + l.norm() * block.max_normal_norm + 1e-3;
  if (gap.squaredNorm() > reach * reach) return 0;

  PcKernelInput in{bx_.data() + block.offset, by_.data() + block.offset,
                   bz_.data() + block.offset, u0_.data() + block.offset,
                   u1_.data() + block.offset, u2_.data() + block.offset, padded_};
  PcKernelOwnship o{static_cast<float>(c[0]),  static_cast<float>(c[1]),
                    static_cast<float>(c[2]),  static_cast<float>(l(0, 0)),
                    static_cast<float>(l(1, 0)), static_cast<float>(l(1, 1)),
                    static_cast<float>(l(2, 0)), static_cast<float>(l(2, 1)),
                    static_cast<float>(l(2, 2))};
  return CountHits(in, o, stop_at);
}

PcResult MonteCarloPcEstimator::Evaluate(int intruder, int step, const OwnshipPosition& own,
                                         double stop_above_pc) const {
  PcResult result;
  if (samples_ == 0) return result;
  // Counting may stop at a count that both decides the conflict and exceeds
  // stop_above_pc; below it every count is exact.
  const double above = std::floor(std::min(stop_above_pc, 1.0) * samples_ + 1e-7) + 1;
  const int stop_at = std::max(threshold_hits_, static_cast<int>(above));
  const int hits = CountHitsAt(intruder, step, own, stop_at);
  result.pc = static_cast<double>(hits) / samples_;
  result.conflict = hits >= threshold_hits_;  // eq. 14: pc >= delta
  result.exact = hits < stop_at || stop_at > samples_;
  return result;
}

}  // namespace cdr
