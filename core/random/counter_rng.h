// Counter-based random numbers: every draw is a pure function of a key
// (seed, stream, intruder, step, sample), never of the order in which draws are
// requested (docs/design.md#determinism). SplitMix64 mixing and our own Box-Muller transform, so
// the numbers are fixed across compilers and library versions (golden files
// stay stable); no std::normal_distribution, no absl::BitGen.
#ifndef CDR_CORE_RANDOM_COUNTER_RNG_H_
#define CDR_CORE_RANDOM_COUNTER_RNG_H_

#include <cmath>
#include <cstdint>
#include <numbers>

namespace cdr {

// The independent streams of draws used by the engine.
enum class RandomStream : uint64_t {
  kIntruderInitial = 1,   // initial component and state of a sampled MJLS trajectory
  kIntruderStep = 2,      // mode switch and process noise at a step of a trajectory
  kIntruderMixture = 3,   // Table I draw from a given per-step mixture
  kOwnship = 4,           // standard normals for the ownship position
  kSimulation = 5,        // closed-loop simulation truth
};

// SplitMix64 finaliser: a bijective 64-bit mix with good avalanche.
inline constexpr uint64_t Mix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// A short sequence of draws for one key. Construct, then call Uniform() /
// Normal() in a fixed order: the k-th draw depends only on (key, k).
class CounterRng {
 public:
  CounterRng(uint64_t seed, RandomStream stream, uint64_t intruder, uint64_t step,
             uint64_t sample)
      : state_(Mix64(Mix64(Mix64(Mix64(Mix64(seed ^ 0x6364722d72616e64ULL) ^
                                       static_cast<uint64_t>(stream)) ^
                                 intruder) ^
                           step) ^
                     sample)) {}

  uint64_t NextBits() {
    state_ += 0x9e3779b97f4a7c15ULL;
    return Mix64(state_);
  }

  // Uniform in [0, 1): 53 random bits.
  double Uniform() { return static_cast<double>(NextBits() >> 11) * 0x1.0p-53; }

  // Uniform in [0, 1) with 24 random bits: exactly representable as a float,
  // so it stays below 1 when stored as one (a rounded double could become 1).
  float UniformFloat() { return static_cast<float>(NextBits() >> 40) * 0x1.0p-24f; }

  // Standard normal by Box-Muller; draws come in pairs, the second is cached.
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1, u2, first;
    PairUniforms(&u1, &u2);
    BoxMuller(u1, u2, &first, &spare_);
    has_spare_ = true;
    return first;
  }

  // The two uniforms of a new Box-Muller pair (what Normal() draws when it
  // has no spare): u1 in (0, 1], so log(u1) is finite, and u2 in [0, 1).
  void PairUniforms(double* u1, double* u2) {
    *u1 = static_cast<double>((NextBits() >> 11) + 1) * 0x1.0p-53;
    *u2 = Uniform();
  }
  // The pair Normal() returns for those uniforms: `first`, then `second`.
  static void BoxMuller(double u1, double u2, double* first, double* second) {
    const double radius = std::sqrt(-2.0 * std::log(u1));
    const double angle = 2.0 * std::numbers::pi * u2;
    *second = radius * std::sin(angle);
    *first = radius * std::cos(angle);
  }

 private:
  uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace cdr

#endif  // CDR_CORE_RANDOM_COUNTER_RNG_H_
