// kSlva and kCslva: the list Viterbi enumerator (trellis/path_enumerator.h)
// with PC checks on each listed path.
#include <array>

#include "core/search/step_checker.h"
#include "core/trellis/path_enumerator.h"

namespace cdr {
namespace {

// PrefixNode::flags bit: the prefix contains a known conflict (Table III n_c).
constexpr uint8_t kBlocked = 0x01;

// Nodes of a listed path from the root (index 0) to the leaf (index N).
void ChainOf(const PrefixSearch& tree, NodeId leaf, std::vector<NodeId>* chain) {
  chain->resize(tree.node(leaf).depth + 1);
  for (NodeId n = leaf; n >= 0; n = tree.node(n).parent) (*chain)[tree.node(n).depth] = n;
}

// Shared loop; `cslva` selects Table III's reuse of known conflicts.
SearchResult ListSearch(const SearchProblem& p, const SearchLimits& l, bool cslva) {
  const Trellis& t = *p.trellis;
  PathEnumerator enumerator(t);
  PrefixSearch& tree = enumerator.mutable_tree();
  StepChecker checker(p, l);
  SearchResult result;
  SearchStats& stats = result.stats;
  std::vector<NodeId> chain;
  StopReason stop = StopReason::kNone;
  while (true) {
    if (stats.paths_enumerated >= l.max_search_depth) {
      stop = StopReason::kSearchDepth;
      break;
    }
    if (checker.LimitReached(tree.num_nodes(), tree.MemoryBytes())) {
      stop = checker.stop_reason();
      break;
    }
    const auto listed = enumerator.Next();  // Table III 2b
    if (!listed) break;
    ++stats.paths_enumerated;
    ChainOf(tree, listed->leaf, &chain);
    const int n_steps = t.horizon();
    int first_step = 1;
    if (cslva) {
      // Table III 2c (tightened): the predecessor with the longest common
      // prefix shares steps 1..s-1; if it conflicts there, so does this path.
      const int s = listed->split_step;
      if (tree.node(chain[s - 1]).flags & kBlocked) {
        ++stats.paths_rejected_without_pc;  // 2d: rejected with no PC computed
        for (int n = s; n <= n_steps; ++n) tree.mutable_node(chain[n]).flags |= kBlocked;
        continue;
      }
      first_step = s;  // 2e: steps before the split are known conflict-free
    }
    int conflict_step = 0;
    for (int n = first_step; n <= n_steps; ++n) {
      const StepChecker::Outcome out = checker.Check(n, checker.PositionAt(tree, chain[n]));
      if (out.conflict) {
        conflict_step = n;
        checker.NoteConflict(out, n, [&] { return tree.ModesOf(listed->leaf); });
        break;
      }
    }
    if (conflict_step == 0) {
      FinishResolved(t, tree.ModesOf(listed->leaf), &result);
      stats.search_depth = stats.paths_enumerated;
      checker.RecordChecks(&stats);
      stats.nodes = tree.num_nodes();
      return result;
    }
    if (cslva)
      for (int n = conflict_step; n <= n_steps; ++n) tree.mutable_node(chain[n]).flags |= kBlocked;
  }
  FinishUnsafe(t, checker, stop, &result);
  stats.search_depth = stats.paths_enumerated;
  checker.RecordChecks(&stats);
  stats.nodes = tree.num_nodes();
  return result;
}

}  // namespace

SearchResult SearchSlva(const SearchProblem& p, const SearchLimits& l) {
  return ListSearch(p, l, /*cslva=*/false);
}

SearchResult SearchCslva(const SearchProblem& p, const SearchLimits& l) {
  return ListSearch(p, l, /*cslva=*/true);
}

}  // namespace cdr
