// Runs Detect/Resolve requests on the worker pool for any transport (gRPC,
// REST): one code path, api::DetectRequestProto / api::ResolveRequestProto
// with a base ResolverOptions carrying the caps, the call's deadline and its
// cancel flag. The calling (I/O) thread only waits; it never computes.
// Records one metrics sample and writes one log line per request.
#ifndef CDR_SERVER_DISPATCHER_H_
#define CDR_SERVER_DISPATCHER_H_

#include <atomic>
#include <functional>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "cdr/v1/cdr.pb.h"
#include "server/metrics.h"
#include "server/options.h"
#include "server/worker_pool.h"

namespace cdr::server {

// What the transport knows about one call.
struct CallContext {
  // The caller's deadline (gRPC deadline, REST timeout); InfiniteFuture = none,
  // then LimitOptions::default_timeout applies.
  absl::Time deadline = absl::InfiniteFuture();
  // Polled while the call waits; true = the client went away (may be empty).
  std::function<bool()> is_cancelled;
  std::string peer;  // for the log line
  // For the log line; empty = the dispatcher makes one (NewRequestId()).
  std::string request_id;
};

// Writes one line (no trailing newline) somewhere; must be thread-safe.
using LogSink = std::function<void(const std::string&)>;
// Standard error, each line prefixed with its RFC 3339 UTC time
// ("2025-01-31T12:00:00.123Z ").
LogSink StderrLogSink();

// A request id unique in this process and unlikely to repeat across
// restarts: 8 hex digits fixed at startup, '-', a counter ("3f2a9c01-42").
std::string NewRequestId();

// The one log line of a request, for every transport:
//   cdr-server: request method=M code=C latency_ms=.. queue_ms=.. termination=T
//   search_depth=.. pc_checks=.. peer=P request_id=ID [refused=R] [error="..."]
// `refused` names why a request was refused before the dispatcher (e.g.
// "body_too_large"); empty for a dispatched one.
std::string RequestLogLine(const RequestRecord& rec, const CallContext& ctx,
                           const absl::Status& status, const std::string& refused = "");

class Dispatcher {
 public:
  // `pool` and `metrics` must outlive the dispatcher, and `metrics` the pool's
  // workers (jobs left running past a grace period touch only those two).
  Dispatcher(WorkerPool* pool, Metrics* metrics, const LimitOptions& limits, LogSink log);

  // The engine's answer, or:
  //   kUnavailable        draining (shutdown begun);
  //   kResourceExhausted  the work queue is full;
  //   kInvalidArgument    malformed request or over a cap (message names field and cap);
  //   kDeadlineExceeded   the call's deadline passed (queued, or the search stopped on it);
  //   kCancelled          the client cancelled (the search stops on the flag).
  // `method` labels the metrics and the log ("Resolve", "ResolveStream").
  absl::StatusOr<v1::ResolveResponse> Resolve(const v1::ResolveRequest& request,
                                              const CallContext& ctx,
                                              const std::string& method = "Resolve");
  absl::StatusOr<v1::DetectResponse> Detect(const v1::DetectRequest& request,
                                            const CallContext& ctx);

  // From now on every call answers kUnavailable; calls already accepted finish.
  void StartDraining() { draining_.store(true); }
  bool draining() const { return draining_.load(); }

 private:
  template <typename Response, typename Request, typename Fn>
  absl::StatusOr<Response> Run(const std::string& method, const Request& request,
                               const CallContext& ctx, Fn engine);

  WorkerPool* pool_;
  Metrics* metrics_;
  LimitOptions limits_;
  ResolverOptions base_;
  LogSink log_;
  std::atomic<bool> draining_{false};
  std::atomic<int> inflight_{0};
};

}  // namespace cdr::server

#endif  // CDR_SERVER_DISPATCHER_H_
