#include "core/trellis/prefix_search.h"

#include <algorithm>

namespace cdr {
PrefixSearch::PrefixSearch(const Trellis& trellis) : trellis_(trellis) {
  PrefixNode root;
  root.mode = static_cast<uint8_t>(trellis.start_mode());
  Bucket& first = buckets_[trellis.CostToGo(0, trellis.start_mode())];
  first.entries.push_back(MakeEntry(0, static_cast<NodeId>(nodes_.push_back(root))));
  entry_capacity_ = first.entries.capacity();
  frontier_size_ = 1;
}

std::optional<PrefixSearch::Popped> PrefixSearch::Pop() {
  if (!stack_.empty()) {
    const Entry e = stack_.back();
    stack_.pop_back();
    --frontier_size_;
    return Popped{e.node, current_f_, e.key()};
  }
  while (!buckets_.empty()) {
    auto it = buckets_.begin();
    Bucket& b = it->second;
    if (!b.sorted) {
      std::sort(b.entries.begin(), b.entries.end());
      b.sorted = true;
    }
    if (b.next < b.entries.size()) {
      current_f_ = it->first;
      --frontier_size_;
      const Entry e = b.entries[b.next++];
      return Popped{e.node, current_f_, e.key()};
    }
    entry_capacity_ -= b.entries.capacity();
    buckets_.erase(it);
  }
  return std::nullopt;
}

void PrefixSearch::Expand(const Popped& popped) {
  const PrefixNode parent = node(popped.node);
  const int depth = parent.depth + 1;
  const Cost parent_g = popped.f - trellis_.CostToGo(parent.depth, parent.mode);
  if (depth > trellis_.horizon()) return;
  const int shift = (trellis_.horizon() - depth) * trellis_.key_bits();
  // Children in decreasing mode order, so the smallest ends on top of the stack.
  Bucket* last_bucket = nullptr;
  Cost last_f = -1;
  for (int j = trellis_.num_modes() - 1; j >= 0; --j) {
    const Cost c = trellis_.TransitionCost(parent.mode, j);
    const Cost h = trellis_.CostToGo(depth, j);
    if (c >= kInfiniteCost || h >= kInfiniteCost) continue;
    PrefixNode child;
    child.parent = popped.node;
    child.mode = static_cast<uint8_t>(j);
    child.depth = static_cast<uint8_t>(depth);
    const Entry e = MakeEntry(popped.key | (static_cast<OrderKey>(j + 1) << shift), static_cast<NodeId>(nodes_.push_back(child)));
    const Cost f = parent_g + c + h;
    ++frontier_size_;
    if (f == popped.f) {  // next in lexicographic order within the current f
      stack_.push_back(e);
      continue;
    }
    if (last_bucket == nullptr || f != last_f) {
      last_bucket = &buckets_[f];
      last_f = f;
    }
    const std::size_t capacity = last_bucket->entries.capacity();
    last_bucket->entries.push_back(e);
    entry_capacity_ += last_bucket->entries.capacity() - capacity;
  }
}

std::vector<int> PrefixSearch::ModesOf(NodeId id) const {
  std::vector<int> modes(node(id).depth);
  for (NodeId n = id; node(n).parent >= 0; n = node(n).parent)
    modes[node(n).depth - 1] = node(n).mode;
  return modes;
}

}  // namespace cdr
