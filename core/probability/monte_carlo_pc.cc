#include "core/probability/monte_carlo_pc.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "core/probability/binomial_bound.h"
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
    const ProtectedZone& zone, int steps, const MonteCarloPcOptions& options,
    const Interrupt& stop) {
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
  e->cylinder_ = zone.shape == ZoneShape::kCylinder;
  e->threshold_ = options.threshold;
  e->threshold_hits_ = static_cast<int>(std::ceil(options.threshold * e->samples_));
  while (e->threshold_hits_ > 0 &&
         static_cast<double>(e->threshold_hits_ - 1) / e->samples_ >= options.threshold)
    --e->threshold_hits_;
  while (static_cast<double>(e->threshold_hits_) / std::max(e->samples_, 1) < options.threshold)
    ++e->threshold_hits_;
  if (options.confidence_level != 0.0) {
    if (!(options.confidence_level > 0.0 && options.confidence_level < 1.0))
      return absl::InvalidArgumentError("confidence level must be in (0, 1)");
    e->confidence_level_ = options.confidence_level;
    e->threshold_hits_ =
        ConfidenceThresholdHits(e->samples_, options.threshold, options.confidence_level);
  }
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
      if (absl::Status s = stop.Check("Monte Carlo PC set-up"); !s.ok()) return s;
      Block block;
      block.offset = (static_cast<std::size_t>(b) * steps + (n - 1)) * e->padded_;
      Vector3d sum = Vector3d::Zero();
      for (int r = 0; r < e->samples_; ++r) sum += cloud.At(n, r).cwiseProduct(e->scale_);
      block.reference = e->samples_ > 0 ? Vector3d(sum / e->samples_) : Vector3d::Zero();
      block.box_min = Vector3d::Constant(std::numeric_limits<double>::infinity());
      block.box_max = -block.box_min;
      block.max_normal_norm = 0.0;
      // Scaled samples with their ownship normals, sorted along the widest axis.
      struct Sample {
        Vector3d p;
        float u[3];
      };
      std::vector<Sample> samples(e->samples_);
      Vector3d lo = Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
      for (int r = 0; r < e->samples_; ++r) {
        samples[r].p = cloud.At(n, r).cwiseProduct(e->scale_) - block.reference;
        const std::size_t d = draws.Index(n, r);
        for (int k = 0; k < 3; ++k) samples[r].u[k] = draws.ownship_normal[k][d];
        lo = lo.cwiseMin(samples[r].p);
        hi = hi.cwiseMax(samples[r].p);
      }
      int axis = 0;
      if (e->samples_ > 0) (hi - lo).maxCoeff(&axis);
      block.axis = axis;
      block.bin_origin = e->samples_ > 0 ? lo[axis] : 0.0;
      block.bin_width = std::max((e->samples_ > 0 ? hi[axis] - lo[axis] : 0.0) / kBins, 1e-12);
      // Counting sort into slabs (stable: within a slab, sample order is kept).
      std::vector<int> bin_of(e->samples_);
      block.bin_start.fill(0);
      for (int r = 0; r < e->samples_; ++r) {
        // Clamped before the cast: a non-finite offset (a request whose
        // predicted positions overflow) lands in an end slab instead of being
        // undefined behaviour; NaN compares false and goes to slab 0.
        const double x = (samples[r].p[axis] - block.bin_origin) / block.bin_width;
        const int k = x >= 0.0 ? (x < kBins ? static_cast<int>(x) : kBins - 1) : 0;
        bin_of[r] = k;
        ++block.bin_start[k + 1];
      }
      for (int k = 0; k < kBins; ++k) block.bin_start[k + 1] += block.bin_start[k];
      std::array<int, kBins> next;
      std::copy(block.bin_start.begin(), block.bin_start.end() - 1, next.begin());
      std::vector<Sample> sorted(e->samples_);
      for (int r = 0; r < e->samples_; ++r) sorted[next[bin_of[r]]++] = samples[r];
      samples = std::move(sorted);
      for (double& m : block.max_abs_normal) m = 0.0;
      for (int r = 0; r < e->samples_; ++r) {
        const std::size_t i = block.offset + r;
        e->bx_[i] = static_cast<float>(samples[r].p[0]);
        e->by_[i] = static_cast<float>(samples[r].p[1]);
        e->bz_[i] = static_cast<float>(samples[r].p[2]);
        const Vector3d pf(e->bx_[i], e->by_[i], e->bz_[i]);
        block.box_min = block.box_min.cwiseMin(pf);
        block.box_max = block.box_max.cwiseMax(pf);
        e->u0_[i] = samples[r].u[0];
        e->u1_[i] = samples[r].u[1];
        e->u2_[i] = samples[r].u[2];
        const double norm = std::sqrt(double(e->u0_[i]) * e->u0_[i] +
                                      double(e->u1_[i]) * e->u1_[i] +
                                      double(e->u2_[i]) * e->u2_[i]);
        block.max_normal_norm = std::max(block.max_normal_norm, norm);
        for (int k = 0; k < 3; ++k)
          block.max_abs_normal[k] = std::max(block.max_abs_normal[k], std::abs(double(samples[r].u[k])));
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
  // Scaled ownship mean (relative to the block's reference) and factor,
  // written out: this runs once per PC check.
  const double c0 = own.mean[0] * scale_[0] - block.reference[0];
  const double c1 = own.mean[1] * scale_[1] - block.reference[1];
  const double c2 = own.mean[2] * scale_[2] - block.reference[2];
  const Matrix3d& f = own.factor;
  const double l00 = scale_[0] * f(0, 0);
  const double l10 = scale_[1] * f(1, 0), l11 = scale_[1] * f(1, 1);
  const double l20 = scale_[2] * f(2, 0), l21 = scale_[2] * f(2, 1), l22 = scale_[2] * f(2, 2);
  // No hit is possible when the ball of radius 1 + ||L||_F max||u|| around c
  // misses the samples' bounding box (||L u|| <= ||L||_F ||u||); for the
  // cylinder, when the disc of that radius misses the box's horizontal
  // extent or the slab its vertical one. The margin covers float rounding in
  // the kernel.
  const double norm_l = std::sqrt(l00 * l00 + l10 * l10 + l11 * l11 + l20 * l20 + l21 * l21 + l22 * l22);
  const double reach = 1.0 + norm_l * block.max_normal_norm + 1e-3;
  const double g0 = std::max({block.box_min[0] - c0, c0 - block.box_max[0], 0.0});
  const double g1 = std::max({block.box_min[1] - c1, c1 - block.box_max[1], 0.0});
  const double g2 = std::max({block.box_min[2] - c2, c2 - block.box_max[2], 0.0});
  if (cylinder_ ? g0 * g0 + g1 * g1 > reach * reach || g2 > reach
                : g0 * g0 + g1 * g1 + g2 * g2 > reach * reach)
    return 0;

  // Only the slab |c_a - b_a| <= 1 + sum_k |L_ak| max|u_k| along the
  // grouping axis a can hit (both shapes lie in |rho_a| <= 1): a run of whole bins, widened to 16-sample
  // groups (the extra samples are counted exactly).
  const int a = block.axis;
  const double ca = a == 0 ? c0 : a == 1 ? c1 : c2;
  const double* mu = block.max_abs_normal;
  const double slab = 1.0 + 1e-3 +
                      (a == 0   ? std::abs(l00) * mu[0]
                       : a == 1 ? std::abs(l10) * mu[0] + std::abs(l11) * mu[1]
                                : std::abs(l20) * mu[0] + std::abs(l21) * mu[1] + std::abs(l22) * mu[2]);
  const auto bin_at = [&](double v) {  // clamped before the cast; NaN -> slab 0
    const double x = std::floor((v - block.bin_origin) / block.bin_width);
    return x >= 0.0 ? (x < kBins - 1 ? static_cast<int>(x) : kBins - 1) : 0;
  };
  const std::size_t begin = static_cast<std::size_t>(block.bin_start[bin_at(ca - slab)]) / 16 * 16;
  const std::size_t end = std::min(
      padded_, (static_cast<std::size_t>(block.bin_start[bin_at(ca + slab) + 1]) + 15) / 16 * 16);
  if (begin >= end) return 0;
  const std::size_t at = block.offset + begin;
  PcKernelInput in{bx_.data() + at, by_.data() + at, bz_.data() + at,
                   u0_.data() + at, u1_.data() + at, u2_.data() + at, end - begin};
  const PcKernelOwnship o{static_cast<float>(c0),  static_cast<float>(c1),
                          static_cast<float>(c2),  static_cast<float>(l00),
                          static_cast<float>(l10), static_cast<float>(l11),
                          static_cast<float>(l20), static_cast<float>(l21),
                          static_cast<float>(l22)};
  return cylinder_ ? CountHitsCylinder(in, o, stop_at) : CountHits(in, o, stop_at);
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
  result.conflict = hits >= threshold_hits_;  // eq. 14 (or its confidence bound) >= delta
  result.exact = hits < stop_at || stop_at > samples_;
  return result;
}

double MonteCarloPcEstimator::UpperBound(const PcResult& result) const {
  if (confidence_level_ == 0.0 || samples_ == 0) return -1.0;
  if (!result.exact) return 1.0;
  const int hits = static_cast<int>(std::lround(result.pc * samples_));
  return ClopperPearsonUpper(hits, samples_, confidence_level_);
}

}  // namespace cdr
