// Independent oracle for the chance-constrained search (docs/design.md#algorithms): walks the
// brute-force path order (tests/core/testing_encounters.h) with a PC table
// per path and derives the answer, its depth, the least-risk candidate and
// the PC-check counts each algorithm must report. Plus a synthetic PC
// function for search-only tests.
#ifndef CDR_TESTS_CORE_SEARCH_SEARCH_ORACLE_H_
#define CDR_TESTS_CORE_SEARCH_SEARCH_ORACLE_H_

#include <algorithm>
#include <bit>
#include <cstdint>
#include <functional>
#include <map>
#include <vector>

#include "core/motion/mode_dynamics.h"
#include "core/probability/pc_estimator.h"
#include "core/random/counter_rng.h"
#include "core/search/search.h"
#include "tests/core/testing_encounters.h"

namespace cdr::testing {

// conflict[b][n - 1] and pc[b][n - 1] of one path, every check made.
struct PathTable {
  std::vector<std::vector<bool>> conflict;
  std::vector<std::vector<double>> pc;
};

struct OracleAnswer {
  bool resolved = false;
  std::vector<int> path;        // the answer, or the least-risk candidate
  int64_t cost = 0;
  uint64_t depth = 0;           // rank of the answer; all paths when none
  uint64_t full_checks = 0;     // brute / slva: every listed path from step 1
  uint64_t distinct_checks = 0; // cslva / best-first: each (prefix, intruder) once
  uint64_t rejected_without_pc = 0;  // cslva: paths whose known conflict precedes the split
  std::vector<uint64_t> conflicting_ranks;  // 1-based ranks of the paths before the answer
};

// `table(path)` gives a path's full PC table. The checks at a step go through
// the intruders in order and stop at the first conflict; a path's checks stop
// at its first conflicting step (search.h).
inline OracleAnswer RunOracle(const std::vector<RankedPath>& order, int intruders,
                              const std::function<PathTable(const std::vector<int>&)>& table) {
  OracleAnswer out;
  // Prefix (as a mode vector) -> feasible? for prefixes already checked.
  std::map<std::vector<int>, bool> known;
  // The 8 best conflicting paths by (PC at the first conflict asc, step desc,
  // rank); the least-risk candidate is chosen among them and the hold plans
  // after the walk (search.h).
  struct Cand {
    double pc;
    int step;
    size_t k;
  };
  std::vector<Cand> cands;
  for (size_t k = 0; k < order.size(); ++k) {
    const std::vector<int>& p = order[k].modes;
    const int n_steps = static_cast<int>(p.size());
    const PathTable t = table(p);
    // First conflict: (step, intruder).
    int fc_step = 0, fc_b = -1;
    for (int n = 1; n <= n_steps && fc_step == 0; ++n)
      for (int b = 0; b < intruders; ++b)
        if (t.conflict[b][n - 1]) {
          fc_step = n;
          fc_b = b;
          break;
        }
    auto checks_at = [&](int n) -> uint64_t {
      return n == fc_step ? static_cast<uint64_t>(fc_b + 1) : static_cast<uint64_t>(intruders);
    };
    // Full checks from step 1.
    const int last = fc_step == 0 ? n_steps : fc_step;
    for (int n = 1; n <= last; ++n) out.full_checks += checks_at(n);
    // Distinct checks: walk the prefixes; stop at a known conflict.
    bool rejected = true;
    for (int n = 1; n <= last; ++n) {
      std::vector<int> prefix(p.begin(), p.begin() + n);
      auto it = known.find(prefix);
      if (it != known.end()) {
        if (!it->second) break;  // known conflict before the first new prefix
        continue;
      }
      rejected = false;
      out.distinct_checks += checks_at(n);
      known[prefix] = n != fc_step;
    }
    if (fc_step == 0) {
      out.resolved = true;
      out.path = p;
      out.cost = order[k].cost;
      out.depth = k + 1;
      return out;
    }
    if (rejected) ++out.rejected_without_pc;
    out.conflicting_ranks.push_back(k + 1);
    const double pc = t.pc[fc_b][fc_step - 1];
    size_t i = 0;
    while (i < cands.size() &&
           !(pc < cands[i].pc || (pc == cands[i].pc && fc_step > cands[i].step)))
      ++i;
    bool seen_prefix = false;  // one candidate per first-conflict prefix
    for (size_t j = 0; j < i; ++j)
      seen_prefix |= cands[j].step == fc_step &&
                     std::equal(p.begin(), p.begin() + fc_step, order[cands[j].k].modes.begin());
    if (i < 8 && !seen_prefix) {
      cands.insert(cands.begin() + i, Cand{pc, fc_step, k});
      if (cands.size() > 8) cands.pop_back();
    }
  }
  // The least-risk candidate: the 8 above, then the hold plans (mode m held
  // for j = 1..N steps, completed the cheapest way: the first path in the
  // order with that prefix), by lowest (max PC, sum PC, cost), first listed
  // on ties.
  std::vector<size_t> listed;
  for (const Cand& c : cands) listed.push_back(c.k);
  if (!order.empty()) {
    const int n_steps = static_cast<int>(order.front().modes.size());
    int modes = 0;
    for (const RankedPath& r : order)
      for (int m : r.modes) modes = std::max(modes, m + 1);
    for (int m = 0; m < modes; ++m)
      for (int j = 1; j <= n_steps; ++j)
        for (size_t k = 0; k < order.size(); ++k)
          if (std::all_of(order[k].modes.begin(), order[k].modes.begin() + j,
                          [m](int x) { return x == m; })) {
            listed.push_back(k);
            break;
          }
  }
  bool found = false;
  double best_max = 0, best_sum = 0;
  int64_t best_cost = 0;
  for (size_t k : listed) {
    const PathTable t = table(order[k].modes);
    double max_pc = 0, sum_pc = 0;  // summed step by step, intruders in order, as the search does
    for (size_t n = 0; n < order[k].modes.size(); ++n)
      for (const auto& row : t.pc) {
        max_pc = std::max(max_pc, row[n]);
        sum_pc += row[n];
      }
    if (!found || max_pc < best_max ||
        (max_pc == best_max &&
         (sum_pc < best_sum || (sum_pc == best_sum && order[k].cost < best_cost)))) {
      found = true;
      best_max = max_pc;
      best_sum = sum_pc;
      best_cost = order[k].cost;
      out.path = order[k].modes;
      out.cost = order[k].cost;
    }
  }
  out.depth = order.size();
  return out;
}

// The full PC table of a path under any PcEstimator, the ownship propagated
// along the path from `initial` (the same arithmetic as the search).
inline PathTable TableOf(const PcEstimator& pc, const Gaussian& initial,
                         const std::vector<ModeDynamics>& dynamics, const std::vector<int>& path) {
  PathTable t;
  const int b_count = pc.num_intruders();
  t.conflict.assign(b_count, std::vector<bool>(path.size(), false));
  t.pc.assign(b_count, std::vector<double>(path.size(), 0.0));
  Gaussian g = initial;
  for (size_t n = 1; n <= path.size(); ++n) {
    g = Propagate(g, dynamics[path[n - 1]]);
    const OwnshipPosition own = OwnshipPositionOf(g);
    for (int b = 0; b < b_count; ++b) {
      const PcResult r = pc.Evaluate(b, static_cast<int>(n), own);
      t.conflict[b][n - 1] = r.conflict;
      t.pc[b][n - 1] = r.pc;
    }
  }
  return t;
}

// A synthetic PC: a hash of (salt, intruder, step, the exact bits of the
// ownship mean) decides the conflict with a per-step rate, and the PC values
// are quantised so that the least-risk tie-breaks are exercised. A pure
// function of the ownship position, as the interface demands.
class SyntheticPc final : public PcEstimator {
 public:
  SyntheticPc(int intruders, int steps, uint64_t salt, std::vector<double> rate_per_step)
      : intruders_(intruders), steps_(steps), salt_(salt), rate_(std::move(rate_per_step)) {}
  int num_intruders() const override { return intruders_; }
  int num_steps() const override { return steps_; }
  // Always exact (an estimator may, but need not, stop early). Declared
  // without `override` for both forms of PcEstimator::Evaluate.
  PcResult Evaluate(int intruder, int step, const OwnshipPosition& own,
                    double /*stop_above_pc*/) const {
    return Evaluate(intruder, step, own);
  }
  PcResult Evaluate(int intruder, int step, const OwnshipPosition& own) const {
    uint64_t h = Mix64(salt_ ^ (static_cast<uint64_t>(intruder) << 40) ^ static_cast<uint64_t>(step));
    for (int k = 0; k < 3; ++k) h = Mix64(h ^ std::bit_cast<uint64_t>(own.mean[k]));
    const double u = static_cast<double>(h >> 11) * 0x1.0p-53;
    PcResult r;
    if (u < rate_[step - 1]) {
      r.pc = 1e-3 * static_cast<double>(1 + (h & 3));  // 1e-3 .. 4e-3
      r.conflict = true;
    } else {
      r.pc = (h & 4) ? 5e-4 : 0.0;
    }
    return r;
  }

 private:
  int intruders_, steps_;
  uint64_t salt_;
  std::vector<double> rate_;
};

inline const Algorithm kAllAlgorithms[] = {Algorithm::kBruteForce, Algorithm::kSlva,
                                           Algorithm::kCslva, Algorithm::kBestFirst};

}  // namespace cdr::testing

#endif  // CDR_TESTS_CORE_SEARCH_SEARCH_ORACLE_H_
