#include "core/prediction/mixture_prediction.h"

#include <algorithm>
#include <numeric>

#include "absl/strings/str_cat.h"
#include "core/motion/mode_dynamics.h"

namespace cdr {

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

  std::vector<MixtureComponent> current;
  for (const FilterComponent& c : intruder.filter) {
    if (c.mode < 0 || c.mode >= m) return absl::InvalidArgumentError("filter mode out of range");
    current.push_back({c.mode, c.weight, c.state});
  }
  double discarded = 0.0;
  for (int n = 1; n <= horizon; ++n) {
    if (absl::Status s = stop.Check("mixture prediction"); !s.ok()) return s;
    std::vector<MixtureComponent> next;
    next.reserve(current.size() * m);
    std::size_t done = 0;
    for (const MixtureComponent& c : current) {
      if ((++done & 1023) == 0) {
        if (absl::Status s = stop.Check("mixture prediction"); !s.ok()) return s;
      }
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
