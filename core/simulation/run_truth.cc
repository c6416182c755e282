#include "core/simulation/run_truth.h"

#include <algorithm>
#include <limits>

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

}  // namespace

RunTruth DrawRunTruth(const Encounter& scenario, const ClosedLoopOptions& options, int run) {
  const RunRandom random(options.seed, run);
  const int steps = options.max_steps, substeps = options.substeps;
  RunTruth truth;
  truth.max_steps = steps;
  truth.substeps = substeps;
  truth.engine_seed = random.Rng(kEngineSeedChannel, 0).NextBits();
  {
    CounterRng rng = random.Rng(kOwnshipTruthChannel, 0);
    truth.own_initial = scenario.ownship.state.mean +
                        LowerFactorPsd<kStateDim>(scenario.ownship.state.covariance) *
                            Normals5(rng);
  }
  for (int k = 1; k <= steps; ++k) {
    CounterRng rng = random.Rng(kOwnshipTruthChannel, k);
    truth.own_acceleration.push_back(Normals3(rng));
  }
  for (size_t b = 0; b < scenario.intruders.size(); ++b) {
    const Intruder& in = scenario.intruders[b];
    const TruthDynamics dynamics(in.modes, scenario.step_s,
                                 in.noise.Scaled(options.truth_process_noise_scale), substeps);
    IntruderTruth path;
    {
      std::vector<double> weights;
      for (const FilterComponent& c : in.filter) weights.push_back(c.weight);
      CounterRng rng = random.Rng(IntruderTruthChannel(b), 0);
      const FilterComponent& c = in.filter[SampleCategory(weights, rng.Uniform())];  // eq. 8
      path.mode.push_back(c.mode);
      path.state.push_back(c.state.mean +
                           LowerFactorPsd<kStateDim>(c.state.covariance) * Normals5(rng));
    }
    const int m = static_cast<int>(in.modes.size());
    for (int k = 1; k <= steps; ++k) {
      CounterRng rng = random.Rng(IntruderTruthChannel(b), k);
      const int mode =
          SampleCategory(Row(in.transition_probabilities, m, path.mode.back()), rng.Uniform());
      const Vector3d w = Normals3(rng);
      const Vector5d from = path.state.back();
      for (int j = 1; j <= substeps; ++j)
        path.position.push_back(PositionOf(dynamics.At(from, mode, j, w)));
      path.mode.push_back(mode);
      path.state.push_back(dynamics.Step(from, mode, w));
    }
    truth.intruders.push_back(std::move(path));
  }
  return truth;
}

TrueFlight::TrueFlight(const Encounter& scenario, const RunTruth& truth)
    : scenario_(scenario),
      truth_(truth),
      own_(scenario.ownship.modes, scenario.step_s, scenario.ownship.noise, truth.substeps) {}

TrueFlight::Step TrueFlight::Fly(int k, const Vector5d& state, int mode) const {
  const int substeps = truth_.substeps;
  const Vector3d& w = truth_.own_acceleration[k];
  Step out{state, std::numeric_limits<double>::infinity(), 0.0, 0, true};
  for (int j = 1; j <= substeps; ++j) {
    const Vector3d own = PositionOf(own_.At(state, mode, j, w));
    const double t = (k + static_cast<double>(j) / substeps) * scenario_.step_s;
    for (size_t b = 0; b < truth_.intruders.size(); ++b) {
      const double s = ScaledSeparation(
          own, truth_.intruders[b].position[static_cast<size_t>(k) * substeps + (j - 1)],
          scenario_.zone);
      if (s < out.min_separation) {
        out.min_separation = s;
        out.min_time_s = t;
        out.min_intruder = static_cast<int>(b);
      }
    }
  }
  out.state = own_.Step(state, mode, w);
  for (size_t b = 0; b < truth_.intruders.size() && out.over; ++b) {
    const IntruderTruth& in = truth_.intruders[b];
    const int in_mode = in.mode[k + 1];
    out.over = SeparationOpening(out.state, own_.VerticalRate(mode), in.state[k + 1],
                                 scenario_.intruders[b].modes[in_mode].vertical_rate_mps,
                                 scenario_.zone);
  }
  return out;
}

double TrueFlight::InitialSeparation(int* intruder) const {
  double best = std::numeric_limits<double>::infinity();
  for (size_t b = 0; b < truth_.intruders.size(); ++b) {
    const double s = ScaledSeparation(PositionOf(truth_.own_initial),
                                      PositionOf(truth_.intruders[b].state[0]), scenario_.zone);
    if (s < best) {
      best = s;
      if (intruder) *intruder = static_cast<int>(b);
    }
  }
  return best;
}

PlanSeparation FlyPlan(const TrueFlight& flight, int k0, const Vector5d& state,
                       const std::vector<int>& plan, int end_mode) {
  PlanSeparation out{std::numeric_limits<double>::infinity(),
                     std::numeric_limits<double>::infinity()};
  Vector5d own = state;
  for (int k = k0; k < flight.max_steps(); ++k) {
    const int i = k - k0;
    const bool own_step = i < static_cast<int>(plan.size());
    const TrueFlight::Step step = flight.Fly(k, own, own_step ? plan[i] : end_mode);
    double& min = own_step ? out.within : out.after;
    min = std::min(min, step.min_separation);
    own = step.state;
    if (step.over) break;
  }
  return out;
}

}  // namespace cdr::simulation
