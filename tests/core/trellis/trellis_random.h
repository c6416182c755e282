// Random trellis instances for the trellis tests: M <= 5 modes, N <= 7 steps,
// integer costs 0..4 in request units, sometimes a random mask of forbidden
// transitions, random start and end modes.
#ifndef CDR_TESTS_CORE_TRELLIS_TRELLIS_RANDOM_H_
#define CDR_TESTS_CORE_TRELLIS_TRELLIS_RANDOM_H_

#include <random>

#include "absl/status/statusor.h"
#include "core/trellis/trellis.h"
#include "tests/core/testing_encounters.h"

namespace cdr::testing {

inline TrellisSpec RandomTrellisSpec(std::mt19937_64& rng) {
  TrellisSpec t;
  t.modes = std::uniform_int_distribution<int>(1, 5)(rng);
  t.horizon = std::uniform_int_distribution<int>(1, 7)(rng);
  t.start = std::uniform_int_distribution<int>(0, t.modes - 1)(rng);
  t.end = std::uniform_int_distribution<int>(0, t.modes - 1)(rng);
  std::uniform_int_distribution<int> cost(0, 4);
  for (int k = 0; k < t.modes * t.modes; ++k) t.cost.push_back(cost(rng));
  if (std::uniform_real_distribution<double>(0, 1)(rng) < 0.5) {
    const double forbid = std::uniform_real_distribution<double>(0.1, 0.7)(rng);
    for (int k = 0; k < t.modes * t.modes; ++k)
      t.allowed.push_back(std::uniform_real_distribution<double>(0, 1)(rng) >= forbid);
  }
  return t;
}

inline absl::StatusOr<Trellis> Build(const TrellisSpec& t) {
  return Trellis::Create(t.modes, t.horizon, t.start, t.end, t.cost, t.allowed);
}

}  // namespace cdr::testing

#endif  // CDR_TESTS_CORE_TRELLIS_TRELLIS_RANDOM_H_
