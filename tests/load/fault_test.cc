// cdr-server under faults, driven by the real cdr-load: a burst of ten times
// the pool's capacity for 10 s (accepted calls' latency and the server's RSS
// stay bounded, nothing crashes), and a server SIGKILLed and restarted on the
// same port while cdr-load runs with a gRPC retry policy (calls recover, none
// hang). cdr-load over mutual TLS is here too.
#include <signal.h>

#include <atomic>
#include <fstream>
#include <future>
#include <iostream>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "api/json.h"
#include "tests/load/load_runner.h"
#include "tests/server/server_harness.h"
#include "tests/server/test_pki.h"

namespace cdr::server_test {
namespace {

using ::testing::HasSubstr;

// VmRSS of `pid` in MiB from /proc/PID/status; -1 when unreadable.
double RssMib(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
  return -1;
}

// Samples a process's RSS every 50 ms on a thread until destroyed; keeps the peak.
class RssSampler {
 public:
  explicit RssSampler(pid_t pid)
      : thread_([this, pid] {
          while (!stop_.load()) {
            const double r = RssMib(pid);
            if (r > peak_.load()) peak_.store(r);
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
          }
        }) {}
  ~RssSampler() {
    stop_.store(true);
    thread_.join();
  }
  double peak_mib() const { return peak_.load(); }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<double> peak_{-1};
  std::thread thread_;
};

// A scenario file with a heavier request (h1-2 at R = 5000 samples, ~10 ms of
// work), so that the workers, not the client, are the bottleneck and the
// queue stays full for the whole burst.
std::string HeavyScenarioFile(const std::string& dir) {
  v1::ResolveRequest r = LoadResolve("h1-2");
  r.mutable_options()->set_samples(5'000);
  const std::string path = dir + "/heavy.json";
  std::ofstream(path) << api::MessageToJson(r, false);
  return path;
}

int CountLines(const std::string& text, const std::string& needle) {
  int n = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// Stated limits (docs/operations.md#limits).
constexpr double kRssLimitMib = 512;
constexpr int kBurstDeadlineMs = 3000;

TEST(LoadOverload, BurstOfTenTimesThePoolCapacityForTenSecondsStaysBounded) {
  constexpr int kWorkers = 2, kQueue = 8, kCallers = 10 * (kWorkers + kQueue);
  ServerProcess server({"--workers=" + std::to_string(kWorkers),
                        "--queue-capacity=" + std::to_string(kQueue)});
  ASSERT_TRUE(server.started()) << server.Log();
  char tmpl[] = "/tmp/cdr_burst_XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const std::string scenario = HeavyScenarioFile(tmpl);
  const double rss_before = RssMib(server.pid());
  LoadResult r;
  double peak = -1;
  {
    RssSampler rss(server.pid());
    r = RunLoad("--server " + server.grpc_address() + " --concurrency " +
                    std::to_string(kCallers) + " --duration-s 10 --deadline-s " +
                    std::to_string(kBurstDeadlineMs / 1000.0) + " --scenario " + scenario,
                40);
    peak = rss.peak_mib();
  }
  std::system(("rm -rf " + std::string(tmpl)).c_str());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  ASSERT_TRUE(r.parsed) << r.out;
  std::cout << "burst: " << r.out << "server RSS MiB before " << rss_before << ", peak " << peak
            << "\n";
  // Zero crashes; every call answered, each with OK or RESOURCE_EXHAUSTED (a
  // full queue), none ran into its deadline (no call waited unboundedly).
  EXPECT_EQ(server.WaitExit(std::chrono::milliseconds(0)), -1) << "the server died";
  EXPECT_EQ(r.Number("sent"), r.Number("answered")) << r.out;
  const double ok = r.At("status", "OK"), shed = r.At("status", "RESOURCE_EXHAUSTED");
  EXPECT_GT(ok, 0) << r.out;
  EXPECT_GT(shed, 0) << r.out;
  EXPECT_EQ(ok + shed, r.Number("answered")) << r.out;
  // Accepted calls wait behind at most the queue: well within the deadline.
  const auto& ok_latency = r.Object("ok_latency_ms");
  EXPECT_LT(ok_latency.fields().at("max").number_value(), kBurstDeadlineMs) << r.out;
  EXPECT_GT(peak, 0);
  EXPECT_LT(peak, kRssLimitMib) << "peak RSS " << peak << " MiB";
  // Still serving normally afterwards.
  grpc::ClientContext ctx;
  ctx.set_deadline(In(10'000));
  v1::ResolveResponse resp;
  EXPECT_TRUE(server.Stub()->Resolve(&ctx, LoadResolve("h1-1"), &resp).ok());
}

constexpr char kRetryUnavailable[] =
    R"({"methodConfig":[{"name":[{"service":"cdr.v1.ConflictResolutionService"}],)"
    R"("retryPolicy":{"maxAttempts":5,"initialBackoff":"0.2s","maxBackoff":"1s",)"
    R"("backoffMultiplier":2,"retryableStatusCodes":["UNAVAILABLE"]}}]})";

TEST(LoadRestart, ServerKilledAndRestartedUnderLoadRecoversWithARetryPolicy) {
  constexpr int kDeadlineMs = 3000;
  auto first = std::make_unique<ServerProcess>();
  ASSERT_TRUE(first->started()) << first->Log();
  const int port = first->grpc_port();
  const std::string address = first->grpc_address();
  auto load = std::async(std::launch::async, [&] {
    return RunLoad("--server " + address + " --concurrency 4 --duration-s 6 --deadline-s " +
                       std::to_string(kDeadlineMs / 1000.0) + " --service-config '" + kRetryUnavailable +
                       "'",
                   30);
  });
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const int before_kill = CountLines(first->Log(), "code=OK");
  first->Signal(SIGKILL);
  first->WaitExit(std::chrono::seconds(5));
  first.reset();
  const auto t_restart = std::chrono::steady_clock::now();
  ServerProcess second({"--grpc-port=" + std::to_string(port)});
  ASSERT_TRUE(second.started()) << second.Log();
  const double restart_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_restart).count();
  ASSERT_EQ(load.wait_for(std::chrono::seconds(20)), std::future_status::ready) << "cdr-load hangs";
  const LoadResult r = load.get();
  ASSERT_EQ(r.exit_code, 0) << r.out;
  ASSERT_TRUE(r.parsed) << r.out;
  const int after_restart = CountLines(second.Log(), "code=OK");
  std::cout << "restart: " << r.out << "OK before the kill " << before_kill
            << ", OK by the restarted server " << after_restart << ", restart took " << restart_ms
            << " ms\n";
  EXPECT_GT(before_kill, 0);
  // Calls recover: the restarted server answers many of them.
  EXPECT_GT(after_restart, 100) << r.out;
  // None hang: every call answered, none later than its deadline (+ slack).
  EXPECT_EQ(r.Number("sent"), r.Number("answered")) << r.out;
  EXPECT_LT(r.Object("latency_ms").fields().at("max").number_value(), kDeadlineMs + 500) << r.out;
  // The retry policy absorbs the outage: failures are at most a handful.
  EXPECT_LE(r.Number("errors"), 0.02 * r.Number("answered")) << r.out;
}

TEST(LoadTls, MutualTlsRunAnswersEveryCall) {
  TestPki pki;
  ASSERT_TRUE(pki.ok()) << pki.log();
  ServerProcess server({"--tls-cert=" + pki.Cert("server"), "--tls-key=" + pki.Key("server"),
                        "--tls-client-ca=" + pki.Cert("ca")});
  ASSERT_TRUE(server.started()) << server.Log();
  const std::string tls = " --tls-ca " + pki.Cert("ca");
  const LoadResult r = RunLoad("--server " + server.grpc_address() +
                               " --concurrency 2 --requests 60" + tls + " --tls-cert " +
                               pki.Cert("client") + " --tls-key " + pki.Key("client"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  ASSERT_TRUE(r.parsed) << r.out;
  EXPECT_EQ(r.At("status", "OK"), 60) << r.out;
  // Without a client certificate cdr-load cannot connect (exit 1).
  const LoadResult refused =
      RunLoad("--server " + server.grpc_address() + " --requests 1 --connect-timeout-s 2" + tls);
  EXPECT_EQ(refused.exit_code, 1) << refused.out;
}

}  // namespace
}  // namespace cdr::server_test
