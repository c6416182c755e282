// kBestFirst: A* over path prefixes in (f, lexicographic) order with the exact
// cost-to-go; lazy PC checks at pop time; an infeasible prefix is dropped with
// its subtree; the first complete feasible prefix popped is the answer.
#include <limits>

#include "core/search/step_checker.h"
#include "core/trellis/path_count.h"
#include "core/trellis/prefix_search.h"

namespace cdr {
namespace {

// A path count that saturated (does not fit in 64 bits) is reported as 0,
// "not counted", never as a made-up 2^64 - 1 (SearchStats::search_depth).
uint64_t Fitting(uint64_t count) {
  return count == std::numeric_limits<uint64_t>::max() ? 0 : count;
}

}  // namespace

SearchResult SearchBestFirst(const SearchProblem& p, const SearchLimits& l) {
  const Trellis& t = *p.trellis;
  PrefixSearch tree(t);
  StepChecker checker(p, l);
  SearchResult result;
  SearchStats& stats = result.stats;
  std::optional<PrefixSearch::Popped> last;
  while (true) {
    if (checker.LimitReached(tree.num_nodes(), tree.MemoryBytes())) {
      FinishUnsafe(t, checker, checker.stop_reason(), &result);
      // Every path ranked before the unexamined frontier has been decided.
      if (last) {
        const uint64_t rank = Fitting(RankOf(t, t.CheapestCompletion(tree.ModesOf(last->node))));
        stats.search_depth = rank > 0 ? rank - 1 : 0;
      }
      break;
    }
    const auto popped = tree.Pop();
    if (!popped) {  // empty queue: no safe maneuver exists
      FinishUnsafe(t, checker, StopReason::kNone, &result);
      stats.search_depth = Fitting(CountPaths(t));
      break;
    }
    last = popped;
    const PrefixNode& node = tree.node(popped->node);
    const int depth = node.depth;
    if (depth > 0) {
      const StepChecker::Outcome out =
          checker.Check(depth, checker.PositionAt(tree, popped->node));
      if (out.conflict) {
        checker.NoteConflict(out, depth, [&] {
          return t.CheapestCompletion(tree.ModesOf(popped->node));
        });
        checker.Forget(tree, popped->node);
        continue;  // dropped with its whole subtree
      }
    }
    if (tree.IsComplete(popped->node)) {
      ++stats.paths_enumerated;
      FinishResolved(t, tree.ModesOf(popped->node), &result);
      stats.search_depth = Fitting(RankOf(t, result.path));
      break;
    }
    tree.Expand(*popped);
  }
  checker.RecordChecks(&stats);
  stats.nodes = tree.num_nodes();
  return result;
}

}  // namespace cdr
