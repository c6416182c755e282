// Builders for core tests: the paper's mode sets and intruder model (§IV),
// Gaussians, and an independent brute-force enumeration of trellis paths in
// the search order (cost, then lexicographic), written without core/trellis so
// that it can serve as an oracle for it.
#ifndef CDR_TESTS_CORE_TESTING_ENCOUNTERS_H_
#define CDR_TESTS_CORE_TESTING_ENCOUNTERS_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/common/linalg.h"
#include "core/model/encounter.h"

namespace cdr::testing {

// ---------------------------------------------------------------- models

// The paper's 5 horizontal ownship modes: CV, CT +1, -1, +2, -2 deg/s.
inline std::vector<FlightMode> PaperHorizontalModes() {
  return {{"CV", 0.0, 0.0}, {"L1", 1.0, 0.0}, {"R1", -1.0, 0.0}, {"L2", 2.0, 0.0},
          {"R2", -2.0, 0.0}};
}

// The paper's 5 vertical ownship modes: CH, +10, -10, +20, -20 m/s.
inline std::vector<FlightMode> PaperVerticalModes() {
  return {{"CH", 0.0, 0.0}, {"C10", 0.0, 10.0}, {"D10", 0.0, -10.0}, {"C20", 0.0, 20.0},
          {"D20", 0.0, -20.0}};
}

// c(i, j) = |w_j - w_i| (eq. 20) or |v_j - v_i| (eq. 22), row-major.
inline std::vector<double> AbsDifferenceCost(const std::vector<FlightMode>& modes) {
  const size_t m = modes.size();
  std::vector<double> c(m * m);
  for (size_t i = 0; i < m; ++i)
    for (size_t j = 0; j < m; ++j)
      c[i * m + j] = std::abs(modes[j].turn_rate_deg_s - modes[i].turn_rate_deg_s) +
                     std::abs(modes[j].vertical_rate_mps - modes[i].vertical_rate_mps);
  return c;
}

// Paper Fig. 1: no direct switch between a left and a right turn (or a climb
// and a descent); everything via the straight mode.
inline std::vector<bool> NoDirectReversalMask(const std::vector<FlightMode>& modes) {
  const size_t m = modes.size();
  std::vector<bool> allowed(m * m, true);
  auto sign = [](const FlightMode& f) {
    const double v = f.turn_rate_deg_s != 0 ? f.turn_rate_deg_s : f.vertical_rate_mps;
    return (v > 0) - (v < 0);
  };
  for (size_t i = 0; i < m; ++i)
    for (size_t j = 0; j < m; ++j)
      if (sign(modes[i]) * sign(modes[j]) < 0) allowed[i * m + j] = false;
  return allowed;
}

inline Matrix5d DiagonalCovariance(double sd_pos, double sd_vel, double sd_z) {
  Matrix5d p = Matrix5d::Zero();
  p(kX, kX) = p(kY, kY) = sd_pos * sd_pos;
  p(kVx, kVx) = p(kVy, kVy) = sd_vel * sd_vel;
  p(kZ, kZ) = sd_z * sd_z;
  return p;
}

inline Vector5d StateVector(double x, double vx, double y, double vy, double z) {
  Vector5d s;
  s << x, vx, y, vy, z;
  return s;
}

// The paper's intruder (§IV): modes CV, CT +-1 deg/s (or CH, +-10 m/s),
// mu0 = (0.8, 0.1, 0.1), pi rows (0.8, 0.1, 0.1), (0.9, 0.1, 0), (0.9, 0, 0.1);
// the filter density has one component per mode with the same Gaussian.
inline Intruder PaperIntruder(const Gaussian& state, double q_horizontal, double q_vertical,
                              bool vertical = false) {
  Intruder in;
  in.id = "intruder";
  if (vertical)
    in.modes = {{"CH", 0.0, 0.0}, {"CC", 0.0, 10.0}, {"CD", 0.0, -10.0}};
  else
    in.modes = {{"CV", 0.0, 0.0}, {"L1", 1.0, 0.0}, {"R1", -1.0, 0.0}};
  in.transition_probabilities = {0.8, 0.1, 0.1, 0.9, 0.1, 0.0, 0.9, 0.0, 0.1};
  in.noise = {q_horizontal, q_vertical};
  const double mu[3] = {0.8, 0.1, 0.1};
  for (int i = 0; i < 3; ++i) in.filter.push_back({i, mu[i], state});
  return in;
}

// A complete, valid encounter with one paper intruder (horizontal scenario).
inline Encounter BasicEncounter(int horizon = 6) {
  Encounter e;
  e.step_s = 5.0;
  e.horizon_steps = horizon;
  e.zone = {2000.0, 300.0};
  Ownship& own = e.ownship;
  own.state.mean = StateVector(0, 200, 0, 0, 3000);
  own.state.covariance = DiagonalCovariance(50, 1, 0);
  own.modes = PaperHorizontalModes();
  own.noise = {0.5, 0.0};
  own.transition_cost = AbsDifferenceCost(own.modes);
  own.start_mode = 0;
  own.end_mode = 0;
  own.plan.assign(horizon, 0);
  Gaussian b;
  b.mean = StateVector(12000, -200, 300, 0, 3000);
  b.covariance = DiagonalCovariance(100, 3, 0);
  e.intruders.push_back(PaperIntruder(b, 2.0, 0.0));
  return e;
}

// ------------------------------------------------------ brute-force trellis

inline constexpr int64_t kNoPath = std::numeric_limits<int64_t>::max();

// An explicit trellis description for the brute-force oracle.
struct TrellisSpec {
  int modes = 1;
  int horizon = 1;
  int start = 0;
  int end = 0;
  std::vector<double> cost;   // M x M, request units
  std::vector<bool> allowed;  // M x M or empty
};

// Integer micro-units, as docs/design.md#search-order prescribes (1e-6 of the request unit).
inline int64_t MicroUnits(double c) { return static_cast<int64_t>(std::llround(c * 1e6)); }

inline bool Allowed(const TrellisSpec& t, int from, int to) {
  return t.allowed.empty() || t.allowed[from * t.modes + to];
}

// Eq. 15 for m_1..m_N straight from the spec; kNoPath when not a path.
inline int64_t BruteCost(const TrellisSpec& t, const std::vector<int>& path) {
  if (static_cast<int>(path.size()) != t.horizon || path.back() != t.end) return kNoPath;
  int64_t total = 0;
  int prev = t.start;
  for (int m : path) {
    if (!Allowed(t, prev, m)) return kNoPath;
    total += MicroUnits(t.cost[prev * t.modes + m]);
    prev = m;
  }
  return total;
}

struct RankedPath {
  int64_t cost;
  std::vector<int> modes;
  bool operator<(const RankedPath& o) const {
    return cost != o.cost ? cost < o.cost : modes < o.modes;
  }
};

// Every finite-cost path, sorted by (cost, lexicographic mode sequence).
inline std::vector<RankedPath> BruteForceOrder(const TrellisSpec& t) {
  std::vector<RankedPath> out;
  std::vector<int> path(t.horizon, 0);
  path.back() = t.end;
  const int free_steps = t.horizon - 1;
  uint64_t total = 1;
  for (int i = 0; i < free_steps; ++i) total *= t.modes;
  for (uint64_t code = 0; code < total; ++code) {
    uint64_t c = code;
    for (int n = free_steps - 1; n >= 0; --n) {
      path[n] = static_cast<int>(c % t.modes);
      c /= t.modes;
    }
    const int64_t cost = BruteCost(t, path);
    if (cost != kNoPath) out.push_back({cost, path});
  }
  std::sort(out.begin(), out.end());
  return out;
}

inline TrellisSpec SpecOf(const Encounter& e) {
  TrellisSpec t;
  t.modes = static_cast<int>(e.ownship.modes.size());
  t.horizon = e.horizon_steps;
  t.start = e.ownship.start_mode;
  t.end = e.ownship.end_mode;
  t.cost = e.ownship.transition_cost;
  t.allowed = e.ownship.allowed_transitions;
  return t;
}

// Length of the longest common prefix of two mode sequences.
inline int CommonPrefix(const std::vector<int>& a, const std::vector<int>& b) {
  int k = 0;
  while (k < static_cast<int>(a.size()) && k < static_cast<int>(b.size()) && a[k] == b[k]) ++k;
  return k;
}

// ------------------------------------------------------ random encounters

struct RandomEncounterInfo {
  std::string kind;  // "head-on", "crossing", "overtake", "on-top", "vertical"
  bool masked = false;
};

inline double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

// A random small encounter meant to conflict: each intruder is aimed at the
// ownship's nominal (constant-velocity) position at a random time within the
// horizon, with a random miss offset; a few intruders sit on the ownship.
// Horizon 3..6, so the full trellis has at most 5^5 = 3125 paths.
inline Encounter RandomConflictEncounter(std::mt19937_64& rng, RandomEncounterInfo* info) {
  Encounter e;
  const bool vertical = Uniform(rng, 0, 1) < 0.25;
  e.step_s = Uniform(rng, 0, 1) < 0.5 ? 5.0 : 10.0;
  e.horizon_steps = std::uniform_int_distribution<int>(3, 6)(rng);
  const int n = e.horizon_steps;
  Ownship& own = e.ownship;
  info->kind = vertical ? "vertical" : "";
  if (vertical) {
    e.zone = {Uniform(rng, 1500, 4000), Uniform(rng, 60, 200)};
    own.modes = PaperVerticalModes();
  } else {
    e.zone = {Uniform(rng, 400, 1500), 300.0};
    const double rates[] = {0.5, 1.0, 1.5, 2.0, 3.0};
    if (Uniform(rng, 0, 1) < 0.6) {
      own.modes = PaperHorizontalModes();
    } else {  // CV plus a random subset of left/right rates
      own.modes = {{"CV", 0.0, 0.0}};
      for (double r : rates) {
        if (Uniform(rng, 0, 1) < 0.35) own.modes.push_back({"L", r, 0.0});
        if (Uniform(rng, 0, 1) < 0.35) own.modes.push_back({"R", -r, 0.0});
      }
      if (own.modes.size() == 1) own.modes.push_back({"L", 2.0, 0.0});
      while (own.modes.size() > 5) own.modes.pop_back();
    }
  }
  const int m = static_cast<int>(own.modes.size());
  own.transition_cost = AbsDifferenceCost(own.modes);
  info->masked = Uniform(rng, 0, 1) < 0.3;
  if (info->masked) own.allowed_transitions = NoDirectReversalMask(own.modes);
  own.start_mode = 0;
  own.end_mode = 0;
  if (Uniform(rng, 0, 1) < 0.15) own.start_mode = std::uniform_int_distribution<int>(0, m - 1)(rng);
  if (Uniform(rng, 0, 1) < 0.15) own.end_mode = std::uniform_int_distribution<int>(0, m - 1)(rng);
  own.plan.assign(n, own.end_mode);

  const double speed = Uniform(rng, 120, 250);
  const double heading = vertical ? 0.0 : Uniform(rng, -std::numbers::pi, std::numbers::pi);
  const double vx = speed * std::cos(heading), vy = speed * std::sin(heading);
  const double z0 = 3000.0;
  own.state.mean = StateVector(0, vx, 0, vy, z0);
  own.state.covariance =
      DiagonalCovariance(Uniform(rng, 10, 80), Uniform(rng, 0.2, 2), vertical ? 10 : 0);
  own.noise = {vertical ? 0.0 : Uniform(rng, 0.05, 1.0), vertical ? Uniform(rng, 0.05, 0.5) : 0.0};

  const int intruders = std::uniform_int_distribution<int>(1, 3)(rng);
  for (int b = 0; b < intruders; ++b) {
    Gaussian g;
    const double u = Uniform(rng, 0, 1);
    if (u < 0.1) {  // sits on the ownship: every maneuver conflicts at step 1
      info->kind += info->kind.empty() ? "on-top" : "+on-top";
      g.mean = own.state.mean;
    } else {
      const double t_meet = Uniform(rng, 0.3, 1.0) * n * e.step_s;
      Vector3d meet(vx * t_meet, vy * t_meet, z0);
      double bh = heading + std::numbers::pi;  // head-on
      std::string kind = "head-on";
      if (!vertical) {
        if (u < 0.45) bh += Uniform(rng, -0.3, 0.3);
        else if (u < 0.85) { bh += (Uniform(rng, 0, 1) < 0.5 ? 1 : -1) * Uniform(rng, 1.2, 2.0); kind = "crossing"; }
        else { bh = heading + Uniform(rng, -0.5, 0.5); kind = "overtake"; }
      }
      const double bs = kind == "overtake" ? Uniform(rng, 30, 100) : Uniform(rng, 100, 230);
      const double bvx = bs * std::cos(bh), bvy = vertical ? 0.0 : bs * std::sin(bh);
      double dz = 0.0;
      Vector3d offset = Vector3d::Zero();
      if (vertical) {
        dz = Uniform(rng, -1.5, 1.5) * e.zone.vertical_m;
      } else {
        const double miss = Uniform(rng, 0, 1.5) * e.zone.horizontal_m, a = Uniform(rng, 0, 6.3);
        offset = Vector3d(miss * std::cos(a), miss * std::sin(a), 0.0);
      }
      // For the overtake kind the intruder flies slower: start it ahead.
      g.mean = StateVector(meet[0] + offset[0] - bvx * t_meet, bvx, meet[1] + offset[1] - bvy * t_meet,
                           bvy, z0 + dz);
      if (info->kind.empty() || info->kind == "vertical") info->kind += (info->kind.empty() ? "" : "+") + kind;
    }
    g.covariance = DiagonalCovariance(Uniform(rng, 30, 150), Uniform(rng, 0.5, 4), vertical ? 10 : 0);
    e.intruders.push_back(PaperIntruder(g, vertical ? 0.0 : Uniform(rng, 0.2, 2.0),
                                        vertical ? Uniform(rng, 0.1, 0.5) : 0.0, vertical));
    e.intruders.back().id = "B" + std::to_string(b);
  }
  return e;
}

}  // namespace cdr::testing

#endif  // CDR_TESTS_CORE_TESTING_ENCOUNTERS_H_
