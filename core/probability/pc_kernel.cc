#include "core/probability/pc_kernel.h"

#include "core/common/cpu_dispatch.h"

namespace cdr {
namespace {

// The hit test of each zone shape on the scaled difference (dx, dy, dz).
struct InBall {
  static bool Hit(float dx, float dy, float dz) { return dx * dx + dy * dy + dz * dz <= 1.0f; }
};
struct InCylinder {
  static bool Hit(float dx, float dy, float dz) {
    return (dx * dx + dy * dy <= 1.0f) & (dz * dz <= 1.0f);
  }
};

template <typename Zone>
inline __attribute__((always_inline)) int Count(const PcKernelInput& in,
                                                const PcKernelOwnship& o, int stop_at) {
  const float* __restrict bx = in.bx;
  const float* __restrict by = in.by;
  const float* __restrict bz = in.bz;
  const float* __restrict u0 = in.u0;
  const float* __restrict u1 = in.u1;
  const float* __restrict u2 = in.u2;
  constexpr std::size_t kChunk = 128;
  int hits = 0;
  for (std::size_t begin = 0; begin < in.count && hits < stop_at; begin += kChunk) {
    const std::size_t end = begin + kChunk < in.count ? begin + kChunk : in.count;
    int chunk_hits = 0;
    for (std::size_t r = begin; r < end; ++r) {
      const float dx = (o.cx - bx[r]) + o.l00 * u0[r];
      const float dy = (o.cy - by[r]) + (o.l10 * u0[r] + o.l11 * u1[r]);
      const float dz = (o.cz - bz[r]) + (o.l20 * u0[r] + o.l21 * u1[r] + o.l22 * u2[r]);
      chunk_hits += Zone::Hit(dx, dy, dz) ? 1 : 0;
    }
    hits += chunk_hits;
  }
  return hits;
}

}  // namespace

CDR_TARGET_CLONES
int CountHits(const PcKernelInput& in, const PcKernelOwnship& o, int stop_at) {
  return Count<InBall>(in, o, stop_at);
}

CDR_TARGET_CLONES
int CountHitsCylinder(const PcKernelInput& in, const PcKernelOwnship& o, int stop_at) {
  return Count<InCylinder>(in, o, stop_at);
}

}  // namespace cdr
