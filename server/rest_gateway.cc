#include "server/rest_gateway.h"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "api/json.h"
#include "core/common/json_text.h"

namespace cdr::server {

// Runs blocking dispatcher calls off the event loop: up to `max` threads,
// started when needed and kept; TryRun refuses beyond that. Stop() lets the
// queued and running jobs finish, then joins.
class BlockingRunner {
 public:
  explicit BlockingRunner(int max) : max_(std::max(1, max)) {}
  ~BlockingRunner() { Stop(); }

  bool TryRun(std::function<void()> job) {
    std::lock_guard<std::mutex> lock(mu_);
    if (stopping_) return false;
    if (idle_ > 0) {
      --idle_;
    } else if (static_cast<int>(threads_.size()) < max_) {
      threads_.emplace_back([this] { Loop(); });
    } else {
      return false;
    }
    jobs_.push_back(std::move(job));
    cv_.notify_one();
    return true;
  }

  void Stop() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stopping_ = true;
    }
    cv_.notify_all();
    for (std::thread& t : threads_) t.join();
    threads_.clear();
  }

 private:
  void Loop() {
    std::unique_lock<std::mutex> lock(mu_);
    for (;;) {
      cv_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
      if (jobs_.empty()) return;
      std::function<void()> job = std::move(jobs_.front());
      jobs_.pop_front();
      lock.unlock();
      job();
      job = nullptr;
      lock.lock();
      ++idle_;
    }
  }

  const int max_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> jobs_;
  std::vector<std::thread> threads_;
  int idle_ = 0;
  bool stopping_ = false;
};

namespace {

HttpResponse Json(int status, std::string body, const std::string& request_id) {
  HttpResponse r;
  r.status = status;
  r.body = std::move(body);
  r.headers.emplace_back("X-Request-Id", request_id);
  return r;
}

HttpResponse Error(const absl::Status& s, const std::string& request_id) {
  HttpResponse r = Json(HttpStatusFor(s.code()),
                        "{\"code\": \"" + absl::StatusCodeToString(s.code()) +
                            "\", \"message\": " + JsonQuote(s.message()) + "}\n",
                        request_id);
  if (s.code() == absl::StatusCode::kResourceExhausted ||
      s.code() == absl::StatusCode::kUnavailable)
    r.headers.emplace_back("Retry-After", "1");
  return r;
}

// The client's X-Request-Id when it is short and plain, else a new one.
std::string RequestIdOf(const HttpRequest& req) {
  const std::string* id = req.Header("X-Request-Id");
  if (id != nullptr && !id->empty() && id->size() <= 64 &&
      std::all_of(id->begin(), id->end(), [](char c) {
        return absl::ascii_isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ||
               c == '.' || c == ':';
      }))
    return *id;
  return NewRequestId();
}

// The RPC a path names, for the metrics' method label; "http" for none.
std::string MethodOf(const std::string& path) {
  if (path == "/v1/detect") return "Detect";
  if (path == "/v1/resolve") return "Resolve";
  if (path == "/v1/sector/detect") return "DetectSector";
  if (path == "/v1/sector/resolve") return "ResolveSector";
  return "http";
}

// The server's own refusals as status codes (caller's mistakes but the
// connection cap, which is the server's capacity) and the flags that set them.
absl::Status RefusalStatus(const HttpRefusal& r) {
  if (r.reason == "too_many_connections")
    return absl::UnavailableError(r.detail + " (--rest-max-connections); retry later");
  if (r.reason == "request_timeout")
    return absl::CancelledError(r.detail + " (--rest-request-timeout-s)");
  if (r.reason == "body_too_large")
    return absl::InvalidArgumentError(r.detail + " (--max-message-bytes)");
  if (r.reason == "headers_too_large")
    return absl::InvalidArgumentError(r.detail + " (--rest-max-headers, --rest-max-header-bytes)");
  return absl::InvalidArgumentError(r.detail);
}

}  // namespace

int HttpStatusFor(absl::StatusCode code) {
  switch (code) {
    case absl::StatusCode::kOk: return 200;
    case absl::StatusCode::kInvalidArgument:
    case absl::StatusCode::kFailedPrecondition:
    case absl::StatusCode::kOutOfRange: return 400;
    case absl::StatusCode::kNotFound: return 404;
    case absl::StatusCode::kResourceExhausted:
    case absl::StatusCode::kUnavailable: return 503;
    case absl::StatusCode::kDeadlineExceeded: return 504;
    case absl::StatusCode::kCancelled: return 499;
    case absl::StatusCode::kUnimplemented: return 501;
    default: return 500;
  }
}

absl::StatusOr<absl::Duration> ParseTimeout(const std::string& text) {
  std::string t = text;
  double scale = 1.0;
  if (absl::EndsWith(t, "ms")) {
    t.resize(t.size() - 2);
    scale = 1e-3;
  } else if (absl::EndsWith(t, "s")) {
    t.resize(t.size() - 1);
  }
  double v = 0;
  if (!absl::SimpleAtod(t, &v) || !(v >= 0) || v > 1e9)
    return absl::InvalidArgumentError("timeout: '" + text +
                                      "' is not a duration (seconds, e.g. 2.5, 2.5s or 250ms)");
  return absl::Seconds(v * scale);
}

HttpServerOptions RestHttpOptions(const RestOptions& rest, int max_body_bytes,
                                  const TlsMaterial& tls) {
  HttpServerOptions o;
  o.name = "rest";
  o.host = rest.host;
  o.port = rest.port;
  o.threads = rest.threads;
  o.limits.max_connections = rest.max_connections;
  o.limits.max_header_bytes = rest.max_header_bytes;
  o.limits.max_header_count = rest.max_header_count;
  o.limits.max_body_bytes = max_body_bytes;
  o.limits.idle_timeout = absl::Seconds(rest.idle_timeout_s);
  o.limits.request_timeout = absl::Seconds(rest.request_timeout_s);
  o.tls.cert_pem = tls.cert_pem;
  o.tls.key_pem = tls.key_pem;
  o.tls.client_ca_pem = tls.client_ca_pem;
  return o;
}

HttpServerOptions HealthHttpOptions(const HealthOptions& health, const RestOptions& rest) {
  HttpServerOptions o;
  o.name = "health";
  o.host = health.host;
  o.port = health.port;
  o.threads = 1;
  o.limits.max_connections = 16;
  o.limits.max_header_bytes = 8 << 10;
  o.limits.max_header_count = 32;
  o.limits.max_body_bytes = 1024;
  o.limits.idle_timeout = absl::Seconds(rest.idle_timeout_s);
  o.limits.request_timeout = absl::Seconds(rest.request_timeout_s);
  return o;
}

RestGateway::RestGateway(Dispatcher* dispatcher, Metrics* metrics, HttpServerOptions http,
                         std::function<bool()> ready, LogSink log, Routes routes, int max_calls)
    : dispatcher_(dispatcher),
      metrics_(metrics),
      ready_(std::move(ready)),
      log_(std::move(log)),
      routes_(routes),
      runner_(std::make_unique<BlockingRunner>(max_calls)) {
  http_ = std::make_unique<HttpServer>(
      std::move(http),
      [this](std::shared_ptr<HttpCall> call, HttpResponder respond) {
        try {
          Handle(std::move(call), std::move(respond));
        } catch (const std::exception& e) {
          // Handle() answers before anything that can throw returns; a
          // responder dropped here closes the connection.
          if (log_) log_(std::string("cdr-server: rest: internal error: ") + e.what());
        }
      },
      [this](const HttpRefusal& r) {
        return Refuse(r.status, RefusalStatus(r), MethodOf(r.path), r.reason, r.peer,
                      NewRequestId());
      });
}

RestGateway::~RestGateway() { Stop(); }

absl::StatusOr<int> RestGateway::Start() { return http_->Start(); }

void RestGateway::Stop() {
  stopping_.store(true);
  runner_->Stop();
  // The answers of the last calls are on their way out: let them go.
  for (int i = 0; i < 1000 && http_->calls_in_progress() > 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  http_->Stop();
}

HttpResponse RestGateway::Refuse(int status, const absl::Status& error, const std::string& method,
                                 const std::string& reason, const std::string& peer,
                                 const std::string& request_id) {
  RequestRecord rec;
  rec.method = method;
  rec.code = absl::StatusCodeToString(error.code());
  if (metrics_ != nullptr) metrics_->RecordRefusal(rec.method, rec.code, reason);
  if (log_) {
    CallContext ctx;
    ctx.peer = peer;
    ctx.request_id = request_id;
    log_(RequestLogLine(rec, ctx, error, reason));
  }
  HttpResponse r = Error(error, request_id);
  r.status = status;
  return r;
}

void RestGateway::Handle(std::shared_ptr<HttpCall> call, HttpResponder respond) {
  const HttpRequest& req = call->request;
  const std::string request_id = RequestIdOf(req);
  const std::string& path = req.path;
  const bool api = routes_ == Routes::kAll && (path == "/v1/detect" || path == "/v1/resolve" ||
                                               path == "/v1/sector/detect" ||
                                               path == "/v1/sector/resolve");
  const bool probe = path == "/healthz" || path == "/readyz";
  const std::string method = routes_ == Routes::kAll ? MethodOf(path) : "http";
  auto refuse = [&](int status, const absl::Status& s, const std::string& reason) {
    respond(Refuse(status, s, method, reason, req.peer, request_id));
  };
  if (!api && !probe) {
    return refuse(404,
                  absl::NotFoundError(
                      "no such path: " + path +
                      (routes_ == Routes::kAll
                           ? " (POST /v1/detect, POST /v1/resolve, POST /v1/sector/detect, "
                             "POST /v1/sector/resolve, GET /healthz, GET /readyz)"
                           : " (the health port serves GET /healthz and GET /readyz)")),
                  "not_found");
  }
  const bool method_ok = api ? req.method == "POST" : req.method == "GET" || req.method == "HEAD";
  if (!method_ok) {
    const std::string allow = api ? "POST" : "GET, HEAD";
    HttpResponse r = Refuse(405,
                            absl::InvalidArgumentError(req.method + " " + path +
                                                       ": method not allowed; use " + allow),
                            method, "method_not_allowed", req.peer, request_id);
    r.headers.emplace_back("Allow", allow);
    return respond(std::move(r));
  }
  if (path == "/healthz") return respond(Json(200, "{\"status\": \"live\"}\n", request_id));
  if (path == "/readyz") {
    if (ready_ && ready_()) return respond(Json(200, "{\"status\": \"ready\"}\n", request_id));
    HttpResponse r = Json(503, "{\"status\": \"not ready\"}\n", request_id);
    r.headers.emplace_back("Retry-After", "1");
    return respond(std::move(r));
  }

  CallContext ctx;
  ctx.peer = req.peer;
  ctx.request_id = request_id;
  ctx.is_cancelled = [this, call] { return call->client_gone() || stopping_.load(); };
  std::optional<std::string> timeout = req.Query("timeout");
  if (!timeout && req.Header("Timeout") != nullptr) timeout = *req.Header("Timeout");
  if (timeout && !timeout->empty()) {
    absl::StatusOr<absl::Duration> d = ParseTimeout(*timeout);
    if (!d.ok()) return refuse(400, d.status(), "bad_request");
    ctx.deadline = absl::Now() + *d;
  }

  // Parsing (up to the body cap) and the wait run on a runner thread, never
  // on the event loop.
  std::function<void()> job = [this, call, respond, ctx, request_id, method, path] {
    auto answer = [&](const auto& out) {
      respond(out.ok() ? Json(200, api::MessageToJson(*out, false), request_id)
                       : Error(out.status(), request_id));
    };
    auto bad_json = [&](const absl::Status& s) {
      respond(Refuse(400, s, method, "bad_json", ctx.peer, request_id));
    };
    try {
      const std::string& body = call->request.body;
      if (path == "/v1/resolve") {
        absl::StatusOr<v1::ResolveRequest> r = api::ParseResolveRequestJson(body);
        if (!r.ok()) return bad_json(r.status());
        answer(dispatcher_->Resolve(*r, ctx));
      } else if (path == "/v1/detect") {
        absl::StatusOr<v1::DetectRequest> r = api::ParseDetectRequestJson(body);
        if (!r.ok()) return bad_json(r.status());
        answer(dispatcher_->Detect(*r, ctx));
      } else if (path == "/v1/sector/resolve") {
        v1::ResolveSectorRequest r;
        if (absl::Status s = api::JsonToMessage(body, &r); !s.ok()) return bad_json(s);
        answer(dispatcher_->ResolveSector(r, ctx));
      } else {
        v1::DetectSectorRequest r;
        if (absl::Status s = api::JsonToMessage(body, &r); !s.ok()) return bad_json(s);
        answer(dispatcher_->DetectSector(r, ctx));
      }
    } catch (const std::exception& e) {
      respond(Error(absl::InternalError(std::string("internal error: ") + e.what()), request_id));
    }
  };
  if (!runner_->TryRun(std::move(job)))
    return refuse(503, absl::ResourceExhaustedError("too many REST calls in flight; retry later"),
                  "too_many_calls");
}

}  // namespace cdr::server
