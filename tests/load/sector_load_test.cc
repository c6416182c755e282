// cdr-load --sector, the real binary run with --json against a real
// cdr-server: ResolveSector (and DetectSector with --sector-rpc detect) on
// the bundled 10-aircraft sector, closed and open loop, bounded by a request
// count and a generous deadline; the server's own request counter shows the
// RPC that arrived. No rate asserts: a sector call takes tens of ms.
#include <cstdlib>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/load/load_runner.h"
#include "tests/server/server_harness.h"

namespace cdr::server_test {
namespace {

std::string Sector10() { return SourceDir() + "/clients/scenarios/sector/sector-10.json"; }

// Sum over codes of the server's cdr_requests_total{method="<method>",...}; -1
// when the scrape fails.
double RequestsTotal(const ServerProcess& server, const std::string& method) {
  const std::string scrape = server.Scrape();
  if (scrape.empty()) return -1;
  double total = 0;
  std::istringstream in(scrape);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("cdr_requests_total{", 0) != 0) continue;
    if (line.find("method=\"" + method + "\"") == std::string::npos) continue;
    total += std::atof(line.c_str() + line.rfind(' ') + 1);
  }
  return total;
}

void ExpectEveryCallOk(const LoadResult& r, double calls) {
  ASSERT_EQ(r.exit_code, 0) << r.out;
  ASSERT_TRUE(r.parsed) << r.out;
  EXPECT_EQ(r.Number("sent"), calls) << r.out;
  EXPECT_EQ(r.Number("answered"), calls) << r.out;
  EXPECT_EQ(r.Number("ok"), calls) << r.out;
  EXPECT_EQ(r.At("status", "OK"), calls) << r.out;
}

TEST(LoadSector, ResolveSectorClosedLoopAnswersEveryCallAndCountsOutcomes) {
  ServerProcess server({"--metrics-port=0"});
  ASSERT_TRUE(server.started()) << server.Log();
  const LoadResult r = RunLoad("--server " + server.grpc_address() + " --sector " + Sector10() +
                                   " --concurrency 2 --requests 6 --deadline-s 60",
                               120);
  ExpectEveryCallOk(r, 6);
  EXPECT_EQ(r.json.fields().at("rpc").string_value(), "ResolveSector") << r.out;
  EXPECT_EQ(r.json.fields().at("mode").string_value(), "closed") << r.out;
  // Same request, same answer: the bundled sector settles every time.
  EXPECT_EQ(r.At("outcomes", "SETTLED"), 6) << r.out;
  EXPECT_FALSE(r.json.fields().count("terminations")) << r.out;
  EXPECT_EQ(RequestsTotal(server, "ResolveSector"), 6) << server.Scrape();
  EXPECT_EQ(RequestsTotal(server, "Resolve"), 0);
}

TEST(LoadSector, DetectSectorOpenLoopSendsItsScheduleAndSeesTheConflicts) {
  ServerProcess server({"--metrics-port=0"});
  ASSERT_TRUE(server.started()) << server.Log();
  const LoadResult r =
      RunLoad("--server " + server.grpc_address() + " --sector " + Sector10() +
                  " --sector-rpc detect --rate 4 --requests 4 --deadline-s 60",
              120);
  ExpectEveryCallOk(r, 4);
  EXPECT_EQ(r.json.fields().at("rpc").string_value(), "DetectSector") << r.out;
  EXPECT_EQ(r.json.fields().at("mode").string_value(), "open") << r.out;
  EXPECT_EQ(r.At("outcomes", "CONFLICT"), 4) << r.out;  // the file seeds two pairs
  EXPECT_EQ(RequestsTotal(server, "DetectSector"), 4) << server.Scrape();
}

TEST(LoadSector, SectorWithScenariosOrABadSectorFileExitsTwo) {
  const LoadResult both = RunLoad("--server 127.0.0.1:1 --sector " + Sector10() +
                                  " --scenario " + ScenarioPath("h1-1"));
  EXPECT_EQ(both.exit_code, 2);
  // A single-ownship request file is not a sector request (unknown field "encounter").
  const LoadResult wrong = RunLoad("--server 127.0.0.1:1 --sector " + ScenarioPath("h1-1"));
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_TRUE(wrong.out.empty()) << wrong.out;
  const LoadResult rpc = RunLoad("--server 127.0.0.1:1 --sector-rpc detect");
  EXPECT_EQ(rpc.exit_code, 2);
}

}  // namespace
}  // namespace cdr::server_test
