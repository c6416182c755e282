// REST/JSON gateway on its own port (cpp-httplib): the cdr.v1 messages in
// protobuf's JSON mapping (api/json.h), through the same Dispatcher as gRPC.
//
//   POST /v1/detect   DetectRequest JSON  -> DetectResponse JSON
//   POST /v1/resolve  ResolveRequest JSON -> ResolveResponse JSON
//   GET  /healthz     200 while the process runs (liveness)
//   GET  /readyz      200 when ready, 503 while draining (readiness)
//
// Deadline: `?timeout=S` or a `Timeout: S` header (seconds; "250ms" and "2s"
// accepted). Errors have the body {"code": "<STATUS_CODE>", "message": "..."}
// and the status 400 (bad JSON: the parser's message; INVALID_ARGUMENT),
// 404 (unknown path), 405 (wrong method, with Allow), 413 (body over
// --max-message-bytes), 503 + Retry-After (queue full, draining),
// 504 (DEADLINE_EXCEEDED), 499 (CANCELLED), 500 (other).
// Handlers catch every exception.
#ifndef CDR_SERVER_REST_GATEWAY_H_
#define CDR_SERVER_REST_GATEWAY_H_

#include <functional>
#include <memory>
#include <thread>

#include "absl/status/statusor.h"
#include "server/dispatcher.h"
#include "server/options.h"

namespace httplib {
class Server;
struct Request;
struct Response;
}  // namespace httplib

namespace cdr::server {

class RestGateway {
 public:
  // `dispatcher` must outlive the gateway; `ready` answers /readyz. With
  // `tls.enabled()` the port speaks HTTPS only (cpp-httplib's SSLServer; files
  // checked beforehand by LoadTlsMaterial), with `tls.mutual()` it completes
  // a handshake only with a client certificate signed by the client CA.
  RestGateway(Dispatcher* dispatcher, const RestOptions& options, int max_body_bytes,
              std::function<bool()> ready, const TlsOptions& tls = {});
  ~RestGateway();  // Stop()

  // Binds host:port (0 = ephemeral) and serves on a background thread.
  // Returns the bound port. Errors: kUnavailable when the port cannot be
  // bound; kInvalidArgument when the TLS files cannot be loaded.
  absl::StatusOr<int> Start();

  // Stops accepting and joins the listener (requests in progress finish). Idempotent.
  void Stop();

 private:
  void Route(const char* method, const httplib::Request& req, httplib::Response& res);

  Dispatcher* dispatcher_;
  RestOptions options_;
  int max_body_bytes_;
  std::function<bool()> ready_;
  std::unique_ptr<httplib::Server> http_;
  std::thread thread_;
};

// The HTTP status for an absl/gRPC status code (see the table above).
int HttpStatusFor(absl::StatusCode code);

// Parses a timeout value: "1.5" or "1.5s" (seconds), "250ms". Errors: kInvalidArgument.
absl::StatusOr<absl::Duration> ParseTimeout(const std::string& text);

}  // namespace cdr::server

#endif  // CDR_SERVER_REST_GATEWAY_H_
