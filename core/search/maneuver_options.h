// Maneuver options: the cheapest safe path for each distinct first maneuver
// (the ownship mode at step 1), the probabilistic counterpart of DAIDALUS's
// guidance bands (docs/design.md#maneuver-options). One best-first growth of the prefix tree serves
// every first mode: the subtrees of different first modes are disjoint, a
// first mode is settled by the first complete feasible prefix it pops, and
// after that its remaining prefixes are dropped unchecked. So the answer for
// first mode j is exactly what kBestFirst returns on the trellis restricted
// to m_1 = j (the first feasible path in (cost, lexicographic) order), and
// the PC checks are those of the restricted searches added up.
#ifndef CDR_CORE_SEARCH_MANEUVER_OPTIONS_H_
#define CDR_CORE_SEARCH_MANEUVER_OPTIONS_H_

#include <vector>

#include "core/search/search.h"

namespace cdr {

// The outcome for one first mode.
struct FirstModeOption {
  int first_mode = 0;  // m_1
  // kResolved: `path` is the cheapest safe path with this first mode.
  // kNoSafeManeuver: every path starting with this mode conflicts.
  // kLimitReached: a limit stopped the search before this mode was settled.
  Termination termination = Termination::kNoSafeManeuver;
  std::vector<int> path;  // m_1..m_N; empty unless kResolved
  Cost cost = kInfiniteCost;  // eq. 15 of `path`; kInfiniteCost unless kResolved
  // kLimitReached: every path with this first mode that costs less than this
  // conflicts (prefixes leave the queue in cost order); 0 when nothing was
  // decided. Unused otherwise.
  Cost unsafe_below_cost = 0;
};

struct ManeuverOptionsResult {
  // One entry per first mode the trellis allows (a transition from the start
  // mode that can still reach the end mode), in increasing mode order.
  std::vector<FirstModeOption> options;
  StopReason stop_reason = StopReason::kNone;  // the limit that stopped it, if any
  SearchStats stats;  // pc_checks and nodes of the whole search
};

// Runs the shared best-first search until every first mode is settled, the
// frontier is empty, or a limit in `limits` (PC checks, nodes, deadline,
// cancellation; max_search_depth is not used) stops it. Deterministic: same
// problem and limits => same result unless the deadline or cancellation stops it.
ManeuverOptionsResult SearchManeuverOptions(const SearchProblem& problem,
                                            const SearchLimits& limits);

}  // namespace cdr

#endif  // CDR_CORE_SEARCH_MANEUVER_OPTIONS_H_
