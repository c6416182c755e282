#include "core/trellis/path_count.h"

#include <limits>
#include <map>
#include <vector>

namespace cdr {
namespace {

uint64_t SaturatingAdd(uint64_t a, uint64_t b) {
  const uint64_t s = a + b;
  return s < a ? std::numeric_limits<uint64_t>::max() : s;
}

}  // namespace

uint64_t CountPaths(const Trellis& t) {
  const int m = t.num_modes(), n_steps = t.horizon();
  std::vector<uint64_t> next(m, 0), cur(m, 0);
  next[t.end_mode()] = 1;  // completions from step N
  for (int n = n_steps - 1; n >= 0; --n) {
    for (int i = 0; i < m; ++i) {
      uint64_t total = 0;
      for (int j = 0; j < m; ++j)
        if (t.TransitionCost(i, j) < kInfiniteCost) total = SaturatingAdd(total, next[j]);
      cur[i] = total;
    }
    std::swap(cur, next);
  }
  return next[t.start_mode()];
}

uint64_t RankOf(const Trellis& t, std::span<const int> path) {
  const int m = t.num_modes(), n_steps = t.horizon();
  const Cost budget = t.PathCost(path);
  if (budget >= kInfiniteCost) return 0;
  // completions[n][i]: completion cost from (step n, mode i) -> number of
  // completions, restricted to costs <= budget.
  using CostCounts = std::map<Cost, uint64_t>;
  std::vector<std::vector<CostCounts>> completions(n_steps + 1, std::vector<CostCounts>(m));
  completions[n_steps][t.end_mode()][0] = 1;
  for (int n = n_steps - 1; n >= 0; --n) {
    for (int i = 0; i < m; ++i) {
      CostCounts& out = completions[n][i];
      for (int j = 0; j < m; ++j) {
        const Cost c = t.TransitionCost(i, j);
        if (c >= kInfiniteCost) continue;
        for (const auto& [rest, count] : completions[n + 1][j]) {
          if (c + rest > budget) break;
          uint64_t& slot = out[c + rest];
          slot = SaturatingAdd(slot, count);
        }
      }
    }
  }
  uint64_t before = 0;
  for (const auto& [cost, count] : completions[0][t.start_mode()]) {
    if (cost >= budget) break;
    before = SaturatingAdd(before, count);
  }
  // Equal cost, lexicographically smaller: branch off the path at step n to a
  // smaller mode j and complete with exactly the remaining budget.
  Cost spent = 0;
  int prev = t.start_mode();
  for (int n = 1; n <= n_steps; ++n) {
    for (int j = 0; j < path[n - 1]; ++j) {
      const Cost c = t.TransitionCost(prev, j);
      if (c >= kInfiniteCost) continue;
      const auto it = completions[n][j].find(budget - spent - c);
      if (it != completions[n][j].end()) before = SaturatingAdd(before, it->second);
    }
    spent += t.TransitionCost(prev, path[n - 1]);
    prev = path[n - 1];
  }
  return SaturatingAdd(before, 1);
}

}  // namespace cdr
