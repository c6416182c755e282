// An encounter made ready for detection and search: validated, trellis built,
// intruders predicted (Monte Carlo samples) and the PC estimator set up.
// Everything here is a pure function of (encounter, options): preparing the
// same request twice gives identical state.
#ifndef CDR_CORE_RESOLVER_PREPARED_ENCOUNTER_H_
#define CDR_CORE_RESOLVER_PREPARED_ENCOUNTER_H_

#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "core/model/encounter.h"
#include "core/motion/mode_dynamics.h"
#include "core/prediction/intruder_samples.h"
#include "core/probability/monte_carlo_pc.h"
#include "core/search/search.h"
#include "core/trellis/trellis.h"
#include "core/validation/validate.h"

namespace cdr {

struct ResolverOptions {
  Algorithm algorithm = Algorithm::kBestFirst;  // the service default (SPEC §4)
  int samples = 1000;           // Monte Carlo runs R per PC (Table I); the paper's value
  double pc_threshold = 1e-3;   // delta (eq. 14); the paper's value
  uint64_t seed = 0;            // keys every random draw (SPEC §3)
  SearchLimits limits;          // depth, PC checks, nodes, deadline, cancellation
  EncounterCaps caps;           // request size caps (SPEC §7)
  int max_samples = 100'000;    // cap on `samples`
};

// Validates the options against their caps (kInvalidArgument naming the field).
absl::Status ValidateOptions(const ResolverOptions& options);

// The PC of every intruder at every step along one plan.
struct PcTable {
  std::vector<std::vector<double>> pc;        // [intruder][step - 1]
  std::vector<int> earliest_conflict_step;    // per intruder; 0 = none
  int earliest_conflict_step_any = 0;         // over all intruders; 0 = none
  double max_pc = 0.0;                        // eq. 3 over intruders and steps
  bool conflict = false;                      // eq. 14
};

// One ownship plan with its evidence.
struct PlanEvaluation {
  std::vector<int> modes;         // m_1..m_N
  double cost = 0.0;              // eq. 15, request units; +inf when not a trellis path
  PcTable pc;
  std::vector<Gaussian> track;    // ownship prediction at steps 0..N
};

class PreparedEncounter {
 public:
  static absl::StatusOr<PreparedEncounter> Create(const Encounter& encounter,
                                                  const ResolverOptions& options);

  const Encounter& encounter() const { return *encounter_; }
  const Trellis& trellis() const { return *trellis_; }
  const std::vector<ModeDynamics>& ownship_dynamics() const { return *dynamics_; }
  const MonteCarloPcEstimator& pc() const { return *pc_; }
  // Intruder b's predicted position samples (for pictures and tests).
  const std::vector<SampleCloud>& clouds() const { return *clouds_; }
  SearchProblem problem() const;

  // Full PC table and track for a plan of N modes (eq. 14 with every check
  // made). The checks here are evidence, not counted as search PC checks.
  // Errors: kInvalidArgument for a plan of the wrong length or a mode out of range.
  absl::StatusOr<PlanEvaluation> Evaluate(const std::vector<int>& modes) const;

 private:
  PreparedEncounter() = default;
  std::shared_ptr<const Encounter> encounter_;
  std::shared_ptr<const Trellis> trellis_;
  std::shared_ptr<const std::vector<ModeDynamics>> dynamics_;
  std::shared_ptr<const std::vector<SampleCloud>> clouds_;
  std::shared_ptr<const MonteCarloPcEstimator> pc_;
};

}  // namespace cdr

#endif  // CDR_CORE_RESOLVER_PREPARED_ENCOUNTER_H_
