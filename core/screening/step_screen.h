// The relevance screen inside the search: one (prefix, step, intruder) check
// answered without the PC estimator when the intruder's reach at that step
// (relevance_screen.h: every mode sequence, every filter component) and the
// ownship's actual position distribution at the prefix bound its PC by
// epsilon. The bound is the screen's chi^2_6 tail with the prefix's ownship
// Gaussian in place of the ownship's reach, so it holds for the true PC of
// that prefix at that step (docs/design.md#relevance-screen).
#ifndef CDR_CORE_SCREENING_STEP_SCREEN_H_
#define CDR_CORE_SCREENING_STEP_SCREEN_H_

#include <vector>

#include "core/common/linalg.h"
#include "core/probability/pc_estimator.h"
#include "core/motion/reach.h"

namespace cdr {

class StepScreen {
 public:
  // `reach[b][n - 1]` holds intruder b's reach at step n (b in the search's
  // intruder order); an empty row means nothing is known (never negligible).
  // `scale` is the diagonal of Lambda; epsilon in [0, 1).
  // `shape` is the zone's (the bound differs for the cylinder).
  StepScreen(std::vector<std::vector<StepReach>> reach, const Vector3d& scale, ZoneShape shape,
             double epsilon);

  // An upper bound of the largest eigenvalue of Lambda P Lambda for the
  // ownship position covariance P = factor factor' (one per prefix, shared by
  // its intruders).
  double OwnVariance(const OwnshipPosition& own) const;
  // True when intruder b's PC at `step` against `own` (with its OwnVariance)
  // is at most epsilon.
  bool Negligible(int intruder, int step, const OwnshipPosition& own, double own_variance) const;

  double epsilon() const { return epsilon_; }

 private:
  std::vector<std::vector<StepReach>> reach_;
  Vector3d scale_;
  ZoneShape shape_;
  double epsilon_;
};

}  // namespace cdr

#endif  // CDR_CORE_SCREENING_STEP_SCREEN_H_
