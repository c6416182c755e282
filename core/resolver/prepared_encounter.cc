#include "core/resolver/prepared_encounter.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/probability/binomial_bound.h"
#include "core/probability/composite_pc.h"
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
  return Build(encounter, options, nullptr);
}

absl::StatusOr<PreparedEncounter> PreparedEncounter::Create(const Encounter& encounter,
                                                            const ResolverOptions& options,
                                                            const SharedPrediction& shared) {
  if (shared.cache == nullptr) return absl::InvalidArgumentError("shared prediction: no cache");
  if (shared.identity.size() != encounter.intruders.size())
    return absl::InvalidArgumentError(absl::StrCat("shared prediction: ", shared.identity.size(),
                                                   " identities for ",
                                                   encounter.intruders.size(), " intruders"));
  if (shared.screen != nullptr && shared.screen->intruders.size() != encounter.intruders.size())
    return absl::InvalidArgumentError("shared prediction: the screen has another intruder count");
  const PredictionCache::Context context{
      encounter.zone.horizontal_m, encounter.zone.vertical_m, encounter.zone.shape,
      encounter.step_s,            encounter.horizon_steps,   options.pc_method,
      options.samples,             options.pc_threshold,      options.confidence_level,
      options.seed};
  if (!shared.cache->context_) shared.cache->context_ = context;
  if (!(*shared.cache->context_ == context))
    return absl::InvalidArgumentError(
        "shared prediction: the cache was filled for another zone, step, horizon or PC options");
  return Build(encounter, options, &shared);
}

absl::StatusOr<PreparedEncounter> PreparedEncounter::Build(const Encounter& encounter,
                                                           const ResolverOptions& options,
                                                           const SharedPrediction* shared) {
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
  std::shared_ptr<const RelevanceScreen> screen =
      shared != nullptr && shared->screen != nullptr
          ? shared->screen
          : std::make_shared<const RelevanceScreen>(
                ScreenIntruders(encounter, *p.dynamics_, ScreenEpsilon(options)));
  p.screen_ = screen;
  const std::vector<int>& relevant = screen->relevant;
  auto clouds = std::make_shared<std::vector<SampleCloud>>();
  clouds->resize(options.pc_method == PcMethod::kExact ? 0 : encounter.intruders.size());
  // Exact mixture expansion (eqs. 10-12), identical components merged, cut
  // only by the component budget; the cut weight is part of the upper bound,
  // bounded by where it can be (its reach in the zone's frame).
  MixturePredictionOptions prune;
  prune.merge_identical = true;
  prune.pruned_scale = ZoneScale(encounter.zone);
  prune.max_components =
      options.exact_components_per_intruder > 0
          ? options.exact_components_per_intruder
          : std::max<std::size_t>(
                1, options.exact_max_components /
                       (static_cast<std::size_t>(n) * std::max<std::size_t>(1, relevant.size())));
  ExactPcOptions exact;
  exact.threshold = options.pc_threshold;
  MonteCarloPcOptions mc;
  mc.threshold = options.pc_threshold;
  if (options.pc_method == PcMethod::kMonteCarloConfidence)
    mc.confidence_level = options.confidence_level;
  const auto bad = [](int b, const absl::Status& s) {
    return IsStop(s) ? s
                     : absl::InvalidArgumentError(
                           absl::StrCat("encounter.intruders[", b, "]: ", s.message()));
  };
  if (shared != nullptr) {
    // Each relevant intruder's estimator on its own, from the cache when it
    // was made for the same intruder with the same draw stream or budget.
    std::vector<std::shared_ptr<const PcEstimator>> parts;
    parts.reserve(relevant.size());
    for (int b : relevant) {
      const uint64_t variant = options.pc_method == PcMethod::kExact
                                   ? static_cast<uint64_t>(prune.max_components)
                                   : static_cast<uint64_t>(b);
      std::shared_ptr<const PcEstimator>& part =
          shared->cache->parts_[{shared->identity[b], variant}];
      if (part != nullptr) {
        ++shared->cache->reused_;
        parts.push_back(part);
        continue;
      }
      const Intruder& intruder = encounter.intruders[b];
      if (options.pc_method == PcMethod::kExact) {
        auto mixture = PredictMixture(intruder, encounter.step_s, n, prune, stop);
        if (!mixture.ok()) return bad(b, mixture.status());
        std::vector<std::vector<PredictedMixture>> one;
        one.push_back(std::move(*mixture));
        CDR_ASSIGN_OR_RETURN(auto estimator, ExactPcEstimator::Create(one, encounter.zone, n, exact));
        part = std::move(estimator);
      } else {
        auto draws = GetStandardDraws(options.seed, b, options.samples, n, stop);
        if (draws == nullptr) return stop.Check("random draws");
        auto cloud = SampleIntruder(intruder, encounter.step_s, n, *draws, stop);
        if (!cloud.ok()) return bad(b, cloud.status());
        std::vector<SampleCloud> one;
        one.push_back(std::move(*cloud));
        CDR_ASSIGN_OR_RETURN(auto estimator, MonteCarloPcEstimator::Create(
                                                 one, {draws}, encounter.zone, n, mc, stop));
        part = std::move(estimator);
      }
      ++shared->cache->made_;
      parts.push_back(part);
    }
    p.pc_ = std::make_shared<const CompositePcEstimator>(std::move(parts), n);
  } else if (options.pc_method == PcMethod::kExact) {
    std::vector<std::vector<PredictedMixture>> mixtures;
    for (int b : relevant) {
      auto mixture = PredictMixture(encounter.intruders[b], encounter.step_s, n, prune, stop);
      if (!mixture.ok()) return bad(b, mixture.status());
      mixtures.push_back(std::move(*mixture));
    }
    CDR_ASSIGN_OR_RETURN(auto estimator,
                         ExactPcEstimator::Create(mixtures, encounter.zone, n, exact));
    p.pc_ = std::move(estimator);
  } else {
    // Draws keyed by the intruder's index in the request, screened or not.
    std::vector<std::shared_ptr<const StandardDraws>> draws;
    std::vector<SampleCloud> relevant_clouds;
    for (int b : relevant) {
      draws.push_back(GetStandardDraws(options.seed, b, options.samples, n, stop));
      if (draws.back() == nullptr) return stop.Check("random draws");
      auto cloud =
          SampleIntruder(encounter.intruders[b], encounter.step_s, n, *draws.back(), stop);
      if (!cloud.ok()) return bad(b, cloud.status());
      relevant_clouds.push_back(std::move(*cloud));
    }
    CDR_ASSIGN_OR_RETURN(auto estimator, MonteCarloPcEstimator::Create(relevant_clouds, draws,
                                                                       encounter.zone, n, mc, stop));
    p.pc_ = std::move(estimator);
    for (size_t k = 0; k < relevant.size(); ++k)
      (*clouds)[relevant[k]] = std::move(relevant_clouds[k]);
  }
  const double epsilon = ScreenEpsilon(options);
  if (options.pc_method == PcMethod::kExact && options.screen.per_step && epsilon > 0.0) {
    std::vector<std::vector<StepReach>> reach;
    for (int b : relevant) reach.push_back(screen->intruders[b].reach);
    p.step_screen_ =
        std::make_shared<const StepScreen>(std::move(reach), ZoneScale(encounter.zone),
                                           encounter.zone.shape, epsilon);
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
  t.screened.assign(b_count, false);
  t.screened_bound.assign(b_count, 0.0);
  for (int b = 0; b < b_count; ++b)
    if (screen_->intruders[b].screened) {
      t.screened[b] = true;
      t.screened_bound[b] = screen_->intruders[b].bound;
    }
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
