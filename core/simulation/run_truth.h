// One closed-loop run's truth, drawn once (docs/design.md#closed-loop): the
// ownship's initial state and its acceleration draw of every step, and every
// intruder's whole trajectory over max_steps. Intruders do not react to the
// ownship, so their truth is a function of (scenario, options, run) alone;
// the ownship's true path is a function of that and of the modes it flies,
// which TrueFlight computes for any mode sequence — the engine's loop and the
// clairvoyant resolver fly the very same truth.
#ifndef CDR_CORE_SIMULATION_RUN_TRUTH_H_
#define CDR_CORE_SIMULATION_RUN_TRUTH_H_

#include <cstdint>
#include <vector>

#include "core/model/encounter.h"
#include "core/random/counter_rng.h"
#include "core/simulation/closed_loop.h"
#include "core/simulation/truth.h"

namespace cdr::simulation {

// The independent draw channels of a run (the `intruder` key of CounterRng):
// every draw of run r is CounterRng(seed, kSimulation, channel, step, r).
enum RunChannel : uint64_t {
  kEngineSeedChannel = 1,
  kOwnshipTruthChannel = 2,     // step 0: initial state; step k: acceleration over (k-1, k]
  kOwnshipEstimateChannel = 3,  // step k: estimate error at time k
};
// Intruder b: truth (step 0: component and state; step k: switch and
// acceleration over (k-1, k]), estimate error at time k, measurement noise at time k.
inline uint64_t IntruderTruthChannel(size_t b) { return 16 + 4 * b; }
inline uint64_t IntruderEstimateChannel(size_t b) { return 16 + 4 * b + 1; }
inline uint64_t IntruderMeasurementChannel(size_t b) { return 16 + 4 * b + 2; }

class RunRandom {
 public:
  RunRandom(uint64_t seed, int run) : seed_(seed), run_(static_cast<uint64_t>(run)) {}
  CounterRng Rng(uint64_t channel, int step) const {
    return CounterRng(seed_, RandomStream::kSimulation, channel, static_cast<uint64_t>(step), run_);
  }

 private:
  uint64_t seed_, run_;
};

struct IntruderTruth {
  std::vector<int> mode;         // [k], k = 0..K: m_0, then the mode flown over (k-1, k]
  std::vector<Vector5d> state;   // [k]: the true state at time kT
  // [(k - 1) S + j - 1]: the true position at time (k - 1 + j / S) T, k = 1..K, j = 1..S.
  std::vector<Vector3d> position;
};

struct RunTruth {
  uint64_t engine_seed = 0;  // the engine's seed for the whole run
  Vector5d own_initial = Vector5d::Zero();
  // [k - 1]: the ownship's standard-normal acceleration draw over (k-1, k], k = 1..K.
  std::vector<Vector3d> own_acceleration;
  std::vector<IntruderTruth> intruders;
  int max_steps = 0;  // K
  int substeps = 0;   // S
};

// The truth of run `run`: K = options.max_steps steps of S = options.substeps
// sub-steps. REQUIRES: options valid and the scenario's intruders given as
// filter densities with their mode model (SimulateRun checks both).
RunTruth DrawRunTruth(const Encounter& scenario, const ClosedLoopOptions& options, int run);

// The ownship flown against a run's truth: one step at a time, from any
// state and in any mode, the true separation at the step's sub-steps and
// whether the encounter is over after it.
class TrueFlight {
 public:
  struct Step {
    Vector5d state;            // the ownship at (k + 1) T
    double min_separation;     // min ||Lambda rho|| over the sub-steps of (k, k+1] and intruders
    double min_time_s;         // when, and with which intruder (the first in sub-step, then
    int min_intruder;          //   intruder order, among equal minima)
    bool over;                 // every intruder's separation opening at (k + 1) T
  };

  // REQUIRES: `scenario` and `truth` outlive this object; truth drawn for `scenario`.
  TrueFlight(const Encounter& scenario, const RunTruth& truth);

  // Flies step k -> k + 1 (0 <= k < max_steps) in ownship `mode` from `state`
  // (the ownship's true state at kT) with the run's acceleration draw of the step.
  Step Fly(int k, const Vector5d& state, int mode) const;

  // Min ||Lambda rho|| over intruders at time 0, and the first intruder at it.
  double InitialSeparation(int* intruder = nullptr) const;

  const RunTruth& truth() const { return truth_; }
  int max_steps() const { return truth_.max_steps; }

 private:
  const Encounter& scenario_;
  const RunTruth& truth_;
  TruthDynamics own_;
};

// The true separation of a plan flown unchanged from step k0 in true state
// `state`: its modes over steps k0+1..k0+plan.size(), then `end_mode` until
// every separation opens or the run's max_steps, as the closed loop flies a
// plan nobody changes. Minima of ||Lambda rho|| over the plan's own steps and
// over the rest; +inf for a part not flown.
struct PlanSeparation {
  double within;
  double after;
};
PlanSeparation FlyPlan(const TrueFlight& flight, int k0, const Vector5d& state,
                       const std::vector<int>& plan, int end_mode);

}  // namespace cdr::simulation

#endif  // CDR_CORE_SIMULATION_RUN_TRUTH_H_
