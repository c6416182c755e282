// The standard random draws behind one intruder's Monte Carlo PC estimate,
// for samples r = 0..R-1 and steps n = 1..N: uniforms and standard normals that
// depend only on (seed, intruder index, n, r) — never on the request's content
// or the order of evaluation (docs/design.md#determinism). Because they do not depend on the
// request, a process-wide cache shares them between requests with the same
// (seed, intruder index, R, N); the cache changes speed, never values.
#ifndef CDR_CORE_RANDOM_STANDARD_DRAWS_H_
#define CDR_CORE_RANDOM_STANDARD_DRAWS_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace cdr {

// Layout: arrays are sample-major within a step: element [(n - 1) * R + r]
// for per-step arrays, [r] for initial arrays. Values are float: they drive a
// float kernel and Monte Carlo noise dwarfs the rounding.
struct StandardDraws {
  int samples = 0;  // R
  int steps = 0;    // N
  // Intruder trajectory start (stream kIntruderInitial, step 0): component
  // choice and the 5 normals of the initial state.
  std::vector<float> initial_uniform;     // [r]
  std::vector<float> initial_normal[5];   // [k][r]
  // Per step (stream kIntruderStep): mode switch (or mixture component
  // choice) and the 3 acceleration normals (or the 3 position normals of a
  // Table I draw from a given mixture).
  std::vector<float> step_uniform;        // [(n-1)R + r]
  std::vector<float> step_normal[3];      // [k][(n-1)R + r]
  // Ownship position normals per step (stream kOwnship).
  std::vector<float> ownship_normal[3];   // [k][(n-1)R + r]

  float StepUniform(int n, int r) const { return step_uniform[Index(n, r)]; }
  std::size_t Index(int n, int r) const {
    return static_cast<std::size_t>(n - 1) * samples + r;
  }
};

// Computes the draws (no cache).
std::unique_ptr<StandardDraws> ComputeStandardDraws(uint64_t seed, int intruder,
                                                    int samples, int steps);

// The draws from the process-wide cache (thread-safe; bounded to ~64 MiB,
// least recently used evicted). Equal to ComputeStandardDraws(...).
std::shared_ptr<const StandardDraws> GetStandardDraws(uint64_t seed, int intruder,
                                                      int samples, int steps);

}  // namespace cdr

#endif  // CDR_CORE_RANDOM_STANDARD_DRAWS_H_
