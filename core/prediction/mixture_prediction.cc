#include "core/prediction/mixture_prediction.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <unordered_map>

#include "absl/strings/str_cat.h"
#include "core/motion/mode_dynamics.h"

namespace cdr {
namespace {

// Mode, mean and the upper triangle of the covariance, compared bit for bit.
using ComponentKey = std::array<double, 1 + kStateDim + kStateDim * (kStateDim + 1) / 2>;

struct ComponentKeyHash {
  std::size_t operator()(const ComponentKey& k) const {
    uint64_t h = 1469598103934665603ull;
    for (double v : k) {
      uint64_t bits;
      std::memcpy(&bits, &v, sizeof bits);
      h = (h ^ bits) * 1099511628211ull;
      h ^= h >> 29;
    }
    return static_cast<std::size_t>(h);
  }
};

void MergeIdentical(std::vector<MixtureComponent>* components) {
  std::unordered_map<ComponentKey, std::size_t, ComponentKeyHash> index;
  index.reserve(components->size());
  std::vector<MixtureComponent> merged;
  merged.reserve(components->size());
  for (MixtureComponent& c : *components) {
    ComponentKey key;
    std::size_t k = 0;
    key[k++] = c.mode;
    for (int i = 0; i < kStateDim; ++i) key[k++] = c.state.mean[i];
    for (int i = 0; i < kStateDim; ++i)
      for (int j = i; j < kStateDim; ++j) key[k++] = c.state.covariance(i, j);
    const auto [it, inserted] = index.try_emplace(key, merged.size());
    if (inserted) merged.push_back(std::move(c));
    else merged[it->second].weight += c.weight;
  }
  components->swap(merged);
}

}  // namespace

absl::StatusOr<std::vector<PredictedMixture>> PredictMixture(
    const Intruder& intruder, double step_s, int horizon,
    const MixturePredictionOptions& options) {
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

  std::vector<MixtureComponent> current;
  for (const FilterComponent& c : intruder.filter) {
    if (c.mode < 0 || c.mode >= m) return absl::InvalidArgumentError("filter mode out of range");
    current.push_back({c.mode, c.weight, c.state});
  }
  double discarded = 0.0;
  for (int n = 1; n <= horizon; ++n) {
    std::vector<MixtureComponent> next;
    next.reserve(current.size() * m);
    for (const MixtureComponent& c : current) {
      for (int j = 0; j < m; ++j) {
        const double w = c.weight * intruder.transition_probabilities[c.mode * m + j];  // eq. 12
        if (w <= 0.0) continue;
        if (w < options.min_weight) {
          discarded += w;
          continue;
        }
        next.push_back({j, w, Propagate(c.state, dynamics[j])});  // eq. 11
      }
    }
    if (options.merge_identical) MergeIdentical(&next);
    if (next.size() > options.max_components) {
      std::vector<size_t> order(next.size());
      std::iota(order.begin(), order.end(), size_t{0});
      std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        return next[a].weight > next[b].weight;
      });
      std::vector<MixtureComponent> kept;
      kept.reserve(options.max_components);
      for (size_t i = 0; i < order.size(); ++i) {
        if (i < options.max_components) kept.push_back(next[order[i]]);
        else discarded += next[order[i]].weight;
      }
      next = std::move(kept);
    }
    current = std::move(next);
    out.push_back({current, discarded});
  }
  return out;
}

}  // namespace cdr
