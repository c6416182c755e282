// The PC side of every search algorithm: ownship state along prefixes (cached
// per prefix-tree node), step checks against all intruders with the PC-check
// count, the limits, and the least-risk candidate. Internal to core/search.
#ifndef CDR_CORE_SEARCH_STEP_CHECKER_H_
#define CDR_CORE_SEARCH_STEP_CHECKER_H_

#include <algorithm>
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
  // first conflict; one PC check per intruder evaluated, unless the problem's
  // step screen proves the intruder negligible there (a screened check).
  Outcome Check(int step, const OwnshipPosition& own);
  // For searches that keep no least-risk candidates (NoteConflict unused):
  // the estimator may stop counting as soon as a conflict is decided, so
  // Outcome::pc is then only a lower bound. Off by default.
  void set_conflict_only(bool on) { conflict_only_ = on; }

  // Ownship position at a prefix-tree node, computed once per node (its
  // ancestors first). Uses PrefixNode::slot.
  const OwnshipPosition& PositionAt(PrefixSearch& tree, NodeId id);
  // Frees the cached state of a node that gets no children (a dropped
  // prefix) when it is the newest cached one, so a search that drops most of
  // its prefixes keeps only the states of those it expands.
  void Forget(PrefixSearch& tree, NodeId id);
  // Ownship Gaussian after one more step in `mode`.
  Gaussian Step(const Gaussian& g, int mode) const;

  // True when a limit has stopped the search; `reason` says which. `nodes`
  // and `tree_bytes` are the prefix tree's size and MemoryBytes(); the
  // cached states are added to the latter. Checks the cancel flag on every
  // call, the clock every 16 calls and after every 16 PC checks (one check
  // of the exact PC can take milliseconds).
  bool LimitReached(std::size_t nodes, std::size_t tree_bytes = 0);
  // Bytes of the cached ownship states.
  std::size_t CachedStateBytes() const { return states_.size() * sizeof(CachedState); }
  // Checks cancellation and the deadline now (LimitReached looks at the clock
  // only every 16th call); true when either stops the search.
  bool ClockOrCancelStops();
  StopReason stop_reason() const { return stop_reason_; }

  // Records a conflicting path: the search keeps the kCandidates best by
  // (PC at the first conflict ascending, conflict step descending, order
  // seen), one per first-conflict prefix (slva and brute force meet the same
  // prefix again on later paths). `path` is called only when the path may
  // enter the list.
  template <typename PathFn>
  void NoteConflict(const Outcome& outcome, int step, PathFn path) {
    std::size_t i = 0;
    while (i < candidates_.size() && !Better(outcome.pc, step, candidates_[i])) ++i;
    if (i >= kCandidates) return;
    std::vector<int> modes = path();
    for (std::size_t k = 0; k < i; ++k)
      if (SamePrefix(candidates_[k], step, modes)) return;
    candidates_.insert(candidates_.begin() + i, Candidate{outcome.pc, step, std::move(modes)});
    if (candidates_.size() > kCandidates) candidates_.pop_back();
  }
  // The least-risk candidate (docs/design.md#least-risk-candidate) among the kept
  // conflicting paths (best-ranked first) and the hold plans: for each mode m
  // (ascending) and j = 1..N, the cheapest completion of m repeated j times
  // (a turn or climb held for j steps, then the cheapest way to the end
  // mode) — the escapes that the first-conflict ranking alone misses. Lowest
  // max PC over all intruders and steps, then lowest sum of PC, then lowest
  // cost, then the first listed. Empty when no conflict was seen. The full PC
  // evaluations made here are evidence, not counted as PC checks. Past
  // SearchLimits::answer_deadline, or once the cancel flag is set, nothing
  // more is evaluated: the best plan so far, or the first listed when none
  // was (the deadline itself is what stopped the search; it is not polled).
  std::vector<int> LeastRiskCandidate() const;

  static constexpr std::size_t kCandidates = 8;

  uint64_t pc_checks() const { return pc_checks_; }
  // Writes pc_checks and pc_checks_screened into `stats`.
  void RecordChecks(SearchStats* stats) const {
    stats->pc_checks = pc_checks_;
    stats->pc_checks_screened = pc_checks_screened_;
  }
  const SearchProblem& problem() const { return problem_; }

 private:
  struct CachedState {
    Gaussian state;
    OwnshipPosition position;
  };
  const SearchProblem& problem_;
  const SearchLimits& limits_;
  ChunkedVector<CachedState> states_;  // growth never moves states
  std::vector<NodeId> chain_;          // PositionAt's scratch
  uint64_t pc_checks_ = 0;
  uint64_t pc_checks_screened_ = 0;
  uint64_t calls_ = 0;
  uint64_t checks_at_clock_ = 0;  // pc_checks_ when the clock was last read
  StopReason stop_reason_ = StopReason::kNone;
  bool conflict_only_ = false;
  struct Candidate {
    double pc;  // at the first conflict
    int step;   // the first conflict step
    std::vector<int> path;
  };
  static bool Better(double pc, int step, const Candidate& c) {
    return pc < c.pc || (pc == c.pc && step > c.step);
  }
  static bool SamePrefix(const Candidate& c, int step, const std::vector<int>& modes) {
    return c.step == step && std::equal(modes.begin(), modes.begin() + step, c.path.begin());
  }
  std::vector<Candidate> candidates_;  // best first, at most kCandidates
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
