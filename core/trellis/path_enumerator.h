// List Viterbi enumerator: every path of the trellis exactly once, in
// (cost, lexicographic) order — the tree-trellis algorithm with the
// orientation reversed (prefixes grown forward, exact backward cost-to-go),
// amortised O(N M log) per path. Each path comes with its split step s: the
// first step at which it differs from every path listed before it (steps
// 1..s-1 are shared with some earlier path). The prefix tree doubles as the
// trie that gives s: walk up from the new leaf to the first node already seen.
#ifndef CDR_CORE_TRELLIS_PATH_ENUMERATOR_H_
#define CDR_CORE_TRELLIS_PATH_ENUMERATOR_H_

#include <optional>

#include "core/trellis/prefix_search.h"

namespace cdr {

class PathEnumerator {
 public:
  struct ListedPath {
    NodeId leaf;     // complete node in tree(); its ancestors are the prefixes
    Cost cost;
    int split_step;  // 1..N
  };

  // REQUIRES: `trellis` outlives this object.
  explicit PathEnumerator(const Trellis& trellis);

  // The next path, or nullopt when every path has been listed.
  std::optional<ListedPath> Next();

  const PrefixSearch& tree() const { return search_; }
  PrefixSearch& mutable_tree() { return search_; }

  // Flag bit in PrefixNode::flags that the enumerator owns.
  static constexpr uint8_t kSeen = 0x80;

 private:
  PrefixSearch search_;
};

}  // namespace cdr

#endif  // CDR_CORE_TRELLIS_PATH_ENUMERATOR_H_
