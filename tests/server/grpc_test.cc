// cdr-server over gRPC: answers equal to the in-process engine, streaming,
// health, reflection, caps.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "api/engine.h"
#include "server/options.h"
#include "proto/health.grpc.pb.h"
#include "proto/reflection.grpc.pb.h"
#include "tests/server/server_harness.h"

#include <google/protobuf/descriptor.pb.h>

namespace cdr::server_test {
namespace {

using ::testing::HasSubstr;

ResolverOptions ServerBase() { return server::BaseResolverOptions(server::LimitOptions{}); }

TEST(ServerGrpc, DetectAndResolveEqualInProcessEngineForEveryPaperScenario) {
  ServerProcess server;
  ASSERT_TRUE(server.started()) << server.Log();
  auto stub = server.Stub();
  for (const std::string& name : PaperScenarios()) {
    SCOPED_TRACE(name);
    const v1::ResolveRequest resolve = LoadResolve(name);
    const auto want = api::ResolveRequestProto(resolve, ServerBase());
    ASSERT_TRUE(want.ok()) << want.status();
    grpc::ClientContext ctx;
    ctx.set_deadline(In(30'000));
    v1::ResolveResponse got;
    const grpc::Status s = stub->Resolve(&ctx, resolve, &got);
    ASSERT_TRUE(s.ok()) << s.error_message();
    std::string diff;
    EXPECT_TRUE(SameMessage(WithoutTiming(got), WithoutTiming(*want), &diff)) << diff;

    const v1::DetectRequest detect = LoadDetect(name);
    const auto want_detect = api::DetectRequestProto(detect, ServerBase());
    ASSERT_TRUE(want_detect.ok()) << want_detect.status();
    grpc::ClientContext dctx;
    dctx.set_deadline(In(30'000));
    v1::DetectResponse got_detect;
    const grpc::Status ds = stub->Detect(&dctx, detect, &got_detect);
    ASSERT_TRUE(ds.ok()) << ds.error_message();
    diff.clear();
    EXPECT_TRUE(SameMessage(WithoutTiming(got_detect), WithoutTiming(*want_detect), &diff))
        << diff;
  }
}

TEST(ServerGrpc, ResolveStreamAnswersTwentyMessagesInOrder) {
  ServerProcess server;
  ASSERT_TRUE(server.started()) << server.Log();
  auto stub = server.Stub();
  grpc::ClientContext ctx;
  ctx.set_deadline(In(30'000));
  auto stream = stub->ResolveStream(&ctx);
  v1::ResolveRequest base = LoadResolve("h1-1");
  // Monte Carlo: twenty EXACT resolves outlast the deadline under ASan; the
  // test is about the stream's order.
  base.mutable_options()->set_pc_method(v1::PC_METHOD_MONTE_CARLO);
  base.mutable_options()->set_samples(200);
  std::vector<v1::ResolveRequest> sent;
  for (int i = 0; i < 20; ++i) {
    v1::ResolveStreamRequest message;
    v1::ResolveRequest& r = *message.mutable_request();
    r = base;
    r.mutable_options()->set_seed(100 + i);  // tags the answer (diagnostics.seed)
    r.mutable_encounter()->mutable_ownship()->mutable_state()->mutable_mean()->set_x_m(10.0 * i);
    ASSERT_TRUE(stream->Write(message));
    sent.push_back(r);
  }
  stream->WritesDone();
  std::vector<v1::ResolveResponse> got;
  v1::ResolveStreamResponse message;
  while (stream->Read(&message)) got.push_back(message.response());
  const grpc::Status s = stream->Finish();
  ASSERT_TRUE(s.ok()) << s.error_message();
  ASSERT_EQ(got.size(), 20u);
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(got[i].diagnostics().seed(), static_cast<uint64_t>(100 + i)) << i;
    const auto want = api::ResolveRequestProto(sent[i], ServerBase());
    ASSERT_TRUE(want.ok());
    std::string diff;
    EXPECT_TRUE(SameMessage(WithoutTiming(got[i]), WithoutTiming(*want), &diff)) << i << diff;
  }
}

TEST(ServerGrpc, HealthIsServing) {
  ServerProcess server;
  ASSERT_TRUE(server.started()) << server.Log();
  auto health = grpc::health::v1::Health::NewStub(server.Channel());
  for (const char* service : {"", "cdr.v1.ConflictResolutionService"}) {
    grpc::ClientContext ctx;
    ctx.set_deadline(In(5'000));
    grpc::health::v1::HealthCheckRequest req;
    req.set_service(service);
    grpc::health::v1::HealthCheckResponse resp;
    const grpc::Status s = health->Check(&ctx, req, &resp);
    ASSERT_TRUE(s.ok()) << service << ": " << s.error_message();
    EXPECT_EQ(resp.status(), grpc::health::v1::HealthCheckResponse::SERVING) << service;
  }
  grpc::ClientContext ctx;
  ctx.set_deadline(In(5'000));
  grpc::health::v1::HealthCheckRequest req;
  req.set_service("no.such.Service");
  grpc::health::v1::HealthCheckResponse resp;
  EXPECT_EQ(health->Check(&ctx, req, &resp).error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST(ServerGrpc, HealthWatchStreamsTheStatusAndItsChangeOnSigterm) {
  ServerProcess server({"--grace-period-s=5"});
  ASSERT_TRUE(server.started()) << server.Log();
  auto health = grpc::health::v1::Health::NewStub(server.Channel());
  grpc::ClientContext ctx;
  ctx.set_deadline(In(20'000));
  grpc::health::v1::HealthCheckRequest req;
  auto watch = health->Watch(&ctx, req);
  grpc::health::v1::HealthCheckResponse resp;
  ASSERT_TRUE(watch->Read(&resp));
  EXPECT_EQ(resp.status(), grpc::health::v1::HealthCheckResponse::SERVING);
  server.Signal(SIGTERM);
  ASSERT_TRUE(watch->Read(&resp));
  EXPECT_EQ(resp.status(), grpc::health::v1::HealthCheckResponse::NOT_SERVING);
  EXPECT_EQ(server.WaitExit(std::chrono::seconds(20)), 0) << server.Log();
}

TEST(ServerGrpc, ReflectionListsServiceAndResolvesItsMethods) {
  ServerProcess server;
  ASSERT_TRUE(server.started()) << server.Log();
  namespace refl = grpc::reflection::v1alpha;
  auto stub = refl::ServerReflection::NewStub(server.Channel());
  grpc::ClientContext ctx;
  ctx.set_deadline(In(10'000));
  auto stream = stub->ServerReflectionInfo(&ctx);

  refl::ServerReflectionRequest list;
  list.set_list_services("");
  ASSERT_TRUE(stream->Write(list));
  refl::ServerReflectionResponse resp;
  ASSERT_TRUE(stream->Read(&resp));
  std::vector<std::string> services;
  for (const auto& s : resp.list_services_response().service()) services.push_back(s.name());
  EXPECT_THAT(services, ::testing::Contains("cdr.v1.ConflictResolutionService"));
  EXPECT_THAT(services, ::testing::Contains("grpc.health.v1.Health"));

  // grpcurl's path: the file containing the service, then its methods' types.
  refl::ServerReflectionRequest file;
  file.set_file_containing_symbol("cdr.v1.ConflictResolutionService");
  ASSERT_TRUE(stream->Write(file));
  ASSERT_TRUE(stream->Read(&resp));
  ASSERT_TRUE(resp.has_file_descriptor_response()) << resp.DebugString();
  bool found = false;
  for (const std::string& bytes : resp.file_descriptor_response().file_descriptor_proto()) {
    google::protobuf::FileDescriptorProto fd;
    ASSERT_TRUE(fd.ParseFromString(bytes));
    for (const auto& svc : fd.service()) {
      if (svc.name() != "ConflictResolutionService") continue;
      found = true;
      std::map<std::string, std::string> methods;
      for (const auto& m : svc.method()) methods[m.name()] = m.input_type() + "->" + m.output_type();
      EXPECT_EQ(methods["Detect"], ".cdr.v1.DetectRequest->.cdr.v1.DetectResponse");
      EXPECT_EQ(methods["Resolve"], ".cdr.v1.ResolveRequest->.cdr.v1.ResolveResponse");
      EXPECT_EQ(methods["ResolveStream"],
                ".cdr.v1.ResolveStreamRequest->.cdr.v1.ResolveStreamResponse");
      for (const auto& m : svc.method()) {
        if (m.name() == "ResolveStream") {
          EXPECT_TRUE(m.client_streaming() && m.server_streaming());
        }
      }
    }
  }
  EXPECT_TRUE(found);

  // A method's symbol resolves too (grpcurl describe cdr.v1.ConflictResolutionService.Resolve).
  refl::ServerReflectionRequest method;
  method.set_file_containing_symbol("cdr.v1.ConflictResolutionService.Resolve");
  ASSERT_TRUE(stream->Write(method));
  ASSERT_TRUE(stream->Read(&resp));
  EXPECT_TRUE(resp.has_file_descriptor_response()) << resp.DebugString();
  refl::ServerReflectionRequest type;
  type.set_file_containing_symbol("cdr.v1.ResolveResponse");
  ASSERT_TRUE(stream->Write(type));
  ASSERT_TRUE(stream->Read(&resp));
  EXPECT_TRUE(resp.has_file_descriptor_response()) << resp.DebugString();
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
}

TEST(ServerGrpc, OverACapIsInvalidArgumentNamingFieldAndCap) {
  ServerProcess server({"--max-horizon-steps=5", "--max-samples=500", "--max-search-depth=1000",
                        "--max-intruders=1", "--max-modes=3"});
  ASSERT_TRUE(server.started()) << server.Log();
  auto stub = server.Stub();
  auto call = [&](const v1::ResolveRequest& r) {
    grpc::ClientContext ctx;
    ctx.set_deadline(In(10'000));
    v1::ResolveResponse resp;
    return stub->Resolve(&ctx, r, &resp);
  };
  v1::ResolveRequest ok = LoadResolve("h1-1");
  ok.mutable_encounter()->set_horizon_steps(5);
  ok.mutable_options()->set_samples(100);
  ok.mutable_encounter()->mutable_ownship()->set_mode_preset(v1::MODE_PRESET_PAPER_HORIZONTAL);

  v1::ResolveRequest horizon = ok;
  horizon.mutable_encounter()->set_horizon_steps(10);
  grpc::Status s = call(horizon);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("encounter.horizon_steps: 10 exceeds the cap of 5"));

  v1::ResolveRequest samples = ok;
  samples.mutable_options()->set_samples(1000);
  s = call(samples);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("options.samples"));
  EXPECT_THAT(s.error_message(), HasSubstr("options.samples: 1000 is not in 1..500 (the cap)"));

  v1::ResolveRequest depth = ok;
  depth.mutable_options()->set_max_search_depth(5000);
  s = call(depth);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("options.max_search_depth: 5000 is over the cap 1000"));

  v1::ResolveRequest intruders = ok;
  *intruders.mutable_encounter()->add_intruders() = ok.encounter().intruders(0);
  s = call(intruders);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("encounter.intruders: 2 intruders exceed the cap of 1"));

  v1::ResolveRequest modes = ok;  // the paper's 5 ownship modes, over a cap of 3
  s = call(modes);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("5 modes exceed the cap of 3"));

  ServerProcess small({"--max-message-bytes=65536"});
  ASSERT_TRUE(small.started()) << small.Log();
  auto small_stub = small.Stub();
  v1::ResolveRequest big = ok;  // over --max-message-bytes
  big.mutable_encounter()->set_description(std::string(100'000, 'x'));
  {
    grpc::ClientContext ctx;
    ctx.set_deadline(In(10'000));
    v1::ResolveResponse resp;
    s = small_stub->Resolve(&ctx, big, &resp);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message();
    EXPECT_THAT(s.error_message(), HasSubstr("over the cap 65536 (--max-message-bytes)"));
  }
  big.mutable_encounter()->set_description(std::string(200'000, 'x'));  // beyond twice the cap
  {
    grpc::ClientContext ctx;
    ctx.set_deadline(In(10'000));
    v1::ResolveResponse resp;
    s = small_stub->Resolve(&ctx, big, &resp);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
  }
}

}  // namespace
}  // namespace cdr::server_test
