// The bad-input catalogue (tests/server/bad_input_catalogue.h) sent to
// a real cdr-server over gRPC (Resolve and Detect) and REST (/v1/resolve and
// /v1/detect): INVALID_ARGUMENT / 400 with a message naming the field; then the
// wire-only classes (wrong JSON types, truncated JSON and protobuf, oversized
// messages); after each table the server is still healthy and serves a good
// request.
#include <gmock/gmock.h>
#include <grpcpp/generic/generic_stub.h>
#include <gtest/gtest.h>

#include <future>

#include "api/engine.h"
#include "proto/health.grpc.pb.h"
#include "server/options.h"
#include "tests/server/bad_input_catalogue.h"
#include "tests/server/server_harness.h"

namespace cdr::server_test {
namespace {

using ::testing::AllOf;
using ::testing::AnyOf;
using ::testing::HasSubstr;

v1::DetectRequest AsDetect(const v1::ResolveRequest& r) {
  v1::DetectRequest d;
  if (r.has_encounter()) *d.mutable_encounter() = r.encounter();
  *d.mutable_options() = r.options();
  return d;
}

// The server answers health SERVING, a good gRPC Resolve and a good REST detect.
void ExpectHealthy(const ServerProcess& server) {
  auto channel = server.Channel();
  {
    grpc::ClientContext ctx;
    ctx.set_deadline(In(5'000));
    grpc::health::v1::HealthCheckRequest req;
    grpc::health::v1::HealthCheckResponse resp;
    const grpc::Status s = grpc::health::v1::Health::NewStub(channel)->Check(&ctx, req, &resp);
    ASSERT_TRUE(s.ok()) << s.error_message() << "\n" << server.Log();
    EXPECT_EQ(resp.status(), grpc::health::v1::HealthCheckResponse::SERVING);
  }
  grpc::ClientContext ctx;
  ctx.set_deadline(In(10'000));
  v1::ResolveResponse resp;
  const grpc::Status s =
      v1::ConflictResolutionService::NewStub(channel)->Resolve(&ctx, CatalogueBaseRequest(), &resp);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(resp.termination(), v1::TERMINATION_RESOLVED);
  auto res = server.Http()->Post("/v1/detect", api::MessageToJson(CatalogueBaseRequest(), false),
                                 "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200) << res->body;
}

TEST(ServerBadInput, EveryCatalogueClassIsInvalidArgumentNamingTheFieldOverGrpcAndRest) {
  ServerProcess server;
  ASSERT_TRUE(server.started()) << server.Log();
  ExpectHealthy(server);
  auto stub = server.Stub();
  auto http = server.Http();
  const auto catalogue = BadInputCatalogue();
  ASSERT_GE(catalogue.size(), 20u);
  for (const BadInput& c : catalogue) {
    SCOPED_TRACE(c.name);
    v1::ResolveRequest r = CatalogueBaseRequest();
    c.spoil(r);
    const auto names_field = AllOf(HasSubstr(c.field), HasSubstr(c.reason));
    {
      grpc::ClientContext ctx;
      ctx.set_deadline(In(10'000));
      v1::ResolveResponse resp;
      const grpc::Status s = stub->Resolve(&ctx, r, &resp);
      EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message();
      EXPECT_THAT(s.error_message(), names_field);
    }
    {
      grpc::ClientContext ctx;
      ctx.set_deadline(In(10'000));
      v1::DetectResponse resp;
      const grpc::Status s = stub->Detect(&ctx, AsDetect(r), &resp);
      EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message();
      EXPECT_THAT(s.error_message(), HasSubstr(c.field));
    }
    for (const char* path : {"/v1/resolve", "/v1/detect"}) {
      auto res = http->Post(path, api::MessageToJson(r, false), "application/json");
      ASSERT_TRUE(res) << path;
      EXPECT_EQ(res->status, 400) << path << " " << res->body;
      EXPECT_THAT(res->body, HasSubstr("\"code\": \"INVALID_ARGUMENT\"")) << path;
      EXPECT_THAT(res->body, HasSubstr(c.field)) << path;
    }
  }
  ExpectHealthy(server);
  EXPECT_EQ(server.WaitExit(std::chrono::milliseconds(0)), -1) << "the server exited";
}

TEST(ServerBadInput, WrongJsonTypesAndTruncatedJsonAre400NamingTheField) {
  ServerProcess server;
  ASSERT_TRUE(server.started()) << server.Log();
  auto http = server.Http();
  const std::string good = api::MessageToJson(CatalogueBaseRequest(), false);
  struct Case {
    std::string body, names;
  } cases[] = {
      {R"({"encounter": {"horizonSteps": "ten"}})", "horizon"},
      {R"({"encounter": {"horizonSteps": -1}})", "horizon"},
      {R"({"encounter": {"horizonSteps": 1.5}})", "horizon"},
      {R"({"encounter": {"stepS": "fast"}})", "step"},
      {R"({"encounter": 5})", "encounter"},
      {R"({"encounter": {"intruders": 7}})", "intruders"},
      {R"({"encounter": {"intruders": [{"id": true}]}})", "id"},
      {R"({"options": {"algorithm": "FASTEST"}})", "algorithm"},
      {R"({"options": {"seed": [1]}})", "seed"},
      {R"({"encounter": {"ownship": {"plan": [0, "x"]}}})", "plan"},
      {R"([1, 2, 3])", "request JSON"},
      {R"("a string")", "request JSON"},
      {"", "request JSON"},
      {good.substr(0, good.size() / 2), "request JSON"},
      {good.substr(0, good.size() - 1), "request JSON"},
      {"{\"encounter\": {\"description\": \"\xff\xfe\"}}", "request JSON"},
  };
  for (const Case& c : cases) {
    for (const char* path : {"/v1/resolve", "/v1/detect"}) {
      auto res = http->Post(path, c.body, "application/json");
      ASSERT_TRUE(res) << path << " " << c.body;
      EXPECT_EQ(res->status, 400) << path << " " << c.body << " -> " << res->body;
      EXPECT_THAT(res->body, HasSubstr("INVALID_ARGUMENT")) << c.body;
      EXPECT_THAT(res->body, HasSubstr(c.names)) << c.body << " -> " << res->body;
    }
  }
  ExpectHealthy(server);
}

// The request as raw bytes: a gRPC call that bypasses the client's serializer.
grpc::Status RawResolve(const ServerProcess& server, const std::string& bytes) {
  grpc::GenericStub stub(server.Channel());
  grpc::Slice slice(bytes);
  grpc::ByteBuffer request(&slice, 1), response;
  grpc::ClientContext ctx;
  ctx.set_deadline(In(10'000));
  std::promise<grpc::Status> done;
  stub.UnaryCall(&ctx, "/cdr.v1.ConflictResolutionService/Resolve", grpc::StubOptions(), &request,
                 &response, [&done](grpc::Status s) { done.set_value(s); });
  return done.get_future().get();
}

TEST(ServerBadInput, TruncatedProtobufIsRefusedAndTheServerStaysHealthy) {
  ServerProcess server;
  ASSERT_TRUE(server.started()) << server.Log();
  v1::ResolveRequest base = CatalogueBaseRequest();
  const std::string bytes = base.SerializeAsString();
  const ResolverOptions server_base = server::BaseResolverOptions(server::LimitOptions{});
  int unparseable = 0, parsed_but_invalid = 0;
  for (size_t cut : {size_t{1}, size_t{2}, bytes.size() / 4, bytes.size() / 3, bytes.size() / 2,
                     bytes.size() - 3, bytes.size() - 1}) {
    const std::string truncated = bytes.substr(0, cut);
    const grpc::Status s = RawResolve(server, truncated);
    // Oracle: what the bytes are. Unparseable bytes are refused by the
    // server's parse (INVALID_ARGUMENT, before any engine code runs); bytes
    // that happen to parse are a shorter message the validator judges.
    v1::ResolveRequest parsed;
    if (!parsed.ParseFromString(truncated)) {
      ++unparseable;
      EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << cut << ": " << s.error_message();
      EXPECT_THAT(s.error_message(), HasSubstr("not a valid cdr.v1.ResolveRequest")) << cut;
    } else {
      const auto want = api::ResolveRequestProto(parsed, server_base);
      if (want.ok()) {
        EXPECT_TRUE(s.ok()) << cut;
      } else {
        ++parsed_but_invalid;
        EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << cut;
        EXPECT_EQ(s.error_message(), want.status().message()) << cut;
      }
    }
  }
  EXPECT_GE(unparseable, 1);
  // Field 1 (encounter) declared 100 bytes long, 3 present: unparseable.
  EXPECT_EQ(RawResolve(server, std::string("\x0a\x64" "abc", 5)).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  // Field 1 with the wrong wire type (a varint) parses as an unknown field:
  // the message has no encounter, which validation names.
  const grpc::Status wrong_type = RawResolve(server, std::string("\x08\x96\x01", 3));
  EXPECT_EQ(wrong_type.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(wrong_type.error_message(), HasSubstr("encounter: required"));
  ++parsed_but_invalid;
  EXPECT_GE(parsed_but_invalid, 1);
  ExpectHealthy(server);
}

TEST(ServerBadInput, OversizedMessagesAreRefusedOverGrpcAndRest) {
  ServerProcess server({"--max-message-bytes=65536"});
  ASSERT_TRUE(server.started()) << server.Log();
  auto stub = server.Stub();
  auto call = [&](size_t description_bytes) {
    v1::ResolveRequest r = CatalogueBaseRequest();
    r.mutable_encounter()->set_description(std::string(description_bytes, 'x'));
    grpc::ClientContext ctx;
    ctx.set_deadline(In(10'000));
    v1::ResolveResponse resp;
    return stub->Resolve(&ctx, r, &resp);
  };
  grpc::Status s = call(100'000);  // over the cap, under twice it: our check names the cap
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("over the cap 65536 (--max-message-bytes)"));
  s = call(200'000);  // over twice the cap: gRPC refuses it before reading it all
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
  EXPECT_TRUE(call(1'000).ok());

  auto http = server.Http();
  v1::ResolveRequest big = CatalogueBaseRequest();
  big.mutable_encounter()->set_description(std::string(100'000, 'x'));
  auto res = http->Post("/v1/resolve", api::MessageToJson(big, false), "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 413);
  res = http->Post("/v1/detect", std::string(10 << 20, '{'), "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 413);
  ExpectHealthy(server);
}

}  // namespace
}  // namespace cdr::server_test
