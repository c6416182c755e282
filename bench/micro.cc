// Micro figures of docs/design.md#numbers: one PC check at R samples (the kernel alone, and
// through the estimator with its bounding-box shortcut), and list enumeration
// per path on the full 5-mode, N = 10 trellis.
#include <climits>
#include <cmath>
#include <cstdio>
#include <vector>

#include "bench/bench.h"
#include "core/probability/pc_kernel.h"
#include "core/random/counter_rng.h"
#include "core/trellis/path_enumerator.h"

namespace cdr::bench {
namespace {

// Median over batches of the time per call of `fn`, in nanoseconds.
template <typename Fn>
double MedianNanosPerCall(int batches, int calls_per_batch, Fn fn) {
  std::vector<double> per_call;
  for (int b = 0; b < batches; ++b) {
    const double start = NowSeconds();
    for (int i = 0; i < calls_per_batch; ++i) fn(i);
    per_call.push_back((NowSeconds() - start) * 1e9 / calls_per_batch);
  }
  return Median(per_call);
}

}  // namespace

int RunMicro(const MicroOptions& options) {
  // Kernel: R intruder samples in a cloud of radius ~0.3 zone units around
  // the ownship, which is itself uncertain: a near, realistic check.
  const std::size_t padded = (static_cast<std::size_t>(options.samples) + 15) / 16 * 16;
  std::vector<float> bx(padded), by(padded), bz(padded), u0(padded), u1(padded), u2(padded);
  CounterRng rng(1, RandomStream::kSimulation, 0, 0, 0);
  for (std::size_t r = 0; r < padded; ++r) {
    bx[r] = static_cast<float>(0.3 * rng.Normal());
    by[r] = static_cast<float>(0.3 * rng.Normal());
    bz[r] = 0.0f;
    u0[r] = static_cast<float>(rng.Normal());
    u1[r] = static_cast<float>(rng.Normal());
    u2[r] = static_cast<float>(rng.Normal());
  }
  const PcKernelInput in{bx.data(), by.data(), bz.data(), u0.data(), u1.data(), u2.data(), padded};
  long hits = 0;
  const double kernel_ns = MedianNanosPerCall(15, 20000, [&](int i) {
    const PcKernelOwnship own{1.0f + 1e-4f * (i & 15), 0.1f, 0.0f, 0.02f, 0.001f,
                              0.02f, 0.0f, 0.0f, 0.0f};
    hits += CountHits(in, own, INT_MAX);
  });

  // Enumeration of every path of the paper's horizontal trellis.
  std::vector<double> cost;
  const double rates[5] = {0, 1, -1, 2, -2};
  for (double a : rates)
    for (double b : rates) cost.push_back(std::abs(a - b));
  const Trellis trellis = *Trellis::Create(5, 10, 0, 0, cost, {});
  std::vector<double> per_path_ns;
  uint64_t paths = 0;
  for (int run = 0; run < 3; ++run) {
    const double start = NowSeconds();
    PathEnumerator e(trellis);
    paths = 0;
    while (e.Next()) ++paths;
    per_path_ns.push_back((NowSeconds() - start) * 1e9 / paths);
  }
  const double enum_ns = Median(per_path_ns);

  if (options.json) {
    std::printf("{\"samples\": %d, \"pc_check_kernel_ns\": %.1f, \"paths\": %lu, "
                "\"enumeration_ns_per_path\": %.1f, \"enumeration_total_s\": %.3f}\n",
                options.samples, kernel_ns, static_cast<unsigned long>(paths), enum_ns,
                enum_ns * paths * 1e-9);
    return hits < 0;  // keeps the kernel calls observable
  }
  std::printf("| figure | measured (median) | target |\n|---|---:|---:|\n");
  std::printf("| one PC check, R = %d (kernel) | %.0f ns | <= 1000 ns |\n", options.samples,
              kernel_ns);
  std::printf("| list enumeration, %lu paths | %.0f ns/path (%.2f s) | <= 500 ns/path (1 s) |\n",
              static_cast<unsigned long>(paths), enum_ns, enum_ns * paths * 1e-9);
  return hits < 0;
}

}  // namespace cdr::bench
