#include "core/simulation/batch.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <optional>
#include <thread>

namespace cdr::simulation {

absl::StatusOr<std::vector<RunRecord>> SimulateRuns(const Encounter& scenario,
                                                    const ClosedLoopOptions& options, int runs,
                                                    int threads) {
  if (runs < 0) return absl::InvalidArgumentError("runs: must be >= 0");
  absl::Status valid = ValidateClosedLoopOptions(options);
  if (!valid.ok()) return valid;
  if (threads <= 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = std::max(1, std::min(threads, runs));
  std::vector<std::optional<absl::StatusOr<RunRecord>>> results(runs);
  std::atomic<int> next{0};
  auto worker = [&]() {
    for (int r = next.fetch_add(1); r < runs; r = next.fetch_add(1))
      results[r].emplace(SimulateRun(scenario, options, r));
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  std::vector<RunRecord> records;
  records.reserve(runs);
  for (auto& r : results) {
    if (!r->ok()) return r->status();
    records.push_back(*std::move(*r));
  }
  return records;
}

double Percentile(std::vector<double>* values, double q) {
  if (values->empty()) return 0.0;
  std::sort(values->begin(), values->end());
  const double n = static_cast<double>(values->size());
  const int rank = std::clamp(static_cast<int>(std::ceil(q * n)), 1, static_cast<int>(n));
  return (*values)[rank - 1];
}

RunSummary Summarise(const std::vector<RunRecord>& records) {
  RunSummary s;
  s.runs = static_cast<int>(records.size());
  std::vector<double> separations, times;
  double cost = 0.0, steps = 0.0;
  for (const RunRecord& r : records) {
    separations.push_back(r.min_separation);
    steps += r.steps;
    if (r.loss_of_separation) ++s.losses_of_separation;
    s.alerts += r.alert_steps;
    for (int t = 0; t < 4; ++t) s.resolutions[t] += r.resolutions[t];
    if (r.alert_steps > 0) {
      ++s.runs_alerted;
      cost += r.maneuver_cost;
    }
    times.insert(times.end(), r.resolution_times_s.begin(), r.resolution_times_s.end());
  }
  if (s.runs > 0) s.mean_steps = steps / s.runs;
  if (s.runs_alerted > 0) s.mean_maneuver_cost = cost / s.runs_alerted;
  if (!times.empty()) {
    double sum = 0.0;
    for (double t : times) sum += t;
    s.mean_resolution_time_s = sum / static_cast<double>(times.size());
    s.p99_resolution_time_s = Percentile(&times, 0.99);
  }
  s.p01_separation = Percentile(&separations, 0.01);
  s.median_separation = Percentile(&separations, 0.5);
  s.min_separation = separations.empty() ? 0.0 : separations.front();
  return s;
}

}  // namespace cdr::simulation
