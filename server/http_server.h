// An HTTP/1.1 server with hard limits (Boost.Beast over Asio): a fixed set of
// event-loop threads serves every connection, so an open, idle or slow
// connection costs a socket and a few KiB, never a thread. Handlers answer
// asynchronously from any thread; responses on one connection go out in
// request order (pipelining), one request at a time.
//
// Limits (HttpLimits), each refused through the `refuse` hook, which writes
// the body (and logs / counts it):
//   header bytes or header count over the cap        431, connection closed
//   body over the cap, Content-Length or chunked      413, connection closed
//   more open connections than the cap                503 at once, closed
//                                                     (TLS: closed at once)
//   a request not complete within request_timeout     408, closed
//   malformed HTTP                                    400, closed
// and a connection with no request in progress is closed after idle_timeout.
// While a handler runs the connection is watched: the client closing it sets
// HttpCall::client_gone().
#ifndef CDR_SERVER_HTTP_SERVER_H_
#define CDR_SERVER_HTTP_SERVER_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"

namespace cdr::server {

struct HttpLimits {
  int max_connections = 256;        // open connections; beyond: 503 and close at once
  int max_header_bytes = 16 << 10;  // request line + header fields; beyond: 431
  int max_header_count = 100;       // header fields; beyond: 431
  int64_t max_body_bytes = 4 << 20; // whatever the transfer encoding; beyond: 413
  // No request in progress (before the first, between keep-alive requests)
  // and nothing received for this long: the connection is closed.
  absl::Duration idle_timeout = absl::Seconds(5);
  // From a request's first byte to its last (slowloris bound); also the TLS
  // handshake's and a response write's limit. Beyond: 408 and close.
  absl::Duration request_timeout = absl::Seconds(10);
};

// PEM texts (already checked, server/tls.h); empty cert = plaintext. With a
// client CA the TLS handshake fails without a client certificate it signed.
struct HttpTls {
  std::string cert_pem, key_pem, client_ca_pem;
  bool enabled() const { return !cert_pem.empty(); }
};

struct HttpServerOptions {
  std::string name = "http";  // in error messages, e.g. "rest"
  std::string host = "127.0.0.1";  // IP address or name; "[::1]" is accepted as "::1"
  int port = 0;                    // 0 = ephemeral
  int threads = 2;                 // event-loop threads (>= 1)
  HttpLimits limits;
  HttpTls tls;
};

struct HttpRequest {
  std::string method;  // "GET", as sent
  std::string target;  // "/v1/resolve?timeout=2"
  std::string path;    // "/v1/resolve"
  std::string query;   // "timeout=2" (undecoded)
  std::vector<std::pair<std::string, std::string>> headers;  // in order, as sent
  std::string body;    // de-chunked
  std::string peer;    // "ipv4:127.0.0.1:40000", "ipv6:[::1]:40000"

  // The first header named `name` (case-insensitive), or null.
  const std::string* Header(std::string_view name) const;
  // The percent-decoded value of query parameter `name`, if present.
  std::optional<std::string> Query(std::string_view name) const;
};

struct HttpResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::vector<std::pair<std::string, std::string>> headers;
  std::string body;
};

// One request being answered.
class HttpCall {
 public:
  explicit HttpCall(HttpRequest request)
      : request(std::move(request)), gone_(std::make_shared<std::atomic<bool>>(false)) {}
  HttpRequest request;
  // True once the client closed (or reset) its connection: the answer can
  // go nowhere. Thread-safe.
  bool client_gone() const { return gone_->load(); }
  void set_client_gone() { gone_->store(true); }
  // The same flag, for an API that takes a shared cancel flag.
  const std::shared_ptr<std::atomic<bool>>& gone_flag() const { return gone_; }

 private:
  std::shared_ptr<std::atomic<bool>> gone_;
};

// Sends the answer to one call. Call it exactly once, from any thread, before
// the server is destroyed (dropping it unanswered closes the connection).
using HttpResponder = std::function<void(HttpResponse)>;
using HttpHandler = std::function<void(std::shared_ptr<HttpCall>, HttpResponder)>;

// A request refused by the server itself (see the table above).
struct HttpRefusal {
  int status = 0;      // 400, 408, 413, 431, 503
  std::string reason;  // "bad_request", "request_timeout", "body_too_large",
                       // "headers_too_large", "too_many_connections"
  std::string detail;  // for the message, e.g. "body over the cap 65536 bytes"
  std::string peer;
  std::string method, path;  // when the request line was read, else empty
};
// Must be thread-safe and cheap; returns the response to send (the server
// sets the status and adds Connection: close).
using HttpRefuse = std::function<HttpResponse(const HttpRefusal&)>;

class HttpServer {
 public:
  HttpServer(HttpServerOptions options, HttpHandler handler, HttpRefuse refuse);
  ~HttpServer();  // Stop()
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Binds host:port (exclusively: a port another socket listens on is an
  // error, whatever its options) and starts serving. Returns the bound port.
  // Errors: kUnavailable naming the address, e.g. "rest: cannot listen on
  // 127.0.0.1:8080: Address already in use"; kInvalidArgument for bad TLS PEM.
  absl::StatusOr<int> Start();

  // Stops accepting, closes every connection and joins the threads.
  // Idempotent. Responders called afterwards do nothing.
  void Stop();

  int open_connections() const;
  // Requests handed to the handler whose answers are not yet written.
  int calls_in_progress() const;

  struct Impl;  // the io_context, acceptor and counters (http_server.cc)

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace cdr::server

#endif  // CDR_SERVER_HTTP_SERVER_H_
