// Best-first growth of the trellis' prefix tree — the engine behind the list
// Viterbi enumerator and the best-first search (docs/design.md#enumeration). A node is a path
// prefix (m_1..m_d); it leaves Pop() in (f, lexicographic) order, with
// f = g (cost so far) + the exact backward cost-to-go, so complete paths leave
// in (cost, lexicographic) order. Children exist only once Expand() made them;
// a child that cannot reach the end mode is never created.
// Bucket queue keyed by f. Within a bucket, order is lexicographic on a
// 128-bit key whose digits are the modes (step 1 most significant, 0 = "no
// mode yet"), so a prefix sorts before its extensions. A bucket is filled only
// while lower buckets are processed, so it is sorted once when it becomes
// current; children with the current f are then exactly the next nodes in
// lexicographic order and go on a depth-first stack (pop O(1) amortised).
#ifndef CDR_CORE_TRELLIS_PREFIX_SEARCH_H_
#define CDR_CORE_TRELLIS_PREFIX_SEARCH_H_

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "core/common/chunked_vector.h"
#include "core/trellis/trellis.h"

namespace cdr {

using NodeId = int32_t;
using OrderKey = unsigned __int128;

// A node's cost so far is not stored: g = f - CostToGo(depth, mode), f from Pop().
struct PrefixNode {
  NodeId parent = -1;   // -1 for the root
  int32_t slot = -1;    // free for the caller (e.g. an index into cached state)
  uint8_t mode = 0;     // m_depth (the start mode for the root)
  uint8_t depth = 0;    // d: the step this node reaches
  uint8_t flags = 0;    // free for the caller
};

class PrefixSearch {
 public:
  struct Popped {
    NodeId node;
    Cost f;
    OrderKey key;
  };

  // REQUIRES: `trellis` outlives this object.
  explicit PrefixSearch(const Trellis& trellis);

  // The next node in (f, key) order; the root comes first. nullopt when the
  // frontier is empty.
  std::optional<Popped> Pop();
  // Pushes the children of a popped node (only those that can still reach the
  // end mode). No-op for a complete node.
  void Expand(const Popped& popped);

  bool IsComplete(NodeId id) const { return node(id).depth == trellis_.horizon(); }
  const PrefixNode& node(NodeId id) const { return nodes_[id]; }
  PrefixNode& mutable_node(NodeId id) { return nodes_[id]; }
  std::size_t num_nodes() const { return nodes_.size(); }
  std::size_t frontier_size() const { return frontier_size_; }
  const Trellis& trellis() const { return trellis_; }
  // m_1..m_depth of a node.
  std::vector<int> ModesOf(NodeId id) const;

 private:
  struct Entry {  // the key as two words keeps the entry at 24 bytes
    uint64_t key_hi, key_lo;
    NodeId node;
    OrderKey key() const { return (static_cast<OrderKey>(key_hi) << 64) | key_lo; }
    bool operator<(const Entry& o) const {
      return key_hi != o.key_hi ? key_hi < o.key_hi : key_lo < o.key_lo;
    }
  };
  static Entry MakeEntry(OrderKey key, NodeId node) {
    return Entry{static_cast<uint64_t>(key >> 64), static_cast<uint64_t>(key), node};
  }
  struct Bucket {
    std::vector<Entry> entries;  // unsorted until the bucket becomes current
    std::size_t next = 0;        // entries before this have been popped
    bool sorted = false;
  };
  const Trellis& trellis_;
  ChunkedVector<PrefixNode> nodes_;  // growth never moves nodes
  std::map<Cost, Bucket> buckets_;  // f -> bucket; begin() is current
  std::vector<Entry> stack_;        // current-f children, smallest on top
  Cost current_f_ = 0;
  std::size_t frontier_size_ = 0;
};

}  // namespace cdr

#endif  // CDR_CORE_TRELLIS_PREFIX_SEARCH_H_
