#include "core/simulation/closed_loop.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/random/counter_rng.h"
#include "core/simulation/truth.h"
#include "core/tracking/imm_filter.h"

namespace cdr::simulation {
namespace {

// The independent draw channels of a run (the `intruder` key of CounterRng).
enum Channel : uint64_t {
  kEngineSeed = 1,
  kOwnshipTruth = 2,     // step 0: initial state; step k: acceleration over (k-1, k]
  kOwnshipEstimate = 3,  // step k: estimate error at time k
};
// Intruder b: truth (step 0: component and state; step k: switch and
// acceleration over (k-1, k]), estimate error at time k, measurement noise at time k.
uint64_t IntruderTruth(size_t b) { return 16 + 4 * b; }
uint64_t IntruderEstimate(size_t b) { return 16 + 4 * b + 1; }
uint64_t IntruderMeasurement(size_t b) { return 16 + 4 * b + 2; }

class RunRandom {
 public:
  RunRandom(uint64_t seed, int run) : seed_(seed), run_(static_cast<uint64_t>(run)) {}
  CounterRng Rng(uint64_t channel, int step) const {
    return CounterRng(seed_, RandomStream::kSimulation, channel, static_cast<uint64_t>(step), run_);
  }

 private:
  uint64_t seed_, run_;
};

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

struct IntruderTruthState {
  Vector5d state;
  int mode = 0;
};

}  // namespace

const char* EstimateSourceName(EstimateSource s) {
  return s == EstimateSource::kImm ? "imm" : "truth";
}

absl::Status ValidateClosedLoopOptions(const ClosedLoopOptions& o) {
  if (o.max_steps < 1) return absl::InvalidArgumentError("max_steps: must be >= 1");
  if (o.substeps < 1) return absl::InvalidArgumentError("substeps: must be >= 1");
  if (!(o.truth_process_noise_scale >= 0.0 && o.truth_process_noise_scale <= 1.0))
    return absl::InvalidArgumentError("truth_process_noise_scale: must be in [0, 1]");
  if (!(o.measurement_sd_xy_m > 0) || !(o.measurement_sd_z_m > 0))
    return absl::InvalidArgumentError("measurement_sd: must be > 0");
  return ValidateOptions(o.resolver);
}

absl::StatusOr<RunRecord> SimulateRun(const Encounter& scenario, const ClosedLoopOptions& options,
                                      int run) {
  CDR_RETURN_IF_ERROR(ValidateClosedLoopOptions(options));
  const Ownship& own = scenario.ownship;
  const int horizon = scenario.horizon_steps;
  const int substeps = options.substeps;
  const double step_s = scenario.step_s;
  if (static_cast<int>(own.plan.size()) != horizon || own.modes.empty() ||
      own.transition_cost.size() != own.modes.size() * own.modes.size())
    return absl::InvalidArgumentError("scenario: ownship plan, modes or costs malformed");
  for (size_t b = 0; b < scenario.intruders.size(); ++b)
    if (!scenario.intruders[b].predicted.empty() || scenario.intruders[b].filter.empty())
      return absl::InvalidArgumentError(absl::StrCat(
          "encounter.intruders[", b, "]: the closed loop needs a filter density and a mode model"));

  const RunRandom random(options.seed, run);
  ResolverOptions engine = options.resolver;
  engine.seed = random.Rng(kEngineSeed, 0).NextBits();

  // The truth at step 0.
  const TruthDynamics own_dynamics(own.modes, step_s, own.noise, substeps);
  const Matrix5d own_factor = LowerFactorPsd<kStateDim>(own.state.covariance);
  Vector5d own_truth;
  {
    CounterRng rng = random.Rng(kOwnshipTruth, 0);
    own_truth = own.state.mean + own_factor * Normals5(rng);
  }
  const size_t b_count = scenario.intruders.size();
  std::vector<TruthDynamics> intruder_dynamics;
  std::vector<std::vector<Matrix5d>> intruder_factors(b_count);
  std::vector<IntruderTruthState> intruders(b_count);
  for (size_t b = 0; b < b_count; ++b) {
    const Intruder& in = scenario.intruders[b];
    const ProcessNoise truth_noise = in.noise.Scaled(options.truth_process_noise_scale);
    intruder_dynamics.emplace_back(in.modes, step_s, truth_noise, substeps);
    std::vector<double> weights;
    for (const FilterComponent& c : in.filter) {
      weights.push_back(c.weight);
      intruder_factors[b].push_back(LowerFactorPsd<kStateDim>(c.state.covariance));
    }
    CounterRng rng = random.Rng(IntruderTruth(b), 0);
    const int c = SampleCategory(weights, rng.Uniform());  // eq. 8: component by mu_0
    intruders[b].mode = in.filter[c].mode;
    intruders[b].state = in.filter[c].state.mean + intruder_factors[b][c] * Normals5(rng);
  }

  RunRecord record;
  record.run = run;
  if (options.record_trace) {
    record.trace.emplace();
    record.trace->engine_seed = engine.seed;
    record.trace->intruders.resize(b_count);
    record.trace->intruder_modes.resize(b_count);
  }
  auto trace_positions = [&]() {
    if (!record.trace) return;
    record.trace->ownship.push_back(PositionOf(own_truth));
    for (size_t b = 0; b < b_count; ++b) {
      record.trace->intruders[b].push_back(PositionOf(intruders[b].state));
      record.trace->intruder_modes[b].push_back(intruders[b].mode);
    }
  };
  trace_positions();
  record.min_separation = std::numeric_limits<double>::infinity();
  auto observe = [&](const Vector5d& a, const Vector5d& b_state, size_t b, double t) {
    const double s = ScaledSeparation(PositionOf(a), PositionOf(b_state), scenario.zone);
    if (s < record.min_separation) {
      record.min_separation = s;
      record.min_separation_time_s = t;
      record.min_separation_intruder = static_cast<int>(b);
    }
  };
  for (size_t b = 0; b < b_count; ++b) observe(own_truth, intruders[b].state, b, 0.0);

  std::vector<std::optional<tracking::ImmFilter>> imm(b_count);
  std::vector<int> plan = own.plan;
  int current_mode = own.start_mode;
  double flown_cost = 0.0;
  int last_step = options.max_steps;  // replan = false: the resolved plan's end
  for (int k = 0; k < last_step; ++k) {
    const bool resolved_once = record.resolutions[static_cast<int>(Termination::kResolved)] > 0;
    if (options.resolution && (options.replan || !resolved_once)) {
      // The estimates at time k and one engine call (Table III steps 1-2).
      Encounter enc = scenario;
      {
        CounterRng rng = random.Rng(kOwnshipEstimate, k);
        enc.ownship.state.mean = own_truth + own_factor * Normals5(rng);
      }
      enc.ownship.start_mode = current_mode;
      enc.ownship.plan = plan;
      for (size_t b = 0; b < b_count; ++b) {
        const Intruder& in = scenario.intruders[b];
        CounterRng rng = random.Rng(IntruderEstimate(b), k);
        std::vector<FilterComponent> estimate =
            TruthBasedEstimate(in.filter, intruder_factors[b], intruders[b].state, Normals5(rng));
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
          CounterRng noise = random.Rng(IntruderMeasurement(b), k);
          const Vector3d n = Normals3(noise);
          const Vector3d z = PositionOf(intruders[b].state) +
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
    flown_cost += TransitionCost(own, current_mode, mode);
    record.flown_modes.push_back(mode);
    Vector3d own_w;
    {
      CounterRng rng = random.Rng(kOwnshipTruth, k + 1);
      own_w = Normals3(rng);
    }
    std::vector<Vector3d> w(b_count);
    for (size_t b = 0; b < b_count; ++b) {
      const Intruder& in = scenario.intruders[b];
      CounterRng rng = random.Rng(IntruderTruth(b), k + 1);
      const int m = static_cast<int>(in.modes.size());
      intruders[b].mode =
          SampleCategory(Row(in.transition_probabilities, m, intruders[b].mode), rng.Uniform());
      w[b] = Normals3(rng);
    }
    for (int j = 1; j <= substeps; ++j) {
      const Vector5d a = own_dynamics.At(own_truth, mode, j, own_w);
      const double t = (k + static_cast<double>(j) / substeps) * step_s;
      for (size_t b = 0; b < b_count; ++b)
        observe(a, intruder_dynamics[b].At(intruders[b].state, intruders[b].mode, j, w[b]), b, t);
    }
    own_truth = own_dynamics.Step(own_truth, mode, own_w);
    for (size_t b = 0; b < b_count; ++b)
      intruders[b].state = intruder_dynamics[b].Step(intruders[b].state, intruders[b].mode, w[b]);
    current_mode = mode;
    plan.erase(plan.begin());
    plan.push_back(own.end_mode);
    record.steps = k + 1;
    trace_positions();

    bool over = true;
    for (size_t b = 0; b < b_count && over; ++b)
      over = SeparationOpening(own_truth, own_dynamics.VerticalRate(current_mode),
                               intruders[b].state,
                               intruder_dynamics[b].VerticalRate(intruders[b].mode), scenario.zone);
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
