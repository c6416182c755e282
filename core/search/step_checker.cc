#include "core/search/step_checker.h"

#include <algorithm>
#include <cmath>

#include "core/motion/mode_dynamics.h"

namespace cdr {
namespace {

// Conflicts ranked by PC to ranking accuracy, and nothing more: a check that
// does not conflict needs no value (the search reads the PC of conflicts
// only), so an estimator can stop once it has decided (pc_estimator.h).
const double kConflictRanking = std::nextafter(1.0, 0.0);

}  // namespace

StepChecker::StepChecker(const SearchProblem& problem, const SearchLimits& limits)
    : problem_(problem), limits_(limits) {
  static_assert(sizeof(CachedState) == kSearchBytesPerCachedState);
}

StepChecker::Outcome StepChecker::Check(int step, const OwnshipPosition& own) {
  Outcome out;
  const int intruders = problem_.pc->num_intruders();
  const StepScreen* screen = problem_.step_screen;
  double own_variance = -1.0;  // computed once, for the first intruder screened
  for (int b = 0; b < intruders; ++b) {
    if (screen != nullptr) {
      if (own_variance < 0.0) own_variance = screen->OwnVariance(own);
      if (screen->Negligible(b, step, own, own_variance)) {
        ++pc_checks_screened_;
        continue;
      }
    }
    ++pc_checks_;
    // Once the candidate list is full, a conflict whose PC exceeds its worst
    // entry cannot enter it: the estimator may stop counting there.
    const double stop_above = conflict_only_                         ? 0.0
                              : candidates_.size() == kCandidates ? candidates_.back().pc
                                                                  : kConflictRanking;
    const PcResult r = problem_.pc->Evaluate(b, step, own, stop_above);
    if (r.conflict) {  // eq. 16 violated
      out.conflict = true;
      out.intruder = b;
      out.pc = r.pc;
      return out;
    }
  }
  return out;
}

Gaussian StepChecker::Step(const Gaussian& g, int mode) const {
  return Propagate(g, (*problem_.ownship_dynamics)[mode]);
}

const OwnshipPosition& StepChecker::PositionAt(PrefixSearch& tree, NodeId id) {
  if (tree.node(id).slot < 0) {
    // Collect the uncached chain up to a cached ancestor (or the root).
    chain_.clear();
    NodeId n = id;
    while (n >= 0 && tree.node(n).slot < 0) {
      chain_.push_back(n);
      n = tree.node(n).parent;
    }
    for (auto it = chain_.rbegin(); it != chain_.rend(); ++it) {
      const PrefixNode& node = tree.node(*it);
      const std::size_t slot = states_.push_back(CachedState{});
      CachedState& s = states_[slot];
      s.state = node.parent < 0 ? *problem_.ownship
                                : Step(states_[tree.node(node.parent).slot].state, node.mode);
      s.position = OwnshipPositionOf(s.state);
      tree.mutable_node(*it).slot = static_cast<int32_t>(slot);
    }
  }
  return states_[tree.node(id).slot].position;
}

const std::size_t kSearchBytesPerNode = PrefixSearch::kBytesPerNode;

void StepChecker::Forget(PrefixSearch& tree, NodeId id) {
  const int32_t slot = tree.node(id).slot;
  if (slot < 0 || static_cast<std::size_t>(slot) + 1 != states_.size()) return;
  states_.pop_back();
  tree.mutable_node(id).slot = -1;
}

bool StepChecker::LimitReached(std::size_t nodes, std::size_t tree_bytes) {
  if (stop_reason_ != StopReason::kNone) return true;
  if (pc_checks_ >= limits_.max_pc_checks) stop_reason_ = StopReason::kPcChecks;
  else if (nodes > limits_.max_nodes || tree_bytes + CachedStateBytes() > limits_.max_memory_bytes)
    stop_reason_ = StopReason::kNodes;
  else if (limits_.cancelled != nullptr && limits_.cancelled->load(std::memory_order_relaxed))
    stop_reason_ = StopReason::kCancelled;  // every call: a step may take milliseconds (exact PC)
  else if ((++calls_ & 15) == 0 || pc_checks_ - checks_at_clock_ >= 16) {
    checks_at_clock_ = pc_checks_;
    return ClockOrCancelStops();
  }
  return stop_reason_ != StopReason::kNone;
}

bool StepChecker::ClockOrCancelStops() {
  if (stop_reason_ != StopReason::kNone) return true;
  if (limits_.cancelled != nullptr && limits_.cancelled->load(std::memory_order_relaxed))
    stop_reason_ = StopReason::kCancelled;
  else if (limits_.deadline != absl::InfiniteFuture() && absl::Now() >= limits_.deadline)
    stop_reason_ = StopReason::kDeadline;
  return stop_reason_ != StopReason::kNone;
}

std::vector<int> StepChecker::LeastRiskCandidate() const {
  const Trellis& trellis = *problem_.trellis;
  const int horizon = trellis.horizon();
  std::vector<std::vector<int>> paths;
  for (const Candidate& c : candidates_) paths.push_back(c.path);
  for (int m = 0; m < trellis.num_modes(); ++m)
    for (int j = 1; j <= horizon; ++j) {
      std::vector<int> hold = trellis.CheapestCompletion(std::vector<int>(j, m));
      if (!hold.empty()) paths.push_back(std::move(hold));
    }
  // Lowest (max PC, sum of PC, cost), the first listed on ties. A path stops
  // being evaluated once its running max PC exceeds the best max PC.
  const std::vector<int>* best = nullptr;
  double best_max = 2.0, best_sum = 0.0;
  Cost best_cost = 0;
  // Past the answer deadline, or once the call is cancelled, nothing more is
  // evaluated: the best plan so far, or the first listed (the maneuver's own
  // table evaluates it anyway).
  const absl::Time answer_deadline = limits_.answer_deadline;
  const auto late = [&] {
    return (limits_.cancelled != nullptr && limits_.cancelled->load(std::memory_order_relaxed)) ||
           (answer_deadline != absl::InfiniteFuture() && absl::Now() >= answer_deadline);
  };
  for (const std::vector<int>& path : paths) {
    if (late()) {
      if (best == nullptr) best = &paths.front();
      break;
    }
    double max_pc = 0.0, sum_pc = 0.0;
    Gaussian g = *problem_.ownship;
    bool cut = false;
    for (int n = 1; n <= horizon && max_pc <= best_max; ++n) {
      if (late()) {
        cut = true;
        break;
      }
      g = Step(g, path[n - 1]);
      const OwnshipPosition own = OwnshipPositionOf(g);
      for (int b = 0; b < problem_.pc->num_intruders(); ++b) {
        const double pc = problem_.pc->Evaluate(b, n, own).pc;
        max_pc = std::max(max_pc, pc);
        sum_pc += pc;
      }
    }
    if (cut) {
      if (best == nullptr) best = &paths.front();
      break;
    }
    if (max_pc > best_max) continue;
    const Cost cost = trellis.PathCost(path);
    if (best == nullptr || max_pc < best_max ||
        (max_pc == best_max && (sum_pc < best_sum || (sum_pc == best_sum && cost < best_cost)))) {
      best = &path;
      best_max = max_pc;
      best_sum = sum_pc;
      best_cost = cost;
    }
  }
  return best != nullptr ? *best : std::vector<int>{};
}

void FinishResolved(const Trellis& trellis, std::vector<int> path, SearchResult* result) {
  result->termination = Termination::kResolved;
  result->stop_reason = StopReason::kNone;
  result->cost = trellis.PathCost(path);
  result->path = std::move(path);
  result->safe = true;
}

void FinishUnsafe(const Trellis& trellis, const StepChecker& checker, StopReason reason,
                  SearchResult* result) {
  result->termination =
      reason == StopReason::kNone ? Termination::kNoSafeManeuver : Termination::kLimitReached;
  result->stop_reason = reason;
  result->path = checker.LeastRiskCandidate();
  if (result->path.empty()) result->path = trellis.BestPath();
  result->cost = trellis.PathCost(result->path);
  result->safe = false;
}

}  // namespace cdr
