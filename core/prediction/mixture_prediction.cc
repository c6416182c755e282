#include "core/prediction/mixture_prediction.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <tuple>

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
    for (std::size_t g = 0; g < groups.size(); ++g) {
      if (((g + 1) & 1023) == 0) {
        if (absl::Status s = stop.Check("mixture prediction"); !s.ok()) return s;
      }
      for (int j = 0; j < m; ++j) {
        const double w = group_weight[g * m + j];
        if (w <= 0.0) continue;
        if (w < options.min_weight) {
          discarded += w;
          continue;
        }
        next.push_back({j, w, Propagate(*groups[g], dynamics[j])});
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
        if (i < options.max_components) kept.push_back(std::move(next[order[i]]));
        else discarded += next[order[i]].weight;
      }
      next = std::move(kept);
    }
    out.push_back({std::move(next), discarded});
  }
  return out;
}

}  // namespace cdr
