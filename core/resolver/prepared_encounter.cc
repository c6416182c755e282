#include "core/resolver/prepared_encounter.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/probability/binomial_bound.h"
#include "core/random/standard_draws.h"
#include "core/screening/screened_pc.h"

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
  if (o.pc_method == PcMethod::kMonteCarloConfidence) {
    if (!(o.confidence_level > 0 && o.confidence_level < 1))
      return absl::InvalidArgumentError("options.confidence_level: must be in (0, 1)");
    // Below this R zero hits still bound PC at or above delta: every check
    // would conflict and every answer would be "no safe maneuver".
    const int min_samples = ConfidenceMinSamples(o.pc_threshold, o.confidence_level);
    if (o.samples < min_samples)
      return absl::InvalidArgumentError(absl::StrCat(
          "options.samples: ", o.samples, " is too few for pc_method confidence: even 0 hits of ",
          o.samples, " bound PC at or above pc_threshold ", o.pc_threshold,
          " at confidence_level ", o.confidence_level,
          ", so no plan could ever be safe; the smallest R that can decide is ", min_samples,
          min_samples > o.max_samples
              ? absl::StrCat(", above the cap ", o.max_samples,
                             ": raise pc_threshold or lower confidence_level")
              : std::string()));
  }
  if (o.exact_max_components < 1)
    return absl::InvalidArgumentError("exact_max_components: must be >= 1");
  if (!(o.screen.epsilon >= 0 && o.screen.epsilon < 1))
    return absl::InvalidArgumentError("screen.epsilon: must be in [0, 1)");
  return absl::OkStatus();
}

double ScreenEpsilon(const ResolverOptions& o) {
  if (!o.screen.enabled) return 0.0;
  return std::min({o.screen.epsilon, 1e-3 * o.pc_threshold, 1e-3 * o.alerts.preventive.min_pc,
                   1e-3 * o.alerts.corrective.min_pc, 1e-3 * o.alerts.warning.min_pc});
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
  auto screen = std::make_shared<const RelevanceScreen>(
      ScreenIntruders(encounter, *p.dynamics_, ScreenEpsilon(options)));
  p.screen_ = screen;
  const std::vector<int>& relevant = screen->relevant;
  auto clouds = std::make_shared<std::vector<SampleCloud>>();
  if (options.pc_method == PcMethod::kExact) {
    // Exact mixture expansion (eqs. 10-12), identical components merged, cut
    // only by the component budget; the cut weight is part of the upper bound.
    std::vector<std::vector<PredictedMixture>> mixtures;
    MixturePredictionOptions prune;
    prune.merge_identical = true;
    prune.max_components = std::max<std::size_t>(
        1, options.exact_max_components /
               (static_cast<std::size_t>(n) * std::max<std::size_t>(1, relevant.size())));
    for (int b : relevant) {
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
    const double epsilon = ScreenEpsilon(options);
    if (options.screen.per_step && epsilon > 0.0) {
      std::vector<std::vector<StepReach>> reach;
      for (int b : relevant) reach.push_back(screen->intruders[b].reach);
      const Vector3d scale(1.0 / encounter.zone.horizontal_m, 1.0 / encounter.zone.horizontal_m,
                           1.0 / encounter.zone.vertical_m);
      p.step_screen_ = std::make_shared<const StepScreen>(std::move(reach), scale, epsilon);
    }
  } else {
    // Draws keyed by the intruder's index in the request, screened or not.
    std::vector<std::shared_ptr<const StandardDraws>> draws;
    std::vector<SampleCloud> relevant_clouds;
    clouds->resize(encounter.intruders.size());
    for (int b : relevant) {
      draws.push_back(GetStandardDraws(options.seed, b, options.samples, n, stop));
      if (draws.back() == nullptr) return stop.Check("random draws");
      auto cloud =
          SampleIntruder(encounter.intruders[b], encounter.step_s, n, *draws.back(), stop);
      if (IsStop(cloud.status())) return cloud.status();
      if (!cloud.ok())
        return absl::InvalidArgumentError(
            absl::StrCat("encounter.intruders[", b, "]: ", cloud.status().message()));
      relevant_clouds.push_back(std::move(*cloud));
    }
    MonteCarloPcOptions mc;
    mc.threshold = options.pc_threshold;
    if (options.pc_method == PcMethod::kMonteCarloConfidence)
      mc.confidence_level = options.confidence_level;
    CDR_ASSIGN_OR_RETURN(auto estimator, MonteCarloPcEstimator::Create(relevant_clouds, draws,
                                                                       encounter.zone, n, mc, stop));
    p.pc_ = std::move(estimator);
    for (size_t k = 0; k < relevant.size(); ++k)
      (*clouds)[relevant[k]] = std::move(relevant_clouds[k]);
  }
  p.clouds_ = std::move(clouds);
  p.all_pc_ = screen->screened == 0 ? p.pc_
                                    : std::make_shared<const ScreenedPcEstimator>(p.pc_, screen);
  return p;
}

SearchProblem PreparedEncounter::problem() const {
  return SearchProblem{trellis_.get(), &encounter_->ownship.state, dynamics_.get(), pc_.get(),
                       step_screen_.get()};
}

absl::StatusOr<PlanEvaluation> PreparedEncounter::Evaluate(const std::vector<int>& modes,
                                                           absl::Time full_values_until) const {
  const PcEstimator& pc = *all_pc_;
  if (static_cast<int>(modes.size()) != pc.num_steps())
    return absl::InvalidArgumentError(absl::StrCat("plan: ", modes.size(), " modes, want ",
                                                   pc.num_steps()));
  for (int m : modes)
    if (m < 0 || m >= static_cast<int>(dynamics_->size()))
      return absl::InvalidArgumentError(absl::StrCat("plan: mode ", m, " out of range"));
  PlanEvaluation out;
  out.modes = modes;
  const Cost cost = trellis_->PathCost(modes);
  out.cost = cost >= kInfiniteCost ? std::numeric_limits<double>::infinity() : FromCost(cost);
  const int b_count = pc.num_intruders();
  PcTable& t = out.pc;
  t.screened_bound.assign(b_count, 0.0);
  for (int b = 0; b < b_count; ++b)
    if (screen_->intruders[b].screened) t.screened_bound[b] = screen_->intruders[b].bound;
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
    const bool decision_only = pc_method_ == PcMethod::kExact &&
                               full_values_until != absl::InfiniteFuture() &&
                               absl::Now() >= full_values_until;
    for (int b = 0; b < b_count; ++b) {
      const PcResult r = pc.Evaluate(b, static_cast<int>(n), own, decision_only ? 0.0 : kFullValue);
      t.pc[b][n - 1] = r.pc;
      if (bounds) t.pc_upper_bound[b][n - 1] = pc.UpperBound(r);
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
