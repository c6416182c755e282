// Shedding under overload: with the one worker held by a long search and no
// queue, every further call — Resolve, Detect, a ResolveStream message, bytes
// that would not even parse — is answered RESOURCE_EXHAUSTED at once, counted
// in cdr_requests_total and cdr_request_duration_seconds, and never reaches
// the worker pool (cdr_pool_jobs_total stays at the one search). Synchronises
// on /metrics; the blocker is cancelled at the end.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <future>

#include "tests/server/server_harness.h"

namespace cdr::server_test {
namespace {

using ::testing::HasSubstr;

TEST(ServerShed, RefusalsUnderOverloadAreResourceExhaustedCountedAndNeverReachThePool) {
  constexpr int kCalls = 150;  // each of Resolve and Detect
  ServerProcess server({"--workers=1", "--queue-capacity=0", "--metrics-port=0"});
  ASSERT_TRUE(server.started()) << server.Log();
  auto stub = server.Stub();
  // The blocker: a search of many seconds, cancelled at the end.
  grpc::ClientContext blocker_ctx;
  blocker_ctx.set_deadline(In(120'000));
  v1::ResolveRequest slow = VeryHardRequest();
  slow.mutable_options()->set_pc_method(v1::PC_METHOD_MONTE_CARLO);  // R is the cost
  slow.mutable_options()->set_samples(20'000);
  auto blocker = std::async(std::launch::async, [&] {
    v1::ResolveResponse out;
    return stub->Resolve(&blocker_ctx, slow, &out);
  });
  ASSERT_TRUE(WaitForMetricAtLeast(server, "cdr_pool_jobs_total", 1)) << server.Log();

  // Every call at once, as asynchronous calls on one connection.
  struct Pending {
    grpc::ClientContext ctx;
    grpc::Status status;
    v1::ResolveResponse resolved;
    v1::DetectResponse detected;
    std::unique_ptr<grpc::ClientAsyncResponseReader<v1::ResolveResponse>> resolve;
    std::unique_ptr<grpc::ClientAsyncResponseReader<v1::DetectResponse>> detect;
  };
  grpc::CompletionQueue cq;
  std::vector<std::unique_ptr<Pending>> calls;
  const v1::ResolveRequest cheap = CheapResolveRequest();
  const v1::DetectRequest detect = LoadDetect("h2-1");
  for (int i = 0; i < 2 * kCalls; ++i) {
    calls.push_back(std::make_unique<Pending>());
    Pending* p = calls.back().get();
    p->ctx.set_deadline(In(60'000));
    if (i % 2 == 0) {
      p->resolve = stub->AsyncResolve(&p->ctx, cheap, &cq);
      p->resolve->Finish(&p->resolved, &p->status, p);
    } else {
      p->detect = stub->AsyncDetect(&p->ctx, detect, &cq);
      p->detect->Finish(&p->detected, &p->status, p);
    }
  }
  for (int i = 0; i < 2 * kCalls; ++i) {
    void* tag = nullptr;
    bool ok = false;
    ASSERT_TRUE(cq.Next(&tag, &ok));
    const grpc::Status& s = static_cast<Pending*>(tag)->status;
    EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
    EXPECT_THAT(s.error_message(), HasSubstr("work queue full"));
  }
  cq.Shutdown();
  // Shed before parsing: bytes that are no request get the same answer.
  const grpc::Status garbage =
      RawCall(server, "/cdr.v1.ConflictResolutionService/Resolve", "\x0a\x64" "abc");
  EXPECT_EQ(garbage.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << garbage.error_message();
  // A stream message too; the stream ends with the refusal.
  grpc::ClientContext stream_ctx;
  stream_ctx.set_deadline(In(60'000));
  auto stream = stub->ResolveStream(&stream_ctx);
  v1::ResolveStreamRequest message;
  *message.mutable_request() = cheap;
  ASSERT_TRUE(stream->Write(message));
  v1::ResolveStreamResponse answer;
  EXPECT_FALSE(stream->Read(&answer));
  EXPECT_EQ(stream->Finish().error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);

  const std::string scrape = server.Scrape();
  EXPECT_EQ(MetricSample(scrape, "cdr_requests_total",
                         {{"method", "Resolve"}, {"code", "RESOURCE_EXHAUSTED"}}),
            kCalls + 1)
      << scrape;
  EXPECT_EQ(MetricSample(scrape, "cdr_requests_total",
                         {{"method", "Detect"}, {"code", "RESOURCE_EXHAUSTED"}}),
            kCalls)
      << scrape;
  EXPECT_EQ(MetricSample(scrape, "cdr_requests_total",
                         {{"method", "ResolveStream"}, {"code", "RESOURCE_EXHAUSTED"}}),
            1)
      << scrape;
  // Their latencies are recorded too (the blocker has not finished).
  EXPECT_EQ(MetricSample(scrape, "cdr_request_duration_seconds_count", {{"method", "Detect"}}),
            kCalls)
      << scrape;
  EXPECT_EQ(MetricSample(scrape, "cdr_request_duration_seconds_count", {{"method", "Resolve"}}),
            kCalls + 1)
      << scrape;
  // None of them reached the worker pool: only the blocker did.
  EXPECT_EQ(MetricSample(scrape, "cdr_pool_jobs_total", {}), 1) << scrape;

  blocker_ctx.TryCancel();
  EXPECT_EQ(blocker.get().error_code(), grpc::StatusCode::CANCELLED);
  // Once the worker is free, calls are served again and counted as jobs.
  v1::ResolveResponse out;
  grpc::ClientContext ctx;
  ctx.set_deadline(In(60'000));
  grpc::Status served = stub->Resolve(&ctx, cheap, &out);
  for (int i = 0; i < 1000 && served.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED; ++i) {
    grpc::ClientContext again;
    again.set_deadline(In(60'000));
    served = stub->Resolve(&again, cheap, &out);  // the cancelled search may still be unwinding
  }
  EXPECT_TRUE(served.ok()) << served.error_message();
  EXPECT_GE(MetricSample(server.Scrape(), "cdr_pool_jobs_total", {}), 2);
}

}  // namespace
}  // namespace cdr::server_test
