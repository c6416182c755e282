#include "core/simulation/closed_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/random/counter_rng.h"
#include "core/simulation/clairvoyant.h"
#include "core/simulation/run_truth.h"
#include "core/simulation/truth.h"
#include "core/tracking/imm_filter.h"

namespace cdr::simulation {
namespace {

Vector5d Normals5(CounterRng& rng) {
  Vector5d n;
  for (int i = 0; i < kStateDim; ++i) n[i] = rng.Normal();
  return n;
}

Vector3d Normals3(CounterRng& rng) {
  Vector3d n;
  for (int i = 0; i < 3; ++i) n[i] = rng.Normal();
  return n;
}

// Estimate components: the scenario's components (modes, weights mu_0,
// covariances) with means = truth + factor * n, one normal vector n for all.
std::vector<FilterComponent> TruthBasedEstimate(const std::vector<FilterComponent>& prior,
                                                const std::vector<Matrix5d>& factors,
                                                const Vector5d& truth, const Vector5d& n) {
  std::vector<FilterComponent> out = prior;
  for (size_t c = 0; c < out.size(); ++c) out[c].state.mean = truth + factors[c] * n;
  return out;
}

double TransitionCost(const Ownship& own, int from, int to) {
  return own.transition_cost[static_cast<size_t>(from) * own.modes.size() + to];
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

const char* EstimateSourceName(EstimateSource s) {
  return s == EstimateSource::kImm ? "imm" : "truth";
}

const char* ResolutionModeName(ResolutionMode m) {
  switch (m) {
    case ResolutionMode::kOff: return "off";
    case ResolutionMode::kEngine: return "on";
    case ResolutionMode::kClairvoyant: return "clairvoyant";
  }
  return "?";
}

absl::Status ValidateClosedLoopOptions(const ClosedLoopOptions& o) {
  if (o.max_steps < 1) return absl::InvalidArgumentError("max_steps: must be >= 1");
  if (o.substeps < 1) return absl::InvalidArgumentError("substeps: must be >= 1");
  if (!(o.truth_process_noise_scale >= 0.0 && o.truth_process_noise_scale <= 1.0))
    return absl::InvalidArgumentError("truth_process_noise_scale: must be in [0, 1]");
  if (!(o.measurement_sd_xy_m > 0) || !(o.measurement_sd_z_m > 0))
    return absl::InvalidArgumentError("measurement_sd: must be > 0");
  if (o.resolution == ResolutionMode::kClairvoyant && !o.replan)
    return absl::InvalidArgumentError(
        "replan: the clairvoyant resolver plans once over the whole run; replan = false does "
        "not apply");
  if (o.clairvoyant_max_nodes < 1)
    return absl::InvalidArgumentError("clairvoyant_max_nodes: must be >= 1");
  return ValidateOptions(o.resolver);
}

absl::StatusOr<RunRecord> SimulateRun(const Encounter& scenario, const ClosedLoopOptions& options,
                                      int run) {
  CDR_RETURN_IF_ERROR(ValidateClosedLoopOptions(options));
  const Ownship& own = scenario.ownship;
  const int horizon = scenario.horizon_steps;
  const double step_s = scenario.step_s;
  if (static_cast<int>(own.plan.size()) != horizon || own.modes.empty() ||
      own.transition_cost.size() != own.modes.size() * own.modes.size())
    return absl::InvalidArgumentError("scenario: ownship plan, modes or costs malformed");
  for (size_t b = 0; b < scenario.intruders.size(); ++b) {
    const Intruder& in = scenario.intruders[b];
    bool model = in.predicted.empty() && !in.filter.empty() && !in.modes.empty() &&
                 in.transition_probabilities.size() == in.modes.size() * in.modes.size();
    for (const FilterComponent& c : in.filter)
      model = model && c.mode >= 0 && c.mode < static_cast<int>(in.modes.size());
    if (!model)
      return absl::InvalidArgumentError(absl::StrCat(
          "encounter.intruders[", b, "]: the closed loop needs a filter density and a mode model"));
  }

  const RunRandom random(options.seed, run);
  ResolverOptions engine = options.resolver;
  const RunTruth truth = DrawRunTruth(scenario, options, run);
  const TrueFlight flight(scenario, truth);
  engine.seed = truth.engine_seed;
  const Matrix5d own_factor = LowerFactorPsd<kStateDim>(own.state.covariance);
  Vector5d own_truth = truth.own_initial;
  const size_t b_count = scenario.intruders.size();
  std::vector<std::vector<Matrix5d>> intruder_factors(b_count);
  for (size_t b = 0; b < b_count; ++b)
    for (const FilterComponent& c : scenario.intruders[b].filter)
      intruder_factors[b].push_back(LowerFactorPsd<kStateDim>(c.state.covariance));

  RunRecord record;
  record.run = run;
  if (options.record_trace) {
    record.trace.emplace();
    record.trace->engine_seed = engine.seed;
    record.trace->intruders.resize(b_count);
    record.trace->intruder_modes.resize(b_count);
  }
  auto trace_positions = [&](int k) {
    if (!record.trace) return;
    record.trace->ownship.push_back(PositionOf(own_truth));
    for (size_t b = 0; b < b_count; ++b) {
      record.trace->intruders[b].push_back(PositionOf(truth.intruders[b].state[k]));
      record.trace->intruder_modes[b].push_back(truth.intruders[b].mode[k]);
    }
  };
  trace_positions(0);
  record.min_separation = flight.InitialSeparation(&record.min_separation_intruder);
  record.min_separation_time_s = 0.0;

  std::vector<int> plan = own.plan;
  Termination clairvoyant_termination = Termination::kNoConflict;
  if (options.resolution == ResolutionMode::kClairvoyant &&
      TrueMinSeparation(flight, plan, own.end_mode) <= 1.0) {
    const auto start = std::chrono::steady_clock::now();
    ClairvoyantOptions clairvoyant;
    clairvoyant.max_nodes = options.clairvoyant_max_nodes;
    CDR_ASSIGN_OR_RETURN(const ClairvoyantPlan found,
                         FindClairvoyantPlan(scenario, flight, clairvoyant));
    record.alert_steps = 1;
    const Termination termination = found.safe         ? Termination::kResolved
                                    : found.exhaustive ? Termination::kNoSafeManeuver
                                                       : Termination::kLimitReached;
    ++record.resolutions[static_cast<int>(termination)];
    record.resolution_times_s.push_back(SecondsSince(start));
    plan = found.modes;
    clairvoyant_termination = termination;
  }

  std::vector<std::optional<tracking::ImmFilter>> imm(b_count);
  int current_mode = own.start_mode;
  double flown_cost = 0.0;
  int last_step = options.max_steps;  // replan = false: the resolved plan's end
  for (int k = 0; k < last_step; ++k) {
    StepTrace step_trace;
    step_trace.step = k;
    step_trace.plan_true_min_within = step_trace.plan_true_min_after =
        std::numeric_limits<double>::quiet_NaN();
    if (k == 0) step_trace.termination = clairvoyant_termination;
    const bool resolved_once = record.resolutions[static_cast<int>(Termination::kResolved)] > 0;
    if (options.resolution == ResolutionMode::kEngine && (options.replan || !resolved_once)) {
      // The estimates at time k and one engine call (Table III steps 1-2).
      Encounter enc = scenario;
      {
        CounterRng rng = random.Rng(kOwnshipEstimateChannel, k);
        enc.ownship.state.mean = own_truth + own_factor * Normals5(rng);
      }
      enc.ownship.start_mode = current_mode;
      enc.ownship.plan = plan;
      for (size_t b = 0; b < b_count; ++b) {
        const Intruder& in = scenario.intruders[b];
        CounterRng rng = random.Rng(IntruderEstimateChannel(b), k);
        std::vector<FilterComponent> estimate =
            TruthBasedEstimate(in.filter, intruder_factors[b], truth.intruders[b].state[k],
                               Normals5(rng));
        if (options.estimates == EstimateSource::kImm) {
          if (!imm[b]) {
            const tracking::ImmModel model{in.modes, in.transition_probabilities, in.noise,
                                           step_s, options.measurement_sd_xy_m,
                                           options.measurement_sd_z_m};
            CDR_ASSIGN_OR_RETURN(auto filter, tracking::ImmFilter::Create(model, estimate));
            imm[b].emplace(std::move(filter));
          } else {
            imm[b]->Predict();
          }
          CounterRng noise = random.Rng(IntruderMeasurementChannel(b), k);
          const Vector3d n = Normals3(noise);
          const Vector3d z = PositionOf(truth.intruders[b].state[k]) +
                             Vector3d(options.measurement_sd_xy_m * n[0],
                                      options.measurement_sd_xy_m * n[1],
                                      options.measurement_sd_z_m * n[2]);
          imm[b]->Update(z);
          estimate = imm[b]->Estimate();
        }
        enc.intruders[b].filter = std::move(estimate);
      }
      absl::StatusOr<Resolution> res = Resolve(enc, engine);
      if (!res.ok())
        return absl::Status(res.status().code(), absl::StrCat("run ", run, " step ", k, ": ",
                                                              res.status().message()));
      if (record.trace) {
        const bool candidate = res->termination == Termination::kNoConflict ||
                               res->termination == Termination::kResolved ||
                               options.unsafe_policy == UnsafePolicy::kFlyCandidate;
        const PcTable& pc = (candidate ? res->maneuver : res->current_plan).pc;
        step_trace.termination = res->termination;
        step_trace.max_pc = step_trace.max_pc_upper_bound = pc.max_pc;
        for (const std::vector<double>& bounds : pc.pc_upper_bound)
          for (double u : bounds)
            step_trace.max_pc_upper_bound = std::max(step_trace.max_pc_upper_bound, u);
        step_trace.conflict_step = pc.earliest_conflict_step_any;
        const PlanSeparation flown = FlyPlan(
            flight, k, own_truth, (candidate ? res->maneuver : res->current_plan).modes,
            own.end_mode);
        step_trace.plan_true_min_within = flown.within;
        step_trace.plan_true_min_after = flown.after;
      }
      if (res->termination != Termination::kNoConflict) {
        ++record.alert_steps;
        ++record.resolutions[static_cast<int>(res->termination)];
        record.resolution_times_s.push_back(res->timing.total_s);
        if (res->termination == Termination::kResolved ||
            options.unsafe_policy == UnsafePolicy::kFlyCandidate)
          plan = res->maneuver.modes;
        if (!options.replan && res->termination == Termination::kResolved)
          last_step = std::min(last_step, k + horizon);
        if (record.trace && record.trace->first_alert_step < 0) {
          record.trace->first_alert_step = k;
          record.trace->first_alert_encounter = std::move(enc);
          record.trace->first_resolution = *std::move(res);
        }
      }
    }

    // Fly one step: ownship on plan[0], intruders on their Markov modes.
    const int mode = plan.front();
    const std::vector<int> plan_flown = record.trace ? plan : std::vector<int>{};
    flown_cost += TransitionCost(own, current_mode, mode);
    record.flown_modes.push_back(mode);
    const TrueFlight::Step step = flight.Fly(k, own_truth, mode);
    if (step.min_separation < record.min_separation) {
      record.min_separation = step.min_separation;
      record.min_separation_time_s = step.min_time_s;
      record.min_separation_intruder = step.min_intruder;
    }
    own_truth = step.state;
    current_mode = mode;
    plan.erase(plan.begin());
    plan.push_back(own.end_mode);
    record.steps = k + 1;
    trace_positions(k + 1);
    if (record.trace) {
      step_trace.plan = plan_flown;
      step_trace.true_min_separation = step.min_separation;
      for (size_t b = 0; b < b_count; ++b)
        step_trace.intruder_modes.push_back(truth.intruders[b].mode[k + 1]);
      record.trace->steps.push_back(std::move(step_trace));
    }
    const bool over = step.over;
    if (over) break;
  }
  // The rest of the plan in force completes the maneuver's cost.
  double rest = 0.0;
  for (int prev = current_mode; int m : plan) {
    rest += TransitionCost(own, prev, m);
    prev = m;
  }
  record.maneuver_cost = flown_cost + rest;
  record.loss_of_separation = record.min_separation <= 1.0;
  return record;
}

}  // namespace cdr::simulation
