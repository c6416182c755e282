#include "core/trellis/trellis.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace cdr {

Cost ToCost(double request_units) {
  return static_cast<Cost>(std::llround(request_units * kCostScale));
}
double FromCost(Cost cost) { return static_cast<double>(cost) / kCostScale; }

absl::StatusOr<Trellis> Trellis::Create(int num_modes, int horizon, int start_mode,
                                        int end_mode, const std::vector<double>& cost,
                                        const std::vector<bool>& allowed) {
  if (num_modes < 1) return absl::InvalidArgumentError("encounter.ownship.modes: at least one mode");
  if (horizon < 1) return absl::InvalidArgumentError("encounter.horizon_steps: at least 1");
  const size_t mm = static_cast<size_t>(num_modes) * num_modes;
  if (cost.size() != mm)
    return absl::InvalidArgumentError(
        absl::StrCat("encounter.ownship.transition_cost.matrix: ", cost.size(), " values, want M x M = ", mm));
  if (!allowed.empty() && allowed.size() != mm)
    return absl::InvalidArgumentError(absl::StrCat(
        "encounter.ownship.allowed_transitions: ", allowed.size(), " values, want M x M = ", mm));
  if (start_mode < 0 || start_mode >= num_modes)
    return absl::InvalidArgumentError("encounter.ownship.start_mode: out of range");
  if (end_mode < 0 || end_mode >= num_modes)
    return absl::InvalidArgumentError("encounter.ownship.end_mode: out of range");
  Trellis t;
  t.num_modes_ = num_modes;
  t.horizon_ = horizon;
  t.start_mode_ = start_mode;
  t.end_mode_ = end_mode;
  t.key_bits_ = 1;
  while ((1 << t.key_bits_) < num_modes + 1) ++t.key_bits_;
  if (t.key_bits_ * horizon > 128)
    return absl::InvalidArgumentError(absl::StrCat(
        "encounter.horizon_steps: ", horizon, " steps of ", num_modes,
        " modes exceed the 128-bit path order key"));
  t.cost_.resize(mm);
  for (size_t k = 0; k < mm; ++k) {
    if (!std::isfinite(cost[k]) || cost[k] < 0 || cost[k] * kCostScale > 1e15)
      return absl::InvalidArgumentError(absl::StrCat(
          "encounter.ownship.transition_cost.matrix[", k, "]: must be finite, >= 0 and <= 1e9"));
    t.cost_[k] = (!allowed.empty() && !allowed[k]) ? kInfiniteCost : ToCost(cost[k]);
  }
  // Backward Viterbi (Table II run from the end): h_N(end) = 0,
  // h_n(i) = min_j c(i, j) + h_{n+1}(j).
  t.cost_to_go_.assign(static_cast<size_t>(horizon + 1) * num_modes, kInfiniteCost);
  t.cost_to_go_[horizon * num_modes + end_mode] = 0;
  for (int n = horizon - 1; n >= 0; --n) {
    for (int i = 0; i < num_modes; ++i) {
      Cost best = kInfiniteCost;
      for (int j = 0; j < num_modes; ++j) {
        const Cost c = t.TransitionCost(i, j), h = t.CostToGo(n + 1, j);
        if (c < kInfiniteCost && h < kInfiniteCost) best = std::min(best, c + h);
      }
      t.cost_to_go_[n * num_modes + i] = best;
    }
  }
  if (t.CostToGo(0, start_mode) >= kInfiniteCost)
    return absl::InvalidArgumentError(absl::StrCat(
        "encounter.ownship.end_mode: mode ", end_mode, " cannot be reached from start mode ",
        start_mode, " in ", horizon, " steps with the allowed transitions"));
  return t;
}

Cost Trellis::PathCost(std::span<const int> modes) const {
  if (static_cast<int>(modes.size()) != horizon_ || modes.back() != end_mode_)
    return kInfiniteCost;
  Cost total = 0;
  int prev = start_mode_;
  for (int m : modes) {
    if (m < 0 || m >= num_modes_) return kInfiniteCost;
    const Cost c = TransitionCost(prev, m);
    if (c >= kInfiniteCost) return kInfiniteCost;
    total += c;
    prev = m;
  }
  return total;
}

std::vector<int> Trellis::CheapestCompletion(std::span<const int> prefix) const {
  std::vector<int> path(prefix.begin(), prefix.end());
  if (static_cast<int>(path.size()) > horizon_) return {};
  int prev = start_mode_;
  for (int m : path) {  // the prefix itself must be a trellis prefix
    if (m < 0 || m >= num_modes_ || TransitionCost(prev, m) >= kInfiniteCost) return {};
    prev = m;
  }
  if (CostToGo(static_cast<int>(path.size()), prev) >= kInfiniteCost) return {};
  for (int n = static_cast<int>(path.size()) + 1; n <= horizon_; ++n) {
    const Cost want = CostToGo(n - 1, prev);
    for (int j = 0; j < num_modes_; ++j) {
      const Cost c = TransitionCost(prev, j), h = CostToGo(n, j);
      if (c < kInfiniteCost && h < kInfiniteCost && c + h == want) {
        path.push_back(j);
        prev = j;
        break;
      }
    }
  }
  return path;
}

std::vector<int> Trellis::BestPath() const { return CheapestCompletion({}); }

}  // namespace cdr
