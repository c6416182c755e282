#include "core/simulation/clairvoyant.h"

#include <algorithm>
#include <limits>
#include <optional>
#include <utility>

#include "core/common/status_macros.h"
#include "core/trellis/prefix_search.h"
#include "core/trellis/trellis.h"

namespace cdr::simulation {
namespace {

// The truth after a prefix m_1..m_d: the ownship at time dT, the true
// minimum so far, and whether the run is over (every separation opening
// after some step <= d, or d >= max_steps): then no later mode matters.
struct PrefixTruth {
  Vector5d own;
  double min_separation;
  bool over;
};

class PrefixFlyer {
 public:
  explicit PrefixFlyer(const TrueFlight& flight) : flight_(flight) {}

  PrefixTruth Root() const { return {flight_.truth().own_initial, flight_.InitialSeparation(), false}; }

  // The prefix extended by `mode` at step d + 1, from the prefix of depth d.
  PrefixTruth Extend(const PrefixTruth& parent, int d, int mode) {
    if (parent.over || d >= flight_.max_steps()) return {parent.own, parent.min_separation, true};
    ++nodes_;
    const TrueFlight::Step step = flight_.Fly(d, parent.own, mode);
    return {step.state, std::min(parent.min_separation, step.min_separation), step.over};
  }

  // A complete prefix (depth N) flown on in `end_mode` to the end of the run;
  // stops early once the minimum is <= `floor`.
  double Finish(PrefixTruth t, int depth, int end_mode, double floor) {
    for (int d = depth; !t.over && t.min_separation > floor; ++d) t = Extend(t, d, end_mode);
    return t.min_separation;
  }

  uint64_t nodes() const { return nodes_; }

 private:
  const TrueFlight& flight_;
  uint64_t nodes_ = 0;
};

// Phase 1: the first path in (cost, lexicographic) order whose true minimum is > 1.
std::optional<ClairvoyantPlan> CheapestSafe(const Trellis& trellis, PrefixFlyer& flyer,
                                            uint64_t max_nodes, bool* exhaustive) {
  PrefixSearch search(trellis);
  std::vector<PrefixTruth> truths;  // by PrefixNode::slot
  const uint64_t start_nodes = flyer.nodes();
  while (std::optional<PrefixSearch::Popped> popped = search.Pop()) {
    if (flyer.nodes() - start_nodes >= max_nodes) {
      *exhaustive = false;
      return std::nullopt;
    }
    PrefixNode& node = search.mutable_node(popped->node);
    const PrefixTruth t =
        node.parent < 0 ? flyer.Root()
                        : flyer.Extend(truths[search.node(node.parent).slot], node.depth - 1,
                                       node.mode);
    if (t.min_separation <= 1.0) continue;  // lost: so is every extension
    if (search.IsComplete(popped->node)) {
      const double min = flyer.Finish(t, node.depth, trellis.end_mode(), 1.0);
      if (min <= 1.0) continue;
      ClairvoyantPlan plan;
      plan.safe = true;
      plan.modes = search.ModesOf(popped->node);
      plan.cost = FromCost(popped->f);
      plan.min_separation = min;
      return plan;
    }
    node.slot = static_cast<int32_t>(truths.size());
    truths.push_back(t);
    search.Expand(*popped);
  }
  return std::nullopt;
}

// Phase 2: depth-first branch and bound for the largest true minimum;
// children in decreasing order of their minimum so far.
class MaxMinSearch {
 public:
  MaxMinSearch(const Trellis& trellis, PrefixFlyer& flyer, uint64_t max_nodes)
      : trellis_(trellis), flyer_(flyer), budget_end_(flyer.nodes() + max_nodes) {}

  void Run() {
    std::vector<int> prefix;
    Visit(flyer_.Root(), trellis_.start_mode(), &prefix);
  }

  bool exhaustive() const { return exhaustive_; }
  const std::vector<int>& best() const { return best_; }
  double best_min() const { return best_min_; }

 private:
  void Visit(const PrefixTruth& t, int last, std::vector<int>* prefix) {
    if (t.min_separation <= best_min_) return;  // no extension does better
    const int d = static_cast<int>(prefix->size());
    if (d == trellis_.horizon()) {
      const double min = flyer_.Finish(t, d, trellis_.end_mode(), best_min_);
      if (min > best_min_) {
        best_min_ = min;
        best_ = *prefix;
      }
      return;
    }
    if (t.over) {  // every completion keeps this minimum: take the cheapest
      best_min_ = t.min_separation;
      best_ = trellis_.CheapestCompletion(*prefix);
      return;
    }
    if (flyer_.nodes() >= budget_end_) {
      exhaustive_ = false;
      if (best_.empty()) {  // a plan to fly all the same: the cheapest completion
        best_ = trellis_.CheapestCompletion(*prefix);
        best_min_ = -std::numeric_limits<double>::infinity();
      }
      return;
    }
    std::vector<std::pair<PrefixTruth, int>> children;
    for (int m = 0; m < trellis_.num_modes(); ++m)
      if (trellis_.TransitionCost(last, m) < kInfiniteCost &&
          trellis_.CostToGo(d + 1, m) < kInfiniteCost)
        children.emplace_back(flyer_.Extend(t, d, m), m);
    std::stable_sort(children.begin(), children.end(), [](const auto& a, const auto& b) {
      return a.first.min_separation > b.first.min_separation;
    });
    for (const auto& [child, m] : children) {
      prefix->push_back(m);
      Visit(child, m, prefix);
      prefix->pop_back();
    }
  }

  const Trellis& trellis_;
  PrefixFlyer& flyer_;
  const uint64_t budget_end_;
  bool exhaustive_ = true;
  std::vector<int> best_;
  double best_min_ = -std::numeric_limits<double>::infinity();
};

}  // namespace

double TrueMinSeparation(const TrueFlight& flight, const std::vector<int>& plan, int end_mode) {
  const PlanSeparation s = FlyPlan(flight, 0, flight.truth().own_initial, plan, end_mode);
  return std::min({flight.InitialSeparation(), s.within, s.after});
}

absl::StatusOr<ClairvoyantPlan> FindClairvoyantPlan(const Encounter& scenario,
                                                    const TrueFlight& flight,
                                                    const ClairvoyantOptions& options) {
  const Ownship& own = scenario.ownship;
  CDR_ASSIGN_OR_RETURN(const Trellis trellis,
                       Trellis::Create(static_cast<int>(own.modes.size()), scenario.horizon_steps,
                                       own.start_mode, own.end_mode, own.transition_cost,
                                       own.allowed_transitions));
  PrefixFlyer flyer(flight);
  bool exhaustive = true;
  std::optional<ClairvoyantPlan> safe = CheapestSafe(trellis, flyer, options.max_nodes, &exhaustive);
  if (safe) {
    safe->nodes = flyer.nodes();
    return *std::move(safe);
  }
  MaxMinSearch search(trellis, flyer, options.max_nodes);
  search.Run();
  ClairvoyantPlan plan;
  plan.exhaustive = exhaustive && search.exhaustive();
  plan.modes = search.best();
  plan.cost = FromCost(trellis.PathCost(plan.modes));
  plan.min_separation = TrueMinSeparation(flight, plan.modes, own.end_mode);
  // Only after a phase-1 cut can phase 2 find a safe plan (then not proven cheapest).
  plan.safe = plan.min_separation > 1.0;
  plan.nodes = flyer.nodes();
  return plan;
}

}  // namespace cdr::simulation
