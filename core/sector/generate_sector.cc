#include "core/sector/generate_sector.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "absl/strings/str_format.h"

namespace cdr {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

SectorAircraft Airliner(int index, double x, double y, double z, double heading, double speed) {
  SectorAircraft a;
  a.id = absl::StrFormat("AC%03d", index);
  a.state.mean << x, speed * std::sin(heading), y, speed * std::cos(heading), z;
  a.state.covariance = Matrix5d::Zero();
  a.state.covariance(kX, kX) = a.state.covariance(kY, kY) = 50.0 * 50.0;
  a.state.covariance(kVx, kVx) = a.state.covariance(kVy, kVy) = 1.0;
  a.modes = {{"CV", 0.0, 0.0}, {"L1", 1.0, 0.0}, {"R1", -1.0, 0.0}, {"L2", 2.0, 0.0},
             {"R2", -2.0, 0.0}};
  a.noise = {0.5, 0.0};
  const size_t m = a.modes.size();
  for (size_t i = 0; i < m; ++i)
    for (size_t j = 0; j < m; ++j)
      a.transition_cost.push_back(std::abs(a.modes[j].turn_rate_deg_s - a.modes[i].turn_rate_deg_s));
  a.intent.modes = {{"CV", 0.0, 0.0}, {"L1", 1.0, 0.0}, {"R1", -1.0, 0.0}};
  a.intent.transition_probabilities = {0.8, 0.1, 0.1, 0.9, 0.1, 0.0, 0.9, 0.0, 0.1};
  a.intent.noise = {2.0, 0.0};
  a.intent.initial_mode_probabilities = {0.8, 0.1, 0.1};
  return a;
}

}  // namespace

Sector GenerateSector(const SectorGeneratorOptions& o) {
  std::mt19937_64 rng(o.seed);
  auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  auto level = [&] {
    return o.lowest_level_m +
           o.level_spacing_m * std::uniform_int_distribution<int>(0, std::max(o.levels - 1, 0))(rng);
  };
  Sector s;
  s.zone = o.zone;
  s.step_s = o.step_s;
  s.horizon_steps = o.horizon_steps;
  const double half = o.side_m / 2;
  const double look_ahead = o.step_s * o.horizon_steps;
  const int seeded = std::clamp(o.conflicting_pairs, 0, o.aircraft / 2);
  // Clear of every aircraft placed so far: no one starts near a loss of
  // separation (redrawn up to kTries times, then placed anyway).
  constexpr int kTries = 100;
  auto clear = [&](const SectorAircraft& a) {
    for (const SectorAircraft& b : s.aircraft) {
      const double dx = a.state.mean[kX] - b.state.mean[kX], dy = a.state.mean[kY] - b.state.mean[kY];
      if (std::abs(a.state.mean[kZ] - b.state.mean[kZ]) < o.zone.vertical_m &&
          std::hypot(dx, dy) < 2 * o.zone.horizontal_m)
        return false;
    }
    return true;
  };
  for (int p = 0; p < seeded; ++p) {
    for (int attempt = 0;; ++attempt) {
      const double z = level();
      const double t = uniform(o.meet_from, o.meet_to) * look_ahead;
      const double ha = uniform(-std::numbers::pi, std::numbers::pi);
      const double sa = uniform(o.min_speed_mps, o.max_speed_mps);
      const double mx = uniform(-half, half) * 0.8, my = uniform(-half, half) * 0.8;
      // One draw per statement: the order of evaluation of operands and
      // arguments is unspecified, and the sector must not depend on the compiler.
      const double crossing = uniform(o.min_crossing_deg, 180.0) * kDeg;
      const double turn = uniform(0, 1) < 0.5 ? crossing : -crossing;
      const double hb = ha + turn, sb = uniform(o.min_speed_mps, o.max_speed_mps);
      const double miss = uniform(0, o.max_miss_fraction) * o.zone.horizontal_m;
      const double ma = uniform(0, 2 * std::numbers::pi);
      const double bx = mx + miss * std::cos(ma), by = my + miss * std::sin(ma);
      SectorAircraft a = Airliner(2 * p, mx - sa * std::sin(ha) * t, my - sa * std::cos(ha) * t,
                                  z, ha, sa);
      SectorAircraft b = Airliner(2 * p + 1, bx - sb * std::sin(hb) * t,
                                  by - sb * std::cos(hb) * t, z, hb, sb);
      const double gap = std::hypot(a.state.mean[kX] - b.state.mean[kX],
                                    a.state.mean[kY] - b.state.mean[kY]);
      if (attempt + 1 < kTries && (!clear(a) || !clear(b) || gap < 2 * o.zone.horizontal_m))
        continue;
      s.aircraft.push_back(std::move(a));
      s.aircraft.push_back(std::move(b));
      break;
    }
  }
  for (int i = 2 * seeded; i < o.aircraft; ++i) {
    for (int attempt = 0;; ++attempt) {
      const double x = uniform(-half, half);
      const double y = uniform(-half, half);
      const double z = level();
      const double heading = uniform(-std::numbers::pi, std::numbers::pi);
      const double speed = uniform(o.min_speed_mps, o.max_speed_mps);
      SectorAircraft a = Airliner(i, x, y, z, heading, speed);
      if (attempt + 1 < kTries && !clear(a)) continue;
      s.aircraft.push_back(std::move(a));
      break;
    }
  }
  for (SectorAircraft& a : s.aircraft) a.plan.assign(o.horizon_steps, 0);
  return s;
}

}  // namespace cdr
