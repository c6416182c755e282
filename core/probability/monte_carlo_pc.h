// Monte Carlo PC (Table I), exact in distribution: R intruder position samples
// per step (prediction/intruder_samples.h) against the ownship Gaussian drawn
// from fixed standard normals keyed by (intruder, step, sample). The estimate
// is hits / R; conflict when it reaches the threshold delta (eq. 14). A hit is
// a difference inside the zone's shape (the ellipsoid or the cylinder,
// encounter.h) in the Lambda-scaled frame.
// Cost per Evaluate: one pass over the samples that can hit — the samples of an
// (intruder, step) are grouped in slabs along their widest axis, so the pass
// covers only the slabs within reach of the ownship — or O(1) when a
// bounding-box test proves no sample can hit. The count is the same either way.
#ifndef CDR_CORE_PROBABILITY_MONTE_CARLO_PC_H_
#define CDR_CORE_PROBABILITY_MONTE_CARLO_PC_H_

#include <array>
#include <climits>
#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "core/prediction/intruder_samples.h"
#include "core/probability/pc_estimator.h"
#include "core/random/standard_draws.h"

namespace cdr {

struct MonteCarloPcOptions {
  double threshold = 1e-3;  // delta of eq. 14
  // 0: the paper's test hits / R >= delta. In (0, 1): the confidence option —
  // conflict when the one-sided Clopper–Pearson upper bound of hits / R at this
  // level reaches delta (binomial_bound.h). It needs R >= log(1 - level) /
  // log(1 - delta) for zero hits to pass (2995 at 0.95 and delta = 1e-3).
  double confidence_level = 0.0;
};

class MonteCarloPcEstimator final : public PcEstimator {
 public:
  // `clouds[b]` are intruder b's samples, `ownship_draws[b]` the draws whose
  // ownship_normal arrays serve intruder b. All clouds share R and cover at
  // least `steps` steps. Polls `stop` per (intruder, step): its status once
  // it fires.
  static absl::StatusOr<std::unique_ptr<MonteCarloPcEstimator>> Create(
      const std::vector<SampleCloud>& clouds,
      const std::vector<std::shared_ptr<const StandardDraws>>& ownship_draws,
      const ProtectedZone& zone, int steps, const MonteCarloPcOptions& options,
      const Interrupt& stop = {});

  int num_intruders() const override { return num_intruders_; }
  int num_steps() const override { return steps_; }
  int samples() const { return samples_; }
  // The hit count from which a check is a conflict (1 for the paper's test at
  // R = 1000, delta = 1e-3; 0 when even zero hits conflict).
  int threshold_hits() const { return threshold_hits_; }
  using PcEstimator::Evaluate;
  PcResult Evaluate(int intruder, int step, const OwnshipPosition& own,
                    double stop_above_pc) const override;
  // With the confidence option: the Clopper–Pearson upper bound of an exact
  // result (1 for a count that stopped early); otherwise -1 (no bound).
  double UpperBound(const PcResult& result) const override;
  // Hit count behind Evaluate (the estimate is hits / samples()), counting
  // stopped once it reaches `stop_at`.
  int CountHitsAt(int intruder, int step, const OwnshipPosition& own,
                  int stop_at = INT_MAX) const;

 private:
  MonteCarloPcEstimator() = default;

  static constexpr int kBins = 32;
  struct Block {  // one (intruder, step)
    std::size_t offset;         // into the sample arrays
    Vector3d reference;         // scaled-frame origin of the float samples
    Vector3d box_min, box_max;  // scaled bounding box of the samples (relative)
    double max_normal_norm;     // max ||u_r|| over the ownship normals
    // Samples are grouped into kBins slabs of equal width along the axis of
    // widest spread (a counting sort: O(R) at set-up).
    int axis;
    double bin_origin, bin_width;
    std::array<int, kBins + 1> bin_start;  // samples of bin k: [bin_start[k], bin_start[k+1])
    double max_abs_normal[3];   // max |u_k| per ownship normal component
  };
  const Block& BlockAt(int intruder, int step) const {
    return blocks_[static_cast<std::size_t>(intruder) * steps_ + (step - 1)];
  }

  int num_intruders_ = 0, steps_ = 0, samples_ = 0;
  std::size_t padded_ = 0;  // samples rounded up to a multiple of 16
  Vector3d scale_;          // diagonal of Lambda
  bool cylinder_ = false;   // the zone's shape: the cylinder, else the ellipsoid
  double threshold_ = 1e-3;
  double confidence_level_ = 0.0;
  int threshold_hits_ = 1;  // smallest hit count k with k / R >= threshold
  std::vector<Block> blocks_;
  std::vector<float> bx_, by_, bz_, u0_, u1_, u2_;
};

}  // namespace cdr

#endif  // CDR_CORE_PROBABILITY_MONTE_CARLO_PC_H_
