// cdr-server under overload, deadlines, cancellation and SIGTERM.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <future>

#include "api/engine.h"
#include "server/options.h"
#include "proto/health.grpc.pb.h"
#include "tests/server/server_harness.h"

namespace cdr::server_test {
namespace {

using ::testing::HasSubstr;

ResolverOptions ServerBase() { return server::BaseResolverOptions(server::LimitOptions{}); }

struct CallResult {
  grpc::Status status;
  v1::ResolveResponse response;
  std::chrono::milliseconds took{0};
};

CallResult Call(v1::ConflictResolutionService::Stub* stub, const v1::ResolveRequest& r,
                int deadline_ms) {
  CallResult out;
  grpc::ClientContext ctx;
  ctx.set_deadline(In(deadline_ms));
  const auto t0 = std::chrono::steady_clock::now();
  out.status = stub->Resolve(&ctx, r, &out.response);
  out.took = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0);
  return out;
}

// A cheap call, answered promptly only when a worker is free.
CallResult CheapCall(v1::ConflictResolutionService::Stub* stub) {
  return Call(stub, CheapResolveRequest(), 10'000);
}

TEST(ServerOverload, OneWorkerQueueOneTwentyConcurrentHardRequests) {
  ServerProcess server({"--workers=1", "--queue-capacity=1"});
  ASSERT_TRUE(server.started()) << server.Log();
  const v1::ResolveRequest hard = HardRequest();
  auto stub = server.Stub();
  std::vector<std::future<CallResult>> calls;
  for (int i = 0; i < 20; ++i)
    calls.push_back(std::async(std::launch::async, [&] { return Call(stub.get(), hard, 30'000); }));
  const auto want = api::ResolveRequestProto(hard, ServerBase());  // meanwhile, in-process
  ASSERT_TRUE(want.ok());
  int ok = 0, exhausted = 0;
  for (auto& f : calls) {
    ASSERT_EQ(f.wait_for(std::chrono::seconds(40)), std::future_status::ready) << "a call hangs";
    const CallResult r = f.get();
    if (r.status.ok()) {
      ++ok;
      std::string diff;
      EXPECT_TRUE(SameMessage(WithoutTiming(r.response), WithoutTiming(*want), &diff)) << diff;
    } else {
      EXPECT_EQ(r.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED)
          << r.status.error_message();
      ++exhausted;
    }
  }
  EXPECT_GE(ok, 1);
  EXPECT_GE(exhausted, 1);
  EXPECT_EQ(ok + exhausted, 20);
  const CallResult after = CheapCall(stub.get());
  EXPECT_TRUE(after.status.ok()) << after.status.error_message();
}

TEST(ServerDeadline, OneMillisecondDeadlineIsDeadlineExceededAndFreesTheWorker) {
  ServerProcess server({"--workers=1", "--queue-capacity=4"});
  ASSERT_TRUE(server.started()) << server.Log();
  auto stub = server.Stub();
  const CallResult r = Call(stub.get(), VeryHardRequest(), 1);
  EXPECT_EQ(r.status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  const CallResult next = CheapCall(stub.get());
  EXPECT_TRUE(next.status.ok()) << next.status.error_message();
  EXPECT_LT(next.took, std::chrono::milliseconds(1000));
}

TEST(ServerDeadline, DeadlineStopsARunningSearchWhichAnswersItsBestCandidate) {
  ServerProcess server({"--workers=1", "--queue-capacity=4"});
  ASSERT_TRUE(server.started()) << server.Log();
  auto stub = server.Stub();
  // The engine stops a margin (12 ms) before the 120 ms deadline and answers.
  const CallResult r = Call(stub.get(), VeryHardRequest(), 120);
  if (r.status.ok()) {
    EXPECT_EQ(r.response.termination(), v1::TERMINATION_LIMIT_REACHED);
    EXPECT_EQ(r.response.diagnostics().stop_reason(), v1::STOP_REASON_DEADLINE);
    EXPECT_FALSE(r.response.safe());
  } else {  // a loaded machine may not answer within the margin
    EXPECT_EQ(r.status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  }
  const CallResult next = CheapCall(stub.get());
  EXPECT_TRUE(next.status.ok()) << next.status.error_message();
  EXPECT_LT(next.took, std::chrono::milliseconds(1000));
}

TEST(ServerCancel, ClientCancelStopsTheSearch) {
  ServerProcess server({"--workers=1", "--queue-capacity=4", "--metrics-port=0"});
  ASSERT_TRUE(server.started()) << server.Log();
  auto stub = server.Stub();
  grpc::ClientContext ctx;
  ctx.set_deadline(In(30'000));
  auto call = std::async(std::launch::async, [&] {
    v1::ResolveResponse resp;
    return stub->Resolve(&ctx, VeryHardRequest(), &resp);
  });
  // Cancel once the server runs the call (observed on /metrics).
  ASSERT_TRUE(WaitForMetricAtLeast(server, "cdr_inflight_requests", 1)) << server.Log();
  ctx.TryCancel();
  EXPECT_EQ(call.get().error_code(), grpc::StatusCode::CANCELLED);
  const CallResult next = CheapCall(stub.get());
  EXPECT_TRUE(next.status.ok()) << next.status.error_message();
  EXPECT_LT(next.took, std::chrono::milliseconds(1000));
  for (int i = 0; i < 100 && server.Log().find("code=CANCELLED") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_THAT(server.Log(), HasSubstr("code=CANCELLED"));
}

TEST(ServerShutdown, SigtermFinishesInFlightRefusesNewCallsAndExitsZero) {
  ServerProcess server(
      {"--workers=2", "--queue-capacity=4", "--grace-period-s=20", "--metrics-port=0"});
  ASSERT_TRUE(server.started()) << server.Log();
  auto stub = server.Stub();
  const v1::ResolveRequest hard = HardRequest();
  std::vector<std::future<CallResult>> inflight;
  for (int i = 0; i < 2; ++i)
    inflight.push_back(
        std::async(std::launch::async, [&] { return Call(stub.get(), hard, 30'000); }));
  ASSERT_TRUE(WaitForMetricAtLeast(server, "cdr_inflight_requests", 2)) << server.Log();
  server.Signal(SIGTERM);
  // Readiness goes false, then new calls are refused.
  auto http = server.Http();
  int ready_status = 0;
  for (int i = 0; i < 200; ++i) {
    auto res = http->Get("/readyz");
    ready_status = res ? res->status : -1;
    if (ready_status == 503) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(ready_status, 503);
  auto health = grpc::health::v1::Health::NewStub(server.Channel());
  {
    grpc::ClientContext ctx;
    ctx.set_deadline(In(2'000));
    grpc::health::v1::HealthCheckRequest req;
    grpc::health::v1::HealthCheckResponse resp;
    const grpc::Status s = health->Check(&ctx, req, &resp);
    ASSERT_TRUE(s.ok()) << s.error_message();  // still listening while draining
    EXPECT_EQ(resp.status(), grpc::health::v1::HealthCheckResponse::NOT_SERVING);
  }
  const CallResult refused = CheapCall(stub.get());
  EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::UNAVAILABLE)
      << refused.status.error_message();

  const auto want = api::ResolveRequestProto(hard, ServerBase());
  ASSERT_TRUE(want.ok());
  for (auto& f : inflight) {
    ASSERT_EQ(f.wait_for(std::chrono::seconds(30)), std::future_status::ready);
    const CallResult r = f.get();
    ASSERT_TRUE(r.status.ok()) << r.status.error_message();
    std::string diff;
    EXPECT_TRUE(SameMessage(WithoutTiming(r.response), WithoutTiming(*want), &diff)) << diff;
  }
  EXPECT_EQ(server.WaitExit(std::chrono::seconds(20)), 0) << server.Log();
  EXPECT_THAT(server.Log(), HasSubstr("received SIGTERM"));
}

}  // namespace
}  // namespace cdr::server_test
