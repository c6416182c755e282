// A PcEstimator made of per-intruder parts: intruder b is intruder 0 of
// parts[b]. Lets encounters that share an intruder share its prepared PC
// state (samples, mixture trees) instead of building it again; each part
// answers exactly what it answers alone, which is what an estimator built
// over all the intruders at once answers for that intruder (both estimators
// keep independent state per intruder).
#ifndef CDR_CORE_PROBABILITY_COMPOSITE_PC_H_
#define CDR_CORE_PROBABILITY_COMPOSITE_PC_H_

#include <memory>
#include <utility>
#include <vector>

#include "core/probability/pc_estimator.h"

namespace cdr {

class CompositePcEstimator final : public PcEstimator {
 public:
  // REQUIRES: every part has one intruder and `steps` steps, and all parts
  // read their results the same way (one method and options).
  CompositePcEstimator(std::vector<std::shared_ptr<const PcEstimator>> parts, int steps)
      : parts_(std::move(parts)), steps_(steps) {}

  int num_intruders() const override { return static_cast<int>(parts_.size()); }
  int num_steps() const override { return steps_; }
  using PcEstimator::Evaluate;
  PcResult Evaluate(int intruder, int step, const OwnshipPosition& own,
                    double stop_above_pc) const override {
    return parts_[intruder]->Evaluate(0, step, own, stop_above_pc);
  }
  double UpperBound(const PcResult& result) const override {
    return parts_.empty() ? result.upper_bound : parts_.front()->UpperBound(result);
  }

 private:
  std::vector<std::shared_ptr<const PcEstimator>> parts_;
  int steps_ = 0;
};

}  // namespace cdr

#endif  // CDR_CORE_PROBABILITY_COMPOSITE_PC_H_
