#include "core/search/maneuver_options.h"

#include "core/search/step_checker.h"
#include "core/trellis/prefix_search.h"

namespace cdr {

ManeuverOptionsResult SearchManeuverOptions(const SearchProblem& p, const SearchLimits& l) {
  const Trellis& t = *p.trellis;
  ManeuverOptionsResult result;
  // option_of[j]: index into result.options of first mode j, or -1.
  std::vector<int> option_of(t.num_modes(), -1);
  for (int j = 0; j < t.num_modes(); ++j) {
    if (t.TransitionCost(t.start_mode(), j) >= kInfiniteCost || t.CostToGo(1, j) >= kInfiniteCost)
      continue;
    option_of[j] = static_cast<int>(result.options.size());
    FirstModeOption option;
    option.first_mode = j;
    result.options.push_back(std::move(option));
  }
  std::vector<bool> settled(result.options.size(), false);
  std::size_t unsettled = result.options.size();

  PrefixSearch tree(t);
  StepChecker checker(p, l);
  checker.set_conflict_only(true);  // only feasibility matters here
  bool exhausted = false;
  Cost last_f = 0;  // f of the last popped prefix: every path cheaper is decided
  while (unsettled > 0) {
    if (checker.LimitReached(tree.num_nodes(), tree.MemoryBytes())) break;
    const auto popped = tree.Pop();
    if (!popped) {
      exhausted = true;
      break;
    }
    last_f = popped->f;
    PrefixNode& node = tree.mutable_node(popped->node);
    const int depth = node.depth;
    if (depth > 0) {
      // A node's first mode, kept in `flags`: its parent was popped first.
      node.flags = depth == 1 ? node.mode : tree.node(node.parent).flags;
      const int option = option_of[node.flags];
      if (settled[option]) continue;  // this first mode has its answer
      if (checker.Check(depth, checker.PositionAt(tree, popped->node)).conflict) {
        checker.Forget(tree, popped->node);
        continue;
      }
      if (tree.IsComplete(popped->node)) {
        FirstModeOption& o = result.options[option];
        o.termination = Termination::kResolved;
        o.path = tree.ModesOf(popped->node);
        o.cost = t.PathCost(o.path);
        settled[option] = true;
        --unsettled;
        ++result.stats.paths_enumerated;
        continue;
      }
    }
    tree.Expand(*popped);
  }
  if (unsettled == 0) exhausted = true;
  for (std::size_t k = 0; k < result.options.size(); ++k) {
    if (settled[k]) continue;
    FirstModeOption& o = result.options[k];
    o.termination = exhausted ? Termination::kNoSafeManeuver : Termination::kLimitReached;
    if (!exhausted) o.unsafe_below_cost = last_f;
  }
  if (!exhausted) result.stop_reason = checker.stop_reason();
  checker.RecordChecks(&result.stats);
  result.stats.nodes = tree.num_nodes();
  return result;
}

}  // namespace cdr
