// The request cost model (core/resolver/request_cost.h) against what the
// engine really does: each request runs in a child process whose peak
// resident memory (VmHWM) above its start must stay within the estimate; the
// exact method's component estimate against the components kept; and the
// preparation stopping on the cancel flag and the deadline.
#include "core/resolver/request_cost.h"

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/probability/exact_pc.h"
#include "core/resolver/resolver.h"
#include "tests/core/testing_encounters.h"
#include "tests/testing/sanitizers.h"
#include "tests/testing/status_matchers.h"

namespace cdr {
namespace {

using ::cdr::testing::StatusIs;
using namespace cdr::testing;

int64_t StatusKb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) return std::atoll(line.c_str() + std::string(key).size());
  return -1;
}

// Peak resident bytes that Resolve(e, o) adds, measured in a child process
// (its high-water mark starts at the parent's resident size); -1 on failure.
int64_t MeasuredPeakBytes(const Encounter& e, const ResolverOptions& o) {
  int fds[2];
  if (::pipe(fds) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    // Reset the high-water mark to the current resident size.
    std::ofstream("/proc/self/clear_refs") << "5";
    const int64_t before = StatusKb("VmRSS:");
    const absl::StatusOr<Resolution> r = Resolve(e, o);
    const int64_t peak = r.ok() ? (StatusKb("VmHWM:") - before) * 1024 : -1;
    if (::write(fds[1], &peak, sizeof peak) != sizeof peak) ::_exit(2);
    ::_exit(0);
  }
  ::close(fds[1]);
  int64_t peak = -1;
  if (::read(fds[0], &peak, sizeof peak) != sizeof peak) peak = -1;
  ::close(fds[0]);
  ::waitpid(pid, nullptr, 0);
  return peak;
}

Encounter WithIntruders(Encounter e, int count) {
  const Intruder first = e.intruders[0];
  e.intruders.assign(count, first);
  return e;
}

Encounter ThirtyOneModes(Encounter e) {
  e.ownship.modes.clear();
  for (int k = 0; k < 31; ++k)
    e.ownship.modes.push_back(
        {"m", k == 0 ? 0.0 : (k % 2 == 1 ? 1 : -1) * 0.2 * ((k + 1) / 2), 0.0});
  e.ownship.transition_cost = AbsDifferenceCost(e.ownship.modes);
  return e;
}

struct Case {
  const char* name;
  Encounter encounter;
  ResolverOptions options;
};

std::vector<Case> Cases() {
  std::vector<Case> out;
  {
    Case c{"Monte Carlo, 1 intruder, R = 100000, N = 40", BasicEncounter(40), {}};
    c.options.samples = 100'000;
    c.options.limits.max_memory_bytes = 16 << 20;
    out.push_back(c);
  }
  {
    Case c{"Monte Carlo, 8 intruders, R = 10000, N = 20", WithIntruders(BasicEncounter(20), 8), {}};
    c.options.samples = 10'000;
    c.options.limits.max_memory_bytes = 16 << 20;
    out.push_back(c);
  }
  {
    Case c{"exact PC, N = 10", BasicEncounter(10), {}};
    c.options.pc_method = PcMethod::kExact;
    c.options.limits.max_memory_bytes = 16 << 20;
    out.push_back(c);
  }
  {
    Case c{"exact PC, 4 intruders, N = 30, 2^18 components", WithIntruders(BasicEncounter(30), 4), {}};
    c.options.pc_method = PcMethod::kExact;
    c.options.exact_max_components = 1 << 18;
    c.options.limits.max_memory_bytes = 16 << 20;
    out.push_back(c);
  }
  {
    // The search runs into its memory cap.
    Case c{"31 ownship modes, search memory 96 MiB", ThirtyOneModes(BasicEncounter(10)), {}};
    c.options.limits.max_memory_bytes = 96 << 20;
    out.push_back(c);
  }
  {
    Case c{"brute force, 5 modes, N = 10", BasicEncounter(10), {}};
    c.options.algorithm = Algorithm::kBruteForce;
    out.push_back(c);
  }
  return out;
}

TEST(RequestCost, EstimateBoundsTheMeasuredPeak) {
  if (kAddressSanitizer) GTEST_SKIP() << "ASan pads and quarantines memory: not the model's bytes";
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.name);
    const RequestCost cost = EstimateRequestCost(c.encounter, c.options);
    const int64_t peak = MeasuredPeakBytes(c.encounter, c.options);
    ASSERT_GE(peak, 0);
    std::printf("%-48s estimate %10s  measured peak %10s\n", c.name,
                FormatBytes(cost.bytes()).c_str(), FormatBytes(peak).c_str());
    EXPECT_LE(static_cast<uint64_t>(peak), cost.bytes());
  }
}

TEST(RequestCost, MonteCarloEstimateIsCloseForALargeRequest) {
  if (kAddressSanitizer) GTEST_SKIP() << "ASan pads and quarantines memory: not the model's bytes";
  // Not pessimistic by much where prediction dominates: a budget refuses
  // what really does not fit, not requests several times smaller.
  const Case c = Cases()[0];
  const RequestCost cost = EstimateRequestCost(c.encounter, c.options);
  const int64_t peak = MeasuredPeakBytes(c.encounter, c.options);
  ASSERT_GT(peak, 0);
  EXPECT_LT(static_cast<double>(cost.bytes()), 1.5 * static_cast<double>(peak) + (32 << 20));
}

TEST(RequestCost, BigRequestsScaleWithTheirSizesAndNameTheFields) {
  ResolverOptions o;
  o.samples = 100'000;
  const RequestCost bomb = EstimateRequestCost(WithIntruders(BasicEncounter(40), 64), o);
  EXPECT_GT(bomb.bytes(), uint64_t{10} << 30);  // ~12 GB
  EXPECT_THAT(bomb.prediction_fields,
              ::testing::AllOf(::testing::HasSubstr("encounter.intruders 64"),
                               ::testing::HasSubstr("options.samples 100000"),
                               ::testing::HasSubstr("encounter.horizon_steps 40")));
  // The search part is its cap, not more.
  ResolverOptions wide;
  wide.limits.max_memory_bytes = 64 << 20;
  const RequestCost search = EstimateRequestCost(ThirtyOneModes(BasicEncounter(10)), wide);
  EXPECT_LE(search.search_bytes, (uint64_t{64} + 2) << 20);
  EXPECT_GE(search.search_bytes, uint64_t{64} << 20);
}

// Components the prepared exact estimator keeps, over intruders and steps.
uint64_t KeptComponents(const Encounter& e, const ResolverOptions& o) {
  absl::StatusOr<PreparedEncounter> p = PreparedEncounter::Create(e, o);
  if (!p.ok()) return 0;
  const auto& exact = dynamic_cast<const ExactPcEstimator&>(*p->problem().pc);
  uint64_t n = 0;
  for (int b = 0; b < exact.num_intruders(); ++b)
    for (int s = 1; s <= exact.num_steps(); ++s) n += exact.components(b, s);
  return n;
}

TEST(RequestCost, ExactComponentEstimateBoundsTheComponentsKept) {
  for (const int horizon : {3, 6, 10}) {
    for (const std::size_t cap : {std::size_t{1} << 19, std::size_t{2000}}) {
      SCOPED_TRACE(::testing::Message() << "N = " << horizon << ", cap " << cap);
      ResolverOptions o;
      o.pc_method = PcMethod::kExact;
      o.exact_max_components = cap;
      o.screen.enabled = false;  // every intruder predicted, as the estimate assumes
      const Encounter e = WithIntruders(BasicEncounter(horizon), 2);
      const uint64_t kept = KeptComponents(e, o);
      const uint64_t estimate = EstimateExactComponents(e, o);
      EXPECT_LE(kept, estimate);
      // The paper intruder (one zero transition per switching mode) with
      // identical components merged: the estimate foresees the merge of the
      // first step, not the rare later ones (Gaussians that arithmetic makes
      // bit-identical), so it is the count within 5 % when no cap binds.
      if (cap == (std::size_t{1} << 19) && horizon <= 6)
        EXPECT_LE(static_cast<double>(estimate), 1.05 * static_cast<double>(kept));
    }
  }
}

TEST(PreparedEncounterStop, CancelFlagAndDeadlineStopThePreparationWithinMilliseconds) {
  // Smaller under ASan, which runs it tens of times slower.
  const Encounter e = BasicEncounter(40);
  ResolverOptions o;
  o.samples = kAddressSanitizer ? 5'000 : 50'000;
  std::atomic<bool> cancelled{true};
  o.limits.cancelled = &cancelled;
  EXPECT_THAT(PreparedEncounter::Create(e, o).status(), StatusIs(absl::StatusCode::kCancelled));
  o.limits.cancelled = nullptr;
  o.limits.deadline = absl::Now() - absl::Seconds(1);
  EXPECT_THAT(PreparedEncounter::Create(e, o).status(),
              StatusIs(absl::StatusCode::kDeadlineExceeded));
  EXPECT_THAT(Resolve(e, o).status(), StatusIs(absl::StatusCode::kDeadlineExceeded));

  // Set while it runs: Create returns soon after, not at the end of its work.
  o.limits.deadline = absl::InfiniteFuture();
  ResolverOptions exact = o;
  exact.pc_method = PcMethod::kExact;
  if (kAddressSanitizer) exact.exact_max_components = 1 << 16;
  for (const ResolverOptions* opts : {&o, &exact}) {
    SCOPED_TRACE(opts == &o ? "Monte Carlo" : "exact PC");
    cancelled = false;
    ResolverOptions with_flag = *opts;
    with_flag.limits.cancelled = &cancelled;
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_TRUE(PreparedEncounter::Create(e, *opts).ok());
    const auto full = std::chrono::steady_clock::now() - t0;
    std::thread canceller([&] {
      std::this_thread::sleep_for(full / 10);
      cancelled = true;
    });
    const auto t1 = std::chrono::steady_clock::now();
    EXPECT_THAT(PreparedEncounter::Create(e, with_flag).status(),
                StatusIs(absl::StatusCode::kCancelled));
    const auto stopped = std::chrono::steady_clock::now() - t1;
    canceller.join();
    std::printf("full preparation %.1f ms, stopped after %.1f ms (flag set at %.1f ms)\n",
                std::chrono::duration<double, std::milli>(full).count(),
                std::chrono::duration<double, std::milli>(stopped).count(),
                std::chrono::duration<double, std::milli>(full / 10).count());
    EXPECT_LT(stopped, full / 2) << "full preparation "
                                 << std::chrono::duration<double, std::milli>(full).count()
                                 << " ms";
  }
}

}  // namespace
}  // namespace cdr
