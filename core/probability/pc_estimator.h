// The probability-of-conflict interface the search sees. PC^(b)_n for
// intruder b at step n = P(||Lambda (x_A,n - x_B,n)|| <= 1) (eqs. 1-2, 13), with
// x_A,n ~ N(ownship position mean, covariance) at that step.
// Implementations are pure functions of (construction inputs, b, n, ownship
// position): every search algorithm sees exactly the same PC (docs/design.md#determinism).
#ifndef CDR_CORE_PROBABILITY_PC_ESTIMATOR_H_
#define CDR_CORE_PROBABILITY_PC_ESTIMATOR_H_

#include "core/common/linalg.h"
#include "core/model/encounter.h"

namespace cdr {

// Ownship position distribution at a step: mean (ENU, m) and a lower factor L
// of its covariance (L L' = P).
struct OwnshipPosition {
  Vector3d mean = Vector3d::Zero();
  Matrix3d factor = Matrix3d::Zero();
};

// The ownship position distribution of a kinematic Gaussian.
OwnshipPosition OwnshipPositionOf(const Gaussian& state);

struct PcResult {
  double pc = 0.0;        // the estimate (a lower bound of it when !exact)
  // The conflict test of eq. 14/16: pc >= delta for Monte Carlo, its confidence
  // bound >= delta with that option, pc + error_bound >= delta for the exact PC.
  bool conflict = false;
  bool exact = true;      // false: evaluation stopped early (see Evaluate)
  // Deterministic estimators: |true PC - pc| <= error_bound (0 for Monte Carlo).
  double error_bound = 0.0;
  // An upper bound of the true PC where the method has one (exact: pc +
  // error_bound); < 0 when it has none or it is computed on request
  // (PcEstimator::UpperBound).
  double upper_bound = -1.0;
  // The part of error_bound that is mixture weight pruned before the PC
  // (exact PC under a component budget): it may lie anywhere, so it counts in
  // full. 0 for Monte Carlo.
  double pruned_weight = 0.0;
};

// stop_above_pc values with a meaning of their own (PcEstimator::Evaluate):
// the value to the estimator's stated accuracy, and a value accurate enough to
// rank conflicts by (the least-risk candidate; exact PC: 1 %).
inline constexpr double kFullValue = 2.0;
inline constexpr double kRankingValue = 1.5;

class PcEstimator {
 public:
  virtual ~PcEstimator() = default;
  virtual int num_intruders() const = 0;
  virtual int num_steps() const = 0;
  // PC of intruder `intruder` (0-based) at step `step` (1..num_steps()).
  // The estimator may stop early, returning exact = false and a lower bound
  // of pc, once it knows both that there is a conflict and that pc exceeds
  // `stop_above_pc` — the search then needs no more (the default: never stop).
  // With stop_above_pc <= 1 it may also stop a non-conflict once decided
  // (exact = false, pc a lower bound): the caller reads no value of it.
  // `conflict` is always exact. Thread-compatible: const calls may run
  // concurrently.
  // With stop_above_pc in (0, 1] the caller ranks conflicts below it by pc: an
  // estimator may compute such a pc only to ranking accuracy, as it does for
  // every value with kRankingValue; kFullValue asks for the stated accuracy.
  virtual PcResult Evaluate(int intruder, int step, const OwnshipPosition& own,
                            double stop_above_pc) const = 0;
  PcResult Evaluate(int intruder, int step, const OwnshipPosition& own) const {
    return Evaluate(intruder, step, own, kFullValue);
  }
  // The upper bound reported with `result` (an Evaluate result of this
  // estimator): result.upper_bound, unless the estimator computes it only on
  // request (the Monte Carlo confidence bound, too costly for every search
  // check). < 0: the method has no bound.
  virtual double UpperBound(const PcResult& result) const { return result.upper_bound; }
};

}  // namespace cdr

#endif  // CDR_CORE_PROBABILITY_PC_ESTIMATOR_H_
