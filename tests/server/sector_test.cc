// Sector mode through a real cdr-server on 127.0.0.1: DetectSector and
// ResolveSector over gRPC and REST (/v1/sector/detect, /v1/sector/resolve)
// answer what the in-process entry points answer (wall times aside), are
// counted and logged under their method names, and bad input (duplicate ids,
// too many aircraft, an aircraft without modes) is INVALID_ARGUMENT / 400
// naming the field.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "api/sector.h"
#include "core/sector/generate_sector.h"
#include "server/options.h"
#include "tests/server/server_harness.h"

namespace cdr::server_test {
namespace {

using ::testing::HasSubstr;

ResolverOptions ServerBase() { return server::BaseResolverOptions(server::LimitOptions{}); }

// A 6-aircraft sector with two seeded conflicts, Monte Carlo (a few ms).
v1::Sector SmallSector() {
  SectorGeneratorOptions g;
  g.seed = 2;
  g.aircraft = 6;
  g.conflicting_pairs = 2;
  g.side_m = 30'000;
  g.min_speed_mps = 150;
  g.max_speed_mps = 230;
  g.levels = 2;
  g.zone = {1500.0, 300.0};
  g.step_s = 5.0;
  g.horizon_steps = 8;
  g.meet_from = 0.8;
  g.meet_to = 0.95;
  return api::SectorToProto(GenerateSector(g));
}

template <typename Request>
Request RequestOf(const v1::Sector& sector) {
  Request r;
  *r.mutable_sector() = sector;
  r.mutable_options()->set_pc_method(v1::PC_METHOD_MONTE_CARLO);
  r.mutable_options()->set_seed(7);
  return r;
}

void ClearWallTimes(v1::SectorDetection* d) { d->clear_wall_s(); }
v1::DetectSectorResponse WithoutWallTimes(v1::DetectSectorResponse r) {
  r.mutable_diagnostics()->clear_timing();
  ClearWallTimes(r.mutable_detection());
  return r;
}
v1::ResolveSectorResponse WithoutWallTimes(v1::ResolveSectorResponse r) {
  r.mutable_diagnostics()->clear_timing();
  ClearWallTimes(r.mutable_before());
  ClearWallTimes(r.mutable_after());
  return r;
}

TEST(ServerSector, GrpcAndRestAnswerAsTheInProcessEngine) {
  ServerProcess server({"--metrics-port=0"});
  ASSERT_TRUE(server.started()) << server.Log();
  auto stub = server.Stub();
  auto http = server.Http();
  const v1::Sector sector = SmallSector();

  const auto detect = RequestOf<v1::DetectSectorRequest>(sector);
  const auto want_detect = api::DetectSectorRequestProto(detect, ServerBase());
  ASSERT_TRUE(want_detect.ok()) << want_detect.status();
  EXPECT_GT(want_detect->detection().conflicting_pairs(), 0u);
  {
    grpc::ClientContext ctx;
    ctx.set_deadline(In(30'000));
    v1::DetectSectorResponse got;
    const grpc::Status s = stub->DetectSector(&ctx, detect, &got);
    ASSERT_TRUE(s.ok()) << s.error_message();
    std::string diff;
    EXPECT_TRUE(SameMessage(WithoutWallTimes(got), WithoutWallTimes(*want_detect), &diff)) << diff;
  }
  {
    auto res = http->Post("/v1/sector/detect", api::MessageToJson(detect, false),
                          "application/json");
    ASSERT_TRUE(res) << http->error();
    ASSERT_EQ(res->status, 200) << res->body;
    v1::DetectSectorResponse got;
    ASSERT_TRUE(api::JsonToMessage(res->body, &got).ok()) << res->body;
    std::string diff;
    EXPECT_TRUE(SameMessage(WithoutWallTimes(got), WithoutWallTimes(*want_detect), &diff)) << diff;
  }

  const auto resolve = RequestOf<v1::ResolveSectorRequest>(sector);
  const auto want = api::ResolveSectorRequestProto(resolve, ServerBase());
  ASSERT_TRUE(want.ok()) << want.status();
  EXPECT_EQ(want->after().conflicting_pairs(), 0u);
  {
    grpc::ClientContext ctx;
    ctx.set_deadline(In(30'000));
    v1::ResolveSectorResponse got;
    const grpc::Status s = stub->ResolveSector(&ctx, resolve, &got);
    ASSERT_TRUE(s.ok()) << s.error_message();
    std::string diff;
    EXPECT_TRUE(SameMessage(WithoutWallTimes(got), WithoutWallTimes(*want), &diff)) << diff;
  }
  {
    auto res = http->Post("/v1/sector/resolve", api::MessageToJson(resolve, false),
                          "application/json");
    ASSERT_TRUE(res) << http->error();
    ASSERT_EQ(res->status, 200) << res->body;
    v1::ResolveSectorResponse got;
    ASSERT_TRUE(api::JsonToMessage(res->body, &got).ok()) << res->body;
    std::string diff;
    EXPECT_TRUE(SameMessage(WithoutWallTimes(got), WithoutWallTimes(*want), &diff)) << diff;
  }
  const std::string metrics = server.Scrape();
  EXPECT_THAT(metrics, HasSubstr("method=\"DetectSector\""));
  EXPECT_THAT(metrics, HasSubstr("method=\"ResolveSector\""));
  EXPECT_THAT(server.Log(), HasSubstr("method=ResolveSector code=OK"));
}

struct BadCase {
  std::string name;
  v1::Sector sector;
  std::string message;  // a substring of the error
};

TEST(ServerSector, BadInputIsInvalidArgumentNamingTheFieldOverGrpcAndRest) {
  ServerProcess server({"--max-sector-aircraft=5"});
  ASSERT_TRUE(server.started()) << server.Log();
  auto stub = server.Stub();
  auto http = server.Http();
  std::vector<BadCase> cases;
  {
    v1::Sector s = SmallSector();
    s.mutable_aircraft()->DeleteSubrange(5, 1);
    s.mutable_aircraft(3)->set_id(s.aircraft(1).id());
    cases.push_back({"duplicate id", s,
                     "sector.aircraft[3].id: duplicate of sector.aircraft[1].id (\\\"" +
                         s.aircraft(1).id() + "\\\")"});
  }
  cases.push_back({"too many aircraft", SmallSector(),
                   "sector.aircraft: 6 aircraft exceed the cap of 5 (--max-sector-aircraft)"});
  {
    v1::Sector s = SmallSector();
    s.mutable_aircraft()->DeleteSubrange(5, 1);
    s.mutable_aircraft(2)->mutable_flight()->clear_modes();
    cases.push_back({"no modes", s, "sector.aircraft[2].flight.modes: required"});
  }
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    // gRPC carries the message as is; the REST body escapes its quotes.
    std::string plain = c.message;
    for (size_t at; (at = plain.find("\\\"")) != std::string::npos;) plain.replace(at, 2, "\"");
    for (int method = 0; method < 2; ++method) {
      grpc::ClientContext ctx;
      ctx.set_deadline(In(10'000));
      grpc::Status s;
      if (method == 0) {
        v1::DetectSectorResponse got;
        s = stub->DetectSector(&ctx, RequestOf<v1::DetectSectorRequest>(c.sector), &got);
      } else {
        v1::ResolveSectorResponse got;
        s = stub->ResolveSector(&ctx, RequestOf<v1::ResolveSectorRequest>(c.sector), &got);
      }
      EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message();
      EXPECT_THAT(s.error_message(), HasSubstr(plain));
    }
    for (const std::string path : {"/v1/sector/detect", "/v1/sector/resolve"}) {
      const std::string body =
          api::MessageToJson(RequestOf<v1::ResolveSectorRequest>(c.sector), false);
      auto res = http->Post(path, body, "application/json");
      ASSERT_TRUE(res) << http->error();
      EXPECT_EQ(res->status, 400) << path << ": " << res->body;
      EXPECT_THAT(res->body, HasSubstr("INVALID_ARGUMENT"));
      EXPECT_THAT(res->body, HasSubstr(c.message)) << path;
    }
  }
  // Still serving: a good sector within the cap.
  v1::Sector good = SmallSector();
  good.mutable_aircraft()->DeleteSubrange(5, 1);
  grpc::ClientContext ctx;
  ctx.set_deadline(In(30'000));
  v1::DetectSectorResponse got;
  const grpc::Status s = stub->DetectSector(&ctx, RequestOf<v1::DetectSectorRequest>(good), &got);
  EXPECT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(got.detection().aircraft_size(), 5);
}

TEST(ServerSector, SectorOverTheRequestMemoryBudgetIsRefusedNamingTheFields) {
  ServerProcess server;  // default limits
  ASSERT_TRUE(server.started()) << server.Log();
  v1::ResolveSectorRequest r;
  ASSERT_TRUE(api::JsonToMessage(
                  ReadFile(SourceDir() + "/clients/scenarios/sector/sector-100.json"), &r)
                  .ok());
  // Monte Carlo: R is the cost being admitted, and at the file's R the 100
  // aircraft run in well under a second (EXACT takes seconds here, minutes
  // under the sanitizers).
  r.mutable_options()->set_pc_method(v1::PC_METHOD_MONTE_CARLO);
  r.mutable_options()->set_samples(100'000);
  grpc::ClientContext ctx;
  ctx.set_deadline(In(10'000));
  v1::ResolveSectorResponse got;
  const grpc::Status s = server.Stub()->ResolveSector(&ctx, r, &got);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message();
  EXPECT_THAT(s.error_message(), HasSubstr("sector.aircraft 100 x options.samples 100000"));
  EXPECT_THAT(s.error_message(), HasSubstr("--request-memory-mb"));
  // The same sector at the file's samples fits and runs (detection: the
  // admission is the same, and a resolve of 100 aircraft takes minutes under
  // the sanitizers).
  r.mutable_options()->clear_samples();
  v1::DetectSectorRequest d;
  *d.mutable_sector() = r.sector();
  *d.mutable_options() = r.options();
  grpc::ClientContext ok_ctx;
  ok_ctx.set_deadline(In(120'000));
  v1::DetectSectorResponse detected;
  const grpc::Status ok = server.Stub()->DetectSector(&ok_ctx, d, &detected);
  EXPECT_TRUE(ok.ok()) << ok.error_message();
  EXPECT_EQ(detected.detection().aircraft_size(), 100);
}

TEST(ServerSector, CliWithServerAnswersAsTheEmbeddedEngine) {
  ServerProcess server;
  ASSERT_TRUE(server.started()) << server.Log();
  const std::string file = SourceDir() + "/clients/scenarios/sector/sector-10.json";
  const std::string out = ::testing::TempDir() + "/sector_cli_out.json";
  for (const std::string command : {"detect-sector", "resolve-sector"}) {
    SCOPED_TRACE(command);
    v1::ResolveSectorResponse answers[2];  // embedded, --server (detect: in a resolve message)
    for (int remote = 0; remote < 2; ++remote) {
      const std::string cmd =
          absl::StrCat("'", CDR_CLI_PATH, "' ", command, " --json '", file, "'",
                       remote ? absl::StrCat(" --server 127.0.0.1:", server.grpc_port()) : "",
                       " >'", out, "'");
      ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
      const std::string json = ReadFile(out);
      if (command == "detect-sector") {
        v1::DetectSectorResponse d;
        ASSERT_TRUE(api::JsonToMessage(json, &d).ok()) << json;
        *answers[remote].mutable_before() = d.detection();
        *answers[remote].mutable_diagnostics() = d.diagnostics();
      } else {
        ASSERT_TRUE(api::JsonToMessage(json, &answers[remote]).ok()) << json;
      }
      answers[remote] = WithoutWallTimes(answers[remote]);
    }
    std::string diff;
    EXPECT_TRUE(SameMessage(answers[1], answers[0], &diff)) << diff;
    EXPECT_GT(answers[1].before().conflicting_pairs(), 0u);
  }
}

}  // namespace
}  // namespace cdr::server_test
