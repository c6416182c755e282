// cdr-server's REST port under abuse, over raw sockets on loopback: bodies
// and headers over the caps (chunked too) refused with bounded memory, silent
// and slow connections that cannot starve /healthz, the connection cap,
// pipelining, a port in use, the plaintext health port beside TLS, refusals
// logged and counted, IPv6 loopback, and a small `ulimit -n`.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <future>
#include <regex>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "proto/health.grpc.pb.h"
#include "tests/server/server_harness.h"
#include "tests/server/test_pki.h"

namespace cdr::server_test {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;
using Clock = std::chrono::steady_clock;

// A TCP client connection driven byte by byte.
class Raw {
 public:
  explicit Raw(int port, bool ipv6 = false) {
    fd_ = ::socket(ipv6 ? AF_INET6 : AF_INET, SOCK_STREAM, 0);
    if (fd_ < 0) return;
    int rc = -1;
    if (ipv6) {
      sockaddr_in6 a{};
      a.sin6_family = AF_INET6;
      a.sin6_port = htons(static_cast<uint16_t>(port));
      a.sin6_addr = in6addr_loopback;
      rc = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    } else {
      sockaddr_in a{};
      a.sin_family = AF_INET;
      a.sin_port = htons(static_cast<uint16_t>(port));
      a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      rc = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    }
    if (rc != 0) Close();
  }
  ~Raw() { Close(); }
  Raw(const Raw&) = delete;
  Raw& operator=(const Raw&) = delete;

  bool ok() const { return fd_ >= 0; }
  void Close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

  // Sends the pieces `next` returns (empty = done) while watching for an
  // answer; stops sending once the server answers or closes, then reads
  // until it closes or `timeout` passes. Returns what was read.
  std::string Exchange(const std::function<std::string()>& next,
                       std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    const auto until = Clock::now() + timeout;
    std::string pending = next(), in;
    bool sending = !pending.empty();
    size_t off = 0;
    while (ok() && Clock::now() < until) {
      pollfd p{fd_, static_cast<short>(POLLIN | (sending ? POLLOUT : 0)), 0};
      if (::poll(&p, 1, 50) < 0) break;
      if (p.revents & (POLLIN | POLLHUP | POLLERR)) {
        char buf[65536];
        const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
        if (n <= 0) break;
        in.append(buf, static_cast<size_t>(n));
        sending = false;  // answered: the rest would not be read
        continue;
      }
      if (sending && (p.revents & POLLOUT)) {
        const ssize_t n = ::send(fd_, pending.data() + off, pending.size() - off, MSG_NOSIGNAL);
        if (n < 0) {
          sending = false;
          continue;
        }
        off += static_cast<size_t>(n);
        if (off == pending.size()) {
          pending = next();
          off = 0;
          sending = !pending.empty();
        }
      }
    }
    return in;
  }
  std::string Exchange(const std::string& request,
                       std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    bool sent = false;
    return Exchange([&] { return std::exchange(sent, true) ? std::string() : request; }, timeout);
  }

 private:
  int fd_ = -1;
};

// kB of a /proc/PID/status field ("VmRSS", "VmHWM").
long ProcStatusKb(pid_t pid, const std::string& field) {
  std::istringstream in(ReadFile("/proc/" + std::to_string(pid) + "/status"));
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(field + ":", 0) == 0) return std::atol(line.c_str() + field.size() + 1);
  return -1;
}

// The value of `series` (name{labels} as printed) in a scrape; 0 if absent.
double SeriesValue(const std::string& scrape, const std::string& series) {
  std::istringstream in(scrape);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(series + " ", 0) == 0) return std::atof(line.c_str() + series.size() + 1);
  return 0;
}

std::string StatusLine(const std::string& response) {
  return response.substr(0, response.find("\r\n"));
}

int CountOf(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

TEST(ServerHttpLimits, ChunkedBodyOverTheCapIs413WithBoundedMemory) {
  ServerProcess server({"--max-message-bytes=65536"});
  ASSERT_TRUE(server.started()) << server.Log();
  ASSERT_EQ(server.Http()->Get("/healthz")->status, 200);
  const long rss_before = ProcStatusKb(server.pid(), "VmRSS");
  // 52 MB in 64 KiB chunks, no Content-Length.
  int chunks = 0;
  const std::string chunk(64 << 10, 'a');
  Raw c(server.rest_port());
  ASSERT_TRUE(c.ok());
  const std::string answer = c.Exchange([&]() -> std::string {
    if (chunks == 0) {
      ++chunks;
      return "POST /v1/resolve HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\n"
             "Transfer-Encoding: chunked\r\n\r\n";
    }
    if (chunks > 800) return chunks++ == 801 ? "0\r\n\r\n" : "";
    ++chunks;
    char head[16];
    std::snprintf(head, sizeof head, "%zx\r\n", chunk.size());
    return head + chunk + "\r\n";
  });
  EXPECT_THAT(StatusLine(answer), StartsWith("HTTP/1.1 413")) << answer.substr(0, 300);
  EXPECT_THAT(answer, HasSubstr("--max-message-bytes"));
  EXPECT_LT(chunks, 800) << "the server read the whole body";
  const long peak = ProcStatusKb(server.pid(), "VmHWM");
  EXPECT_LT(peak - rss_before, 32 << 10) << "peak RSS grew by " << (peak - rss_before) << " kB";
  // Still serving.
  EXPECT_EQ(server.Http()->Get("/healthz")->status, 200);
}

TEST(ServerHttpLimits, HeaderFloodIs431WithBoundedMemory) {
  ServerProcess server;
  ASSERT_TRUE(server.started()) << server.Log();
  ASSERT_EQ(server.Http()->Get("/healthz")->status, 200);
  const long rss_before = ProcStatusKb(server.pid(), "VmRSS");
  // 100,000 x 1 KB header fields on one connection (100 MB).
  int sent = 0;
  Raw c(server.rest_port());
  ASSERT_TRUE(c.ok());
  const std::string answer = c.Exchange([&]() -> std::string {
    if (sent == 0) return ++sent, "GET /healthz HTTP/1.1\r\nHost: t\r\n";
    if (sent > 100'000) return sent++ == 100'001 ? "\r\n" : "";
    return "X-Flood-" + std::to_string(sent++) + ": " + std::string(1000, 'v') + "\r\n";
  });
  EXPECT_THAT(StatusLine(answer), StartsWith("HTTP/1.1 431")) << answer.substr(0, 300);
  EXPECT_LT(sent, 100'000) << "the server read every header";
  const long peak = ProcStatusKb(server.pid(), "VmHWM");
  EXPECT_LT(peak - rss_before, 32 << 10) << "peak RSS grew by " << (peak - rss_before) << " kB";

  // Many small fields: the count cap, not the byte cap.
  std::string many = "GET /healthz HTTP/1.1\r\nHost: t\r\n";
  for (int i = 0; i < 150; ++i) many += "a" + std::to_string(i) + ": b\r\n";
  Raw d(server.rest_port());
  const std::string refused = d.Exchange(many + "\r\n");
  EXPECT_THAT(StatusLine(refused), StartsWith("HTTP/1.1 431")) << refused;
  EXPECT_THAT(refused, HasSubstr("more than 100 header fields"));
  EXPECT_EQ(server.Http()->Get("/healthz")->status, 200);
}

TEST(ServerHttpLimits, SilentConnectionsDoNotStarveHealthz) {
  ServerProcess server;
  ASSERT_TRUE(server.started()) << server.Log();
  std::vector<std::unique_ptr<Raw>> silent;
  for (int i = 0; i < 64; ++i) {
    silent.push_back(std::make_unique<Raw>(server.rest_port()));
    ASSERT_TRUE(silent.back()->ok());
  }
  // While they sit, /healthz answers (generous bound: only catches a hang).
  for (int i = 0; i < 3; ++i) {
    HttpClientOptions o;
    o.timeout_s = 5;
    HttpClient http("127.0.0.1", server.rest_port(), o);
    auto res = http.Get("/healthz");
    ASSERT_TRUE(res) << "with 64 silent connections: " << http.error();
    EXPECT_EQ(res->status, 200);
  }
}

TEST(ServerHttpLimits, SlowRequestIsCutOffWith408AtTheRequestTimeout) {
  ServerProcess server({"--rest-request-timeout-s=2"});
  ASSERT_TRUE(server.started()) << server.Log();
  // One byte every 200 ms: each read makes progress, the request as a whole
  // would take ~44 s.
  const std::string request =
      "GET /healthz HTTP/1.1\r\nHost: t\r\nX-Slow: " + std::string(200, 's') + "\r\n\r\n";
  size_t i = 0;
  Raw slow(server.rest_port());
  ASSERT_TRUE(slow.ok());
  const std::string got = slow.Exchange(
      [&]() -> std::string {
        if (i > 0) std::this_thread::sleep_for(std::chrono::milliseconds(200));
        return i < request.size() ? std::string(1, request[i++]) : "";
      },
      std::chrono::seconds(15));
  EXPECT_THAT(StatusLine(got), StartsWith("HTTP/1.1 408")) << got;
  EXPECT_LT(i, request.size()) << "the whole slow request was read";
  EXPECT_EQ(server.Http()->Get("/healthz")->status, 200);
}

TEST(ServerHttpLimits, ConnectionsOverTheCapGet503AtOnceAndAreCounted) {
  ServerProcess server({"--rest-max-connections=8", "--metrics-port=0"});
  ASSERT_TRUE(server.started()) << server.Log();
  std::vector<std::unique_ptr<Raw>> held;
  for (int i = 0; i < 8; ++i) held.push_back(std::make_unique<Raw>(server.rest_port()));
  // Accepted in order: the ninth finds the cap reached and gets 503 without
  // sending anything.
  Raw ninth(server.rest_port());
  ASSERT_TRUE(ninth.ok());
  const std::string refused = ninth.Exchange([] { return std::string(); },
                                             std::chrono::seconds(5));
  EXPECT_THAT(StatusLine(refused), StartsWith("HTTP/1.1 503")) << refused;
  EXPECT_THAT(refused, HasSubstr("Retry-After: 1"));
  EXPECT_THAT(refused, HasSubstr("--rest-max-connections"));
  // A freed slot serves again.
  held.pop_back();
  int status = 0;
  for (int i = 0; i < 100 && status != 200; ++i) {
    auto res = server.Http()->Get("/healthz");
    status = res ? res->status : -1;
    if (status != 200) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(status, 200);
  auto scrape = server.Http(server.metrics_port())->Get("/metrics");
  ASSERT_TRUE(scrape);
  EXPECT_GE(SeriesValue(scrape->body, "cdr_http_refusals_total{reason=\"too_many_connections\"}"),
            1);
  EXPECT_GE(SeriesValue(scrape->body, "cdr_requests_total{code=\"UNAVAILABLE\",method=\"http\"}"),
            1);
}

TEST(ServerHttpLimits, ThreePipelinedRequestsGetThreeAnswersInOrder) {
  ServerProcess server;
  ASSERT_TRUE(server.started()) << server.Log();
  const std::string detect = ReadFile(ScenarioPath("h1-1"));
  Raw c(server.rest_port());
  ASSERT_TRUE(c.ok());
  const std::string got = c.Exchange(
      "GET /healthz HTTP/1.1\r\nHost: t\r\n\r\n"
      "POST /v1/detect HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\n"
      "Content-Length: " + std::to_string(detect.size()) + "\r\n\r\n" + detect +
      "GET /nowhere HTTP/1.1\r\nHost: t\r\nConnection: close\r\n\r\n");
  const size_t a = got.find("HTTP/1.1 200"), b = got.find("HTTP/1.1 200", a + 1),
               d = got.find("HTTP/1.1 404");
  ASSERT_NE(a, std::string::npos) << got;
  ASSERT_NE(b, std::string::npos) << got;
  ASSERT_NE(d, std::string::npos) << got;
  EXPECT_LT(a, b);
  EXPECT_LT(b, d);
  EXPECT_EQ(CountOf(got, "HTTP/1.1 "), 3) << got;
  EXPECT_THAT(got.substr(a, b - a), HasSubstr("\"live\""));
  EXPECT_THAT(got.substr(b, d - b), HasSubstr("\"currentPlan\""));
}

TEST(ServerHttpLimits, ClientClosingItsConnectionCancelsItsCall) {
  ServerProcess server({"--workers=1", "--queue-capacity=4"});
  ASSERT_TRUE(server.started()) << server.Log();
  const std::string hard = api::MessageToJson(VeryHardRequest(), false);  // ~3 s of search
  {
    Raw c(server.rest_port());
    ASSERT_TRUE(c.ok());
    c.Exchange("POST /v1/resolve HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\n"
               "Content-Length: " + std::to_string(hard.size()) + "\r\n\r\n" + hard,
               std::chrono::milliseconds(300));
  }  // closed, unanswered
  for (int i = 0; i < 200 && server.Log().find("code=CANCELLED") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_THAT(server.Log(), HasSubstr("method=Resolve code=CANCELLED"));
  // The only worker is free again.
  auto res = server.Http()->Post("/v1/detect", ReadFile(ScenarioPath("h1-1")), "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200) << res->body;
}

// Runs cdr-server with `flags` (it must exit at once); its exit code and output.
std::pair<int, std::string> RunServerExpectingExit(const std::string& flags) {
  const std::string cmd = std::string("timeout -s KILL 10 ") + CDR_SERVER_PATH +
                          " --grpc-port=0 --rest-port=0 --metrics-port=-1 " + flags + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return {-1, ""};
  std::string out;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int status = ::pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

void ExpectPortInUse(const std::string& flag) {
  const std::string port = flag.substr(flag.find('=') + 1);
  const auto [code, out] = RunServerExpectingExit(flag);
  EXPECT_EQ(code, 2) << flag << "\n" << out;
  EXPECT_THAT(out, HasSubstr("127.0.0.1:" + port + ": Address already in use")) << out;
  EXPECT_THAT(out, Not(HasSubstr(" ready:"))) << out;
}

TEST(ServerHttpLimits, RestPortInUseExitsTwoNamingThePort) {
  ServerProcess first;
  ASSERT_TRUE(first.started()) << first.Log();
  ExpectPortInUse("--rest-port=" + std::to_string(first.rest_port()));
  EXPECT_EQ(first.Http()->Get("/healthz")->status, 200);  // the first one still serves
}

TEST(ServerHttpLimits, HealthPortInUseExitsTwoNamingThePort) {
  ServerProcess first({"--health-port=0"});
  ASSERT_TRUE(first.started()) << first.Log();
  ExpectPortInUse("--health-port=" + std::to_string(first.health_port()));
  EXPECT_EQ(first.Http(first.health_port())->Get("/healthz")->status, 200);
}

TEST(ServerHttpLimits, HealthPortAnswersInPlaintextWhileRestIsTlsOnly) {
  TestPki pki;
  ASSERT_TRUE(pki.ok()) << pki.log();
  ServerProcess server({"--tls-cert=" + pki.Cert("server"), "--tls-key=" + pki.Key("server"),
                        "--tls-client-ca=" + pki.Cert("ca"), "--health-port=0"});
  ASSERT_TRUE(server.started()) << server.Log();
  ASSERT_GT(server.health_port(), 0);
  auto health = server.Http(server.health_port());
  auto res = health->Get("/healthz");
  ASSERT_TRUE(res) << health->error();
  EXPECT_EQ(res->status, 200);
  res = health->Get("/readyz");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  res = health->Post("/v1/resolve", "{}", "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 404) << "the health port serves no API";
  EXPECT_FALSE(server.Http()->Get("/healthz")) << "the REST port stays TLS-only";
  // The Dockerfile HEALTHCHECK's way: bash /dev/tcp, HTTP/1.0.
  Raw raw(server.health_port());
  EXPECT_THAT(raw.Exchange("GET /healthz HTTP/1.0\r\nHost: localhost\r\n\r\n"),
              StartsWith("HTTP/1.1 200"));
}

TEST(ServerHttpLimits, RefusalsBeforeTheDispatcherAreLoggedAndCounted) {
  ServerProcess server({"--metrics-port=0", "--max-message-bytes=4096"});
  ASSERT_TRUE(server.started()) << server.Log();
  auto http = server.Http();
  EXPECT_EQ(http->Post("/v1/resolve", {{"X-Request-Id", "ground-7"}}, "{bad", "application/json")
                ->status,
            400);
  EXPECT_EQ(http->Get("/v1/resolve")->status, 405);
  EXPECT_EQ(http->Get("/nowhere")->status, 404);
  EXPECT_EQ(http->Post("/v1/detect", std::string(10000, ' '), "application/json")->status, 413);
  Raw big(server.rest_port());
  EXPECT_THAT(StatusLine(big.Exchange("GET /healthz HTTP/1.1\r\nX-Big: " +
                                      std::string(20000, 'x') + "\r\n\r\n")),
              StartsWith("HTTP/1.1 431"));
  auto scrape = server.Http(server.metrics_port())->Get("/metrics");
  ASSERT_TRUE(scrape);
  const std::string& m = scrape->body;
  for (const char* reason :
       {"bad_json", "method_not_allowed", "not_found", "body_too_large", "headers_too_large"})
    EXPECT_EQ(SeriesValue(m, std::string("cdr_http_refusals_total{reason=\"") + reason + "\"}"), 1)
        << reason << "\n" << m;
  EXPECT_EQ(SeriesValue(m, "cdr_requests_total{code=\"INVALID_ARGUMENT\",method=\"Resolve\"}"), 2);
  EXPECT_EQ(SeriesValue(m, "cdr_requests_total{code=\"NOT_FOUND\",method=\"http\"}"), 1);
  EXPECT_EQ(SeriesValue(m, "cdr_requests_total{code=\"INVALID_ARGUMENT\",method=\"Detect\"}"), 1);
  EXPECT_EQ(SeriesValue(m, "cdr_requests_total{code=\"INVALID_ARGUMENT\",method=\"http\"}"), 1);

  // One line each, with an RFC 3339 UTC time and a request id (the client's
  // when it sent one).
  const std::string log = server.Log();
  EXPECT_THAT(log, HasSubstr("request_id=ground-7 refused=bad_json"));
  for (const char* reason : {"refused=method_not_allowed", "refused=not_found",
                             "refused=body_too_large", "refused=headers_too_large"})
    EXPECT_THAT(log, HasSubstr(reason));
  std::istringstream lines(log);
  std::string line;
  const std::regex stamped(R"(^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z cdr-server: .*)");
  int request_lines = 0;
  while (std::getline(lines, line)) {
    if (line.find("cdr-server: ") == std::string::npos) continue;  // e.g. gRPC's own
    EXPECT_TRUE(std::regex_match(line, stamped)) << line;
    if (line.find("cdr-server: request ") != std::string::npos) {
      ++request_lines;
      EXPECT_THAT(line, HasSubstr(" request_id="));
    }
  }
  EXPECT_EQ(request_lines, 5) << log;
}

bool Ipv6LoopbackWorks() {
  const int fd = ::socket(AF_INET6, SOCK_STREAM, 0);
  if (fd < 0) return false;
  sockaddr_in6 a{};
  a.sin6_family = AF_INET6;
  a.sin6_addr = in6addr_loopback;
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(fd);
  return ok;
}

TEST(ServerHttpLimits, EveryPortServesOnIpv6LoopbackWithOrWithoutBrackets) {
  if (!Ipv6LoopbackWorks()) GTEST_SKIP() << "no IPv6 loopback on this machine";
  for (const std::string host : {"::1", "[::1]"}) {
    SCOPED_TRACE(host);
    ServerProcess server({"--host=" + host, "--metrics-port=0"});
    ASSERT_TRUE(server.started()) << server.Log();
    for (int port : {server.rest_port(), server.metrics_port()}) {
      HttpClient http("::1", port);
      auto res = http.Get(port == server.metrics_port() ? "/metrics" : "/healthz");
      ASSERT_TRUE(res) << port << ": " << http.error();
      EXPECT_EQ(res->status, 200);
    }
    auto channel = grpc::CreateChannel("[::1]:" + std::to_string(server.grpc_port()),
                                       grpc::InsecureChannelCredentials());
    grpc::ClientContext ctx;
    ctx.set_deadline(In(5'000));
    grpc::health::v1::HealthCheckRequest req;
    grpc::health::v1::HealthCheckResponse resp;
    const grpc::Status s = grpc::health::v1::Health::NewStub(channel)->Check(&ctx, req, &resp);
    EXPECT_TRUE(s.ok()) << s.error_message() << "\n" << server.Log();
  }
}

TEST(ServerHttpLimits, SilentRestConnectionsLeaveFileDescriptorsForGrpc) {
  ServerProcess server({}, /*max_open_files=*/256);
  ASSERT_TRUE(server.started()) << server.Log();
  EXPECT_THAT(server.Log(), HasSubstr("lowered to 64"));
  std::vector<std::unique_ptr<Raw>> silent;
  for (int i = 0; i < 250; ++i) silent.push_back(std::make_unique<Raw>(server.rest_port()));
  auto detect = [&] {
    grpc::ChannelArguments args;
    args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);  // a new connection
    auto stub = v1::ConflictResolutionService::NewStub(grpc::CreateCustomChannel(
        server.grpc_address(), grpc::InsecureChannelCredentials(), args));
    grpc::ClientContext ctx;
    ctx.set_deadline(In(3'000));  // generous: the call takes milliseconds
    v1::DetectResponse resp;
    return stub->Detect(&ctx, LoadDetect("h1-1"), &resp);
  };
  grpc::Status s = detect();
  EXPECT_TRUE(s.ok()) << "with 250 silent REST connections: " << s.error_message();
  silent.clear();
  s = detect();
  EXPECT_TRUE(s.ok()) << "after they closed: " << s.error_message();
  int status = 0;
  for (int i = 0; i < 100 && status != 200; ++i) {
    auto res = server.Http()->Get("/healthz");
    status = res ? res->status : -1;
    if (status != 200) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(status, 200);
}

}  // namespace
}  // namespace cdr::server_test
