// Counting paths of a trellis in the search order (total cost, then
// lexicographic order of the mode sequence) — the order every algorithm
// follows (docs/design.md#search-order), so that "search depth" is a well-defined rank.
// Counts saturate at UINT64_MAX.
#ifndef CDR_CORE_TRELLIS_PATH_COUNT_H_
#define CDR_CORE_TRELLIS_PATH_COUNT_H_

#include <cstdint>
#include <span>

#include "core/trellis/trellis.h"

namespace cdr {

// Number of paths with finite cost. Cost O(N M^2).
uint64_t CountPaths(const Trellis& trellis);

// 1 + the number of paths that come before `path` in the search order.
// REQUIRES: trellis.PathCost(path) is finite. Cost O(N M^2 K), K the number of
// distinct partial costs not above the path's cost.
uint64_t RankOf(const Trellis& trellis, std::span<const int> path);

}  // namespace cdr

#endif  // CDR_CORE_TRELLIS_PATH_COUNT_H_
