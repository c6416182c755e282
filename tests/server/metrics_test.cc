// Scrapes cdr-server's /metrics: Prometheus text format (promtool when
// installed) and counters/histograms that moved by the calls made.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "tests/server/server_harness.h"

namespace cdr::server_test {
namespace {

using Labels = std::map<std::string, std::string>;

// The value of the sample `name{labels}` in a text-format scrape; -1 if absent.
double Sample(const std::string& scrape, const std::string& name, const Labels& labels) {
  std::istringstream in(scrape);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const size_t brace = line.find('{');
    const size_t space = line.rfind(' ');
    const std::string n = line.substr(0, std::min(brace, line.find(' ')));
    if (n != name) continue;
    Labels got;
    if (brace != std::string::npos) {
      const std::string body = line.substr(brace + 1, line.find('}') - brace - 1);
      size_t pos = 0;
      while (pos < body.size()) {
        const size_t eq = body.find('=', pos);
        const size_t end = body.find('"', eq + 2);
        got[body.substr(pos, eq - pos)] = body.substr(eq + 2, end - eq - 2);
        pos = end + 2;  // past '",'
      }
    }
    if (got == labels) return std::stod(line.substr(space + 1));
  }
  return -1;
}

double Count(const std::string& scrape, const std::string& name, const Labels& labels) {
  const double v = Sample(scrape, name, labels);
  return v < 0 ? 0 : v;
}

TEST(ServerMetrics, ScrapeParsesAndCountersMoveByTheCallsMade) {
  ServerProcess server({"--metrics-port=0", "--workers=2"});
  ASSERT_TRUE(server.started()) << server.Log();
  ASSERT_GT(server.metrics_port(), 0);
  auto scrape_http = server.Http(server.metrics_port());
  auto before = scrape_http->Get("/metrics");
  ASSERT_TRUE(before);
  ASSERT_EQ(before->status, 200);

  auto stub = server.Stub();
  constexpr int kDetects = 3, kResolves = 2;
  for (int i = 0; i < kDetects; ++i) {
    grpc::ClientContext ctx;
    ctx.set_deadline(In(10'000));
    v1::DetectResponse resp;
    ASSERT_TRUE(stub->Detect(&ctx, LoadDetect("h1-1"), &resp).ok());
  }
  for (int i = 0; i < kResolves; ++i) {
    grpc::ClientContext ctx;
    ctx.set_deadline(In(10'000));
    v1::ResolveResponse resp;
    ASSERT_TRUE(stub->Resolve(&ctx, LoadResolve("h1-1"), &resp).ok());
  }
  {
    grpc::ClientContext ctx;  // one failure: no encounter
    ctx.set_deadline(In(10'000));
    v1::ResolveResponse resp;
    EXPECT_EQ(stub->Resolve(&ctx, v1::ResolveRequest(), &resp).error_code(),
              grpc::StatusCode::INVALID_ARGUMENT);
  }
  auto after = scrape_http->Get("/metrics");
  ASSERT_TRUE(after);
  ASSERT_EQ(after->status, 200);
  const std::string& a = after->body;
  const std::string& b = before->body;

  auto moved = [&](const std::string& name, const Labels& labels) {
    return Count(a, name, labels) - Count(b, name, labels);
  };
  EXPECT_EQ(moved("cdr_requests_total", {{"method", "Detect"}, {"code", "OK"}}), kDetects);
  EXPECT_EQ(moved("cdr_requests_total", {{"method", "Resolve"}, {"code", "OK"}}), kResolves);
  EXPECT_EQ(moved("cdr_requests_total", {{"method", "Resolve"}, {"code", "INVALID_ARGUMENT"}}), 1);
  EXPECT_EQ(moved("cdr_request_duration_seconds_count", {{"method", "Detect"}}), kDetects);
  EXPECT_EQ(moved("cdr_request_duration_seconds_count", {{"method", "Resolve"}}), kResolves + 1);
  EXPECT_EQ(moved("cdr_request_duration_seconds_bucket", {{"method", "Detect"}, {"le", "+Inf"}}),
            kDetects);
  EXPECT_GT(moved("cdr_request_duration_seconds_sum", {{"method", "Detect"}}), 0);
  // Every request that reached a worker waited in the queue, the invalid one too.
  EXPECT_EQ(moved("cdr_queue_wait_seconds_count", {}), kDetects + kResolves + 1);
  EXPECT_EQ(moved("cdr_search_depth_count", {}), kResolves);
  EXPECT_EQ(moved("cdr_pc_checks_count", {}), kResolves);
  EXPECT_EQ(moved("cdr_resolutions_total", {{"termination", "TERMINATION_RESOLVED"}}), kResolves);
  EXPECT_EQ(moved("cdr_conflicts_detected_total", {}), kDetects + kResolves);  // h1-1 conflicts
  EXPECT_EQ(Sample(a, "cdr_workers", {}), 2);
  EXPECT_EQ(Sample(a, "cdr_queue_depth", {}), 0);
  EXPECT_EQ(Sample(a, "cdr_inflight_requests", {}), 0);
  EXPECT_EQ(Sample(a, "cdr_build_info", {{"version", CDR_VERSION}}), 1);
  for (const char* name : {"cdr_requests_total", "cdr_request_duration_seconds",
                           "cdr_queue_wait_seconds", "cdr_search_depth", "cdr_pc_checks",
                           "cdr_resolutions_total", "cdr_conflicts_detected_total",
                           "cdr_queue_depth", "cdr_inflight_requests", "cdr_workers",
                           "cdr_build_info"})
    EXPECT_NE(a.find(std::string("# TYPE ") + name + " "), std::string::npos) << name;

  // promtool (Debian's prometheus package) checks the text format, when installed.
  const std::string promtool = CDR_PROMTOOL;
  if (!promtool.empty()) {
    char tmpl[] = "/tmp/cdr_metrics_XXXXXX";
    const int fd = ::mkstemp(tmpl);
    ASSERT_GE(fd, 0);
    ::close(fd);
    { std::ofstream(tmpl) << a; }
    const std::string cmd = "'" + promtool + "' check metrics < " + tmpl + " > " + tmpl +
                            ".out 2>&1";
    const int rc = std::system(cmd.c_str());
    const std::string out = ReadFile(std::string(tmpl) + ".out");
    std::remove(tmpl);
    std::remove((std::string(tmpl) + ".out").c_str());
    // promtool exits 1 with "error while linting" for a parse error and 3
    // for lint findings; prometheus-cpp's own exposer_* families may have
    // some, ours must have none.
    EXPECT_TRUE(WIFEXITED(rc)) << out;
    std::istringstream lines(out);
    for (std::string line; std::getline(lines, line);)
      EXPECT_EQ(line.find("cdr_"), std::string::npos) << "promtool: " << line;
    EXPECT_EQ(out.find("error while linting"), std::string::npos) << out;
  }
  server.Signal(SIGTERM);
  EXPECT_EQ(server.WaitExit(std::chrono::seconds(15)), 0) << server.Log();
}

}  // namespace
}  // namespace cdr::server_test
