#include "core/resolver/prepared_encounter.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/random/standard_draws.h"

namespace cdr {
namespace {

// A stop (cancellation, deadline) is passed through as is, not as bad input.
bool IsStop(const absl::Status& s) {
  return s.code() == absl::StatusCode::kCancelled ||
         s.code() == absl::StatusCode::kDeadlineExceeded;
}

}  // namespace

absl::Status ValidateOptions(const ResolverOptions& o) {
  if (o.samples < 1 || o.samples > o.max_samples)
    return absl::InvalidArgumentError(absl::StrCat(
        "options.samples: ", o.samples, " is not in 1..", o.max_samples, " (the cap)"));
  if (!std::isfinite(o.pc_threshold) || o.pc_threshold <= 0 || o.pc_threshold > 1)
    return absl::InvalidArgumentError("options.pc_threshold: must be in (0, 1]");
  CDR_RETURN_IF_ERROR(ValidateAlertOptions(o.alerts));
  if (o.pc_method == PcMethod::kMonteCarloConfidence &&
      !(o.confidence_level > 0 && o.confidence_level < 1))
    return absl::InvalidArgumentError("options.confidence_level: must be in (0, 1)");
  if (o.exact_max_components < 1)
    return absl::InvalidArgumentError("exact_max_components: must be >= 1");
  return absl::OkStatus();
}

absl::StatusOr<PreparedEncounter> PreparedEncounter::Create(const Encounter& encounter,
                                                            const ResolverOptions& options) {
  CDR_RETURN_IF_ERROR(ValidateOptions(options));
  CDR_RETURN_IF_ERROR(ValidateEncounter(encounter, options.caps));
  // The search's deadline and cancel flag also stop the preparation.
  const Interrupt stop{options.limits.deadline, options.limits.cancelled};
  PreparedEncounter p;
  p.encounter_ = std::make_shared<const Encounter>(encounter);
  const Ownship& own = encounter.ownship;
  const int n = encounter.horizon_steps;
  CDR_ASSIGN_OR_RETURN(Trellis trellis,
                       Trellis::Create(static_cast<int>(own.modes.size()), n, own.start_mode,
                                       own.end_mode, own.transition_cost,
                                       own.allowed_transitions));
  p.trellis_ = std::make_shared<const Trellis>(std::move(trellis));
  p.dynamics_ = std::make_shared<const std::vector<ModeDynamics>>(
      DiscretizeModes(own.modes, encounter.step_s, own.noise));

  p.pc_method_ = options.pc_method;
  auto clouds = std::make_shared<std::vector<SampleCloud>>();
  if (options.pc_method == PcMethod::kExact) {
    // Exact mixture expansion (eqs. 10-12), identical components merged, cut
    // only by the component budget; the cut weight is part of the upper bound.
    std::vector<std::vector<PredictedMixture>> mixtures;
    MixturePredictionOptions prune;
    prune.merge_identical = true;
    prune.max_components = std::max<std::size_t>(
        1, options.exact_max_components /
               (static_cast<std::size_t>(n) * std::max<std::size_t>(1, encounter.intruders.size())));
    for (size_t b = 0; b < encounter.intruders.size(); ++b) {
      auto mixture = PredictMixture(encounter.intruders[b], encounter.step_s, n, prune, stop);
      if (IsStop(mixture.status())) return mixture.status();
      if (!mixture.ok())
        return absl::InvalidArgumentError(
            absl::StrCat("encounter.intruders[", b, "]: ", mixture.status().message()));
      mixtures.push_back(std::move(*mixture));
    }
    ExactPcOptions exact;
    exact.threshold = options.pc_threshold;
    CDR_ASSIGN_OR_RETURN(auto estimator,
                         ExactPcEstimator::Create(mixtures, encounter.zone, n, exact));
    p.pc_ = std::move(estimator);
    p.clouds_ = std::move(clouds);
    return p;
  }
  std::vector<std::shared_ptr<const StandardDraws>> draws;
  for (size_t b = 0; b < encounter.intruders.size(); ++b) {
    draws.push_back(
        GetStandardDraws(options.seed, static_cast<int>(b), options.samples, n, stop));
    if (draws.back() == nullptr) return stop.Check("random draws");
    auto cloud = SampleIntruder(encounter.intruders[b], encounter.step_s, n, *draws.back(), stop);
    if (IsStop(cloud.status())) return cloud.status();
    if (!cloud.ok())
      return absl::InvalidArgumentError(
          absl::StrCat("encounter.intruders[", b, "]: ", cloud.status().message()));
    clouds->push_back(std::move(*cloud));
  }
  MonteCarloPcOptions mc;
  mc.threshold = options.pc_threshold;
  if (options.pc_method == PcMethod::kMonteCarloConfidence)
    mc.confidence_level = options.confidence_level;
  CDR_ASSIGN_OR_RETURN(auto estimator,
                       MonteCarloPcEstimator::Create(*clouds, draws, encounter.zone, n, mc, stop));
  p.pc_ = std::move(estimator);
  p.clouds_ = std::move(clouds);
  return p;
}

SearchProblem PreparedEncounter::problem() const {
  return SearchProblem{trellis_.get(), &encounter_->ownship.state, dynamics_.get(), pc_.get()};
}

absl::StatusOr<PlanEvaluation> PreparedEncounter::Evaluate(const std::vector<int>& modes) const {
  if (static_cast<int>(modes.size()) != pc_->num_steps())
    return absl::InvalidArgumentError(absl::StrCat("plan: ", modes.size(), " modes, want ",
                                                   pc_->num_steps()));
  for (int m : modes)
    if (m < 0 || m >= static_cast<int>(dynamics_->size()))
      return absl::InvalidArgumentError(absl::StrCat("plan: mode ", m, " out of range"));
  PlanEvaluation out;
  out.modes = modes;
  const Cost cost = trellis_->PathCost(modes);
  out.cost = cost >= kInfiniteCost ? std::numeric_limits<double>::infinity() : FromCost(cost);
  const int b_count = pc_->num_intruders();
  PcTable& t = out.pc;
  t.pc.assign(b_count, std::vector<double>(modes.size(), 0.0));
  t.earliest_conflict_step.assign(b_count, 0);
  const bool bounds = pc_method_ != PcMethod::kMonteCarlo;
  if (bounds) t.pc_upper_bound.assign(b_count, std::vector<double>(modes.size(), 0.0));
  if (pc_method_ == PcMethod::kExact) {
    t.pc_error_bound.assign(b_count, std::vector<double>(modes.size(), 0.0));
    t.pc_pruned_weight.assign(b_count, std::vector<double>(modes.size(), 0.0));
  }
  Gaussian g = encounter_->ownship.state;
  out.track.push_back(g);
  for (size_t n = 1; n <= modes.size(); ++n) {
    g = Propagate(g, (*dynamics_)[modes[n - 1]]);
    out.track.push_back(g);
    const OwnshipPosition own = OwnshipPositionOf(g);
    for (int b = 0; b < b_count; ++b) {
      const PcResult r = pc_->Evaluate(b, static_cast<int>(n), own);
      t.pc[b][n - 1] = r.pc;
      if (bounds) t.pc_upper_bound[b][n - 1] = pc_->UpperBound(r);
      if (!t.pc_error_bound.empty()) {
        t.pc_error_bound[b][n - 1] = r.error_bound;
        t.pc_pruned_weight[b][n - 1] = r.pruned_weight;
      }
      t.max_pc = std::max(t.max_pc, r.pc);
      if (r.conflict) {
        t.conflict = true;
        if (t.earliest_conflict_step[b] == 0) t.earliest_conflict_step[b] = static_cast<int>(n);
        if (t.earliest_conflict_step_any == 0) t.earliest_conflict_step_any = static_cast<int>(n);
      }
    }
  }
  return out;
}

}  // namespace cdr
