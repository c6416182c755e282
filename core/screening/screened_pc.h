// The PC of every intruder of a request in the request's order, from the
// estimator built for the unscreened intruders only: a screened intruder
// answers its screen bound (relevance_screen.h) without any work — pc 0,
// no conflict, upper_bound = error_bound = the step's bound.
#ifndef CDR_CORE_SCREENING_SCREENED_PC_H_
#define CDR_CORE_SCREENING_SCREENED_PC_H_

#include <memory>
#include <vector>

#include "core/probability/pc_estimator.h"
#include "core/screening/relevance_screen.h"

namespace cdr {

class ScreenedPcEstimator final : public PcEstimator {
 public:
  // `relevant` has one intruder per entry of screen.relevant, in that order.
  ScreenedPcEstimator(std::shared_ptr<const PcEstimator> relevant,
                      std::shared_ptr<const RelevanceScreen> screen);

  int num_intruders() const override { return static_cast<int>(screen_->intruders.size()); }
  int num_steps() const override { return relevant_->num_steps(); }
  using PcEstimator::Evaluate;
  PcResult Evaluate(int intruder, int step, const OwnshipPosition& own,
                    double stop_above_pc) const override;
  // The relevant estimator's reading of a result: for a screened intruder the
  // Monte Carlo confidence bound of zero hits (what an unscreened run reports),
  // the screen bound for the exact PC.
  double UpperBound(const PcResult& result) const override {
    return relevant_->UpperBound(result);
  }

 private:
  std::shared_ptr<const PcEstimator> relevant_;
  std::shared_ptr<const RelevanceScreen> screen_;
  std::vector<int> index_;  // request index -> relevant index, -1 when screened
};

}  // namespace cdr

#endif  // CDR_CORE_SCREENING_SCREENED_PC_H_
