#include "server/dispatcher.h"

#include <condition_variable>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <random>

#include "absl/strings/str_format.h"
#include "api/engine.h"

namespace cdr::server {
namespace {

template <typename Response>
struct CallState {
  std::atomic<bool> cancelled{false};
  std::mutex mu;
  std::condition_variable cv;
  std::optional<absl::StatusOr<Response>> result;
  absl::Duration queue_wait;
};

// Fills the record fields that come from an answer.
void Describe(const v1::ResolveResponse& r, RequestRecord* rec) {
  rec->termination = v1::Termination_Name(r.termination());
  rec->search_depth = r.diagnostics().search_depth();
  rec->pc_checks = r.diagnostics().pc_checks();
  rec->conflict = r.current_plan().conflict();
}
void Describe(const v1::DetectResponse& r, RequestRecord* rec) {
  rec->pc_checks = r.diagnostics().pc_checks();
  rec->conflict = r.current_plan().conflict();
}

// A cancelled call, or one whose answer came too late, is the call's failure,
// not a LIMIT_REACHED answer. (The engine stops a search a margin before the
// deadline, so a search stopped by the deadline normally answers in time:
// LIMIT_REACHED with the least-risk plan.)
absl::Status StopStatus(const v1::ResolveResponse& r, absl::Time deadline) {
  if (r.termination() != v1::TERMINATION_LIMIT_REACHED) return absl::OkStatus();
  const bool late = absl::Now() >= deadline;
  if (r.diagnostics().stop_reason() == v1::STOP_REASON_CANCELLED)
    return late ? absl::DeadlineExceededError("deadline exceeded; search stopped")
                : absl::CancelledError("cancelled by the client; search stopped");
  if (r.diagnostics().stop_reason() == v1::STOP_REASON_DEADLINE && late)
    return absl::DeadlineExceededError(absl::StrFormat(
        "deadline exceeded; search stopped after %d paths", r.diagnostics().search_depth()));
  return absl::OkStatus();
}
absl::Status StopStatus(const v1::DetectResponse&, absl::Time) { return absl::OkStatus(); }

template <typename Request>
absl::Status CheckCaps(const Request& request, const LimitOptions& limits) {
  const size_t bytes = request.ByteSizeLong();
  if (bytes > static_cast<size_t>(limits.max_message_bytes))
    return absl::InvalidArgumentError(
        absl::StrFormat("request: %d bytes is over the cap %d (--max-message-bytes)", bytes,
                        limits.max_message_bytes));
  const v1::Options& o = request.options();
  if (o.has_max_search_depth() && o.max_search_depth() > limits.max_search_depth)
    return absl::InvalidArgumentError(
        absl::StrFormat("options.max_search_depth: %d is over the cap %d (--max-search-depth)",
                        o.max_search_depth(), limits.max_search_depth));
  return absl::OkStatus();
}

}  // namespace

LogSink StderrLogSink() {
  static std::mutex mu;
  return [](const std::string& line) {
    const std::string stamp =
        absl::FormatTime("%Y-%m-%dT%H:%M:%E3SZ", absl::Now(), absl::UTCTimeZone());
    std::lock_guard<std::mutex> lock(mu);
    std::fprintf(stderr, "%s %s\n", stamp.c_str(), line.c_str());
    std::fflush(stderr);
  };
}

std::string NewRequestId() {
  static const uint32_t prefix = std::random_device{}();
  static std::atomic<uint64_t> next{1};
  return absl::StrFormat("%08x-%d", prefix, next.fetch_add(1));
}

std::string RequestLogLine(const RequestRecord& rec, const CallContext& ctx,
                           const absl::Status& status, const std::string& refused) {
  std::string error;  // one line: quotes and line breaks escaped
  for (char c : status.message()) {
    if (c == '"' || c == '\\') error += '\\';
    if (c == '\n') error += "\\n";
    else error += c;
  }
  return absl::StrFormat(
      "cdr-server: request method=%s code=%s latency_ms=%.3f queue_ms=%.3f termination=%s "
      "search_depth=%d pc_checks=%d peer=%s request_id=%s%s%s",
      rec.method, rec.code, absl::ToDoubleMilliseconds(rec.latency),
      absl::ToDoubleMilliseconds(rec.queue_wait), rec.termination.empty() ? "-" : rec.termination,
      rec.search_depth, rec.pc_checks, ctx.peer.empty() ? "-" : ctx.peer,
      ctx.request_id.empty() ? "-" : ctx.request_id, refused.empty() ? "" : " refused=" + refused,
      status.ok() ? "" : " error=\"" + error + "\"");
}

Dispatcher::Dispatcher(WorkerPool* pool, Metrics* metrics, const LimitOptions& limits, LogSink log)
    : pool_(pool),
      metrics_(metrics),
      limits_(limits),
      base_(BaseResolverOptions(limits)),
      log_(std::move(log)) {}

template <typename Response, typename Request, typename Fn>
absl::StatusOr<Response> Dispatcher::Run(const std::string& method, const Request& request,
                                         const CallContext& ctx, Fn engine) {
  const absl::Time start = absl::Now();
  RequestRecord rec;
  rec.method = method;
  absl::StatusOr<Response> out = absl::UnknownError("not run");
  inflight_.fetch_add(1);
  metrics_->SetInflight(inflight_.load());

  absl::Time deadline = ctx.deadline;
  if (deadline == absl::InfiniteFuture() && limits_.default_timeout > absl::ZeroDuration())
    deadline = start + limits_.default_timeout;

  auto state = std::make_shared<CallState<Response>>();
  absl::Status admitted = draining() ? absl::UnavailableError("server is draining (shutting down)")
                                     : CheckCaps(request, limits_);
  if (admitted.ok()) {
    auto owned = std::make_shared<const Request>(request);
    ResolverOptions base = base_;
    base.limits.deadline = deadline;
    base.limits.cancelled = &state->cancelled;
    // The job captures no `this`: it may outlive the dispatcher (not the pool
    // or the metrics) when a grace period expires.
    WorkerPool* pool = pool_;
    Metrics* metrics = metrics_;
    admitted = pool_->TrySubmit([pool, metrics, state, owned, base, deadline, start, engine] {
      const absl::Time begun = absl::Now();
      metrics->SetQueueDepth(static_cast<double>(pool->queued()));
      absl::StatusOr<Response> r = absl::UnknownError("not run");
      if (state->cancelled.load()) {
        r = absl::CancelledError("cancelled by the client before it started");
      } else if (begun >= deadline) {
        r = absl::DeadlineExceededError("deadline passed while queued");
      } else {
        r = engine(*owned, base);
        if (r.ok()) {
          if (absl::Status s = StopStatus(*r, deadline); !s.ok()) r = s;
        }
      }
      std::lock_guard<std::mutex> lock(state->mu);
      state->queue_wait = begun - start;
      state->result = std::move(r);
      state->cv.notify_all();
    });
    metrics_->SetQueueDepth(static_cast<double>(pool_->queued()));
  }

  if (!admitted.ok()) {
    out = admitted;
  } else {
    std::unique_lock<std::mutex> lock(state->mu);
    for (;;) {
      if (state->cv.wait_for(lock, std::chrono::milliseconds(5),
                             [&] { return state->result.has_value(); })) {
        out = std::move(*state->result);
        rec.ran = true;
        rec.queue_wait = state->queue_wait;
        break;
      }
      if (ctx.is_cancelled && ctx.is_cancelled()) {
        // gRPC also reports a call past its deadline as cancelled.
        state->cancelled.store(true);
        out = absl::Now() >= deadline ? absl::DeadlineExceededError("deadline exceeded")
                                      : absl::CancelledError("cancelled by the client");
        break;
      }
      if (absl::Now() >= deadline + absl::Milliseconds(50)) {
        // The engine did not stop on the deadline (e.g. still preparing):
        // tell it to stop and free this thread.
        state->cancelled.store(true);
        out = absl::DeadlineExceededError("deadline exceeded");
        break;
      }
    }
  }

  rec.code = absl::StatusCodeToString(out.status().code());
  if (out.ok()) Describe(*out, &rec);
  rec.latency = absl::Now() - start;
  metrics_->Record(rec);
  inflight_.fetch_sub(1);
  metrics_->SetInflight(inflight_.load());
  if (log_) {
    CallContext logged;
    logged.peer = ctx.peer;
    logged.request_id = ctx.request_id.empty() ? NewRequestId() : ctx.request_id;
    log_(RequestLogLine(rec, logged, out.status()));
  }
  return out;
}

absl::StatusOr<v1::ResolveResponse> Dispatcher::Resolve(const v1::ResolveRequest& request,
                                                        const CallContext& ctx,
                                                        const std::string& method) {
  return Run<v1::ResolveResponse>(method, request, ctx,
                                  [](const v1::ResolveRequest& r, const ResolverOptions& base) {
                                    return api::ResolveRequestProto(r, base);
                                  });
}

absl::StatusOr<v1::DetectResponse> Dispatcher::Detect(const v1::DetectRequest& request,
                                                      const CallContext& ctx) {
  return Run<v1::DetectResponse>("Detect", request, ctx,
                                 [](const v1::DetectRequest& r, const ResolverOptions& base) {
                                   return api::DetectRequestProto(r, base);
                                 });
}

}  // namespace cdr::server
