// The model-switching trellis (paper §III-B, Fig. 1): modes 0..M-1 at steps
// 0..N, the start mode fixed at step 0 and the end mode at step N. A path is
// the mode sequence (m_1, ..., m_N) with m_N = end; its cost is eq. 15.
// Costs are integers (micro-units of the request's cost unit) so that ties
// are exact; a forbidden transition has kInfiniteCost.
#ifndef CDR_CORE_TRELLIS_TRELLIS_H_
#define CDR_CORE_TRELLIS_TRELLIS_H_

#include <cstdint>
#include <span>
#include <vector>

#include "absl/status/statusor.h"

namespace cdr {

using Cost = int64_t;
inline constexpr Cost kInfiniteCost = INT64_MAX / 4;
// Integer cost units per unit of the request's cost (1e-6 resolution).
inline constexpr double kCostScale = 1e6;

Cost ToCost(double request_units);
double FromCost(Cost cost);

class Trellis {
 public:
  // `cost` is M x M row-major in request units (finite, >= 0); `allowed` is
  // M x M row-major or empty (all allowed). Errors: kInvalidArgument naming
  // the problem (sizes, modes out of range, an end mode that cannot be
  // reached from the start mode in `horizon` steps, a trellis too large for
  // the 128-bit path order key).
  static absl::StatusOr<Trellis> Create(int num_modes, int horizon, int start_mode,
                                        int end_mode, const std::vector<double>& cost,
                                        const std::vector<bool>& allowed);

  int num_modes() const { return num_modes_; }
  int horizon() const { return horizon_; }
  int start_mode() const { return start_mode_; }
  int end_mode() const { return end_mode_; }

  // c(from, to) (eq. 20/22 or explicit), kInfiniteCost when forbidden.
  Cost TransitionCost(int from, int to) const { return cost_[from * num_modes_ + to]; }
  // Exact minimum cost from mode `mode` at step `step` to the end mode at step
  // N (the backward Viterbi recursion of Table II); kInfiniteCost if none.
  Cost CostToGo(int step, int mode) const { return cost_to_go_[step * num_modes_ + mode]; }
  // Eq. 15 for modes m_1..m_N (size N); kInfiniteCost if a transition is
  // forbidden or m_N is not the end mode.
  Cost PathCost(std::span<const int> modes) const;
  // The cheapest path; among equal costs the lexicographically smallest.
  std::vector<int> BestPath() const;
  // The cheapest, then lexicographically smallest, completion of a prefix
  // m_1..m_d (d <= N) to a full path; empty if none exists (including a
  // prefix with a forbidden transition or a mode out of range).
  std::vector<int> CheapestCompletion(std::span<const int> prefix) const;

  // Bits per mode digit in the lexicographic order key (prefix_search.h).
  int key_bits() const { return key_bits_; }

 private:
  int num_modes_ = 0, horizon_ = 0, start_mode_ = 0, end_mode_ = 0, key_bits_ = 0;
  std::vector<Cost> cost_;         // M x M
  std::vector<Cost> cost_to_go_;   // (N + 1) x M
};

}  // namespace cdr

#endif  // CDR_CORE_TRELLIS_TRELLIS_H_
