#include "core/resolver/request_cost.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/prediction/mixture_prediction.h"
#include "core/search/search.h"

namespace cdr {
namespace {

// Sizes are multiplied in double (no overflow whatever the counts) and
// clamped when converted back.
uint64_t ToBytes(double v) {
  if (!(v > 0)) return 0;
  if (v >= 1.8e19) return std::numeric_limits<uint64_t>::max() / 4;  // far over any budget
  return static_cast<uint64_t>(std::ceil(v));
}

int ModeCount(const Intruder& in) { return static_cast<int>(in.modes.size()); }

// Bytes of the request's own data.
double EncounterBytes(const Encounter& e) {
  auto modes_bytes = [](const std::vector<FlightMode>& modes) {
    double b = 0;
    for (const FlightMode& m : modes) b += sizeof(FlightMode) + m.name.capacity();
    return b;
  };
  const Ownship& own = e.ownship;
  double b = sizeof(Encounter) + modes_bytes(own.modes) +
             8.0 * own.transition_cost.size() + own.allowed_transitions.size() / 8.0 +
             4.0 * own.plan.size();
  for (const Intruder& in : e.intruders) {
    b += sizeof(Intruder) + in.id.capacity() + modes_bytes(in.modes) +
         8.0 * in.transition_probabilities.size() +
         static_cast<double>(in.filter.size()) * sizeof(FilterComponent);
    for (const auto& step : in.predicted)
      b += sizeof(step) + static_cast<double>(step.size()) * sizeof(PredictedComponent);
  }
  return b;
}

// The answer: the current plan, the maneuver and (with maneuver options) one
// plan per first mode, each with per-intruder, per-step PC tables and a
// track, held as core structs, wire messages and the serialized bytes.
double AnswerBytes(const Encounter& e, const ResolverOptions& o) {
  const double plans = 2.0 + (o.maneuver_options ? e.ownship.modes.size() : 0);
  const double n = std::max(e.horizon_steps, 0);
  const double per_plan = static_cast<double>(e.intruders.size()) * (n * 3 * 8 + 128) +
                          (n + 1) * (sizeof(Gaussian) + 128);
  return 3 * plans * per_plan;
}

// Components kept per step (the share PreparedEncounter::Create gives each
// intruder and step of exact_max_components).
double ExactShare(const Encounter& e, const ResolverOptions& o) {
  const double n = std::max(e.horizon_steps, 1);
  const double b = std::max<double>(1, e.intruders.size());
  return std::max(1.0, std::floor(static_cast<double>(o.exact_max_components) / (n * b)));
}

// One intruder's exact expansion: components kept summed over the steps, and
// the largest unpruned expansion of one step (allocated before the cut).
struct Expansion {
  double kept = 0;
  double largest_step = 0;
};

Expansion ExpandIntruder(const Intruder& in, int horizon, double share) {
  Expansion out;
  if (!in.predicted.empty()) {  // given as mixtures: copied as they are
    for (int n = 0; n < horizon && n < static_cast<int>(in.predicted.size()); ++n) {
      out.kept += static_cast<double>(in.predicted[n].size());
      out.largest_step = std::max(out.largest_step, static_cast<double>(in.predicted[n].size()));
    }
    return out;
  }
  const int m = ModeCount(in);
  const bool matrix_ok = in.transition_probabilities.size() == static_cast<size_t>(m) * m;
  auto allowed = [&](int i, int j) {
    return !matrix_ok || in.transition_probabilities[i * m + j] > 0;
  };
  // Components per mode: v[j] at step n + 1 = sum over i with pi_ij > 0 of
  // v[i]. The exact expansion merges bit-identical Gaussians: filter
  // components sharing one state (an intruder given as a `state`: one per
  // mode) give one component per reachable mode at step 1, not one per
  // transition. Later merges (arithmetic that happens to be exact) are not
  // foreseen: the count stays an upper bound.
  std::vector<double> v(std::max(m, 1), 0.0);
  std::vector<bool> grouped(in.filter.size(), false);
  std::vector<double> first(std::max(m, 1), 0.0);  // step 1 after the merge
  for (std::size_t a = 0; a < in.filter.size(); ++a) {
    if (grouped[a]) continue;
    std::vector<bool> from(std::max(m, 1), false);
    for (std::size_t c = a; c < in.filter.size(); ++c) {
      const FilterComponent& f = in.filter[c];
      if (grouped[c] || !(f.state.mean == in.filter[a].state.mean) ||
          !(f.state.covariance == in.filter[a].state.covariance))
        continue;
      grouped[c] = true;
      if (f.mode >= 0 && f.mode < m) from[f.mode] = true;
    }
    for (int j = 0; j < m; ++j) {
      bool reached = false;
      for (int i = 0; i < m && !reached; ++i) reached = from[i] && allowed(i, j);
      if (reached) first[j] += 1;
    }
  }
  for (int n = 1; n <= horizon; ++n) {
    std::vector<double> next = first;
    if (n > 1) {
      std::fill(next.begin(), next.end(), 0.0);
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j)
          if (allowed(i, j)) next[j] += v[i];
    }
    double total_before_cut = 0;
    for (double x : next) total_before_cut += x;
    out.largest_step = std::max(out.largest_step, total_before_cut);
    const double kept = std::min(total_before_cut, share);
    if (total_before_cut > kept && total_before_cut > 0)
      for (double& x : next) x *= kept / total_before_cut;  // the cut, spread over modes
    out.kept += kept;
    v = std::move(next);
  }
  return out;
}

double SearchBytes(const Encounter& e, const ResolverOptions& o) {
  const double m = static_cast<double>(e.ownship.modes.size());
  const double n = std::max(e.horizon_steps, 0);
  // Least-risk candidates: the hold plans (m x n paths of n modes) and a few more.
  const double candidates = (m * n + 16) * (n * sizeof(int) + 32);
  if (o.algorithm == Algorithm::kBruteForce) {
    // Sorted (cost, code) pairs of every path, at most 2^22 (brute_force.cc),
    // with vector-growth slack.
    const double paths = std::min(std::pow(m, std::max(n - 1, 0.0)), std::ldexp(1.0, 22));
    return 2 * 16 * paths + candidates;
  }
  // Every prefix of the trellis, each cached once checked, at most the cap
  // (checked before each step, so a step's children and one chunk of each
  // array of slack on top).
  double prefixes = 0, level = 1;
  for (int d = 0; d <= n && prefixes < 1e18; ++d, level *= m) prefixes += level;
  const double whole_tree = prefixes * (kSearchBytesPerNode + kSearchBytesPerCachedState);
  const double cap = static_cast<double>(o.limits.max_memory_bytes) + (1 << 20);
  return std::min(whole_tree, cap) + candidates;
}

}  // namespace

uint64_t EstimateExactComponents(const Encounter& e, const ResolverOptions& o) {
  const double share = ExactShare(e, o);
  double kept = 0;
  for (const Intruder& in : e.intruders) kept += ExpandIntruder(in, e.horizon_steps, share).kept;
  return ToBytes(kept);
}

RequestCost EstimateRequestCost(const Encounter& e, const ResolverOptions& o) {
  RequestCost cost;
  // The encounter is held by the caller and copied into the prepared encounter.
  cost.input_bytes = ToBytes(2 * EncounterBytes(e) + AnswerBytes(e, o));
  const double b = static_cast<double>(e.intruders.size());
  const double n = std::max(e.horizon_steps, 0);
  const double r = std::max(o.samples, 0);
  if (o.pc_method == PcMethod::kExact) {
    const double share = ExactShare(e, o);
    double kept = 0, largest_step = 0, work = 0;
    for (const Intruder& in : e.intruders) {
      const Expansion x = ExpandIntruder(in, e.horizon_steps, share);
      kept += x.kept;
      largest_step = std::max(largest_step, x.largest_step);
      work += x.kept * std::max(ModeCount(in), 1);
    }
    // The last step's expansion before its cut (component and sort index).
    const double transient = largest_step * (sizeof(MixtureComponent) + sizeof(size_t));
    cost.prediction_bytes = ToBytes(kept * kExactBytesPerComponent + transient);
    cost.prediction_work = ToBytes(work);
    cost.prediction_fields = absl::StrFormat(
        "options.pc_method EXACT: ~%.0f mixture components over encounter.intruders %d x "
        "encounter.horizon_steps %d (exact_max_components %d)",
        kept, e.intruders.size(), e.horizon_steps, o.exact_max_components);
  } else {
    const double padded = std::ceil(r / 16) * 16;
    double bytes = 0;
    double mixtures = 0;  // components of `predicted` intruders, copied
    for (const Intruder& in : e.intruders) {
      bytes += sizeof(float) * r * (6 + 7 * n);  // StandardDrawsBytes
      bytes += 24 * r * n + 24 * padded * n;  // cloud; estimator arrays
      for (int k = 0; k < e.horizon_steps && k < static_cast<int>(in.predicted.size()); ++k)
        mixtures += static_cast<double>(in.predicted[k].size());
    }
    bytes += 40 * r + mixtures * sizeof(MixtureComponent);  // set-up scratch
    cost.prediction_bytes = ToBytes(bytes);
    cost.prediction_work = ToBytes(2 * b * r * n);  // draws and samples
    cost.prediction_fields = absl::StrFormat(
        "Monte Carlo samples: encounter.intruders %d x options.samples %d x "
        "encounter.horizon_steps %d",
        e.intruders.size(), o.samples, e.horizon_steps);
  }
  cost.search_bytes = ToBytes(SearchBytes(e, o));
  return cost;
}

std::string FormatBytes(uint64_t bytes) {
  const double b = static_cast<double>(bytes);
  if (b >= 1024.0 * 1024 * 1024) return absl::StrFormat("%.1f GiB", b / (1024.0 * 1024 * 1024));
  if (b >= 1024.0 * 1024) return absl::StrFormat("%.1f MiB", b / (1024.0 * 1024));
  if (b >= 1024.0) return absl::StrFormat("%.1f KiB", b / 1024.0);
  return absl::StrFormat("%d B", bytes);
}

}  // namespace cdr
