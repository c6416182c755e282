#include "server/http_server.h"

#define BOOST_BEAST_USE_STD_STRING_VIEW 1
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/stream_traits.hpp>
#include <boost/beast/http/basic_parser.hpp>
#include <boost/beast/http/error.hpp>
#include <boost/beast/http/status.hpp>

#include <array>
#include <chrono>
#include <mutex>
#include <thread>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "server/options.h"

namespace cdr::server {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace ssl = asio::ssl;
using tcp = asio::ip::tcp;
using error_code = boost::system::error_code;
using Clock = std::chrono::steady_clock;

Clock::duration ToChrono(absl::Duration d) { return absl::ToChronoNanoseconds(d); }

// A connection refused at the cap lingers this long (its 503 written, its
// input read and dropped) so that the client reads the 503 instead of a reset;
// at most kMaxRefusing such connections at once, beyond that they are closed.
constexpr auto kLinger = std::chrono::seconds(1);
constexpr int kMaxRefusing = 16;

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string PercentDecode(std::string_view s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '+') {
      out += ' ';
    } else if (s[i] == '%' && i + 2 < s.size() && HexDigit(s[i + 1]) >= 0 &&
               HexDigit(s[i + 2]) >= 0) {
      out += static_cast<char>(HexDigit(s[i + 1]) * 16 + HexDigit(s[i + 2]));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

std::string PeerName(const tcp::socket& s) {
  error_code ec;
  const tcp::endpoint ep = s.remote_endpoint(ec);
  if (ec) return "unknown";
  const asio::ip::address a = ep.address();
  if (a.is_v4()) return absl::StrCat("ipv4:", a.to_string(), ":", ep.port());
  return absl::StrCat("ipv6:[", a.to_string(), "]:", ep.port());
}

// The request parser: header fields counted as they come (the byte cap is
// basic_parser's header_limit, the body cap its body_limit, for chunked
// bodies too), the body appended to a string.
class RequestParser : public http::basic_parser<true> {
 public:
  explicit RequestParser(const HttpLimits& limits) : max_fields_(limits.max_header_count) {
    header_limit(static_cast<std::uint32_t>(limits.max_header_bytes));
    body_limit(static_cast<std::uint64_t>(limits.max_body_bytes));
  }
  HttpRequest request;
  int version = 11;
  bool too_many_fields = false;

 private:
  void on_request_impl(http::verb, std::string_view method, std::string_view target, int v,
                       error_code&) override {
    request.method = std::string(method);
    request.target = std::string(target);
    version = v;
  }
  void on_response_impl(int, std::string_view, int, error_code&) override {}
  void on_field_impl(http::field, std::string_view name, std::string_view value,
                     error_code& ec) override {
    if (static_cast<int>(request.headers.size()) >= max_fields_) {
      too_many_fields = true;
      ec = http::error::header_limit;
      return;
    }
    request.headers.emplace_back(std::string(name), std::string(value));
  }
  void on_header_impl(error_code&) override {}
  void on_body_init_impl(const boost::optional<std::uint64_t>& length, error_code&) override {
    if (length) request.body.reserve(static_cast<size_t>(*length));  // <= body_limit
  }
  std::size_t on_body_impl(std::string_view s, error_code&) override {
    request.body.append(s);
    return s.size();
  }
  void on_chunk_header_impl(std::uint64_t, std::string_view, error_code&) override {}
  std::size_t on_chunk_body_impl(std::uint64_t, std::string_view s, error_code&) override {
    request.body.append(s);
    return s.size();
  }
  void on_finish_impl(error_code&) override {}

  int max_fields_;
};

std::string Serialize(const HttpResponse& r, int version, bool keep_alive, bool head) {
  std::string out = absl::StrCat(
      "HTTP/1.1 ", r.status, " ",
      std::string(http::obsolete_reason(static_cast<http::status>(r.status))), "\r\n");
  if (!r.content_type.empty()) absl::StrAppend(&out, "Content-Type: ", r.content_type, "\r\n");
  absl::StrAppend(&out, "Content-Length: ", r.body.size(), "\r\n");
  for (const auto& [k, v] : r.headers) absl::StrAppend(&out, k, ": ", v, "\r\n");
  if (!keep_alive) out += "Connection: close\r\n";
  else if (version < 11) out += "Connection: keep-alive\r\n";
  out += "\r\n";
  if (!head) out += r.body;
  return out;
}

}  // namespace

const std::string* HttpRequest::Header(std::string_view name) const {
  for (const auto& [k, v] : headers)
    if (absl::EqualsIgnoreCase(k, absl::string_view(name.data(), name.size()))) return &v;
  return nullptr;
}

std::optional<std::string> HttpRequest::Query(std::string_view name) const {
  std::string_view q = query;
  while (!q.empty()) {
    const size_t amp = q.find('&');
    std::string_view pair = q.substr(0, amp);
    q = amp == std::string_view::npos ? std::string_view() : q.substr(amp + 1);
    const size_t eq = pair.find('=');
    if (PercentDecode(pair.substr(0, eq)) != name) continue;
    return eq == std::string_view::npos ? std::string() : PercentDecode(pair.substr(eq + 1));
  }
  return std::nullopt;
}

struct HttpServer::Impl {
  Impl(HttpServerOptions o, HttpHandler h, HttpRefuse r)
      : options(std::move(o)), handler(std::move(h)), refuse(std::move(r)),
        ioc(std::max(1, options.threads)) {}

  void Accept();
  void OnAccept(const error_code& ec, tcp::socket socket);
  HttpResponse Refusal(const HttpRefusal& r) {
    HttpResponse resp = refuse ? refuse(r) : HttpResponse{};
    resp.status = r.status;
    return resp;
  }

  const HttpServerOptions options;
  const HttpHandler handler;
  const HttpRefuse refuse;
  // Before ioc: sessions destroyed with the io_context's pending handlers
  // still count themselves out here.
  std::atomic<int> open{0};
  std::atomic<int> refusing{0};
  std::atomic<int> answering{0};
  std::atomic<bool> stopped{false};
  std::optional<ssl::context> tls;
  asio::io_context ioc;
  tcp::acceptor acceptor{ioc};
  asio::steady_timer backoff{ioc};
  std::vector<std::thread> threads;
  std::mutex stop_mu;
};

namespace {

// One connection: the phases below, all on the socket's strand.
template <class Stream>
class Session : public std::enable_shared_from_this<Session<Stream>> {
 public:
  // `counted`: an admitted connection (Impl::open), else one refused at the cap.
  Session(HttpServer::Impl* impl, Stream stream, bool counted)
      : impl_(impl),
        stream_(std::move(stream)),
        buffer_(static_cast<size_t>(impl->options.limits.max_header_bytes) + 4096),
        timer_(stream_.get_executor()),
        counted_(counted),
        peer_(PeerName(Socket())) {}
  ~Session() {
    Answered();
    if (counted_) impl_->open.fetch_sub(1);
    else impl_->refusing.fetch_sub(1);
  }

  void Start() {
    if constexpr (std::is_same_v<Stream, tcp::socket>) {
      StartRequest();
    } else {
      phase_ = Phase::kHandshake;
      Arm(impl_->options.limits.request_timeout);
      stream_.async_handshake(ssl::stream_base::server,
                              [self = this->shared_from_this()](const error_code& ec) {
                                if (self->phase_ == Phase::kClosed) return;
                                if (ec) return self->Close();
                                self->StartRequest();
                              });
    }
  }

  // Writes `response` (a refusal at the connection cap) and closes.
  void StartRefused(HttpResponse response) {
    keep_alive_ = false;
    Write(Serialize(response, 11, false, false));
  }

 private:
  // kIdle: no request begun (idle timeout); kReading: one begun (request
  // timeout); kCalling: the handler has it (no timeout, the peer watched);
  // kWriting: its answer going out; kAfterWrite: waiting for the watch read.
  enum class Phase {
    kHandshake, kIdle, kReading, kCalling, kWriting, kAfterWrite, kLinger, kClosed
  };

  tcp::socket& Socket() { return beast::get_lowest_layer(stream_); }
  const HttpLimits& limits() const { return impl_->options.limits; }

  void Arm(absl::Duration d) { ArmAt(Clock::now() + ToChrono(d)); }
  void ArmAt(Clock::time_point t) {
    timer_.expires_at(t);
    timer_.async_wait([self = this->shared_from_this()](const error_code& ec) {
      if (!ec) self->OnTimer();
    });
  }
  void OnTimer() {
    if (timer_.expiry() > Clock::now()) return;  // re-armed since
    switch (phase_) {
      case Phase::kIdle:
      case Phase::kReading:
      case Phase::kAfterWrite: {
        timed_out_ = true;
        error_code ec;
        Socket().cancel(ec);  // the pending read completes with operation_aborted
        break;
      }
      case Phase::kHandshake:
      case Phase::kWriting:
      case Phase::kLinger: Close(); break;
      case Phase::kCalling:
      case Phase::kClosed: break;
    }
  }

  void StartRequest() {
    parser_.emplace(limits());
    parser_->eager(false);  // stop after the header: Expect: 100-continue
    header_seen_ = false;
    timed_out_ = false;
    phase_ = Phase::kIdle;
    Arm(limits().idle_timeout);
    Parse();
  }

  // Feeds the buffered bytes to the parser; then dispatches, or reads more.
  void Parse() {
    for (;;) {
      if (phase_ == Phase::kIdle && buffer_.size() > 0) {
        phase_ = Phase::kReading;  // the request's first byte: its own clock starts
        Arm(limits().request_timeout);
      }
      error_code ec;
      size_t used = 0;
      if (buffer_.size() > 0) {
        used = parser_->put(buffer_.data(), ec);
        buffer_.consume(used);
      }
      if (ec == http::error::need_more) ec = {};
      if (ec) return OnReadError(ec);
      if (parser_->is_header_done() && !header_seen_) {
        header_seen_ = true;
        parser_->eager(true);
        const std::string* expect = parser_->request.Header("Expect");
        if (!parser_->is_done() && expect != nullptr &&
            absl::EqualsIgnoreCase(absl::StripAsciiWhitespace(*expect), "100-continue")) {
          interim_ = "HTTP/1.1 100 Continue\r\n\r\n";
          asio::async_write(stream_, asio::buffer(interim_),
                            [self = this->shared_from_this()](const error_code& e, size_t) {
                              if (self->phase_ == Phase::kClosed) return;
                              if (e) return self->Close();
                              self->Parse();
                            });
          return;
        }
      }
      if (parser_->is_done()) return Dispatch();
      if (used == 0 || buffer_.size() == 0) break;
    }
    if (buffer_.size() >= buffer_.max_size())  // a header that cannot fit
      return OnReadError(http::error::buffer_overflow);
    stream_.async_read_some(
        buffer_.prepare(std::min<size_t>(64 << 10, buffer_.max_size() - buffer_.size())),
        [self = this->shared_from_this()](const error_code& ec, size_t n) {
          self->OnBytes(ec, n);
        });
  }

  void OnBytes(const error_code& ec, size_t n) {
    if (phase_ == Phase::kClosed) return;
    if (timed_out_) return OnReadError(ec);
    if (ec) return Close();  // closed or reset by the client: nothing to answer
    buffer_.commit(n);
    Parse();
  }

  void OnReadError(const error_code& ec) {
    if (timed_out_) {
      timed_out_ = false;
      if (phase_ != Phase::kReading || !std::is_same_v<Stream, tcp::socket>) return Close();
      return Refuse(408, "request_timeout",
                    absl::StrCat("request not complete within ",
                                 absl::FormatDuration(limits().request_timeout)));
    }
    if (ec == http::error::header_limit || ec == http::error::buffer_overflow) {
      return Refuse(431, "headers_too_large",
                    parser_->too_many_fields
                        ? absl::StrCat("more than ", limits().max_header_count, " header fields")
                        : absl::StrCat("request header over ", limits().max_header_bytes,
                                       " bytes"));
    }
    if (ec == http::error::body_limit)
      return Refuse(413, "body_too_large",
                    absl::StrCat("request body over ", limits().max_body_bytes, " bytes"));
    if (ec.category() == http::make_error_code(http::error::end_of_stream).category())
      return Refuse(400, "bad_request", absl::StrCat("malformed HTTP request: ", ec.message()));
    Close();
  }

  void Refuse(int status, std::string reason, std::string detail) {
    HttpRefusal r;
    r.status = status;
    r.reason = std::move(reason);
    r.detail = std::move(detail);
    r.peer = peer_;
    if (parser_) {
      r.method = parser_->request.method;
      r.path = parser_->request.target.substr(0, parser_->request.target.find('?'));
    }
    keep_alive_ = false;
    Write(Serialize(impl_->Refusal(r), 11, false, false));
  }

  void Dispatch() {
    HttpRequest req = std::move(parser_->request);
    const size_t q = req.target.find('?');
    req.path = req.target.substr(0, q);
    if (q != std::string::npos) req.query = req.target.substr(q + 1);
    req.peer = peer_;
    keep_alive_ = parser_->keep_alive();
    version_ = parser_->version;
    head_ = req.method == "HEAD";
    parser_.reset();
    call_ = std::make_shared<HttpCall>(std::move(req));
    answering_ = true;
    impl_->answering.fetch_add(1);
    phase_ = Phase::kCalling;
    timer_.cancel();
    WatchPeer();
    auto self = this->shared_from_this();
    auto executor = stream_.get_executor();
    HttpResponder respond = [self, executor](HttpResponse r) {
      asio::post(executor, [self, r = std::move(r)]() mutable { self->OnResponse(std::move(r)); });
    };
    impl_->handler(call_, std::move(respond));
  }

  // While a call runs (and its answer is written): a read that notices the
  // client leaving. Bytes it gets (a pipelined request) stay in the buffer;
  // once a next request is there, the watch ends (it would wait for bytes
  // the client has no reason to send).
  void WatchPeer() {
    if (watching_ || peer_closed_ || buffer_.size() > 0) return;
    const size_t room = buffer_.max_size() - buffer_.size();
    if (room == 0) return;  // back-pressure: the client sent far ahead
    watching_ = true;
    stream_.async_read_some(buffer_.prepare(std::min<size_t>(room, 16 << 10)),
                            [self = this->shared_from_this()](const error_code& ec, size_t n) {
                              self->OnWatch(ec, n);
                            });
  }
  void OnWatch(const error_code& ec, size_t n) {
    watching_ = false;
    if (phase_ == Phase::kClosed) return;
    if (ec) {
      peer_closed_ = true;
      if (call_) call_->set_client_gone();
    } else {
      buffer_.commit(n);
    }
    switch (phase_) {
      case Phase::kCalling:
      case Phase::kWriting:
        if (!ec) WatchPeer();
        break;
      case Phase::kAfterWrite:
        if (ec) return Close();
        StartRequest();
        break;
      default: break;
    }
  }

  void OnResponse(HttpResponse r) {
    if (phase_ != Phase::kCalling) return;
    if (peer_closed_) return Close();
    Write(Serialize(r, version_, keep_alive_, head_));
  }

  void Write(std::string bytes) {
    out_ = std::move(bytes);
    phase_ = Phase::kWriting;
    Arm(limits().request_timeout);
    asio::async_write(stream_, asio::buffer(out_),
                      [self = this->shared_from_this()](const error_code& ec, size_t) {
                        self->OnWrite(ec);
                      });
  }

  void Answered() {
    if (answering_) impl_->answering.fetch_sub(1);
    answering_ = false;
  }

  void OnWrite(const error_code& ec) {
    if (phase_ == Phase::kClosed) return;
    Answered();
    call_.reset();
    out_.clear();
    if (ec) return Close();
    if (!keep_alive_) return Linger();
    if (watching_) {  // the next request starts when that read returns
      phase_ = Phase::kAfterWrite;
      Arm(limits().idle_timeout);
      return;
    }
    if (peer_closed_) return Close();
    StartRequest();
  }

  // Half-closes and drops what the client still sends (at most kLinger), so
  // that a response written before its request was read in full arrives
  // instead of a reset.
  void Linger() {
    if (watching_) return Close();
    phase_ = Phase::kLinger;
    error_code ec;
    Socket().shutdown(tcp::socket::shutdown_send, ec);
    ArmAt(Clock::now() + kLinger);
    Drain();
  }
  void Drain() {
    Socket().async_read_some(asio::buffer(scratch_),
                             [self = this->shared_from_this()](const error_code& ec, size_t) {
                               if (self->phase_ == Phase::kClosed) return;
                               if (ec) return self->Close();
                               self->Drain();
                             });
  }

  void Close() {
    phase_ = Phase::kClosed;
    error_code ec;
    timer_.cancel();
    Socket().shutdown(tcp::socket::shutdown_both, ec);
    Socket().close(ec);
    call_.reset();
    Answered();
  }

  HttpServer::Impl* impl_;
  Stream stream_;
  beast::flat_buffer buffer_;
  asio::steady_timer timer_;
  const bool counted_;
  const std::string peer_;
  Phase phase_ = Phase::kIdle;
  std::optional<RequestParser> parser_;
  bool header_seen_ = false;
  bool timed_out_ = false;
  bool watching_ = false;
  bool answering_ = false;
  bool peer_closed_ = false;
  bool keep_alive_ = true;
  bool head_ = false;
  int version_ = 11;
  std::shared_ptr<HttpCall> call_;
  std::string out_, interim_;
  std::array<char, 16 << 10> scratch_;
};

}  // namespace

void HttpServer::Impl::Accept() {
  acceptor.async_accept(asio::make_strand(ioc), [this](const error_code& ec, tcp::socket socket) {
    OnAccept(ec, std::move(socket));
  });
}

void HttpServer::Impl::OnAccept(const error_code& ec, tcp::socket socket) {
  if (stopped.load() || ec == asio::error::operation_aborted) return;
  if (ec) {
    // Out of file descriptors (or buffers): retry shortly instead of spinning.
    backoff.expires_after(std::chrono::milliseconds(50));
    backoff.async_wait([this](const error_code& e) {
      if (!e) Accept();
    });
    return;
  }
  error_code ignored;
  socket.set_option(tcp::no_delay(true), ignored);
  if (open.load() >= options.limits.max_connections) {
    HttpRefusal r;
    r.status = 503;
    r.reason = "too_many_connections";
    r.detail = absl::StrCat("more than ", options.limits.max_connections, " open connections");
    r.peer = PeerName(socket);
    HttpResponse resp = Refusal(r);
    resp.headers.emplace_back("Retry-After", "1");
    if (tls.has_value() || refusing.load() >= kMaxRefusing) {
      socket.close(ignored);  // a TLS handshake would cost what the cap protects
    } else {
      refusing.fetch_add(1);
      std::make_shared<Session<tcp::socket>>(this, std::move(socket), false)
          ->StartRefused(std::move(resp));
    }
  } else {
    open.fetch_add(1);
    if (tls.has_value()) {
      std::make_shared<Session<ssl::stream<tcp::socket>>>(
          this, ssl::stream<tcp::socket>(std::move(socket), *tls), true)
          ->Start();
    } else {
      std::make_shared<Session<tcp::socket>>(this, std::move(socket), true)->Start();
    }
  }
  Accept();
}

HttpServer::HttpServer(HttpServerOptions options, HttpHandler handler, HttpRefuse refuse)
    : impl_(std::make_shared<Impl>(std::move(options), std::move(handler), std::move(refuse))) {}

HttpServer::~HttpServer() { Stop(); }

int HttpServer::open_connections() const { return impl_->open.load(); }
int HttpServer::calls_in_progress() const { return impl_->answering.load(); }

absl::StatusOr<int> HttpServer::Start() {
  Impl& m = *impl_;
  const HttpServerOptions& o = m.options;
  const std::string where = HostPort(o.host, o.port);
  if (o.tls.enabled()) {
    m.tls.emplace(ssl::context::tls_server);
    m.tls->set_options(ssl::context::default_workarounds | ssl::context::no_sslv2 |
                       ssl::context::no_sslv3 | ssl::context::no_tlsv1 |
                       ssl::context::no_tlsv1_1 | ssl::context::single_dh_use);
    error_code ec;
    m.tls->use_certificate_chain(asio::buffer(o.tls.cert_pem), ec);
    if (!ec) m.tls->use_private_key(asio::buffer(o.tls.key_pem), ssl::context::pem, ec);
    if (!ec && !o.tls.client_ca_pem.empty()) {
      m.tls->add_certificate_authority(asio::buffer(o.tls.client_ca_pem), ec);
      if (!ec)
        m.tls->set_verify_mode(ssl::verify_peer | ssl::verify_fail_if_no_peer_cert, ec);
    }
    if (ec)
      return absl::InvalidArgumentError(
          absl::StrCat(o.name, ": cannot use the TLS certificate, key or client CA: ",
                       ec.message()));
  }
  error_code ec;
  tcp::resolver resolver(m.ioc);
  std::string host = o.host;
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']')
    host = host.substr(1, host.size() - 2);
  const auto results = resolver.resolve(host, std::to_string(o.port),
                                        tcp::resolver::passive | tcp::resolver::numeric_service,
                                        ec);
  if (ec || results.empty())
    return absl::UnavailableError(
        absl::StrCat(o.name, ": cannot listen on ", where, ": ", ec ? ec.message() : "no address"));
  const tcp::endpoint endpoint = results.begin()->endpoint();
  m.acceptor.open(endpoint.protocol(), ec);
  // SO_REUSEADDR only: a restart may bind over connections in TIME_WAIT, but
  // Linux still refuses a port another socket listens on (no SO_REUSEPORT).
  if (!ec) m.acceptor.set_option(tcp::acceptor::reuse_address(true), ec);
  if (!ec) m.acceptor.bind(endpoint, ec);
  if (!ec) m.acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    error_code ignored;
    m.acceptor.close(ignored);
    return absl::UnavailableError(
        absl::StrCat(o.name, ": cannot listen on ", where, ": ", ec.message()));
  }
  const int port = m.acceptor.local_endpoint(ec).port();
  m.Accept();
  for (int i = 0; i < std::max(1, o.threads); ++i) m.threads.emplace_back([&m] { m.ioc.run(); });
  return port;
}

void HttpServer::Stop() {
  Impl& m = *impl_;
  std::lock_guard<std::mutex> lock(m.stop_mu);
  if (m.stopped.exchange(true) && m.threads.empty()) return;
  asio::post(m.ioc, [&m] {
    error_code ignored;
    m.acceptor.close(ignored);
    m.backoff.cancel();
  });
  m.ioc.stop();
  for (std::thread& t : m.threads) t.join();
  m.threads.clear();
}

}  // namespace cdr::server
