// cdr-load, the real binary run with --json, against real cdr-server
// processes: closed loop on one server, round-robin scale-out over two (each
// server's own cdr_requests_total shows its share), open loop at a fixed rate.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

#include <gmock/gmock.h>
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include "tests/load/load_runner.h"
#include "tests/server/server_harness.h"

namespace cdr::server_test {
namespace {

// Sum of a server's cdr_requests_total{method="Resolve",...} over codes, from
// its /metrics; -1 when the scrape fails.
double ResolveRequestsTotal(const ServerProcess& server) {
  auto res = server.Http(server.metrics_port())->Get("/metrics");
  if (!res || res->status != 200) return -1;
  double total = 0;
  std::istringstream in(res->body);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("cdr_requests_total{", 0) != 0) continue;
    if (line.find("method=\"Resolve\"") == std::string::npos) continue;
    total += std::atof(line.c_str() + line.rfind(' ') + 1);
  }
  return total;
}

void ExpectAllOk(const LoadResult& r) {
  ASSERT_EQ(r.exit_code, 0) << r.out;
  ASSERT_TRUE(r.parsed) << r.out;
  EXPECT_EQ(r.Number("errors"), 0) << r.out;
  EXPECT_GT(r.Number("answered"), 0) << r.out;
  EXPECT_EQ(r.Number("ok"), r.Number("answered")) << r.out;
  EXPECT_EQ(r.Number("sent"), r.Number("answered")) << r.out;
  const auto& status = r.Object("status");
  EXPECT_EQ(status.fields_size(), 1) << r.out;
  ASSERT_TRUE(status.fields().count("OK")) << r.out;
  EXPECT_EQ(status.fields().at("OK").number_value(), r.Number("answered"));
  // Every paper scenario of the default mix resolves.
  const auto& terms = r.Object("terminations");
  ASSERT_TRUE(terms.fields().count("TERMINATION_RESOLVED")) << r.out;
  EXPECT_EQ(terms.fields().at("TERMINATION_RESOLVED").number_value(), r.Number("ok")) << r.out;
}

TEST(LoadClosedLoop, OneServerForTwoSecondsAnswersEveryCallOk) {
  ServerProcess server;
  ASSERT_TRUE(server.started()) << server.Log();
  const LoadResult r =
      RunLoad("--server " + server.grpc_address() + " --concurrency 4 --duration-s 2");
  ExpectAllOk(r);
  EXPECT_EQ(r.json.fields().at("mode").string_value(), "closed");
  EXPECT_GT(r.Number("throughput_rps"), 0);
  EXPECT_GE(r.Number("elapsed_s"), 1.9);
  EXPECT_LT(r.Number("elapsed_s"), 4.0);
  const auto& lat = r.Object("latency_ms");
  EXPECT_GT(lat.fields().at("p50").number_value(), 0);
  EXPECT_LE(lat.fields().at("p50").number_value(), lat.fields().at("p99").number_value());
  EXPECT_LE(lat.fields().at("p99").number_value(), lat.fields().at("max").number_value());
}

TEST(LoadScaleOut, RoundRobinOverTwoServersGivesEachAtLeastThirtyPercent) {
  ServerProcess a({"--metrics-port=0"});
  ServerProcess b({"--metrics-port=0"});
  ASSERT_TRUE(a.started()) << a.Log();
  ASSERT_TRUE(b.started()) << b.Log();
  const double before_a = ResolveRequestsTotal(a), before_b = ResolveRequestsTotal(b);
  ASSERT_GE(before_a, 0);
  ASSERT_GE(before_b, 0);
  const LoadResult r = RunLoad("--server ipv4:127.0.0.1:" + std::to_string(a.grpc_port()) +
                               ",127.0.0.1:" + std::to_string(b.grpc_port()) +
                               " --concurrency 8 --requests 600 --duration-s 10");
  ExpectAllOk(r);
  EXPECT_EQ(r.Number("answered"), 600) << r.out;
  const double got_a = ResolveRequestsTotal(a) - before_a;
  const double got_b = ResolveRequestsTotal(b) - before_b;
  EXPECT_EQ(got_a + got_b, 600) << "a " << got_a << ", b " << got_b;
  EXPECT_GE(got_a, 0.3 * 600) << "a " << got_a << ", b " << got_b;
  EXPECT_GE(got_b, 0.3 * 600) << "a " << got_a << ", b " << got_b;
}

// The scenario as a Monte Carlo request (~1 ms a call): the open loop's pacing
// is what is tested, with headroom for a busy machine.
std::string MonteCarloCopy(const std::string& name) {
  std::ifstream in(ScenarioPath(name));
  std::stringstream text;
  text << in.rdbuf();
  std::string json = text.str();
  const std::string key = "\"options\": {";
  const std::size_t at = json.find(key);
  if (at != std::string::npos)
    json.insert(at + key.size(), "\"pcMethod\": \"PC_METHOD_MONTE_CARLO\", ");
  const std::string path = ::testing::TempDir() + "/load_mc_" + name + ".json";
  std::ofstream(path) << json;
  return path;
}

TEST(LoadOpenLoop, TwoHundredPerSecondForOneAndAHalfSecondsSendsAboutThreeHundred) {
  ServerProcess server;
  ASSERT_TRUE(server.started()) << server.Log();
  const LoadResult r = RunLoad("--server " + server.grpc_address() +
                               " --rate 200 --duration-s 1.5 --scenario " +
                               MonteCarloCopy("h1-1") + " --scenario " + MonteCarloCopy("v-2"));
  ExpectAllOk(r);
  EXPECT_EQ(r.json.fields().at("mode").string_value(), "open");
  EXPECT_NEAR(r.Number("sent"), 300, 0.15 * 300) << r.out;
  EXPECT_EQ(r.Number("scenarios"), 2);
  EXPECT_LT(r.Number("elapsed_s"), 3.0) << r.out;
}

// --capacity-first: a closed-loop phase (the capacity), then the open loop,
// the goodput as the ratio of their OK/s, and the server's threads and CPU
// read from /proc (--server-pid).
TEST(LoadGoodput, CapacityFirstRunsBothPhasesAndReportsTheGoodputAndTheServersThreads) {
  ServerProcess server;
  ASSERT_TRUE(server.started()) << server.Log();
  const LoadResult r = RunLoad(
      "--server " + server.grpc_address() + " --capacity-first --concurrency 2 " +
      "--capacity-duration-s 1 --rate 50 --duration-s 1 --server-pid " +
      std::to_string(server.pid()) + " --scenario " + MonteCarloCopy("h1-1"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  ASSERT_TRUE(r.parsed) << r.out;
  // The open loop at the top level, as without --capacity-first.
  EXPECT_EQ(r.json.fields().at("mode").string_value(), "open") << r.out;
  EXPECT_EQ(r.Number("sent"), 50) << r.out;
  EXPECT_EQ(r.Number("answered"), 50) << r.out;
  EXPECT_GT(r.Number("ok"), 0) << r.out;
  // The capacity phase: closed loop, 2 callers, every call answered.
  ASSERT_TRUE(r.json.fields().count("capacity")) << r.out;
  const auto& cap = r.Object("capacity").fields();
  EXPECT_EQ(cap.at("mode").string_value(), "closed") << r.out;
  EXPECT_EQ(cap.at("concurrency").number_value(), 2) << r.out;
  EXPECT_GT(cap.at("ok").number_value(), 0) << r.out;
  EXPECT_EQ(cap.at("sent").number_value(), cap.at("answered").number_value()) << r.out;
  EXPECT_EQ(r.Number("capacity_ok_rps"), cap.at("ok_rps").number_value()) << r.out;
  EXPECT_NEAR(r.Number("goodput_ratio"), r.Number("ok_rps") / r.Number("capacity_ok_rps"), 1e-3)
      << r.out;
  // The server's threads (the largest count) and CPU, per phase.
  EXPECT_GT(r.Number("server_threads_max"), 0) << r.out;
  EXPECT_GT(cap.at("server_threads_max").number_value(), 0) << r.out;
  EXPECT_GT(cap.at("server_cpu_s").number_value(), 0) << r.out;
  EXPECT_GT(r.Number("server_cpu_s"), 0) << r.out;
  EXPECT_GE(r.Number("load_cpu_s"), 0) << r.out;
}

TEST(LoadUsage, CapacityFirstWithoutARateExitsTwo) {
  const LoadResult r = RunLoad("--server 127.0.0.1:1 --capacity-first");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(LoadUsage, UnreadableScenarioFileExitsTwoBeforeConnecting) {
  const LoadResult r = RunLoad("--server 127.0.0.1:1 --scenario /nonexistent/x.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
}

}  // namespace
}  // namespace cdr::server_test
