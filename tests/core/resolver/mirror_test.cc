// A mirrored world gives the mirrored answer. Reflecting an encounter in the
// x-axis (y -> -y, vy -> -vy) and relabelling every mode by its mirror image
// (turn rate -w for w, the vertical rate kept) is a symmetry of the models:
// the mirrored encounter's PC tables are the original's, so its resolution has
// the same termination, cost and safety, and its maneuver mirrored back is a
// conflict-free plan of the original of that cost. Where the (cost,
// lexicographic) order has no tie the two maneuvers are each other's mirror
// image exactly. An asymmetric slip — an axis or a covariance entry read for
// the other, one noise applied to both horizontal axes, a sign lost in one of
// the two turn directions — breaks it. Certified EXACT PCs, so that the
// comparison is of deterministic values.
#include <cmath>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/resolver/resolver.h"
#include "tests/core/testing_encounters.h"
#include "tests/testing/status_matchers.h"

namespace cdr {
namespace {

using ::cdr::testing::IsOk;

// sigma(m): the index of the mode that turns the other way at the same
// vertical rate; nullopt when a mode set has no mirror image.
std::optional<std::vector<int>> MirrorModes(const std::vector<FlightMode>& modes) {
  std::vector<int> sigma(modes.size(), -1);
  for (size_t i = 0; i < modes.size(); ++i)
    for (size_t j = 0; j < modes.size(); ++j)
      if (modes[j].turn_rate_deg_s == -modes[i].turn_rate_deg_s &&
          modes[j].vertical_rate_mps == modes[i].vertical_rate_mps)
        sigma[i] = static_cast<int>(j);
  for (int s : sigma)
    if (s < 0) return std::nullopt;
  return sigma;
}

Gaussian MirrorState(const Gaussian& g) {
  Matrix5d s = Matrix5d::Identity();
  s(kY, kY) = -1.0;
  s(kVy, kVy) = -1.0;
  return Gaussian{s * g.mean, s * g.covariance * s};
}

// m x m row-major matrix with rows and columns relabelled by sigma.
template <typename T>
std::vector<T> Relabel(const std::vector<T>& a, const std::vector<int>& sigma) {
  if (a.empty()) return a;
  const size_t m = sigma.size();
  std::vector<T> out(a.size());
  for (size_t i = 0; i < m; ++i)
    for (size_t j = 0; j < m; ++j) out[sigma[i] * m + sigma[j]] = a[i * m + j];
  return out;
}

std::vector<int> MapPlan(const std::vector<int>& plan, const std::vector<int>& sigma) {
  std::vector<int> out;
  for (int m : plan) out.push_back(sigma[m]);
  return out;
}

// The mirrored encounter, or nullopt when a mode set is not symmetric.
// `own_sigma` receives the ownship's relabelling.
std::optional<Encounter> Mirror(const Encounter& e, std::vector<int>* own_sigma) {
  Encounter m = e;
  const auto sigma = MirrorModes(e.ownship.modes);
  if (!sigma) return std::nullopt;
  *own_sigma = *sigma;
  Ownship& own = m.ownship;
  own.state = MirrorState(e.ownship.state);
  own.transition_cost = Relabel(e.ownship.transition_cost, *sigma);
  own.allowed_transitions = Relabel(e.ownship.allowed_transitions, *sigma);
  own.start_mode = (*sigma)[e.ownship.start_mode];
  own.end_mode = (*sigma)[e.ownship.end_mode];
  own.plan = MapPlan(e.ownship.plan, *sigma);
  for (Intruder& in : m.intruders) {
    const auto s = MirrorModes(in.modes);
    if (!s) return std::nullopt;
    in.transition_probabilities = Relabel(in.transition_probabilities, *s);
    for (FilterComponent& c : in.filter) {
      c.mode = (*s)[c.mode];
      c.state = MirrorState(c.state);
    }
    for (auto& step : in.predicted)
      for (PredictedComponent& c : step) c.state = MirrorState(c.state);
  }
  if (m.next_waypoint) m.next_waypoint->y() = -m.next_waypoint->y();
  return m;
}

TEST(ResolverMirror, AMirroredEncounterGivesTheMirroredManeuver) {
  std::mt19937_64 rng(20261218);
  ResolverOptions options;
  options.pc_method = PcMethod::kExact;
  int cases = 0, resolved = 0, identical = 0;
  while (cases < 40) {
    testing::RandomEncounterInfo info;
    const Encounter e = testing::RandomConflictEncounter(rng, &info);
    std::vector<int> sigma;
    const std::optional<Encounter> m = Mirror(e, &sigma);
    if (!m) continue;
    auto original = Resolve(e, options);
    if (!original.ok()) continue;  // e.g. an unreachable end mode: not this test's subject
    ++cases;
    SCOPED_TRACE("case " + std::to_string(cases) + " (" + info.kind + ")");
    auto mirrored = Resolve(*m, options);
    ASSERT_THAT(mirrored, IsOk());
    EXPECT_EQ(mirrored->termination, original->termination);
    EXPECT_EQ(mirrored->safe, original->safe);
    EXPECT_EQ(mirrored->current_plan.pc.conflict, original->current_plan.pc.conflict);
    // The current plan's PC, computed in each world to EXACT's 1 % tolerance.
    EXPECT_NEAR(mirrored->current_plan.pc.max_pc, original->current_plan.pc.max_pc,
                0.02 * original->current_plan.pc.max_pc + 1e-12);
    if (original->termination != Termination::kResolved) continue;
    ++resolved;
    EXPECT_EQ(mirrored->maneuver.cost, original->maneuver.cost);
    const std::vector<int> back = MapPlan(mirrored->maneuver.modes, sigma);  // sigma = sigma^-1
    identical += back == original->maneuver.modes;
    // Mirrored back, the maneuver is a conflict-free plan of the original.
    Encounter check = e;
    check.ownship.plan = back;
    auto detected = Detect(check, options);
    ASSERT_THAT(detected, IsOk());
    EXPECT_FALSE(detected->current_plan.pc.conflict);
  }
  std::printf("mirror: %d cases, %d resolved, %d maneuvers identical mirrored back\n", cases,
              resolved, identical);
  EXPECT_GT(resolved, 0);
  EXPECT_GT(identical, 0);
}

}  // namespace
}  // namespace cdr
