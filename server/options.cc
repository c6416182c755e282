#include "server/options.h"

#include <algorithm>
#include <cstdlib>
#include <functional>
#include <limits>
#include <sstream>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "core/random/standard_draws.h"

namespace cdr::server {
namespace {

struct Flag {
  const char* name;  // without "--"
  const char* env;
  std::string default_value;
  const char* help;
  std::function<bool(const std::string&, ServerOptions&)> set;  // false = malformed
};

bool SetInt(const std::string& v, int& out, int min) {
  int x = 0;
  if (!absl::SimpleAtoi(v, &x) || x < min) return false;
  out = x;
  return true;
}

bool SetU64(const std::string& v, uint64_t& out) {
  uint64_t x = 0;
  if (!absl::SimpleAtoi(v, &x) || x == 0) return false;
  out = x;
  return true;
}

bool SetMb(const std::string& v, uint64_t& out) {
  uint64_t x = 0;
  if (!absl::SimpleAtoi(v, &x) || x == 0 || x > (uint64_t{1} << 30)) return false;
  out = x;
  return true;
}

// A bind address: "::1" and "[::1]" both give "::1".
std::string UnbracketHost(const std::string& host) {
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']')
    return host.substr(1, host.size() - 2);
  return host;
}

// A bind address, unbracketed; false for an empty or malformed one.
bool SetHost(const std::string& v, std::string& out) {
  const std::string h = UnbracketHost(v);
  if (h.empty() || h.find_first_of("[]/ ") != std::string::npos) return false;
  out = h;
  return true;
}

bool SetSeconds(const std::string& v, absl::Duration& out) {
  double s = 0;
  if (!absl::SimpleAtod(v, &s) || !(s >= 0) || s > 1e9) return false;
  out = absl::Seconds(s);
  return true;
}

std::string Str(int x) { return std::to_string(x); }
std::string Str(uint64_t x) { return std::to_string(x); }
std::string Str(absl::Duration d) {
  std::ostringstream s;
  s << absl::ToDoubleSeconds(d);
  return s.str();
}

const std::vector<Flag>& Flags() {
  static const ServerOptions d;
  static const auto* flags = new std::vector<Flag>{
      {"host", "CDR_HOST", d.grpc.host,
       "bind address of every port (container: 0.0.0.0; IPv6: ::1 or [::1])",
       [](const std::string& v, ServerOptions& o) {
         if (!SetHost(v, o.grpc.host)) return false;
         o.rest.host = o.metrics.host = o.health.host = o.grpc.host;
         return true;
       }},
      {"grpc-port", "CDR_GRPC_PORT", Str(d.grpc.port), "gRPC port (0 = ephemeral)",
       [](const std::string& v, ServerOptions& o) { return SetInt(v, o.grpc.port, 0); }},
      {"rest-port", "CDR_REST_PORT", Str(d.rest.port), "REST/JSON port (0 = ephemeral, -1 = off)",
       [](const std::string& v, ServerOptions& o) { return SetInt(v, o.rest.port, -1); }},
      {"rest-threads", "CDR_REST_THREADS", Str(d.rest.threads),
       "REST event-loop threads (shared by every connection)",
       [](const std::string& v, ServerOptions& o) { return SetInt(v, o.rest.threads, 1); }},
      {"rest-max-connections", "CDR_REST_MAX_CONNECTIONS", Str(d.rest.max_connections),
       "REST: open connections; beyond, 503 at once (lowered to fit ulimit -n)",
       [](const std::string& v, ServerOptions& o) {
         return SetInt(v, o.rest.max_connections, 1);
       }},
      {"rest-max-header-bytes", "CDR_REST_MAX_HEADER_BYTES", Str(d.rest.max_header_bytes),
       "REST: request line + header fields, bytes; beyond, 431",
       [](const std::string& v, ServerOptions& o) {
         return SetInt(v, o.rest.max_header_bytes, 1024);
       }},
      {"rest-max-headers", "CDR_REST_MAX_HEADERS", Str(d.rest.max_header_count),
       "REST: header fields per request; beyond, 431",
       [](const std::string& v, ServerOptions& o) {
         return SetInt(v, o.rest.max_header_count, 8);
       }},
      {"rest-idle-timeout-s", "CDR_REST_IDLE_TIMEOUT_S", Str(d.rest.idle_timeout_s),
       "REST: close a connection with no request in progress after this many silent seconds",
       [](const std::string& v, ServerOptions& o) {
         return SetInt(v, o.rest.idle_timeout_s, 1);
       }},
      {"rest-request-timeout-s", "CDR_REST_REQUEST_TIMEOUT_S", Str(d.rest.request_timeout_s),
       "REST: a request must arrive whole within this many seconds; else 408",
       [](const std::string& v, ServerOptions& o) {
         return SetInt(v, o.rest.request_timeout_s, 1);
       }},
      {"health-port", "CDR_HEALTH_PORT", Str(d.health.port),
       "plaintext GET /healthz /readyz port, for probes when TLS is on (0 = ephemeral, -1 = off)",
       [](const std::string& v, ServerOptions& o) { return SetInt(v, o.health.port, -1); }},
      {"health-host", "CDR_HEALTH_HOST", "",
       "bind address of the (always plaintext) health port; default: --host",
       [](const std::string& v, ServerOptions& o) { return SetHost(v, o.health.host); }},
      {"metrics-port", "CDR_METRICS_PORT", Str(d.metrics.port),
       "Prometheus /metrics port (0 = ephemeral, -1 = off)",
       [](const std::string& v, ServerOptions& o) { return SetInt(v, o.metrics.port, -1); }},
      {"metrics-host", "CDR_METRICS_HOST", "",
       "bind address of the (always plaintext) metrics port; default: --host",
       [](const std::string& v, ServerOptions& o) { return SetHost(v, o.metrics.host); }},
      {"tls-cert", "CDR_TLS_CERT", d.tls.cert_file,
       "PEM server certificate chain: TLS on the gRPC and REST ports (with --tls-key)",
       [](const std::string& v, ServerOptions& o) {
         o.tls.cert_file = v;
         return true;
       }},
      {"tls-key", "CDR_TLS_KEY", d.tls.key_file, "PEM private key of --tls-cert",
       [](const std::string& v, ServerOptions& o) {
         o.tls.key_file = v;
         return true;
       }},
      {"tls-client-ca", "CDR_TLS_CLIENT_CA", d.tls.client_ca_file,
       "PEM CA certificate(s): mutual TLS, only clients with a certificate it signed are served",
       [](const std::string& v, ServerOptions& o) {
         o.tls.client_ca_file = v;
         return true;
       }},
      {"workers", "CDR_WORKERS", Str(d.pool.workers),
       "worker threads for the numerics (0 = hardware threads)",
       [](const std::string& v, ServerOptions& o) { return SetInt(v, o.pool.workers, 0); }},
      {"queue-capacity", "CDR_QUEUE_CAPACITY", Str(d.pool.queue_capacity),
       "requests that may wait for a worker; beyond: RESOURCE_EXHAUSTED / 503",
       [](const std::string& v, ServerOptions& o) {
         return SetInt(v, o.pool.queue_capacity, 0);
       }},
      {"grace-period-s", "CDR_GRACE_PERIOD_S", Str(d.grace_period),
       "SIGTERM/SIGINT: seconds in-flight work may take to finish",
       [](const std::string& v, ServerOptions& o) { return SetSeconds(v, o.grace_period); }},
      {"default-timeout-s", "CDR_DEFAULT_TIMEOUT_S", Str(d.limits.default_timeout),
       "deadline of a request that sets none (0 = none)",
       [](const std::string& v, ServerOptions& o) {
         return SetSeconds(v, o.limits.default_timeout);
       }},
      {"max-intruders", "CDR_MAX_INTRUDERS", Str(d.limits.caps.max_intruders),
       "cap on encounter.intruders",
       [](const std::string& v, ServerOptions& o) {
         return SetInt(v, o.limits.caps.max_intruders, 1);
       }},
      {"max-sector-aircraft", "CDR_MAX_SECTOR_AIRCRAFT", Str(d.limits.max_sector_aircraft),
       "cap on sector.aircraft (DetectSector, ResolveSector)",
       [](const std::string& v, ServerOptions& o) {
         return SetInt(v, o.limits.max_sector_aircraft, 1);
       }},
      {"max-horizon-steps", "CDR_MAX_HORIZON_STEPS", Str(d.limits.caps.max_horizon_steps),
       "cap on encounter.horizon_steps (N)",
       [](const std::string& v, ServerOptions& o) {
         return SetInt(v, o.limits.caps.max_horizon_steps, 1);
       }},
      {"max-modes", "CDR_MAX_MODES", Str(d.limits.caps.max_modes),
       "cap on the modes of the ownship and of each intruder",
       [](const std::string& v, ServerOptions& o) {
         return SetInt(v, o.limits.caps.max_modes, 1);
       }},
      {"max-samples", "CDR_MAX_SAMPLES", Str(d.limits.max_samples),
       "cap on options.samples (Monte Carlo runs R)",
       [](const std::string& v, ServerOptions& o) {
         return SetInt(v, o.limits.max_samples, 1);
       }},
      {"max-search-depth", "CDR_MAX_SEARCH_DEPTH", Str(d.limits.max_search_depth),
       "cap on options.max_search_depth, and the default depth limit",
       [](const std::string& v, ServerOptions& o) {
         return SetU64(v, o.limits.max_search_depth);
       }},
      {"max-message-bytes", "CDR_MAX_MESSAGE_BYTES", Str(d.limits.max_message_bytes),
       "cap on one request message (gRPC message, REST body)",
       [](const std::string& v, ServerOptions& o) {
         return SetInt(v, o.limits.max_message_bytes, 1024);
       }},
      {"memory-budget-mb", "CDR_MEMORY_BUDGET_MB", Str(d.limits.memory_budget_mb),
       "MiB that admitted requests may allocate together (searches of the workers included); "
       "over it: RESOURCE_EXHAUSTED",
       [](const std::string& v, ServerOptions& o) {
         return SetMb(v, o.limits.memory_budget_mb);
       }},
      {"request-memory-mb", "CDR_REQUEST_MEMORY_MB", Str(d.limits.request_memory_mb),
       "MiB one request may need (estimated before it runs); over it: INVALID_ARGUMENT",
       [](const std::string& v, ServerOptions& o) {
         return SetMb(v, o.limits.request_memory_mb);
       }},
      {"search-memory-mb", "CDR_SEARCH_MEMORY_MB", Str(d.limits.search_memory_mb),
       "MiB of one search's prefix tree; over it the search stops (LIMIT_REACHED, NODES)",
       [](const std::string& v, ServerOptions& o) {
         return SetMb(v, o.limits.search_memory_mb);
       }},
      {"grpc-threads", "CDR_GRPC_THREADS", Str(d.grpc.threads),
       "gRPC threads (network and admission; they never compute)",
       [](const std::string& v, ServerOptions& o) { return SetInt(v, o.grpc.threads, 1); }},
      {"max-streams", "CDR_MAX_STREAMS", Str(d.grpc.max_streams),
       "open ResolveStream calls, server-wide; beyond: RESOURCE_EXHAUSTED",
       [](const std::string& v, ServerOptions& o) { return SetInt(v, o.grpc.max_streams, 1); }},
      {"max-concurrent-streams", "CDR_MAX_CONCURRENT_STREAMS", Str(d.grpc.max_concurrent_streams),
       "gRPC calls at once per HTTP/2 connection",
       [](const std::string& v, ServerOptions& o) {
         return SetInt(v, o.grpc.max_concurrent_streams, 1);
       }},
      {"port-file", "CDR_PORT_FILE", d.port_file,
       "write \"grpc=P rest=P metrics=P health=P\" lines here once listening",
       [](const std::string& v, ServerOptions& o) {
         o.port_file = v;
         return true;
       }},
  };
  return *flags;
}

const Flag* Find(const std::string& name) {
  for (const Flag& f : Flags())
    if (name == f.name) return &f;
  return nullptr;
}

}  // namespace

ResolverOptions BaseResolverOptions(const LimitOptions& limits) {
  ResolverOptions base;
  base.caps = limits.caps;
  base.max_samples = limits.max_samples;
  base.limits.max_search_depth = limits.max_search_depth;
  base.limits.max_memory_bytes = limits.search_memory_mb << 20;
  return base;
}

absl::StatusOr<LimitOptions> EffectiveLimits(const LimitOptions& limits, int workers) {
  LimitOptions out = limits;
  if (out.request_memory_mb > out.memory_budget_mb)
    return absl::InvalidArgumentError(absl::StrCat(
        "--request-memory-mb ", out.request_memory_mb, " is over --memory-budget-mb ",
        out.memory_budget_mb));
  if (out.search_memory_mb >= out.request_memory_mb)
    return absl::InvalidArgumentError(absl::StrCat(
        "--search-memory-mb ", out.search_memory_mb, " must be below --request-memory-mb ",
        out.request_memory_mb, " (a search is part of its request)"));
  if (workers > 1) {
    const uint64_t most = (out.memory_budget_mb - out.request_memory_mb) / (workers - 1);
    if (most < 1)
      return absl::InvalidArgumentError(absl::StrCat(
          "--memory-budget-mb ", out.memory_budget_mb, " leaves no search memory for ", workers,
          " workers beside --request-memory-mb ", out.request_memory_mb));
    out.search_memory_mb = std::min(out.search_memory_mb, most);
  }
  return out;
}

uint64_t WorstCaseMemoryBytes(const ServerOptions& options) {
  return (options.limits.memory_budget_mb << 20) + kStandardDrawsCacheBytes +
         kGrpcBufferQuotaBytes + kServerBaselineBytes;
}

std::string HostPort(const std::string& host, int port) {
  const bool v6 = host.find(':') != std::string::npos;
  return (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

absl::StatusOr<ParsedFlags> ParseFlags(int argc, const char* const* argv) {
  ParsedFlags parsed;
  std::vector<std::pair<const Flag*, std::string>> given;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      parsed.help = true;
      return parsed;
    }
    if (arg == "--version") {
      parsed.version = true;
      return parsed;
    }
    if (arg.rfind("--", 0) != 0) return absl::InvalidArgumentError("unexpected argument " + arg);
    std::string name = arg.substr(2), value;
    const size_t eq = name.find('=');
    const bool has_value = eq != std::string::npos;
    if (has_value) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const Flag* f = Find(name);
    if (f == nullptr) return absl::InvalidArgumentError("unknown flag --" + name + " (see --help)");
    if (!has_value) {
      if (i + 1 >= argc) return absl::InvalidArgumentError("--" + name + ": missing value");
      value = argv[++i];
    }
    given.emplace_back(f, value);
  }
  for (const Flag& f : Flags()) {
    const char* env = std::getenv(f.env);
    if (env != nullptr && !f.set(env, parsed.options))
      return absl::InvalidArgumentError(std::string(f.env) + ": malformed value '" + env + "'");
  }
  auto env_or_empty = [](const char* name) {
    const char* v = std::getenv(name);
    return std::string(v != nullptr ? v : "");
  };
  std::string metrics_host_value = env_or_empty("CDR_METRICS_HOST");
  std::string health_host_value = env_or_empty("CDR_HEALTH_HOST");
  for (const auto& [f, value] : given) {
    if (!f->set(value, parsed.options))
      return absl::InvalidArgumentError(std::string("--") + f->name + ": malformed value '" +
                                        value + "'");
    if (std::string(f->name) == "metrics-host") metrics_host_value = value;
    if (std::string(f->name) == "health-host") health_host_value = value;
  }
  ServerOptions& o = parsed.options;
  // Over --host, whatever the order.
  if (!metrics_host_value.empty()) o.metrics.host = UnbracketHost(metrics_host_value);
  if (!health_host_value.empty()) o.health.host = UnbracketHost(health_host_value);
  if (o.tls.cert_file.empty() != o.tls.key_file.empty())
    return absl::InvalidArgumentError(o.tls.cert_file.empty()
                                          ? "--tls-key needs --tls-cert"
                                          : "--tls-cert needs --tls-key");
  if (!o.tls.client_ca_file.empty() && o.tls.cert_file.empty())
    return absl::InvalidArgumentError(
        "--tls-client-ca needs --tls-cert and --tls-key (mutual TLS is TLS first)");
  return parsed;
}

std::string HelpText() {
  std::ostringstream s;
  s << "cdr-server: probabilistic conflict detection and resolution over gRPC, REST and\n"
       "Prometheus metrics. Flags take --name=value or --name value; each falls back to\n"
       "its environment variable, then to the default.\n\n";
  for (const Flag& f : Flags()) {
    std::string head = std::string("  --") + f.name + " (" + f.env + ")";
    s << head << "\n      " << f.help << "; default: "
      << (f.default_value.empty() ? "\"\"" : f.default_value) << "\n";
  }
  s << "  --help\n      print this text\n";
  s << "  --version\n      print \"cdr-server VERSION\" and exit\n";
  return s.str();
}

}  // namespace cdr::server
