// The Monte Carlo hit count of Table I for one (intruder, step), in the
// Lambda-scaled frame: counts r with ||c + L u_r - b_r|| <= 1 (the ellipsoid;
// CountHitsCylinder: the cylinder), where c is the
// ownship mean, L the lower factor of its covariance (both scaled by Lambda),
// u_r fixed standard normals and b_r the intruder samples. Structure of
// arrays, no allocation, vectorised (AVX-512 or AVX2 clone where the CPU has it; no FMA contraction, so
// every clone gives the same count).
#ifndef CDR_CORE_PROBABILITY_PC_KERNEL_H_
#define CDR_CORE_PROBABILITY_PC_KERNEL_H_

#include <cstddef>

namespace cdr {

struct PcKernelInput {
  // Intruder samples, relative to a reference point subtracted from c too.
  const float* bx;
  const float* by;
  const float* bz;
  // Ownship standard normals.
  const float* u0;
  const float* u1;
  const float* u2;
  std::size_t count;  // a multiple of 16; padding samples never hit
};

struct PcKernelOwnship {
  float cx, cy, cz;              // scaled mean minus the reference point
  float l00, l10, l11, l20, l21, l22;  // scaled lower factor
};

// Number of samples inside the unit ball, counted in a fixed order; the count
// stops (returns early) once it reaches `stop_at` (checked every 128 samples),
// so a result >= stop_at means "at least that many".
int CountHits(const PcKernelInput& in, const PcKernelOwnship& own, int stop_at);

// The same count for the cylinder zone: samples with dx^2 + dy^2 <= 1 and
// dz^2 <= 1 (same layout, order, stopping and rounding as CountHits).
int CountHitsCylinder(const PcKernelInput& in, const PcKernelOwnship& own, int stop_at);

}  // namespace cdr

#endif  // CDR_CORE_PROBABILITY_PC_KERNEL_H_
