// The server's Prometheus metrics (names in base units) and, optionally, the
// pull endpoint serving them at /metrics. Every method is thread-safe.
#ifndef CDR_SERVER_METRICS_H_
#define CDR_SERVER_METRICS_H_

#include <atomic>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"

namespace prometheus {
class Registry;
class Gauge;
class Histogram;
template <typename T> class Family;
class Counter;
}  // namespace prometheus

namespace cdr::server {

class HttpServer;

// The RPCs a call can be shed from before any work, and the codes of a shed
// call: the fixed keys of Metrics::RecordShed.
enum class ShedMethod { kDetect, kResolve, kResolveStream };
enum class ShedCode { kResourceExhausted, kUnavailable };
inline constexpr int kShedMethods = 3;
inline constexpr int kShedCodes = 2;
const char* ShedMethodName(ShedMethod m);  // "Detect", "Resolve", "ResolveStream"
const char* ShedCodeName(ShedCode c);      // "RESOURCE_EXHAUSTED", "UNAVAILABLE"

// What one finished request contributes.
struct RequestRecord {
  std::string method;          // "Detect", "Resolve", "ResolveStream" (per message)
  std::string code;            // absl/gRPC code name, e.g. "OK", "RESOURCE_EXHAUSTED"
  absl::Duration latency;      // receipt to answer
  bool ran = false;            // the engine ran and answered (fields below are set)
  absl::Duration queue_wait;   // submission to the start on a worker
  std::string termination;     // Resolve: "TERMINATION_RESOLVED", ...; empty for Detect
  uint64_t search_depth = 0;
  uint64_t pc_checks = 0;
  bool conflict = false;       // the current plan conflicts
  uint64_t cost_bytes = 0;     // the admission's memory estimate; 0 if refused before it
};

class Metrics {
 public:
  // Registers every family; `version` labels cdr_build_info.
  explicit Metrics(const std::string& version);
  ~Metrics();

  void Record(const RequestRecord& r);
  // What Record does for a call shed before any work (latency only), without
  // a lock or an allocation once each series exists: the same
  // cdr_requests_total{method, code} and cdr_request_duration_seconds{method}
  // series, looked up on first use and kept.
  void RecordShed(ShedMethod method, ShedCode code, absl::Duration latency);
  // One more job accepted by the worker pool (cdr_pool_jobs_total): a call
  // refused before it does not count.
  void CountPoolJob();
  // A request refused before it reached the dispatcher (REST: bad JSON, 404,
  // 405, 413, 431, 408, 503 at the connection cap): one more
  // cdr_requests_total{method, code} (method "http" when the path names no
  // RPC) and cdr_http_refusals_total{reason} (reason e.g. "body_too_large").
  void RecordRefusal(const std::string& method, const std::string& code,
                     const std::string& reason);
  void SetQueueDepth(double n);
  void SetInflight(double n);
  void SetWorkers(double n);
  void SetMemoryReserved(double bytes);  // bytes admitted requests hold in the budget
  void SetMemoryBudget(double bytes);    // the budget's capacity
  void SetOpenStreams(double n);         // ResolveStream calls open

  // Serves GET /metrics (Prometheus text format) on host:port (0 = ephemeral;
  // IPv6 too) until destruction, on server/http_server.h with small caps.
  // Returns the bound port. Errors: kUnavailable when the port cannot be bound.
  absl::StatusOr<int> Serve(const std::string& host, int port);

 private:
  std::shared_ptr<prometheus::Registry> registry_;
  std::unique_ptr<HttpServer> http_;
  prometheus::Family<prometheus::Counter>* requests_;
  prometheus::Family<prometheus::Histogram>* duration_;
  prometheus::Family<prometheus::Counter>* resolutions_;
  prometheus::Family<prometheus::Counter>* refusals_;
  prometheus::Histogram* queue_wait_;
  prometheus::Histogram* search_depth_;
  prometheus::Histogram* pc_checks_;
  prometheus::Counter* conflicts_;
  prometheus::Gauge* queue_depth_;
  prometheus::Gauge* inflight_;
  prometheus::Gauge* workers_;
  prometheus::Gauge* memory_reserved_;
  prometheus::Gauge* memory_budget_;
  prometheus::Gauge* open_streams_;
  prometheus::Counter* pool_jobs_;
  std::atomic<prometheus::Counter*> shed_requests_[kShedMethods][kShedCodes] = {};
  std::atomic<prometheus::Histogram*> shed_duration_[kShedMethods] = {};
};

}  // namespace cdr::server

#endif  // CDR_SERVER_METRICS_H_
