#include "core/trellis/prefix_search.h"

#include <algorithm>

namespace cdr {
namespace {

// Min-heap order on keys (std heap algorithms build max-heaps).
struct KeyGreater {
  template <typename E>
  bool operator()(const E& a, const E& b) const { return a.key > b.key; }
};

}  // namespace

PrefixSearch::PrefixSearch(const Trellis& trellis) : trellis_(trellis) {
  PrefixNode root;
  root.mode = static_cast<uint8_t>(trellis.start_mode());
  nodes_.push_back(root);
  buckets_[trellis.CostToGo(0, trellis.start_mode())].push_back({0, 0});
  frontier_size_ = 1;
}

std::optional<PrefixSearch::Popped> PrefixSearch::Pop() {
  if (buckets_.empty()) return std::nullopt;
  auto it = buckets_.begin();
  std::vector<Entry>& heap = it->second;
  std::pop_heap(heap.begin(), heap.end(), KeyGreater());
  const Entry e = heap.back();
  heap.pop_back();
  const Cost f = it->first;
  if (heap.empty()) buckets_.erase(it);
  --frontier_size_;
  return Popped{e.node, f, e.key};
}

void PrefixSearch::Expand(const Popped& popped) {
  const PrefixNode parent = nodes_[popped.node];
  const int depth = parent.depth + 1;
  if (depth > trellis_.horizon()) return;
  const int m = trellis_.num_modes();
  const int shift = (trellis_.horizon() - depth) * trellis_.key_bits();
  // Children in increasing mode order; all of one f share a bucket.
  std::vector<Entry>* last_bucket = nullptr;
  Cost last_f = -1;
  for (int j = 0; j < m; ++j) {
    const Cost c = trellis_.TransitionCost(parent.mode, j);
    const Cost h = trellis_.CostToGo(depth, j);
    if (c >= kInfiniteCost || h >= kInfiniteCost) continue;
    PrefixNode child;
    child.g = parent.g + c;
    child.parent = popped.node;
    child.mode = static_cast<uint8_t>(j);
    child.depth = static_cast<uint8_t>(depth);
    const NodeId id = static_cast<NodeId>(nodes_.size());
    nodes_.push_back(child);
    const Cost f = child.g + h;
    if (last_bucket == nullptr || f != last_f) {
      last_bucket = &buckets_[f];
      last_f = f;
    }
    last_bucket->push_back({popped.key | (static_cast<OrderKey>(j + 1) << shift), id});
    std::push_heap(last_bucket->begin(), last_bucket->end(), KeyGreater());
    ++frontier_size_;
  }
}

std::vector<int> PrefixSearch::ModesOf(NodeId id) const {
  std::vector<int> modes(nodes_[id].depth);
  for (NodeId n = id; nodes_[n].parent >= 0; n = nodes_[n].parent)
    modes[nodes_[n].depth - 1] = nodes_[n].mode;
  return modes;
}

}  // namespace cdr
