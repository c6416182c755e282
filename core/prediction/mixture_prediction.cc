#include "core/prediction/mixture_prediction.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <tuple>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/common/bit_key_index.h"
#include "core/motion/mode_dynamics.h"

namespace cdr {
namespace {

// Mean and the upper triangle of the covariance of a kinematic Gaussian.
using GaussianKey = std::array<double, kStateDim + kStateDim * (kStateDim + 1) / 2>;

GaussianKey KeyOf(const Gaussian& g) {
  GaussianKey key;
  std::size_t k = 0;
  for (int i = 0; i < kStateDim; ++i) key[k++] = g.mean[i];
  for (int i = 0; i < kStateDim; ++i)
    for (int j = i; j < kStateDim; ++j) key[k++] = g.covariance(i, j);
  return key;
}

// Pruned weight, per step: the pieces where it can be, grouped at the end
// into at most kMaxPrunedPieces cylinders (a grid of x strips, each cut by y,
// equal counts; deterministic).
class PrunedReach {
 public:
  PrunedReach(const std::vector<ModeDynamics>& dynamics, int horizon, const Vector3d& scale)
      : dynamics_(dynamics), horizon_(horizon), scale_(scale), steps_(horizon) {}
  bool enabled() const { return scale_.squaredNorm() > 0.0 && bounded_; }
  // A component of weight `w` whose parent is group `g` of step n - 1 (n = 1:
  // the start) dropped on its way to step n: it and its descendants lie in the
  // parent's reach from step n on. Collected per parent, then FlushStep.
  void Drop(double w, std::size_t g) {
    if (!enabled()) return;
    if (pending_.size() <= g) pending_.resize(g + 1, 0.0);
    pending_[g] += w;
  }
  // One reach per parent that lost weight this step (in group order).
  void FlushStep(const std::vector<const Gaussian*>& parents, int n) {
    for (std::size_t g = 0; g < pending_.size() && enabled(); ++g) {
      if (!(pending_[g] > 0.0)) continue;
      const std::vector<StepReach> reach =
          ReachOf(*parents[g], dynamics_, horizon_ - n + 1, scale_);
      if (reach.size() != static_cast<std::size_t>(horizon_ - n + 1)) {
        bounded_ = false;
        break;
      }
      for (int k = n; k <= horizon_; ++k) steps_[k - 1].push_back({pending_[g], reach[k - n]});
    }
    pending_.clear();
  }
  // The grouped pieces of step n; empty when some piece had no bound.
  std::vector<PrunedPiece> Grouped(int n) {
    std::vector<PrunedPiece>& pieces = steps_[n - 1];
    if (!bounded_ || pieces.empty()) return {};
    constexpr int kStrips = 8;
    const std::size_t count = pieces.size();
    std::vector<std::size_t> order(count);
    std::iota(order.begin(), order.end(), std::size_t{0});
    const auto by = [&](auto key) {
      return [&, key](std::size_t a, std::size_t b) {
        const double ka = key(pieces[a].reach), kb = key(pieces[b].reach);
        return ka < kb || (ka == kb && a < b);
      };
    };
    std::sort(order.begin(), order.end(), by([](const StepReach& r) { return r.x; }));
    std::vector<PrunedPiece> out;
    const std::size_t per_strip = (count + kStrips - 1) / kStrips;
    for (std::size_t s0 = 0; s0 < count; s0 += per_strip) {
      const std::size_t s1 = std::min(count, s0 + per_strip);
      std::sort(order.begin() + s0, order.begin() + s1,
                by([](const StepReach& r) { return r.y; }));
      const std::size_t per_cell = (s1 - s0 + kStrips - 1) / kStrips;
      for (std::size_t c0 = s0; c0 < s1; c0 += per_cell) {
        PrunedPiece cell = pieces[order[c0]];
        for (std::size_t i = c0 + 1; i < std::min(s1, c0 + per_cell); ++i) {
          cell.weight += pieces[order[i]].weight;
          cell.reach = Enclose(cell.reach, pieces[order[i]].reach);
        }
        out.push_back(cell);
      }
    }
    pieces.clear();
    pieces.shrink_to_fit();
    return out;
  }

 private:
  const std::vector<ModeDynamics>& dynamics_;
  int horizon_;
  Vector3d scale_;
  bool bounded_ = true;
  std::vector<double> pending_;  // weight dropped this step, per parent group
  std::vector<std::vector<PrunedPiece>> steps_;
};

}  // namespace

absl::StatusOr<std::vector<PredictedMixture>> PredictMixture(
    const Intruder& intruder, double step_s, int horizon,
    const MixturePredictionOptions& options, const Interrupt& stop) {
  std::vector<PredictedMixture> out;
  if (!intruder.predicted.empty()) {
    if (static_cast<int>(intruder.predicted.size()) < horizon) {
      return absl::InvalidArgumentError(
          absl::StrCat("predicted: ", intruder.predicted.size(),
                       " steps given, horizon needs ", horizon));
    }
    for (int n = 0; n < horizon; ++n) {
      PredictedMixture step;
      for (const PredictedComponent& c : intruder.predicted[n])
        step.components.push_back({0, c.weight, c.state});
      out.push_back(std::move(step));
    }
    return out;
  }
  const int m = static_cast<int>(intruder.modes.size());
  if (m == 0 || intruder.transition_probabilities.size() != static_cast<size_t>(m * m))
    return absl::InvalidArgumentError("intruder needs modes and an M x M transition matrix");
  const std::vector<ModeDynamics> dynamics =
      DiscretizeModes(intruder.modes, step_s, intruder.noise);

  std::vector<MixtureComponent> start;
  for (const FilterComponent& c : intruder.filter) {
    if (c.mode < 0 || c.mode >= m) return absl::InvalidArgumentError("filter mode out of range");
    start.push_back({c.mode, c.weight, c.state});
  }
  out.reserve(horizon);
  double discarded = 0.0;
  // Per step: the parents' Gaussians (merged when bit-identical, with
  // merge_identical), the weight each sends into each mode (eq. 12), then one
  // Kalman prediction per (Gaussian, mode) (eq. 11).
  std::vector<const Gaussian*> groups;
  std::vector<double> group_weight;  // [group * m + j]
  PrunedReach pruned(dynamics, horizon, options.pruned_scale);
  for (int n = 1; n <= horizon; ++n) {
    if (absl::Status s = stop.Check("mixture prediction"); !s.ok()) return s;
    const std::vector<MixtureComponent>& current = n == 1 ? start : out.back().components;
    groups.clear();
    group_weight.clear();
    BitKeyIndex<std::tuple_size_v<GaussianKey>> index(
        options.merge_identical ? current.size() : 1);
    for (const MixtureComponent& c : current) {
      std::size_t g = groups.size();
      bool inserted = true;
      if (options.merge_identical) g = index.Insert(KeyOf(c.state), &inserted);
      if (inserted) {
        groups.push_back(&c.state);
        group_weight.resize(group_weight.size() + m, 0.0);
      }
      for (int j = 0; j < m; ++j)
        group_weight[g * m + j] += c.weight * intruder.transition_probabilities[c.mode * m + j];
    }
    std::vector<MixtureComponent> next;
    next.reserve(groups.size() * m);
    std::vector<std::size_t> parent;  // group of each element of `next`
    if (pruned.enabled()) parent.reserve(groups.size() * m);
    for (std::size_t g = 0; g < groups.size(); ++g) {
      if (((g + 1) & 1023) == 0) {
        if (absl::Status s = stop.Check("mixture prediction"); !s.ok()) return s;
      }
      for (int j = 0; j < m; ++j) {
        const double w = group_weight[g * m + j];
        if (w <= 0.0) continue;
        if (w < options.min_weight) {
          discarded += w;
          pruned.Drop(w, g);
          continue;
        }
        next.push_back({j, w, Propagate(*groups[g], dynamics[j])});
        if (pruned.enabled()) parent.push_back(g);
      }
    }
    if (next.size() > options.max_components) {
      std::vector<size_t> order(next.size());
      std::iota(order.begin(), order.end(), size_t{0});
      std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        return next[a].weight > next[b].weight;
      });
      std::vector<MixtureComponent> kept;
      kept.reserve(options.max_components);
      for (size_t i = 0; i < order.size(); ++i) {
        if (i < options.max_components) {
          kept.push_back(std::move(next[order[i]]));
        } else {
          discarded += next[order[i]].weight;
          if (pruned.enabled()) pruned.Drop(next[order[i]].weight, parent[order[i]]);
        }
      }
      next = std::move(kept);
    }
    pruned.FlushStep(groups, n);
    out.push_back({std::move(next), discarded, pruned.Grouped(n)});
  }
  return out;
}

}  // namespace cdr
