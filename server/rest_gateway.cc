#include "server/rest_gateway.h"

#include <httplib.h>

#include <exception>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "api/json.h"

namespace cdr::server {
namespace {

std::string JsonEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out;
}

void SendError(httplib::Response& res, const absl::Status& s) {
  res.status = HttpStatusFor(s.code());
  if (s.code() == absl::StatusCode::kResourceExhausted ||
      s.code() == absl::StatusCode::kUnavailable)
    res.set_header("Retry-After", "1");
  res.set_content("{\"code\": \"" + absl::StatusCodeToString(s.code()) + "\", \"message\": \"" +
                      JsonEscape(std::string(s.message())) + "\"}\n",
                  "application/json");
}

void SendJson(httplib::Response& res, int status, const std::string& body) {
  res.status = status;
  res.set_content(body, "application/json");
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

RestGateway::RestGateway(Dispatcher* dispatcher, const RestOptions& options, int max_body_bytes,
                         std::function<bool()> ready, const TlsOptions& tls)
    : dispatcher_(dispatcher),
      options_(options),
      max_body_bytes_(max_body_bytes),
      ready_(std::move(ready)),
      http_(tls.enabled()
                ? std::make_unique<httplib::SSLServer>(
                      tls.cert_file.c_str(), tls.key_file.c_str(),
                      tls.mutual() ? tls.client_ca_file.c_str() : nullptr)
                : std::make_unique<httplib::Server>()) {}

RestGateway::~RestGateway() { Stop(); }

absl::StatusOr<int> RestGateway::Start() {
  httplib::Server& h = *http_;
  if (!h.is_valid())
    return absl::InvalidArgumentError("rest: cannot load the TLS certificate, key or client CA");
  h.set_tcp_nodelay(true);
  // A silent client is dropped after the idle timeout: before its first
  // request and between requests (keep-alive wait), and within one (reads).
  h.set_keep_alive_timeout(options_.idle_timeout_s);
  h.set_read_timeout(options_.idle_timeout_s, 0);
  h.set_payload_max_length(static_cast<size_t>(max_body_bytes_));
  const int threads = options_.threads;
  h.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  h.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
    SendError(res, absl::InternalError("internal error"));
  });
  auto route = [this](const char* method) {
    return [this, method](const httplib::Request& req, httplib::Response& res) {
      try {
        Route(method, req, res);
      } catch (const std::exception& e) {
        SendError(res, absl::InternalError(std::string("internal error: ") + e.what()));
      } catch (...) {
        SendError(res, absl::InternalError("internal error"));
      }
    };
  };
  h.Get(".*", route("GET"));
  h.Post(".*", route("POST"));
  h.Put(".*", route("PUT"));
  h.Patch(".*", route("PATCH"));
  h.Delete(".*", route("DELETE"));
  h.Options(".*", route("OPTIONS"));

  int port = options_.port;
  if (port == 0) {
    port = h.bind_to_any_port(options_.host);
    if (port < 0) return absl::UnavailableError("rest: cannot bind " + options_.host);
  } else if (!h.bind_to_port(options_.host, port)) {
    return absl::UnavailableError("rest: cannot bind " + options_.host + ":" + std::to_string(port));
  }
  thread_ = std::thread([this] { http_->listen_after_bind(); });
  // stop() before the listener runs would be lost: wait until it does.
  for (int i = 0; i < 5000 && !http_->is_running(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  return port;
}

void RestGateway::Stop() {
  if (thread_.joinable()) {
    http_->stop();
    thread_.join();
  }
}

void RestGateway::Route(const char* method, const httplib::Request& req, httplib::Response& res) {
  const std::string m = method;
  const std::string& path = req.path;
  const bool api = path == "/v1/detect" || path == "/v1/resolve";
  const bool probe = path == "/healthz" || path == "/readyz";
  if (!api && !probe)
    return SendError(res, absl::NotFoundError("no such path: " + path +
                                              " (POST /v1/detect, POST /v1/resolve, GET /healthz, "
                                              "GET /readyz)"));
  const char* want = api ? "POST" : "GET";
  if (m != want) {
    res.set_header("Allow", want);
    SendError(res, absl::InvalidArgumentError(m + " " + path + ": method not allowed; use " + want));
    res.status = 405;
    return;
  }
  if (path == "/healthz") return SendJson(res, 200, "{\"status\": \"live\"}\n");
  if (path == "/readyz") {
    if (ready_ && ready_()) return SendJson(res, 200, "{\"status\": \"ready\"}\n");
    res.set_header("Retry-After", "1");
    return SendJson(res, 503, "{\"status\": \"not ready\"}\n");
  }

  CallContext ctx;
  ctx.peer = "ipv4:" + req.remote_addr + ":" + std::to_string(req.remote_port);
  std::string timeout;
  if (req.has_param("timeout")) timeout = req.get_param_value("timeout");
  else if (req.has_header("Timeout")) timeout = req.get_header_value("Timeout");
  if (!timeout.empty()) {
    absl::StatusOr<absl::Duration> d = ParseTimeout(timeout);
    if (!d.ok()) return SendError(res, d.status());
    ctx.deadline = absl::Now() + *d;
  }

  if (path == "/v1/resolve") {
    absl::StatusOr<v1::ResolveRequest> request = api::ParseResolveRequestJson(req.body);
    if (!request.ok()) return SendError(res, request.status());
    absl::StatusOr<v1::ResolveResponse> r = dispatcher_->Resolve(*request, ctx);
    if (!r.ok()) return SendError(res, r.status());
    return SendJson(res, 200, api::MessageToJson(*r, false));
  }
  absl::StatusOr<v1::DetectRequest> request = api::ParseDetectRequestJson(req.body);
  if (!request.ok()) return SendError(res, request.status());
  absl::StatusOr<v1::DetectResponse> r = dispatcher_->Detect(*request, ctx);
  if (!r.ok()) return SendError(res, r.status());
  SendJson(res, 200, api::MessageToJson(*r, false));
}

}  // namespace cdr::server
