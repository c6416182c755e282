#include "core/probability/pc_kernel.h"

namespace cdr {

__attribute__((target_clones("avx2", "default")))
int CountHits(const PcKernelInput& in, const PcKernelOwnship& o) {
  const float* __restrict bx = in.bx;
  const float* __restrict by = in.by;
  const float* __restrict bz = in.bz;
  const float* __restrict u0 = in.u0;
  const float* __restrict u1 = in.u1;
  const float* __restrict u2 = in.u2;
  int hits = 0;
  for (std::size_t r = 0; r < in.count; ++r) {
    const float dx = (o.cx - bx[r]) + o.l00 * u0[r];
    const float dy = (o.cy - by[r]) + (o.l10 * u0[r] + o.l11 * u1[r]);
    const float dz = (o.cz - bz[r]) + (o.l20 * u0[r] + o.l21 * u1[r] + o.l22 * u2[r]);
    hits += (dx * dx + dy * dy + dz * dz <= 1.0f) ? 1 : 0;
  }
  return hits;
}

}  // namespace cdr
