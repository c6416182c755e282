// Runs Detect/Resolve requests on the worker pool for any transport (gRPC,
// REST): one code path. Admission happens on the calling (I/O) thread and
// costs microseconds when the answer is "no": draining, a full queue, the
// caps, the request's estimated memory (core/resolver/request_cost.h) over
// the per-request budget, or over what is left of the process-wide memory
// budget. An admitted request reserves its memory and runs on a worker; the
// I/O thread never computes. Records one metrics sample and writes one log
// line per request.
//
// Deadlines: the engine stops a safety margin before the call's deadline
// (EngineDeadline), so that a search cut short by the deadline still answers
// in time — LIMIT_REACHED with the least-risk candidate, marked unsafe, the
// same as options.timeout_s gives — instead of a bare DEADLINE_EXCEEDED.
// DEADLINE_EXCEEDED remains for a call with no time left to answer (its
// deadline passed while it was queued or while the intruders were predicted,
// or the answer came too late).
#ifndef CDR_SERVER_DISPATCHER_H_
#define CDR_SERVER_DISPATCHER_H_

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_set>

#include "absl/functional/function_ref.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "cdr/v1/cdr.pb.h"
#include "server/memory_budget.h"
#include "server/metrics.h"
#include "server/options.h"
#include "server/worker_pool.h"

namespace cdr::server {

// What the transport knows about one call.
struct CallContext {
  // The caller's deadline (gRPC deadline, REST timeout); InfiniteFuture = none,
  // then LimitOptions::default_timeout applies.
  absl::Time deadline = absl::InfiniteFuture();
  // Blocking calls only: polled while the call waits; true = the client went
  // away (may be empty).
  std::function<bool()> is_cancelled;
  // Asynchronous calls: the transport sets it when the client goes away or
  // the call's deadline fires (may be null: the dispatcher makes one).
  std::shared_ptr<std::atomic<bool>> cancelled;
  std::string peer;  // for the log line
  // For the log line; empty = the dispatcher makes one (NewRequestId()).
  std::string request_id;
};

// The engine's deadline for a call with `deadline` received at `start`: a
// margin of a tenth of the call's time, at least 2 ms and at most 250 ms,
// before it (InfiniteFuture stays so), for the answer's way back. The
// engine keeps its own margin inside that for the least-risk candidate and
// its evidence (core/resolver/resolver.h).
absl::Time EngineDeadline(absl::Time start, absl::Time deadline);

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
//   search_depth=.. pc_checks=.. cost_mib=.. peer=P request_id=ID [refused=R] [error="..."]
// cost_mib is the admission's memory estimate (0.0 for a call refused before it).
// `refused` names why a request was refused before the dispatcher (e.g.
// "body_too_large"); empty for a dispatched one.
std::string RequestLogLine(const RequestRecord& rec, const CallContext& ctx,
                           const absl::Status& status, const std::string& refused = "");

class Dispatcher {
 public:
  template <typename Response>
  using Done = std::function<void(absl::StatusOr<Response>)>;

  // `pool` and `metrics` must outlive the dispatcher, and `metrics` the pool's
  // workers (jobs left running past a grace period touch only those two).
  // `limits` as returned by EffectiveLimits for the pool's worker count.
  Dispatcher(WorkerPool* pool, Metrics* metrics, const LimitOptions& limits, LogSink log);
  // CancelAll(), then waits (up to 5 s) for the admitted calls to end.
  ~Dispatcher();

  // Runs the request and calls `done` exactly once with the engine's answer, or:
  //   kUnavailable        draining (shutdown begun), or cancelled by the shutdown;
  //   kResourceExhausted  the work queue is full, the process memory budget
  //                       is taken, or the engine ran out of memory;
  //   kInvalidArgument    malformed request, over a cap, or needing more
  //                       memory than one request may (the message names the
  //                       fields, the estimate and the budget);
  //   kDeadlineExceeded   no time left to answer (see above);
  //   kCancelled          the client cancelled (every stage of the engine stops on it).
  // Never blocks: a refusal calls `done` before returning; an admitted call
  // calls it on the worker, once the worker counts as idle again. `method`
  // labels the metrics and the log ("Resolve", "ResolveStream").
  void ResolveAsync(const v1::ResolveRequest& request, const CallContext& ctx,
                    const std::string& method, Done<v1::ResolveResponse> done);
  void DetectAsync(const v1::DetectRequest& request, const CallContext& ctx,
                   Done<v1::DetectResponse> done);
  // Sector mode (api/sector.h), the same way: over --max-sector-aircraft is
  // kInvalidArgument naming sector.aircraft and the flag; admission by
  // EstimateSectorCost (core/sector/sector_cost.h). Methods "DetectSector",
  // "ResolveSector".
  void DetectSectorAsync(const v1::DetectSectorRequest& request, const CallContext& ctx,
                         Done<v1::DetectSectorResponse> done);
  void ResolveSectorAsync(const v1::ResolveSectorRequest& request, const CallContext& ctx,
                          Done<v1::ResolveSectorResponse> done);

  // The same, waiting for the answer (REST): the calling thread only waits.
  absl::StatusOr<v1::ResolveResponse> Resolve(const v1::ResolveRequest& request,
                                              const CallContext& ctx,
                                              const std::string& method = "Resolve");
  absl::StatusOr<v1::DetectResponse> Detect(const v1::DetectRequest& request,
                                            const CallContext& ctx);
  absl::StatusOr<v1::DetectSectorResponse> DetectSector(const v1::DetectSectorRequest& request,
                                                        const CallContext& ctx);
  absl::StatusOr<v1::ResolveSectorResponse> ResolveSector(
      const v1::ResolveSectorRequest& request, const CallContext& ctx);

  // Counts and logs a call the transport refused before the dispatcher saw
  // it (e.g. the open-stream cap).
  void RecordRefusal(const std::string& method, const absl::Status& status,
                     const std::string& peer);
  // The refusal a call would get now whatever it asks — UNAVAILABLE while
  // draining, RESOURCE_EXHAUSTED while the work queue is full — counted and
  // logged (rate-limited) as RecordRefusal does; OK otherwise. Lets a
  // transport shed a call before it parses or copies the request, and costs
  // no allocation: the statuses are built once (ShedStatus), the metrics
  // series are kept, `peer` is called only when the refusal is logged.
  // `received` is when the transport got the call (its latency).
  const absl::Status& ShedNow(ShedMethod method, absl::Time received,
                              absl::FunctionRef<std::string()> peer);
  // The status ShedNow answers with `code` (the same object every time).
  const absl::Status& ShedStatus(ShedCode code) const {
    return code == ShedCode::kUnavailable ? draining_status_ : queue_full_status_;
  }

  // From now on every call answers kUnavailable; calls already accepted finish.
  void StartDraining() { draining_.store(true); }
  bool draining() const { return draining_.load(); }
  // Cancels every admitted call (shutdown after the grace period): each
  // answers kUnavailable within milliseconds.
  void CancelAll();


 private:
  struct Call;
  template <typename Response, typename Request, typename Convert, typename Run>
  void Submit(const std::string& method, const Request& request, const CallContext& ctx,
              Convert convert, Run run, bool search, Done<Response> done);
  template <typename Response>
  absl::StatusOr<Response> Wait(
      const CallContext& ctx,
      const std::function<void(const CallContext&, Done<Response>)>& start);
  void Finish(const Call& call, const absl::Status& status, RequestRecord* rec);
  // Whether one more shed call may be logged now (kShedLinesPerSecond); logs
  // the summary of the second before when a new second begins.
  bool MayLogShed(absl::Time now);

  WorkerPool* pool_;
  Metrics* metrics_;
  LimitOptions limits_;
  ResolverOptions base_;
  LogSink log_;
  MemoryBudget budget_;  // what is left beside the workers' search memory
  const absl::Status ok_status_, draining_status_, queue_full_status_;
  std::atomic<bool> draining_{false};
  std::atomic<int> inflight_{0};
  // Shed calls (RESOURCE_EXHAUSTED, UNAVAILABLE) are counted each, but
  // logged at most kShedLinesPerSecond a second, then summed up in one line:
  // under overload the log must not cost more than the shedding.
  static constexpr int kShedLinesPerSecond = 20;
  std::mutex shed_log_mu_;
  absl::Time shed_log_second_ = absl::InfinitePast();
  int shed_logged_ = 0, shed_unlogged_ = 0;
  std::mutex calls_mu_;
  std::unordered_set<Call*> calls_;  // admitted and not finished (CancelAll)
};

}  // namespace cdr::server

#endif  // CDR_SERVER_DISPATCHER_H_
