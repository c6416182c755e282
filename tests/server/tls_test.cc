// cdr-server with TLS and mutual TLS (--tls-cert, --tls-key, --tls-client-ca)
// on throwaway certificates (tests/server/test_pki.h): who is served and who is
// refused, over gRPC, REST and cdr-cli; the metrics port stays plaintext; bad
// TLS files stop the server at startup with a message naming the flag.
#include <sys/wait.h>

#include <cstdio>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "proto/health.grpc.pb.h"
#include "tests/server/server_harness.h"
#include "tests/server/test_pki.h"

namespace cdr::server_test {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// A gRPC channel over TLS trusting `ca_pem`, presenting `cert_pem` + `key_pem`
// when given; its own subchannel (no connection shared with other tests).
std::shared_ptr<grpc::Channel> TlsChannel(const ServerProcess& server, const std::string& ca_pem,
                                          const std::string& cert_pem = "",
                                          const std::string& key_pem = "") {
  grpc::SslCredentialsOptions o;
  o.pem_root_certs = ca_pem;
  o.pem_cert_chain = cert_pem;
  o.pem_private_key = key_pem;
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  return grpc::CreateCustomChannel(server.grpc_address(), grpc::SslCredentials(o), args);
}

grpc::Status Resolve(const std::shared_ptr<grpc::Channel>& channel, v1::ResolveResponse* resp) {
  grpc::ClientContext ctx;
  ctx.set_deadline(In(5'000));
  return v1::ConflictResolutionService::NewStub(channel)->Resolve(&ctx, LoadResolve("h1-1"), resp);
}

// An HTTPS client to the REST port trusting the test CA, with a client
// certificate when `client` names one (see TestPki).
std::unique_ptr<HttpClient> Https(const ServerProcess& server, const TestPki& pki,
                                  const std::string& client = "", const std::string& trust = "ca") {
  HttpClientOptions o;
  o.https = true;
  o.ca_file = pki.Cert(trust);
  if (!client.empty()) {
    o.cert_file = pki.Cert(client);
    o.key_file = pki.Key(client);
  }
  o.timeout_s = 10;
  return std::make_unique<HttpClient>("127.0.0.1", server.rest_port(), o);
}

std::vector<std::string> MutualTlsFlags(const TestPki& pki) {
  return {"--tls-cert=" + pki.Cert("server"), "--tls-key=" + pki.Key("server"),
          "--tls-client-ca=" + pki.Cert("ca")};
}

TEST(ServerTls, MutualTlsServesAClientWithACertificateFromTheClientCa) {
  TestPki pki;
  ASSERT_TRUE(pki.ok()) << pki.log();
  std::vector<std::string> flags = MutualTlsFlags(pki);
  flags.push_back("--metrics-port=0");
  ServerProcess server(flags);
  ASSERT_TRUE(server.started()) << server.Log();
  EXPECT_THAT(server.Log(), HasSubstr("mutual TLS, client certificates required"));

  // gRPC: the same answer as over plaintext (the in-process engine's).
  auto channel = TlsChannel(server, pki.CertPem("ca"), pki.CertPem("client"), pki.KeyPem("client"));
  v1::ResolveResponse resp;
  const grpc::Status s = Resolve(channel, &resp);
  ASSERT_TRUE(s.ok()) << s.error_message() << "\n" << server.Log();
  EXPECT_EQ(resp.termination(), v1::TERMINATION_RESOLVED);
  {
    grpc::ClientContext ctx;
    ctx.set_deadline(In(5'000));
    grpc::health::v1::HealthCheckRequest req;
    grpc::health::v1::HealthCheckResponse health;
    ASSERT_TRUE(grpc::health::v1::Health::NewStub(channel)->Check(&ctx, req, &health).ok());
    EXPECT_EQ(health.status(), grpc::health::v1::HealthCheckResponse::SERVING);
  }

  // REST over HTTPS with the client certificate.
  auto https = Https(server, pki, "client");
  auto res = https->Post("/v1/resolve", ReadFile(ScenarioPath("h1-1")), "application/json");
  ASSERT_TRUE(res) << https->error() << "\n" << server.Log();
  EXPECT_EQ(res->status, 200) << res->body;
  EXPECT_THAT(res->body, HasSubstr("\"termination\":\"TERMINATION_RESOLVED\""));

  // cdr-cli --server with its TLS flags prints the same report.
  const std::string cli = std::string(CDR_CLI_PATH) + " resolve " + ScenarioPath("h1-1") +
                          " --json --server " + server.grpc_address() + " --timeout-s 10" +
                          " --tls-ca " + pki.Cert("ca") + " --tls-cert " + pki.Cert("client") +
                          " --tls-key " + pki.Key("client") + " 2>&1";
  FILE* p = ::popen(cli.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int status = ::pclose(p);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << out;
  EXPECT_THAT(out, HasSubstr("\"termination\": \"TERMINATION_RESOLVED\""));

  // The metrics port stays plaintext HTTP.
  auto metrics = server.Http(server.metrics_port());
  res = metrics->Get("/metrics");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_THAT(res->body, HasSubstr("cdr_requests_total{code=\"OK\",method=\"Resolve\"}"));
}

TEST(ServerTls, MutualTlsRefusesNoCertificateAnotherCasCertificateAndPlaintext) {
  TestPki pki;
  ASSERT_TRUE(pki.ok()) << pki.log();
  ServerProcess server(MutualTlsFlags(pki));
  ASSERT_TRUE(server.started()) << server.Log();
  v1::ResolveResponse resp;

  grpc::Status s = Resolve(TlsChannel(server, pki.CertPem("ca")), &resp);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAVAILABLE) << "no client certificate";
  s = Resolve(TlsChannel(server, pki.CertPem("ca"), pki.CertPem("rogue"), pki.KeyPem("rogue")),
              &resp);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAVAILABLE) << "client certificate of another CA";
  s = Resolve(server.Channel(), &resp);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAVAILABLE) << "plaintext";

  const std::string body = ReadFile(ScenarioPath("h1-1"));
  auto res = Https(server, pki)->Post("/v1/resolve", body, "application/json");
  EXPECT_FALSE(res) << "REST without a client certificate got " << res->status;
  res = Https(server, pki, "rogue")->Post("/v1/resolve", body, "application/json");
  EXPECT_FALSE(res) << "REST with another CA's certificate got " << res->status;
  res = server.Http()->Post("/v1/resolve", body, "application/json");
  EXPECT_FALSE(res) << "plaintext REST got " << res->status;

  // None of them reached the engine; a ground station with a good certificate still does.
  EXPECT_THAT(server.Log(), Not(HasSubstr("cdr-server: request ")));
  s = Resolve(TlsChannel(server, pki.CertPem("ca"), pki.CertPem("client"), pki.KeyPem("client")),
              &resp);
  EXPECT_TRUE(s.ok()) << s.error_message();
  res = Https(server, pki, "client")->Get("/healthz");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
}

TEST(ServerTls, TlsWithoutClientCaServesPlainTlsClientsAndRefusesPlaintext) {
  TestPki pki;
  ASSERT_TRUE(pki.ok()) << pki.log();
  ServerProcess server({"--tls-cert=" + pki.Cert("server"), "--tls-key=" + pki.Key("server")});
  ASSERT_TRUE(server.started()) << server.Log();
  EXPECT_THAT(server.Log(), HasSubstr("(TLS)"));
  v1::ResolveResponse resp;
  grpc::Status s = Resolve(TlsChannel(server, pki.CertPem("ca")), &resp);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(resp.termination(), v1::TERMINATION_RESOLVED);
  auto tls_client = Https(server, pki);
  auto res = tls_client->Post("/v1/detect", ReadFile(ScenarioPath("h1-1")), "application/json");
  ASSERT_TRUE(res) << tls_client->error();
  EXPECT_EQ(res->status, 200) << res->body;

  // Plaintext is refused; so is a client that does not trust the server's CA.
  s = Resolve(server.Channel(), &resp);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAVAILABLE);
  s = Resolve(TlsChannel(server, pki.CertPem("other-ca")), &resp);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_FALSE(server.Http()->Get("/healthz"));
  EXPECT_FALSE(Https(server, pki, "", "other-ca")->Get("/healthz"));
}

// Runs cdr-server with `flags` (it must exit at once; `env` are shell variable
// assignments); its exit code and output.
std::pair<int, std::string> RunServerExpectingExit(const std::string& flags,
                                                   const std::string& env = "") {
  const std::string cmd = env + " timeout -s KILL 10 " + CDR_SERVER_PATH +
                          " --grpc-port=0 --rest-port=0 --metrics-port=-1 " + flags + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return {-1, ""};
  std::string out;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int status = ::pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

TEST(ServerTls, BadTlsFilesStopTheServerAtStartupNamingTheFlag) {
  TestPki pki;
  ASSERT_TRUE(pki.ok()) << pki.log();
  const std::string cert = pki.Cert("server"), key = pki.Key("server");
  struct Case {
    std::string flags, message;
  } cases[] = {
      {"--tls-cert=" + pki.dir() + "/missing.pem --tls-key=" + key,
       "--tls-cert " + pki.dir() + "/missing.pem: cannot read (No such file or directory)"},
      {"--tls-cert=" + cert + " --tls-key=" + pki.dir() + "/missing.key", "--tls-key"},
      {"--tls-cert=" + key + " --tls-key=" + key, "no PEM certificate"},
      {"--tls-cert=" + cert + " --tls-key=" + cert, "no unencrypted PEM private key"},
      {"--tls-cert=" + cert + " --tls-key=" + pki.Key("client"), "is not the private key"},
      {"--tls-cert=" + cert + " --tls-key=" + key + " --tls-client-ca=" + key,
       "--tls-client-ca " + key + ": no PEM certificate"},
      {"--tls-cert=" + cert + " --tls-key=" + key + " --tls-client-ca=" + pki.dir() + "/none.pem",
       "--tls-client-ca"},
      {"--tls-cert=" + cert, "--tls-cert needs --tls-key"},
      {"--tls-client-ca=" + pki.Cert("ca"), "--tls-client-ca needs --tls-cert"},
  };
  for (const Case& c : cases) {
    const auto [code, out] = RunServerExpectingExit(c.flags);
    EXPECT_EQ(code, 2) << c.flags << "\n" << out;
    EXPECT_THAT(out, HasSubstr(c.message)) << c.flags;
    EXPECT_THAT(out, Not(HasSubstr("listening"))) << c.flags;
  }
  // The environment fallbacks are read and checked alike.
  const auto [code, out] = RunServerExpectingExit(
      "", "CDR_TLS_CERT=" + cert + " CDR_TLS_KEY=" + pki.dir() + "/missing.key");
  EXPECT_EQ(code, 2) << out;
  EXPECT_THAT(out, HasSubstr("--tls-key " + pki.dir() + "/missing.key: cannot read"));
}

}  // namespace
}  // namespace cdr::server_test
