// A 60 s soak at twice the server's capacity (measured first, closed loop,
// in the same test): open-loop cdr-load against the default server while the
// server's RSS is sampled every second. Every call must be answered — OK, or
// refused with a proper code (RESOURCE_EXHAUSTED: shed; DEADLINE_EXCEEDED: no
// time left) — and RSS must level off: the last 20 s peak no higher than the
// 10-40 s peak plus a small margin. No throughput assert (the figures are
// printed). LABELS soak: not part of the quick run nor of the ASan stage.
#include <fstream>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>

#include "tests/load/load_runner.h"
#include "tests/server/server_harness.h"

namespace cdr::server_test {
namespace {

constexpr int kSoakSeconds = 60;

TEST(LoadSoak, SixtySecondsAtTwiceCapacityAnswersEveryCallAndRssLevelsOff) {
  ServerProcess server({"--metrics-port=0"});
  ASSERT_TRUE(server.started()) << server.Log();
  const LoadResult capacity =
      RunLoad("--server " + server.grpc_address() + " --concurrency 8 --duration-s 3", 30);
  ASSERT_EQ(capacity.exit_code, 0) << capacity.out;
  const double ok_per_s = capacity.Number("ok_rps");
  ASSERT_GT(ok_per_s, 0) << capacity.out;
  const int rate = static_cast<int>(2 * ok_per_s) + 1;

  std::vector<double> rss_mib;
  std::atomic<bool> done{false};
  std::thread sampler([&] {
    while (!done.load()) {
      rss_mib.push_back(static_cast<double>(server.RssBytes()) / (1 << 20));
      for (int i = 0; i < 20 && !done.load(); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });
  const LoadResult soak = RunLoad("--server " + server.grpc_address() + " --rate " +
                                      std::to_string(rate) + " --duration-s " +
                                      std::to_string(kSoakSeconds),
                                  kSoakSeconds + 60);
  done.store(true);
  sampler.join();
  std::cout << "capacity " << ok_per_s << " OK/s; soak at " << rate << "/s: " << soak.out;
  std::cout << "RSS MiB per second:";
  for (double r : rss_mib) std::cout << " " << static_cast<int>(r);
  std::cout << "\n";

  ASSERT_EQ(soak.exit_code, 0) << soak.out;
  ASSERT_TRUE(soak.parsed) << soak.out;
  EXPECT_EQ(soak.Number("sent"), soak.Number("answered")) << "every call answered";
  const double ok = soak.At("status", "OK"), shed = soak.At("status", "RESOURCE_EXHAUSTED"),
               late = soak.At("status", "DEADLINE_EXCEEDED");
  EXPECT_GT(ok, 0) << soak.out;
  EXPECT_EQ(ok + shed + late, soak.Number("answered")) << "only proper codes: " << soak.out;

  ASSERT_GE(rss_mib.size(), static_cast<size_t>(kSoakSeconds - 5));
  double middle = 0, last = 0;
  for (size_t i = 0; i < rss_mib.size(); ++i) {
    if (i >= 10 && i < 40) middle = std::max(middle, rss_mib[i]);
    if (i + 20 >= rss_mib.size()) last = std::max(last, rss_mib[i]);
  }
  EXPECT_LE(last, middle * 1.05 + 16) << "RSS still growing";
  EXPECT_EQ(server.WaitExit(std::chrono::milliseconds(0)), -1) << "the server died";
  grpc::ClientContext ctx;
  ctx.set_deadline(In(10'000));
  v1::ResolveResponse resp;
  EXPECT_TRUE(server.Stub()->Resolve(&ctx, LoadResolve("h1-1"), &resp).ok());
}

}  // namespace
}  // namespace cdr::server_test
