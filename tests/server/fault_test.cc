// cdr-server against misbehaving clients: connections that never send (raw
// TCP, held open) on the gRPC and REST ports, and a stream cancelled in the
// middle of a search. Unary-call cancellation and deadlines are in
// robustness_test.cc.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/server/server_harness.h"

namespace cdr::server_test {
namespace {

using ::testing::HasSubstr;

// A TCP connection to 127.0.0.1:port that sends nothing; closed on destruction.
class SilentConnection {
 public:
  explicit SilentConnection(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~SilentConnection() { ::close(fd_); }
  bool connected() const { return connected_; }
  // True when the server closed the connection (EOF or reset) within `timeout_ms`.
  bool ClosedByServerWithin(int timeout_ms) const {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return false;
    char c;
    return ::recv(fd_, &c, 1, 0) <= 0;
  }

 private:
  int fd_ = -1;
  bool connected_ = false;
};

bool CheapResolveOk(const ServerProcess& server) {
  grpc::ClientContext ctx;
  ctx.set_deadline(In(10'000));
  v1::ResolveResponse resp;
  return server.Stub()->Resolve(&ctx, CheapResolveRequest(), &resp).ok();
}

int RestDetectStatus(const ServerProcess& server) {
  auto res = server.Http()->Post("/v1/detect", ReadFile(ScenarioPath("h1-1")), "application/json");
  return res ? res->status : -1;
}

TEST(ServerFault, SilentConnectionsDoNotStopOthersAndRestClosesThemAfterTheIdleTimeout) {
  ServerProcess server({"--rest-threads=4", "--rest-idle-timeout-s=1"});
  ASSERT_TRUE(server.started()) << server.Log();
  std::vector<std::unique_ptr<SilentConnection>> grpc_silent, rest_silent;
  for (int i = 0; i < 16; ++i) {
    grpc_silent.push_back(std::make_unique<SilentConnection>(server.grpc_port()));
    ASSERT_TRUE(grpc_silent.back()->connected());
  }
  for (int i = 0; i < 3; ++i) {
    rest_silent.push_back(std::make_unique<SilentConnection>(server.rest_port()));
    ASSERT_TRUE(rest_silent.back()->connected());
  }
  // Others are served while the silent connections are held.
  EXPECT_TRUE(CheapResolveOk(server));
  EXPECT_EQ(RestDetectStatus(server), 200);
  // REST drops each silent connection after --rest-idle-timeout-s (1 s).
  for (auto& c : rest_silent) EXPECT_TRUE(c->ClosedByServerWithin(5'000));
  EXPECT_TRUE(CheapResolveOk(server));

  // More silent connections than REST event-loop threads: they hold no
  // thread, a new REST client is served.
  rest_silent.clear();
  for (int i = 0; i < 8; ++i) rest_silent.push_back(std::make_unique<SilentConnection>(server.rest_port()));
  EXPECT_TRUE(CheapResolveOk(server)) << "gRPC is not held up by REST's threads";
  EXPECT_EQ(RestDetectStatus(server), 200);
  for (auto& c : rest_silent) EXPECT_TRUE(c->ClosedByServerWithin(5'000));
  EXPECT_EQ(server.WaitExit(std::chrono::milliseconds(0)), -1) << "the server exited";
}

TEST(ServerCancel, CancelledStreamStopsItsSearchAndFreesTheWorker) {
  ServerProcess server({"--workers=1", "--queue-capacity=4", "--metrics-port=0"});
  ASSERT_TRUE(server.started()) << server.Log();
  auto stub = server.Stub();
  grpc::ClientContext ctx;
  ctx.set_deadline(In(30'000));
  auto stream = stub->ResolveStream(&ctx);
  v1::ResolveStreamRequest message;
  *message.mutable_request() = VeryHardRequest();
  ASSERT_TRUE(stream->Write(message));  // a multi-second search
  ASSERT_TRUE(WaitForMetricAtLeast(server, "cdr_inflight_requests", 1)) << server.Log();
  ctx.TryCancel();
  EXPECT_EQ(stream->Finish().error_code(), grpc::StatusCode::CANCELLED);
  // The only worker is free at once (the full search takes seconds).
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(CheapResolveOk(server));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(1000));
  for (int i = 0; i < 100 && server.Log().find("method=ResolveStream code=CANCELLED") ==
                                 std::string::npos;
       ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_THAT(server.Log(), HasSubstr("method=ResolveStream code=CANCELLED"));
}

}  // namespace
}  // namespace cdr::server_test
