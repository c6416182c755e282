// The clairvoyant resolver of docs/validation.md: knowing a run's whole truth
// (every intruder's true future and the ownship's own disturbances), the
// cheapest plan of the engine's trellis (the scenario's ownship modes, costs,
// allowed transitions, start and end modes, horizon N) whose true separation
// holds over the run, flown as the closed loop flies any plan: its N modes,
// then the end mode until every separation opens or max_steps. A loss of
// separation it suffers too is unavoidable with one plan of this trellis (a
// re-planning resolver can fly longer maneuvers, e.g. climb past step N).
#ifndef CDR_CORE_SIMULATION_CLAIRVOYANT_H_
#define CDR_CORE_SIMULATION_CLAIRVOYANT_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "core/model/encounter.h"
#include "core/simulation/run_truth.h"

namespace cdr::simulation {

struct ClairvoyantOptions {
  // Most steps flown (prefix nodes evaluated) by each of the two phases below.
  uint64_t max_nodes = 1'000'000;
};

struct ClairvoyantPlan {
  // The true min ||Lambda rho|| over the run flying `modes` is > 1.
  bool safe = false;
  // false: a phase stopped at max_nodes: `modes` is the best plan found, a
  // safe one not proven cheapest, an unsafe one not proven best.
  bool exhaustive = true;
  std::vector<int> modes;  // m_1..m_N
  double cost = 0.0;       // eq. 15, the scenario's unit
  double min_separation = 0.0;  // true min ||Lambda rho|| over the run flying `modes`
  uint64_t nodes = 0;      // steps flown by the search
};

// The true min ||Lambda rho|| of the run (time 0 included) flying `plan`
// (m_1.., any length) and then `end_mode` until every separation opens or
// the run's max_steps — what SimulateRun measures with `plan` as nominal plan.
double TrueMinSeparation(const TrueFlight& flight, const std::vector<int>& plan, int end_mode);

// Phase 1: the trellis paths in the search order (cost, then lexicographic;
// core/trellis/prefix_search.h), a prefix dropped as soon as its true
// separation is lost: the first complete path that keeps it is the cheapest,
// and among equal costs the lexicographically smallest, safe plan. Phase 2,
// only when no path is safe: depth-first branch and bound for the path with
// the largest true minimum (the minimum over a prefix bounds every
// extension's). Errors: kInvalidArgument when the scenario's trellis is malformed.
absl::StatusOr<ClairvoyantPlan> FindClairvoyantPlan(const Encounter& scenario,
                                                    const TrueFlight& flight,
                                                    const ClairvoyantOptions& options = {});

}  // namespace cdr::simulation

#endif  // CDR_CORE_SIMULATION_CLAIRVOYANT_H_
