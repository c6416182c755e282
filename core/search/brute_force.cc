// kBruteForce: every path, sorted by (cost, lexicographic), checked in full
// from step 1 — independent of the prefix tree, so it is an oracle for it.
#include <algorithm>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/search/step_checker.h"
#include "core/trellis/path_count.h"

namespace cdr {

absl::StatusOr<SearchResult> SearchBruteForce(const SearchProblem& p, const SearchLimits& l) {
  const Trellis& t = *p.trellis;
  const int m = t.num_modes(), n_steps = t.horizon();
  // 2^22 paths (64 MiB of (cost, code) pairs) covers the paper's full 5-mode
  // N = 10 trellis (5^9 = 1,953,125) and bounds what one request can allocate.
  constexpr uint64_t kMaxPaths = uint64_t{1} << 22;
  uint64_t sequences = 1;  // M^(N-1) candidate sequences m_1..m_{N-1}
  for (int n = 1; n < n_steps; ++n) {
    sequences *= m;
    if (sequences > kMaxPaths)
      return absl::InvalidArgumentError(absl::StrCat(
          "search.algorithm: brute force is limited to 2^22 paths; this trellis has ", m,
          "^", n_steps - 1));
  }
  // Odometer over m_1..m_{N-1} with m_1 most significant: numeric order of
  // the code is lexicographic order of the sequence.
  SearchResult result;
  StepChecker checker(p, l);
  std::vector<std::pair<Cost, uint64_t>> paths;
  std::vector<int> modes(n_steps, 0);
  modes[n_steps - 1] = t.end_mode();
  for (uint64_t code = 0; code < sequences; ++code) {
    // Listing millions of paths takes a while: honour the deadline and
    // cancellation here too.
    if ((code & 0xFFFF) == 0xFFFF && checker.ClockOrCancelStops()) {
      FinishUnsafe(t, checker, checker.stop_reason(), &result);
      return result;
    }
    uint64_t c = code;
    for (int n = n_steps - 2; n >= 0; --n) {
      modes[n] = static_cast<int>(c % m);
      c /= m;
    }
    const Cost cost = t.PathCost(modes);
    if (cost < kInfiniteCost) paths.emplace_back(cost, code);
  }
  std::sort(paths.begin(), paths.end());
  for (const auto& [cost, code] : paths) {
    if (result.stats.paths_enumerated >= l.max_search_depth) {
      FinishUnsafe(t, checker, StopReason::kSearchDepth, &result);
      result.stats.search_depth = result.stats.paths_enumerated;
      checker.RecordChecks(&result.stats);
      return result;
    }
    if (checker.LimitReached(0)) break;
    uint64_t c = code;
    for (int n = n_steps - 2; n >= 0; --n) {
      modes[n] = static_cast<int>(c % m);
      c /= m;
    }
    ++result.stats.paths_enumerated;
    Gaussian own = *p.ownship;
    bool conflict = false;
    for (int n = 1; n <= n_steps && !conflict; ++n) {
      own = checker.Step(own, modes[n - 1]);
      const StepChecker::Outcome out = checker.Check(n, OwnshipPositionOf(own));
      if (out.conflict) {
        conflict = true;
        checker.NoteConflict(out, n, [&] { return modes; });
      }
    }
    if (!conflict) {
      FinishResolved(t, modes, &result);
      result.stats.search_depth = result.stats.paths_enumerated;
      checker.RecordChecks(&result.stats);
      return result;
    }
  }
  FinishUnsafe(t, checker, checker.stop_reason(), &result);
  result.stats.search_depth = result.stats.paths_enumerated;
  checker.RecordChecks(&result.stats);
  return result;
}

}  // namespace cdr
