// cdr-server's REST/JSON gateway over real HTTP (libcurl).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <future>

#include "api/engine.h"
#include "server/options.h"
#include "tests/server/server_harness.h"
#include "tests/testing/sanitizers.h"

namespace cdr::server_test {
namespace {

using ::testing::HasSubstr;

ResolverOptions ServerBase() { return server::BaseResolverOptions(server::LimitOptions{}); }

TEST(ServerRest, DetectAndResolveEqualInProcessEngineForEveryPaperScenario) {
  ServerProcess server;
  ASSERT_TRUE(server.started()) << server.Log();
  auto http = server.Http();
  for (const std::string& name : PaperScenarios()) {
    SCOPED_TRACE(name);
    const std::string body = ReadFile(ScenarioPath(name));
    auto res = http->Post("/v1/resolve", body, "application/json");
    ASSERT_TRUE(res) << http->error();
    ASSERT_EQ(res->status, 200) << res->body;
    EXPECT_EQ(res->get_header_value("Content-Type"), "application/json");
    v1::ResolveResponse got;
    ASSERT_TRUE(api::JsonToMessage(res->body, &got).ok()) << res->body;
    const auto want = api::ResolveRequestProto(LoadResolve(name), ServerBase());
    ASSERT_TRUE(want.ok());
    std::string diff;
    EXPECT_TRUE(SameMessage(WithoutTiming(got), WithoutTiming(*want), &diff)) << diff;
    EXPECT_THAT(res->body, HasSubstr(want->maneuver().instruction()));  // the words, in JSON
    EXPECT_FALSE(want->maneuver().instruction().empty());

    // The same scenario in the geodetic form answers with the same plan.
    auto geo = http->Post("/v1/resolve",
                          ReadFile(SourceDir() +
                                   "/clients/scenarios/paper-geodetic/" + name + ".json"),
                          "application/json");
    ASSERT_TRUE(geo) << http->error();
    ASSERT_EQ(geo->status, 200) << geo->body;
    v1::ResolveResponse got_geo;
    ASSERT_TRUE(api::JsonToMessage(geo->body, &got_geo).ok()) << geo->body;
    EXPECT_EQ(got_geo.maneuver().instruction(), got.maneuver().instruction());
    EXPECT_EQ(got_geo.maneuver().cost(), got.maneuver().cost());
    EXPECT_TRUE(got_geo.maneuver().track(0).has_position_geodetic());

    res = http->Post("/v1/detect", body, "application/json");
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    v1::DetectResponse got_detect;
    ASSERT_TRUE(api::JsonToMessage(res->body, &got_detect).ok()) << res->body;
    const auto want_detect = api::DetectRequestProto(LoadDetect(name), ServerBase());
    ASSERT_TRUE(want_detect.ok());
    diff.clear();
    EXPECT_TRUE(SameMessage(WithoutTiming(got_detect), WithoutTiming(*want_detect), &diff))
        << diff;
  }
}

TEST(ServerRest, ProbesAndErrors) {
  ServerProcess server;
  ASSERT_TRUE(server.started()) << server.Log();
  auto http = server.Http();
  auto res = http->Get("/healthz");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  res = http->Get("/readyz");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);

  res = http->Get("/v1/resolve");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 405);
  EXPECT_EQ(res->get_header_value("Allow"), "POST");
  res = http->Post("/healthz", "", "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 405);
  res = http->Delete("/v1/detect");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 405);

  res = http->Get("/v2/nothing");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 404);
  res = http->Post("/v1/nothing", "{}", "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 404);

  // Bad JSON: 400 with the protobuf parser's message.
  const std::string bad = "{\"encounter\": {\"horizonSteps\": }";
  v1::ResolveRequest scratch;
  const absl::Status parser = api::JsonToMessage(bad, &scratch);
  ASSERT_FALSE(parser.ok());
  res = http->Post("/v1/resolve", bad, "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 400);
  EXPECT_THAT(res->body, HasSubstr("INVALID_ARGUMENT"));
  EXPECT_THAT(res->body, HasSubstr("request JSON: "));
  const std::string first_line(parser.message().substr(0, parser.message().find('\n')));
  EXPECT_THAT(res->body, HasSubstr(first_line));

  res = http->Post("/v1/resolve", "{\"bogusField\": 1}", "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 400);
  EXPECT_THAT(res->body, HasSubstr("bogusField"));

  res = http->Post("/v1/resolve", "{}", "application/json");  // valid JSON, no encounter
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 400);
  EXPECT_THAT(res->body, HasSubstr("encounter: required"));

  res = http->Post("/v1/resolve?timeout=soon", "{}", "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 400);
  EXPECT_THAT(res->body, HasSubstr("timeout"));
}

// The timeout stops the search (LIMIT_REACHED by the deadline, with the
// least-risk plan, in time); a timeout too short for any answer is a 504.
TEST(ServerRest, TimeoutParameterAndHeaderBecomeTheDeadline) {
  // The search fills 256 MiB after ~3 s (idle): twice that cap keeps it
  // going past the 2 s deadline (ServerDeadline.ADeadlineWithTimeLeft...).
  ServerProcess server({"--workers=1", "--search-memory-mb=512", "--request-memory-mb=600"});
  ASSERT_TRUE(server.started()) << server.Log();
  auto http = server.Http();
  // Monte Carlo at R = 20000 (a quarter under ASan): prepared in well under
  // the deadline, each PC check slow enough that the search outlasts it.
  v1::ResolveRequest request = VeryHardRequest();
  request.mutable_options()->set_pc_method(v1::PC_METHOD_MONTE_CARLO);
  request.mutable_options()->set_samples(::cdr::testing::kAddressSanitizer ? 5'000 : 20'000);
  const std::string hard = api::MessageToJson(request, false);
  auto res = http->Post("/v1/resolve?timeout=2s", hard, "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200) << res->body;
  EXPECT_THAT(res->body, HasSubstr("TERMINATION_LIMIT_REACHED"));
  EXPECT_THAT(res->body, HasSubstr("STOP_REASON_DEADLINE"));
  res = http->Post("/v1/resolve", {{"Timeout", "0.001"}}, hard, "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 504) << res->body;
  EXPECT_THAT(res->body, HasSubstr("DEADLINE_EXCEEDED"));
  // The worker is free at once: a cheap call is answered promptly.
  const auto t0 = std::chrono::steady_clock::now();
  res = http->Post("/v1/detect?timeout=5", ReadFile(ScenarioPath("h1-1")), "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200) << res->body;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(1500));
}

TEST(ServerRest, FullQueueIs503WithRetryAfter) {
  ServerProcess server({"--workers=1", "--queue-capacity=0", "--metrics-port=0"});
  ASSERT_TRUE(server.started()) << server.Log();
  // Occupy the only worker with a hard gRPC call.
  auto stub = server.Stub();
  auto busy = std::async(std::launch::async, [&] {
    grpc::ClientContext ctx;
    ctx.set_deadline(In(30'000));
    v1::ResolveResponse resp;
    return stub->Resolve(&ctx, HardRequest(), &resp).error_code();
  });
  ASSERT_TRUE(WaitForMetricAtLeast(server, "cdr_inflight_requests", 1)) << server.Log();
  auto http = server.Http();
  auto res = http->Post("/v1/detect", ReadFile(ScenarioPath("h1-1")), "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 503) << res->body;
  EXPECT_EQ(res->get_header_value("Retry-After"), "1");
  EXPECT_THAT(res->body, HasSubstr("RESOURCE_EXHAUSTED"));
  EXPECT_EQ(busy.get(), grpc::StatusCode::OK);
}

}  // namespace
}  // namespace cdr::server_test
