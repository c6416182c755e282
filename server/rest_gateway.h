// REST/JSON gateway (server/http_server.h): the cdr.v1 messages in
// protobuf's JSON mapping (api/json.h), through the same Dispatcher as gRPC.
//
//   POST /v1/detect   DetectRequest JSON  -> DetectResponse JSON
//   POST /v1/resolve  ResolveRequest JSON -> ResolveResponse JSON
//   POST /v1/sector/detect   DetectSectorRequest JSON  -> DetectSectorResponse JSON
//   POST /v1/sector/resolve  ResolveSectorRequest JSON -> ResolveSectorResponse JSON
//   GET  /healthz     200 while the process runs (liveness)
//   GET  /readyz      200 when ready, 503 while draining (readiness)
// (the health port serves the last two only).
//
// Deadline: `?timeout=S` or a `Timeout: S` header (seconds; "250ms" and "2s"
// accepted). A client that closes its connection cancels its call. Errors
// have the body {"code": "<STATUS_CODE>", "message": "..."} and the status
// 400 (bad JSON: the parser's message; malformed HTTP; INVALID_ARGUMENT),
// 404 (unknown path), 405 (wrong method, with Allow), 408 (request not
// complete within --rest-request-timeout-s), 413 (body over
// --max-message-bytes, chunked or not), 431 (header fields over
// --rest-max-headers / --rest-max-header-bytes), 503 + Retry-After (queue
// full, draining, over --rest-max-connections), 504 (DEADLINE_EXCEEDED), 499
// (CANCELLED), 500 (other). Every answer carries X-Request-Id (the client's,
// when it sent a sane one); every refusal before the dispatcher is logged and
// counted (Metrics::RecordRefusal).
#ifndef CDR_SERVER_REST_GATEWAY_H_
#define CDR_SERVER_REST_GATEWAY_H_

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "server/dispatcher.h"
#include "server/http_server.h"
#include "server/metrics.h"
#include "server/options.h"
#include "server/tls.h"

namespace cdr::server {

class BlockingRunner;

class RestGateway {
 public:
  enum class Routes {
    kAll,         // the REST port: the API and the probes
    kProbesOnly,  // the health port: /healthz and /readyz
  };

  // `dispatcher` (may be null with kProbesOnly) and `metrics` must outlive
  // the gateway; `ready` answers /readyz. `max_calls`: API calls in flight at
  // once (each waits on a thread of its own); beyond, 503 RESOURCE_EXHAUSTED.
  RestGateway(Dispatcher* dispatcher, Metrics* metrics, HttpServerOptions http,
              std::function<bool()> ready, LogSink log, Routes routes = Routes::kAll,
              int max_calls = 64);
  ~RestGateway();  // Stop()

  // Binds host:port (0 = ephemeral, exclusively) and serves. Returns the
  // bound port. Errors: kUnavailable naming the address when it cannot be
  // bound; kInvalidArgument when the TLS material cannot be used.
  absl::StatusOr<int> Start();

  // Cancels the calls in flight (they answer 499 within milliseconds, their
  // engine work stops on the cancel flag), lets the answers go out, then
  // closes every connection. Idempotent.
  void Stop();

 private:
  void Handle(std::shared_ptr<HttpCall> call, HttpResponder respond);
  // Logs and counts a refusal; its response (status set, X-Request-Id).
  HttpResponse Refuse(int status, const absl::Status& error, const std::string& method,
                      const std::string& reason, const std::string& peer,
                      const std::string& request_id);

  Dispatcher* dispatcher_;
  Metrics* metrics_;
  std::function<bool()> ready_;
  LogSink log_;
  Routes routes_;
  std::atomic<bool> stopping_{false};
  std::unique_ptr<BlockingRunner> runner_;
  std::unique_ptr<HttpServer> http_;
};

// The HTTP server options of the REST port: `rest`'s bind and limits, the
// body cap, and TLS when `tls` has a certificate.
HttpServerOptions RestHttpOptions(const RestOptions& rest, int max_body_bytes,
                                  const TlsMaterial& tls);
// The health port's: plaintext, one thread, small caps (probes only).
HttpServerOptions HealthHttpOptions(const HealthOptions& health, const RestOptions& rest);

// The HTTP status for an absl/gRPC status code (see the table above).
int HttpStatusFor(absl::StatusCode code);

// Parses a timeout value: "1.5" or "1.5s" (seconds), "250ms". Errors: kInvalidArgument.
absl::StatusOr<absl::Duration> ParseTimeout(const std::string& text);

}  // namespace cdr::server

#endif  // CDR_SERVER_REST_GATEWAY_H_
