#include "core/screening/screened_pc.h"

#include <utility>

namespace cdr {

ScreenedPcEstimator::ScreenedPcEstimator(std::shared_ptr<const PcEstimator> relevant,
                                         std::shared_ptr<const RelevanceScreen> screen)
    : relevant_(std::move(relevant)), screen_(std::move(screen)) {
  index_.assign(screen_->intruders.size(), -1);
  for (size_t k = 0; k < screen_->relevant.size(); ++k)
    index_[screen_->relevant[k]] = static_cast<int>(k);
}

PcResult ScreenedPcEstimator::Evaluate(int intruder, int step, const OwnshipPosition& own,
                                       double stop_above_pc) const {
  const int k = index_[intruder];
  if (k >= 0) return relevant_->Evaluate(k, step, own, stop_above_pc);
  PcResult r;
  r.pc = 0.0;
  r.conflict = false;
  r.exact = true;
  r.error_bound = r.upper_bound = screen_->intruders[intruder].step_bound[step - 1];
  return r;
}

}  // namespace cdr
