#include "core/trellis/path_enumerator.h"

namespace cdr {

PathEnumerator::PathEnumerator(const Trellis& trellis) : search_(trellis) {
  search_.mutable_node(0).flags |= kSeen;  // the root is shared by every path
}

std::optional<PathEnumerator::ListedPath> PathEnumerator::Next() {
  while (auto popped = search_.Pop()) {
    if (!search_.IsComplete(popped->node)) {
      search_.Expand(*popped);
      continue;
    }
    // Walk up to the first node an earlier path went through.
    NodeId n = popped->node;
    while (!(search_.node(n).flags & kSeen)) {
      search_.mutable_node(n).flags |= kSeen;
      n = search_.node(n).parent;
    }
    return ListedPath{popped->node, popped->f, search_.node(n).depth + 1};
  }
  return std::nullopt;
}

}  // namespace cdr
