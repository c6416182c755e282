#include "core/simulation/sector_loop.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <optional>
#include <thread>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/random/counter_rng.h"
#include "core/sector/resolve_sector.h"
#include "core/simulation/batch.h"
#include "core/simulation/run_truth.h"
#include "core/simulation/truth.h"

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

// A pair is a loss strictly inside the zone: aircraft flying exactly the
// separation minimum (adjacent flight levels 1000 ft apart against a 1000 ft
// zone) sit on its boundary, up to rounding of their altitudes.
constexpr double kLossBelow = 1.0 - 1e-9;

double TransitionCost(const SectorAircraft& a, int from, int to) {
  return a.transition_cost[static_cast<size_t>(from) * a.modes.size() + to];
}

// The mode model an aircraft's truth flies: its own modes when under control
// (maneuverable), its intent model otherwise.
struct AircraftTruth {
  bool controlled = true;
  TruthDynamics dynamics;
  std::vector<double> transition_probabilities;  // !controlled: pi
  Vector5d state;
  int mode = 0;  // controlled: the flight mode just flown; else the intent mode
};

AircraftTruth DrawInitialTruth(const SectorAircraft& a, const Sector& sector,
                               const SectorLoopOptions& options, const RunRandom& random,
                               size_t i) {
  const double scale = options.truth_process_noise_scale;
  CounterRng rng = random.Rng(IntruderTruthChannel(i), 0);
  if (a.maneuverable) {
    AircraftTruth t{true, TruthDynamics(a.modes, sector.step_s, a.noise.Scaled(scale),
                                        options.substeps),
                    {}, Vector5d::Zero(), a.start_mode};
    t.state = a.state.mean + LowerFactorPsd<kStateDim>(a.state.covariance) * Normals5(rng);
    return t;
  }
  const IntentModel& intent = a.intent;
  std::vector<double> weights = intent.initial_mode_probabilities;
  std::vector<int> modes;
  if (!intent.filter.empty()) {
    weights.clear();
    for (const FilterComponent& c : intent.filter) {
      weights.push_back(c.weight);
      modes.push_back(c.mode);
    }
  }
  const int pick = SampleCategory(weights, rng.Uniform());  // eq. 7 / 8
  AircraftTruth t{false, TruthDynamics(intent.modes, sector.step_s, intent.noise.Scaled(scale),
                                       options.substeps),
                  intent.transition_probabilities, Vector5d::Zero(),
                  modes.empty() ? pick : modes[pick]};
  t.state = a.state.mean + LowerFactorPsd<kStateDim>(a.state.covariance) * Normals5(rng);
  return t;
}

// The sector as the station sees it at step k: truth + estimate error, the
// plans in force, the modes just flown.
Sector Estimated(const Sector& sector, const std::vector<AircraftTruth>& truth,
                 const std::vector<std::vector<int>>& plans,
                 const std::vector<Matrix5d>& state_factors,
                 const std::vector<std::vector<Matrix5d>>& filter_factors,
                 const RunRandom& random, int k) {
  Sector out = sector;
  for (size_t i = 0; i < out.aircraft.size(); ++i) {
    SectorAircraft& a = out.aircraft[i];
    CounterRng rng = random.Rng(IntruderEstimateChannel(i), k);
    const Vector5d n = Normals5(rng);
    a.state.mean = truth[i].state + state_factors[i] * n;
    for (size_t c = 0; c < a.intent.filter.size(); ++c)
      a.intent.filter[c].state.mean = truth[i].state + filter_factors[i][c] * n;
    a.plan = plans[i];
    if (truth[i].controlled) a.start_mode = truth[i].mode;
  }
  return out;
}

}  // namespace

absl::Status ValidateSectorLoopOptions(const SectorLoopOptions& o) {
  if (o.max_steps < 1) return absl::InvalidArgumentError("max_steps: must be >= 1");
  if (o.substeps < 1) return absl::InvalidArgumentError("substeps: must be >= 1");
  if (!(o.truth_process_noise_scale >= 0.0 && o.truth_process_noise_scale <= 1.0))
    return absl::InvalidArgumentError("truth_process_noise_scale: must be in [0, 1]");
  return absl::OkStatus();
}

absl::StatusOr<SectorRunRecord> SimulateSectorRun(const Sector& sector,
                                                  const SectorLoopOptions& options, int run) {
  CDR_RETURN_IF_ERROR(ValidateSectorLoopOptions(options));
  CDR_RETURN_IF_ERROR(ValidateSector(sector, options.sector));
  const size_t n = sector.aircraft.size();
  const int substeps = options.substeps;
  const RunRandom random(options.seed, run);
  SectorOptions engine = options.sector;
  engine.resolver.seed = random.Rng(kEngineSeedChannel, 0).NextBits();

  std::vector<AircraftTruth> truth;
  std::vector<std::vector<int>> plans;
  std::vector<Matrix5d> state_factors;
  std::vector<std::vector<Matrix5d>> filter_factors(n);
  for (size_t i = 0; i < n; ++i) {
    const SectorAircraft& a = sector.aircraft[i];
    truth.push_back(DrawInitialTruth(a, sector, options, random, i));
    plans.push_back(a.plan);
    state_factors.push_back(LowerFactorPsd<kStateDim>(a.state.covariance));
    for (const FilterComponent& c : a.intent.filter)
      filter_factors[i].push_back(LowerFactorPsd<kStateDim>(c.state.covariance));
  }

  SectorRunRecord record;
  record.run = run;
  std::vector<bool> lost(n * n, false);  // [i * n + j], i < j
  double min_separation = std::numeric_limits<double>::infinity();
  // Every pair's separation at positions `at[i]`; a pair inside the zone is a LoS.
  auto check = [&](const std::vector<Vector3d>& at) {
    for (size_t i = 0; i < n; ++i)
      for (size_t j = i + 1; j < n; ++j) {
        const double s = ScaledSeparation(at[i], at[j], sector.zone);
        min_separation = std::min(min_separation, s);
        if (s < kLossBelow) lost[i * n + j] = true;
      }
  };
  {
    std::vector<Vector3d> at;
    for (const AircraftTruth& t : truth) at.push_back(PositionOf(t.state));
    check(at);
  }
  std::vector<double> flown_cost(n, 0.0);
  std::vector<std::vector<Vector3d>> sub(substeps, std::vector<Vector3d>(n));
  for (int k = 0; k < options.max_steps; ++k) {
    if (options.resolution) {
      const Sector seen =
          Estimated(sector, truth, plans, state_factors, filter_factors, random, k);
      absl::StatusOr<SectorResolution> res = ResolveSector(seen, engine);
      if (!res.ok())
        return absl::Status(res.status().code(), absl::StrCat("run ", run, " step ", k, ": ",
                                                              res.status().message()));
      ++record.resolve_calls;
      record.resolve_times_s.push_back(res->wall_s);
      if (res->before.conflicting_pairs > 0) ++record.alert_steps;
      record.unresolved += static_cast<int>(res->unresolved.size());
      for (size_t i = 0; i < n; ++i) {
        if (!sector.aircraft[i].maneuverable) continue;
        if (res->aircraft[i].plan != plans[i]) ++record.replans;
        plans[i] = res->aircraft[i].plan;
      }
    }
    // Fly one step: the controlled aircraft on plan[0], the others on their Markov modes.
    for (size_t i = 0; i < n; ++i) {
      AircraftTruth& t = truth[i];
      CounterRng rng = random.Rng(IntruderTruthChannel(i), k + 1);
      int mode = 0;
      if (t.controlled) {
        const SectorAircraft& a = sector.aircraft[i];
        mode = plans[i].front();
        flown_cost[i] += TransitionCost(a, t.mode, mode);
        plans[i].erase(plans[i].begin());
        plans[i].push_back(a.end_mode);
      } else {
        mode = SampleCategory(Row(t.transition_probabilities, t.dynamics.num_modes(), t.mode),
                              rng.Uniform());
      }
      const Vector3d w = Normals3(rng);
      for (int j = 1; j <= substeps; ++j) sub[j - 1][i] = PositionOf(t.dynamics.At(t.state, mode, j, w));
      t.state = t.dynamics.Step(t.state, mode, w);
      t.mode = mode;
    }
    for (const std::vector<Vector3d>& at : sub) check(at);
    record.steps = k + 1;
  }
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j)
      if (lost[i * n + j]) record.los_pairs.emplace_back(static_cast<int>(i), static_cast<int>(j));
  record.min_separation = min_separation;
  // The rest of each plan in force completes its maneuver's cost.
  for (size_t i = 0; i < n; ++i) {
    if (!truth[i].controlled) continue;
    double cost = flown_cost[i];
    for (int prev = truth[i].mode; int m : plans[i]) {
      cost += TransitionCost(sector.aircraft[i], prev, m);
      prev = m;
    }
    record.maneuver_cost += cost;
  }
  return record;
}

absl::StatusOr<std::vector<SectorRunRecord>> SimulateSectorRuns(const Sector& sector,
                                                                const SectorLoopOptions& options,
                                                                int runs, int threads) {
  if (runs < 0) return absl::InvalidArgumentError("runs: must be >= 0");
  CDR_RETURN_IF_ERROR(ValidateSectorLoopOptions(options));
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::max(1, std::min(threads, runs));
  std::vector<std::optional<absl::StatusOr<SectorRunRecord>>> results(runs);
  std::atomic<int> next{0};
  auto worker = [&]() {
    for (int r = next.fetch_add(1); r < runs; r = next.fetch_add(1))
      results[r].emplace(SimulateSectorRun(sector, options, r));
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  std::vector<SectorRunRecord> records;
  records.reserve(runs);
  for (auto& r : results) {
    if (!r->ok()) return r->status();
    records.push_back(*std::move(*r));
  }
  return records;
}

SectorRunSummary SummariseSector(const std::vector<SectorRunRecord>& records) {
  SectorRunSummary s;
  s.runs = static_cast<int>(records.size());
  std::vector<double> separations, times;
  double cost = 0.0;
  for (const SectorRunRecord& r : records) {
    s.los_pairs += static_cast<int>(r.los_pairs.size());
    if (!r.los_pairs.empty()) ++s.runs_with_los;
    s.alert_steps += r.alert_steps;
    s.resolve_calls += r.resolve_calls;
    s.replans += r.replans;
    s.unresolved += r.unresolved;
    cost += r.maneuver_cost;
    separations.push_back(r.min_separation);
    times.insert(times.end(), r.resolve_times_s.begin(), r.resolve_times_s.end());
  }
  if (s.runs > 0) s.mean_maneuver_cost = cost / s.runs;
  if (!times.empty()) {
    double sum = 0.0;
    for (double t : times) sum += t;
    s.mean_resolve_time_s = sum / static_cast<double>(times.size());
    s.p99_resolve_time_s = Percentile(&times, 0.99);
  }
  s.median_separation = Percentile(&separations, 0.5);
  s.min_separation = separations.empty() ? 0.0 : separations.front();
  return s;
}

}  // namespace cdr::simulation
