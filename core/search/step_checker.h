// The PC side of every search algorithm: ownship state along prefixes (cached
// per prefix-tree node), step checks against all intruders with the PC-check
// count, the limits, and the least-risk candidate. Internal to core/search.
#ifndef CDR_CORE_SEARCH_STEP_CHECKER_H_
#define CDR_CORE_SEARCH_STEP_CHECKER_H_

#include <vector>

#include "core/common/chunked_vector.h"
#include "core/search/search.h"
#include "core/trellis/prefix_search.h"

namespace cdr {

class StepChecker {
 public:
  struct Outcome {
    bool conflict = false;
    int intruder = -1;  // the intruder that conflicts
    double pc = 0.0;    // its PC
  };

  StepChecker(const SearchProblem& problem, const SearchLimits& limits);

  // Checks step `step` (1..N) for every intruder in order, stopping at the
  // first conflict; one PC check per intruder evaluated.
  Outcome Check(int step, const OwnshipPosition& own);

  // Ownship position at a prefix-tree node, computed once per node (its
  // ancestors first). Uses PrefixNode::slot.
  const OwnshipPosition& PositionAt(PrefixSearch& tree, NodeId id);
  // Ownship Gaussian after one more step in `mode`.
  Gaussian Step(const Gaussian& g, int mode) const;

  // True when a limit has stopped the search; `reason` says which. Checks
  // the clock every 64 calls.
  bool LimitReached(std::size_t nodes);
  StopReason stop_reason() const { return stop_reason_; }

  // Records a conflicting path candidate. `path` is called only when the
  // candidate is better than the best so far.
  template <typename PathFn>
  void NoteConflict(const Outcome& outcome, int step, PathFn path) {
    if (!has_candidate_ || outcome.pc < candidate_pc_ ||
        (outcome.pc == candidate_pc_ && step > candidate_step_)) {
      has_candidate_ = true;
      candidate_pc_ = outcome.pc;
      candidate_step_ = step;
      candidate_ = path();
    }
  }
  bool has_candidate() const { return has_candidate_; }
  const std::vector<int>& candidate() const { return candidate_; }

  uint64_t pc_checks() const { return pc_checks_; }
  const SearchProblem& problem() const { return problem_; }

 private:
  struct CachedState {
    Gaussian state;
    OwnshipPosition position;
  };
  const SearchProblem& problem_;
  const SearchLimits& limits_;
  ChunkedVector<CachedState> states_;  // growth never moves states
  uint64_t pc_checks_ = 0;
  uint64_t calls_ = 0;
  StopReason stop_reason_ = StopReason::kNone;
  bool has_candidate_ = false;
  double candidate_pc_ = 0.0;
  int candidate_step_ = 0;
  std::vector<int> candidate_;
};

// Shared ending of a search: fills termination, path and cost.
void FinishResolved(const Trellis& trellis, std::vector<int> path, SearchResult* result);
void FinishUnsafe(const Trellis& trellis, const StepChecker& checker, StopReason reason,
                  SearchResult* result);

// The algorithms (search.cc dispatches).
absl::StatusOr<SearchResult> SearchBruteForce(const SearchProblem& p, const SearchLimits& l);
SearchResult SearchSlva(const SearchProblem& p, const SearchLimits& l);
SearchResult SearchCslva(const SearchProblem& p, const SearchLimits& l);
SearchResult SearchBestFirst(const SearchProblem& p, const SearchLimits& l);

}  // namespace cdr

#endif  // CDR_CORE_SEARCH_STEP_CHECKER_H_
