// The chance-constrained trellis search (eqs. 15-16): the cheapest ownship
// path whose PC stays below the threshold for every intruder and step. Four
// algorithms (docs/design.md#algorithms) return the same answer — the first feasible path in
// (cost, lexicographic) order — and differ only in the work they do:
//  * kBruteForce: sorts every path, full PC checks on each (test oracle);
//  * kSlva: list Viterbi enumeration, full PC checks from step 1 per path;
//  * kCslva: Table III on the same enumerator, with the tightened step 2c —
//    reject without PC when the longest-common-prefix predecessor conflicts
//    before the split, else check from the split step;
//  * kBestFirst: A* over prefixes, each popped prefix checked at its newest
//    step, an infeasible prefix dropped with its subtree. Same PC checks as
//    kCslva, but never lists the paths behind an infeasible prefix.
// A "PC check" is one PC^(b)_n evaluation. Intruders are checked in order
// within a step, steps in order along a path; a check stops at the first
// conflict.
#ifndef CDR_CORE_SEARCH_SEARCH_H_
#define CDR_CORE_SEARCH_SEARCH_H_

#include <atomic>
#include <cstdint>
#include <limits>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "core/motion/mode_dynamics.h"
#include "core/probability/pc_estimator.h"
#include "core/screening/step_screen.h"
#include "core/trellis/trellis.h"

namespace cdr {

enum class Algorithm { kBruteForce, kSlva, kCslva, kBestFirst };

// How a resolution ended (docs/design.md#terminations). kNoConflict is decided before any search.
enum class Termination { kNoConflict, kResolved, kNoSafeManeuver, kLimitReached };

// Which limit stopped a kLimitReached search.
enum class StopReason { kNone, kSearchDepth, kPcChecks, kNodes, kDeadline, kCancelled };

struct SearchLimits {
  // List algorithms (brute, slva, cslva): most paths listed. Not used by
  // best-first, which lists no paths behind infeasible prefixes.
  uint64_t max_search_depth = std::numeric_limits<uint64_t>::max();
  // Most PC checks (all algorithms).
  uint64_t max_pc_checks = std::numeric_limits<uint64_t>::max();
  // Most prefix-tree nodes held (no count limit by default: max_memory_bytes
  // bounds the tree).
  uint64_t max_nodes = std::numeric_limits<uint64_t>::max();
  // Most bytes the search holds — prefix tree, frontier and the cached ownship
  // states (SearchMemoryBytes) — checked before each step; over it the search
  // stops kNodes. A node costs at most kSearchBytesPerNode (60 B), plus
  // kSearchBytesPerCachedState (336 B) once checked. 256 MiB holds every
  // list-algorithm search of the paper's trellis (5 modes, N = 10: 4.4
  // million prefixes, ~160 MiB); 31 modes fill it in about a second.
  uint64_t max_memory_bytes = uint64_t{256} << 20;
  // Stop when this time passes (absl::InfiniteFuture() = never).
  absl::Time deadline = absl::InfiniteFuture();
  // A search without a safe plan still returns the least-risk candidate
  // (SearchResult::path); its evaluation stops starting new plans at this time
  // and keeps the best so far (the best-ranked conflicting path when none was
  // evaluated). The resolver sets it to leave time for the answer's evidence.
  absl::Time answer_deadline = absl::InfiniteFuture();
  // Stop when this becomes true (may be null).
  const std::atomic<bool>* cancelled = nullptr;
};

// Bytes per prefix-tree node (node and queue entry), and per node whose
// ownship state is cached (a node the search popped and checked) on top.
extern const std::size_t kSearchBytesPerNode;
inline constexpr std::size_t kSearchBytesPerCachedState = sizeof(Gaussian) + sizeof(OwnshipPosition);

struct SearchStats {
  // Rank of the answer in the search order; NO_SAFE_MANEUVER: the number of
  // paths (all rejected); LIMIT_REACHED: paths decided before the stop. 0 =
  // not counted: best-first decides whole subtrees at once, and a count over
  // 2^64 - 1 (e.g. 5 modes at N = 40: 1.8e27 paths) is not reported.
  uint64_t search_depth = 0;
  uint64_t paths_enumerated = 0;           // complete paths listed (popped, for best-first)
  uint64_t paths_rejected_without_pc = 0;  // cslva: rejected by a known conflict
  uint64_t pc_checks = 0;                  // PC estimator calls
  // Checks answered by the step screen (SearchProblem::step_screen) without
  // the estimator: not in pc_checks.
  uint64_t pc_checks_screened = 0;
  uint64_t nodes = 0;                      // prefix-tree nodes created
};

struct SearchResult {
  Termination termination = Termination::kNoSafeManeuver;
  StopReason stop_reason = StopReason::kNone;
  // kResolved: the answer. Otherwise the least-risk candidate, not safe: of
  // the 8 conflicting paths seen with the lowest PC at their first conflict
  // (ties: later conflict step, then search order) and the hold plans (each
  // mode held for 1..N steps, then cheapest to the end mode), the one with
  // the lowest max PC over all intruders and steps (ties: lowest sum of PC,
  // lowest cost, then that listing order; step_checker.h). Every algorithm
  // sees the same first-conflict prefixes in the same order, so for
  // NO_SAFE_MANEUVER all return the same candidate. Modes m_1..m_N.
  std::vector<int> path;
  Cost cost = 0;
  bool safe = false;
  SearchStats stats;
};

// What the search is given: the trellis, the ownship's initial Gaussian and
// per-mode dynamics (mode i of the trellis = dynamics[i]), the PC oracle, and
// optionally a step screen over the same intruders: a check it proves
// negligible (PC <= its epsilon, below the threshold) is not a conflict and
// costs no estimator call.
struct SearchProblem {
  const Trellis* trellis = nullptr;
  const Gaussian* ownship = nullptr;
  const std::vector<ModeDynamics>* ownship_dynamics = nullptr;
  const PcEstimator* pc = nullptr;
  const StepScreen* step_screen = nullptr;
};

// Runs one algorithm. Same problem and limits => same result (unless the
// deadline or cancellation stops it). Errors: kInvalidArgument for a brute
// force request over more than 2^22 paths.
absl::StatusOr<SearchResult> Search(const SearchProblem& problem, Algorithm algorithm,
                                    const SearchLimits& limits);

const char* AlgorithmName(Algorithm a);     // "brute", "slva", "cslva", "best-first"
const char* TerminationName(Termination t); // "NO_CONFLICT", "RESOLVED", ...
const char* StopReasonName(StopReason r);

}  // namespace cdr

#endif  // CDR_CORE_SEARCH_SEARCH_H_
