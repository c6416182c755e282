#include "server/dispatcher.h"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <memory>
#include <mutex>
#include <new>
#include <optional>
#include <random>
#include <thread>

#include "absl/strings/str_format.h"
#include "api/engine.h"
#include "api/sector.h"
#include "core/sector/sector_cost.h"
#include "core/resolver/request_cost.h"

namespace cdr::server {
namespace {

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
void Describe(const v1::DetectSectorResponse& r, RequestRecord* rec) {
  rec->conflict = r.detection().conflicting_pairs() > 0;
}
void Describe(const v1::ResolveSectorResponse& r, RequestRecord* rec) {
  // A sector resolution settles or leaves aircraft unresolved.
  rec->termination = r.unresolved().empty() ? "SECTOR_RESOLVED" : "SECTOR_UNRESOLVED";
  rec->search_depth = r.diagnostics().search_depth();
  rec->pc_checks = r.diagnostics().pc_checks();
  rec->conflict = r.before().conflicting_pairs() > 0;
}

// Which limit stopped a LIMIT_REACHED search (STOP_REASON_NONE otherwise).
v1::StopReason SearchStop(const v1::ResolveResponse& r) {
  return r.termination() == v1::TERMINATION_LIMIT_REACHED ? r.diagnostics().stop_reason()
                                                          : v1::STOP_REASON_NONE;
}
v1::StopReason SearchStop(const v1::DetectResponse&) { return v1::STOP_REASON_NONE; }
v1::StopReason SearchStop(const v1::DetectSectorResponse&) { return v1::STOP_REASON_NONE; }
// The first aircraft (request order) whose last Resolve a limit stopped.
v1::StopReason SearchStop(const v1::ResolveSectorResponse& r) {
  return r.diagnostics().stop_reason();
}

// Caps a request type has beyond those of every request.
absl::Status CheckCount(const v1::ResolveRequest&, const LimitOptions&) { return absl::OkStatus(); }
absl::Status CheckCount(const v1::DetectRequest&, const LimitOptions&) { return absl::OkStatus(); }
template <typename SectorRequest>
absl::Status CheckCount(const SectorRequest& request, const LimitOptions& limits) {
  const int count = request.sector().aircraft_size();
  if (count > limits.max_sector_aircraft)
    return absl::InvalidArgumentError(
        absl::StrFormat("sector.aircraft: %d aircraft exceed the cap of %d (--max-sector-aircraft)",
                        count, limits.max_sector_aircraft));
  return absl::OkStatus();
}

// The admission estimate of a converted request.
RequestCost CostOf(const api::ConvertedRequest& r, bool search) {
  RequestCost cost = EstimateRequestCost(r.encounter, r.options);
  if (!search) cost.search_bytes = 0;
  return cost;
}
RequestCost CostOf(const api::ConvertedSectorRequest& r, bool search) {
  return EstimateSectorCost(r.sector, r.options, search);
}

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
  return CheckCount(request, limits);
}

double Mib(uint64_t bytes) { return static_cast<double>(bytes) / (1 << 20); }

absl::Duration DeadlineMargin(absl::Time start, absl::Time deadline) {
  return std::clamp((deadline - start) / 10, absl::Milliseconds(2), absl::Milliseconds(250));
}

}  // namespace

absl::Time EngineDeadline(absl::Time start, absl::Time deadline) {
  if (deadline == absl::InfiniteFuture()) return deadline;
  return deadline - DeadlineMargin(start, deadline);
}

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

// One admitted (or refused) call.
struct Dispatcher::Call {
  std::string method, peer, request_id;
  absl::Time start, deadline;  // deadline: the caller's, or the default
  std::shared_ptr<std::atomic<bool>> cancelled;
  std::atomic<bool> shutdown{false};  // cancelled by CancelAll
  uint64_t reserved = 0;              // bytes held in the memory budget
  uint64_t cost_bytes = 0;            // the request's estimate
  absl::Duration queue_wait;
  bool ran = false;

  // A cancel this close to the deadline is the deadline's doing: the client's
  // own deadline timer fires first (it started before the server received
  // the call) and cancels the stream just before the server's.
  bool Late() const {
    if (deadline == absl::InfiniteFuture()) return false;
    const absl::Duration slack =
        std::max(absl::Milliseconds(20), (deadline - start) / 50);
    return absl::Now() >= deadline - slack;
  }
  // Why a stopped engine stopped, as the call's status.
  absl::Status StopError(const std::string& what) const {
    if (shutdown.load())
      return absl::UnavailableError("server shutting down: call cancelled (" + what + ")");
    if (Late()) return absl::DeadlineExceededError("deadline exceeded (" + what + ")");
    if (cancelled->load()) return absl::CancelledError("cancelled by the client (" + what + ")");
    return absl::DeadlineExceededError("deadline: no time left to answer (" + what + ")");
  }
};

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
      "search_depth=%d pc_checks=%d cost_mib=%.1f peer=%s request_id=%s%s%s",
      rec.method, rec.code, absl::ToDoubleMilliseconds(rec.latency),
      absl::ToDoubleMilliseconds(rec.queue_wait), rec.termination.empty() ? "-" : rec.termination,
      rec.search_depth, rec.pc_checks, Mib(rec.cost_bytes), ctx.peer.empty() ? "-" : ctx.peer,
      ctx.request_id.empty() ? "-" : ctx.request_id, refused.empty() ? "" : " refused=" + refused,
      status.ok() ? "" : " error=\"" + error + "\"");
}

Dispatcher::Dispatcher(WorkerPool* pool, Metrics* metrics, const LimitOptions& limits, LogSink log)
    : pool_(pool),
      metrics_(metrics),
      limits_(limits),
      base_(BaseResolverOptions(limits)),
      log_(std::move(log)),
      budget_((limits.memory_budget_mb - std::min<uint64_t>(
                                             limits.memory_budget_mb,
                                             limits.search_memory_mb * pool->workers()))
              << 20),
      draining_status_(absl::UnavailableError("server is draining (shutting down)")),
      queue_full_status_(absl::ResourceExhaustedError(absl::StrFormat(
          "work queue full (%d waiting, every worker busy); retry later", pool->queue_capacity()))) {}

Dispatcher::~Dispatcher() {
  CancelAll();
  for (int i = 0; i < 1000; ++i) {
    {
      std::lock_guard<std::mutex> lock(calls_mu_);
      if (calls_.empty()) return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void Dispatcher::CancelAll() {
  std::lock_guard<std::mutex> lock(calls_mu_);
  for (Call* c : calls_) {
    c->shutdown.store(true);
    c->cancelled->store(true);
  }
}

void Dispatcher::RecordRefusal(const std::string& method, const absl::Status& status,
                               const std::string& peer) {
  Call call;
  call.method = method;
  call.peer = peer;
  call.start = absl::Now();
  RequestRecord rec;
  Finish(call, status, &rec);
}

const absl::Status& Dispatcher::ShedNow(ShedMethod method, absl::Time received,
                                        absl::FunctionRef<std::string()> peer) {
  ShedCode code;
  if (draining()) code = ShedCode::kUnavailable;
  else if (!pool_->WouldAccept()) code = ShedCode::kResourceExhausted;
  else return ok_status_;
  const absl::Time now = absl::Now();
  metrics_->RecordShed(method, code, now - received);
  const absl::Status& status = ShedStatus(code);
  if (log_ && MayLogShed(now)) {
    RequestRecord rec;
    rec.method = ShedMethodName(method);
    rec.code = ShedCodeName(code);
    rec.latency = now - received;
    CallContext logged;
    logged.peer = peer();
    logged.request_id = NewRequestId();
    log_(RequestLogLine(rec, logged, status));
  }
  return status;
}

bool Dispatcher::MayLogShed(absl::Time now) {
  std::string summary;
  {
    std::lock_guard<std::mutex> lock(shed_log_mu_);
    if (now - shed_log_second_ >= absl::Seconds(1)) {
      if (shed_unlogged_ > 0)
        summary = absl::StrFormat(
            "cdr-server: %d more calls shed (RESOURCE_EXHAUSTED / UNAVAILABLE) in the second "
            "before, not logged one by one",
            shed_unlogged_);
      shed_log_second_ = now;
      shed_logged_ = shed_unlogged_ = 0;
    }
    if (shed_logged_ >= kShedLinesPerSecond) {
      ++shed_unlogged_;
      return false;
    }
    ++shed_logged_;
  }
  if (!summary.empty()) log_(summary);
  return true;
}

void Dispatcher::Finish(const Call& call, const absl::Status& status, RequestRecord* rec) {
  const absl::Time now = absl::Now();
  rec->method = call.method;
  rec->code = absl::StatusCodeToString(status.code());
  rec->ran = call.ran;
  rec->queue_wait = call.queue_wait;
  rec->latency = now - call.start;
  rec->cost_bytes = call.cost_bytes;
  metrics_->Record(*rec);
  if (!log_) return;
  if (!call.ran &&
      (status.code() == absl::StatusCode::kResourceExhausted ||
       status.code() == absl::StatusCode::kUnavailable) &&
      !MayLogShed(now))
    return;
  CallContext logged;
  logged.peer = call.peer;
  logged.request_id = call.request_id.empty() ? NewRequestId() : call.request_id;
  log_(RequestLogLine(*rec, logged, status));
}

template <typename Response, typename Request, typename Convert, typename Run>
void Dispatcher::Submit(const std::string& method, const Request& request, const CallContext& ctx,
                        Convert convert, Run run, bool search, Done<Response> done) {
  auto call = std::make_shared<Call>();
  call->method = method;
  call->peer = ctx.peer;
  call->request_id = ctx.request_id;
  call->start = absl::Now();
  call->cancelled = ctx.cancelled ? ctx.cancelled : std::make_shared<std::atomic<bool>>(false);
  call->deadline = ctx.deadline;
  if (call->deadline == absl::InfiniteFuture() && limits_.default_timeout > absl::ZeroDuration())
    call->deadline = call->start + limits_.default_timeout;
  metrics_->SetInflight(inflight_.fetch_add(1) + 1);

  auto refuse = [&](const absl::Status& status) {
    RequestRecord rec;
    Finish(*call, status, &rec);
    metrics_->SetInflight(inflight_.fetch_sub(1) - 1);
    done(status);
  };
  try {
    if (draining()) return refuse(draining_status_);
    // The cheap refusal first: under overload most calls end here.
    if (!pool_->WouldAccept()) return refuse(queue_full_status_);
    if (absl::Status s = CheckCaps(request, limits_); !s.ok()) return refuse(s);
    ResolverOptions base = base_;
    base.limits.deadline = EngineDeadline(call->start, call->deadline);
    base.limits.cancelled = call->cancelled.get();
    auto converted = convert(request, base);
    if (!converted.ok()) return refuse(converted.status());

    const RequestCost cost = CostOf(*converted, search);
    call->cost_bytes = cost.bytes();
    // One request may need at most the per-request budget, and its data no
    // more than the shared budget holds (else it could never run here).
    const uint64_t request_budget = std::min<uint64_t>(
        limits_.request_memory_mb << 20, budget_.capacity() + cost.search_bytes);
    const uint64_t reserve = cost.input_bytes + cost.prediction_bytes + 2 * request.ByteSizeLong();
    if (cost.bytes() > request_budget || reserve > budget_.capacity())
      return refuse(absl::InvalidArgumentError(absl::StrFormat(
          "request needs ~%s (%s: %s; search: %s), over the per-request memory budget of %s "
          "(--request-memory-mb, --memory-budget-mb); lower those fields",
          FormatBytes(cost.bytes()), cost.prediction_fields, FormatBytes(cost.prediction_bytes),
          FormatBytes(cost.search_bytes), FormatBytes(request_budget))));
    if (!budget_.TryReserve(reserve))
      return refuse(absl::ResourceExhaustedError(absl::StrFormat(
          "memory budget in use: %s of %s reserved by admitted requests, this one needs %s; "
          "retry later",
          FormatBytes(budget_.in_use()), FormatBytes(budget_.capacity()), FormatBytes(reserve))));
    call->reserved = reserve;
    {
      std::lock_guard<std::mutex> lock(calls_mu_);
      calls_.insert(call.get());
    }

    auto input = std::make_shared<std::decay_t<decltype(*converted)>>(std::move(*converted));
    auto result = std::make_shared<std::optional<absl::StatusOr<Response>>>();
    auto job = [call, input, result, run, pool = pool_, metrics = metrics_]() mutable {
      const absl::Time begun = absl::Now();
      call->queue_wait = begun - call->start;
      metrics->SetQueueDepth(static_cast<double>(pool->queued()));
      absl::StatusOr<Response> r = absl::UnknownError("not run");
      try {
        if (call->cancelled->load()) {
          r = call->StopError("before it started");
        } else if (begun >= call->deadline) {
          r = absl::DeadlineExceededError("deadline passed while queued");
        } else {
          call->ran = true;
          r = run(*input);
          if (!r.ok() && (r.status().code() == absl::StatusCode::kCancelled ||
                          r.status().code() == absl::StatusCode::kDeadlineExceeded)) {
            r = call->StopError(std::string(r.status().message()));
          } else if (r.ok()) {
            const v1::StopReason stop = SearchStop(*r);
            if (stop == v1::STOP_REASON_CANCELLED) r = call->StopError("search stopped");
            else if (stop == v1::STOP_REASON_DEADLINE && absl::Now() >= call->deadline)
              r = absl::DeadlineExceededError(
                  "deadline exceeded; the answer was not ready in time");
          }
        }
      } catch (const std::bad_alloc&) {
        r = absl::ResourceExhaustedError("out of memory while running this request; retry later");
      }
      input.reset();  // free the request before its caller hears of the result
      *result = std::move(r);
    };
    auto deliver = [this, call, result, done] {
      absl::StatusOr<Response> r = std::move(**result);
      budget_.Release(call->reserved);
      metrics_->SetMemoryReserved(static_cast<double>(budget_.in_use()));
      RequestRecord rec;
      if (r.ok() && call->ran) Describe(*r, &rec);
      Finish(*call, r.status(), &rec);
      {
        std::lock_guard<std::mutex> lock(calls_mu_);
        calls_.erase(call.get());
      }
      metrics_->SetInflight(inflight_.fetch_sub(1) - 1);
      metrics_->SetQueueDepth(static_cast<double>(pool_->queued()));
      done(std::move(r));
    };
    absl::Status submitted = pool_->TrySubmit(std::move(job), std::move(deliver));
    if (submitted.ok()) metrics_->CountPoolJob();
    metrics_->SetMemoryReserved(static_cast<double>(budget_.in_use()));
    metrics_->SetQueueDepth(static_cast<double>(pool_->queued()));
    if (!submitted.ok()) {
      {
        std::lock_guard<std::mutex> lock(calls_mu_);
        calls_.erase(call.get());
      }
      budget_.Release(call->reserved);
      return refuse(submitted);
    }
  } catch (const std::bad_alloc&) {
    refuse(absl::ResourceExhaustedError("out of memory while admitting this request"));
  }
}

void Dispatcher::ResolveAsync(const v1::ResolveRequest& request, const CallContext& ctx,
                              const std::string& method, Done<v1::ResolveResponse> done) {
  Submit<v1::ResolveResponse>(
      method, request, ctx,
      [](const v1::ResolveRequest& r, const ResolverOptions& base) {
        return api::ConvertResolveRequest(r, base);
      },
      [](const api::ConvertedRequest& in) { return api::RunResolve(in); }, /*search=*/true,
      std::move(done));
}

void Dispatcher::DetectAsync(const v1::DetectRequest& request, const CallContext& ctx,
                             Done<v1::DetectResponse> done) {
  Submit<v1::DetectResponse>(
      "Detect", request, ctx,
      [](const v1::DetectRequest& r, const ResolverOptions& base) {
        return api::ConvertDetectRequest(r, base);
      },
      [](const api::ConvertedRequest& in) { return api::RunDetect(in); }, /*search=*/false,
      std::move(done));
}

void Dispatcher::DetectSectorAsync(const v1::DetectSectorRequest& request, const CallContext& ctx,
                                   Done<v1::DetectSectorResponse> done) {
  const int cap = limits_.max_sector_aircraft;
  Submit<v1::DetectSectorResponse>(
      "DetectSector", request, ctx,
      [cap](const v1::DetectSectorRequest& r, const ResolverOptions& base) {
        return api::ConvertDetectSectorRequest(r, base, cap);
      },
      [](const api::ConvertedSectorRequest& in) { return api::RunDetectSector(in); },
      /*search=*/false, std::move(done));
}

void Dispatcher::ResolveSectorAsync(const v1::ResolveSectorRequest& request,
                                    const CallContext& ctx,
                                    Done<v1::ResolveSectorResponse> done) {
  const int cap = limits_.max_sector_aircraft;
  Submit<v1::ResolveSectorResponse>(
      "ResolveSector", request, ctx,
      [cap](const v1::ResolveSectorRequest& r, const ResolverOptions& base) {
        return api::ConvertResolveSectorRequest(r, base, cap);
      },
      [](const api::ConvertedSectorRequest& in) { return api::RunResolveSector(in); },
      /*search=*/true, std::move(done));
}

template <typename Response>
absl::StatusOr<Response> Dispatcher::Wait(
    const CallContext& ctx, const std::function<void(const CallContext&, Done<Response>)>& start) {
  struct Sync {
    std::mutex mu;
    std::condition_variable cv;
    std::optional<absl::StatusOr<Response>> result;
  };
  auto sync = std::make_shared<Sync>();
  CallContext c = ctx;
  if (!c.cancelled) c.cancelled = std::make_shared<std::atomic<bool>>(false);
  const absl::Time deadline =
      ctx.deadline != absl::InfiniteFuture() || limits_.default_timeout <= absl::ZeroDuration()
          ? ctx.deadline
          : absl::Now() + limits_.default_timeout;
  start(c, [sync](absl::StatusOr<Response> r) {
    std::lock_guard<std::mutex> lock(sync->mu);
    sync->result = std::move(r);
    sync->cv.notify_all();
  });
  std::unique_lock<std::mutex> lock(sync->mu);
  while (!sync->result.has_value()) {
    sync->cv.wait_for(lock, std::chrono::milliseconds(5));
    if (sync->result.has_value()) break;
    // Past the deadline (with a margin for the answer in flight) or with the
    // client gone, tell the engine to stop; it answers within milliseconds.
    if ((ctx.is_cancelled && ctx.is_cancelled()) ||
        absl::Now() >= deadline + absl::Milliseconds(50))
      c.cancelled->store(true);
  }
  return std::move(*sync->result);
}

absl::StatusOr<v1::ResolveResponse> Dispatcher::Resolve(const v1::ResolveRequest& request,
                                                        const CallContext& ctx,
                                                        const std::string& method) {
  return Wait<v1::ResolveResponse>(
      ctx, [&](const CallContext& c, Done<v1::ResolveResponse> done) {
        ResolveAsync(request, c, method, std::move(done));
      });
}

absl::StatusOr<v1::DetectResponse> Dispatcher::Detect(const v1::DetectRequest& request,
                                                      const CallContext& ctx) {
  return Wait<v1::DetectResponse>(ctx, [&](const CallContext& c, Done<v1::DetectResponse> done) {
    DetectAsync(request, c, std::move(done));
  });
}

absl::StatusOr<v1::DetectSectorResponse> Dispatcher::DetectSector(
    const v1::DetectSectorRequest& request, const CallContext& ctx) {
  return Wait<v1::DetectSectorResponse>(
      ctx, [&](const CallContext& c, Done<v1::DetectSectorResponse> done) {
        DetectSectorAsync(request, c, std::move(done));
      });
}

absl::StatusOr<v1::ResolveSectorResponse> Dispatcher::ResolveSector(
    const v1::ResolveSectorRequest& request, const CallContext& ctx) {
  return Wait<v1::ResolveSectorResponse>(
      ctx, [&](const CallContext& c, Done<v1::ResolveSectorResponse> done) {
        ResolveSectorAsync(request, c, std::move(done));
      });
}

}  // namespace cdr::server
