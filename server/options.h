// cdr-server configuration: nested per concern (Triton-style), filled from
// command-line flags with environment-variable fallbacks (flag > env >
// default), the container convention.
#ifndef CDR_SERVER_OPTIONS_H_
#define CDR_SERVER_OPTIONS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "core/resolver/prepared_encounter.h"
#include "server/worker_pool.h"

namespace cdr::server {

struct GrpcOptions {
  std::string host = "127.0.0.1";  // bind address; the container sets 0.0.0.0
  int port = 50051;                // 0 = an ephemeral port (reported at startup)
  // Open ResolveStream calls, server-wide; one more is refused at once with
  // RESOURCE_EXHAUSTED. An idle stream holds no thread, only its buffers.
  int max_streams = 1000;
  // Concurrent calls per HTTP/2 connection (GRPC_ARG_MAX_CONCURRENT_STREAMS);
  // a client opening more waits for one to end.
  int max_concurrent_streams = 100;
  // Threads that poll the network and admit gRPC calls (one completion queue
  // each); they never compute. One handles ~15,000 calls/s here, and every
  // further thread competes for the same sockets: on a 2-core virtual
  // machine two threads double the CPU a refused call costs (63 -> 130 us).
  int threads = 1;
};

struct RestOptions {
  std::string host = "127.0.0.1";
  int port = 8080;  // 0 = ephemeral; < 0 = no REST gateway
  // Event-loop threads: they parse and write; numerics run on the pool. Any
  // number of connections share them (an idle connection holds no thread).
  int threads = 2;
  // Open connections; a new one beyond this gets 503 at once (TLS: is
  // closed) without costing a thread. Lowered at startup to leave file
  // descriptors for gRPC when `ulimit -n` is small.
  int max_connections = 256;
  int max_header_bytes = 16 << 10;  // request line + header fields; beyond: 431
  int max_header_count = 100;       // header fields; beyond: 431
  // Seconds (>= 1): a connection with no request in progress that sends
  // nothing for this long (before its first request, between keep-alive
  // requests) is closed.
  int idle_timeout_s = 5;
  // Seconds (>= 1): a request must arrive whole (first byte to last, body
  // included) within this long, else 408 and close (slow senders).
  int request_timeout_s = 10;
};

// A plaintext listener for /healthz and /readyz only, on its own bind: for
// Docker HEALTHCHECK and Kubernetes httpGet probes when REST and gRPC are
// TLS-only.
struct HealthOptions {
  std::string host = "127.0.0.1";
  int port = -1;  // 0 = ephemeral; < 0 = off
};

// The metrics endpoint is always plaintext HTTP, on its own bind address (a
// scrape network apart from the ground stations' one).
struct MetricsOptions {
  std::string host = "127.0.0.1";
  int port = 9090;  // 0 = ephemeral; < 0 = no metrics endpoint
};

// Transport security of the gRPC and REST ports (PEM file paths; empty = off).
// cert + key: TLS (server authentication). client_ca as well: mutual TLS, only
// clients presenting a certificate signed by that CA are served (gRPC:
// REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY; REST: the handshake fails
// without a verified client certificate).
struct TlsOptions {
  std::string cert_file;       // server certificate chain (PEM)
  std::string key_file;        // its private key (PEM, unencrypted)
  std::string client_ca_file;  // CA certificate(s) that client certificates must chain to
  bool enabled() const { return !cert_file.empty(); }
  bool mutual() const { return !client_ca_file.empty(); }
};

// Request caps: over a cap is kInvalidArgument naming the field and the cap.
struct LimitOptions {
  EncounterCaps caps;                 // intruders, horizon N, modes, ...
  int max_samples = 100'000;          // Monte Carlo runs R per PC
  int max_sector_aircraft = 200;      // sector.aircraft of DetectSector / ResolveSector
  uint64_t max_search_depth = 10'000'000;  // options.max_search_depth, and the default limit
  // One request message: over it is kInvalidArgument; gRPC itself refuses
  // messages over twice this (RESOURCE_EXHAUSTED), REST bodies over it get 413.
  int max_message_bytes = 4 << 20;
  // Deadline applied when the caller sets none; zero = no default deadline.
  absl::Duration default_timeout = absl::Seconds(30);
  // Memory, in MiB (request costs: core/resolver/request_cost.h). The process
  // budget is what every admitted request may allocate together: each worker
  // holds search_memory_mb for its search, the rest is shared by the admitted
  // requests' data and predictions, reserved at admission (over it:
  // RESOURCE_EXHAUSTED at once) and released when the job ends. One request
  // may need at most request_memory_mb (over it: INVALID_ARGUMENT naming the
  // fields). The defaults fit a 1 GiB container with 2 workers
  // (WorstCaseMemoryBytes: 960 MiB).
  uint64_t memory_budget_mb = 768;
  uint64_t request_memory_mb = 448;
  // A search stops (LIMIT_REACHED, stop reason NODES) once its prefix tree
  // and cached states hold this much. Lowered at startup when the workers'
  // searches would not leave request_memory_mb of the budget (EffectiveLimits).
  // 256 MiB holds every list-algorithm search of the paper's trellis (5
  // modes, N = 10: 4.4 million prefixes, ~160 MiB); best-first needs far less.
  uint64_t search_memory_mb = 256;
};

struct ServerOptions {
  GrpcOptions grpc;
  RestOptions rest;
  MetricsOptions metrics;
  HealthOptions health;
  TlsOptions tls;
  PoolOptions pool;
  LimitOptions limits;
  absl::Duration grace_period = absl::Seconds(10);  // SIGTERM: time for in-flight work
  // Written once every port is listening: "grpc=P\nrest=P\nmetrics=P\nhealth=P\n".
  std::string port_file;
};

// The engine options every request starts from: caps, max_samples, the
// search-depth and search-memory limits from `limits` (deadline and
// cancellation are per call).
ResolverOptions BaseResolverOptions(const LimitOptions& limits);

// `limits` with search_memory_mb lowered, if needed, so that `workers`
// searches leave request_memory_mb - search_memory_mb of the budget to share:
// at most (memory_budget_mb - request_memory_mb) / (workers - 1).
// Errors: kInvalidArgument naming the flags when request_memory_mb exceeds
// memory_budget_mb, search_memory_mb is not below request_memory_mb, or less
// than 1 MiB per search would be left.
absl::StatusOr<LimitOptions> EffectiveLimits(const LimitOptions& limits, int workers);

// Memory the server process may use at most with `options` (after
// EffectiveLimits): the memory budget, the process-wide draws cache, gRPC's
// buffer quota (kGrpcBufferQuotaBytes) and a fixed baseline (code, threads,
// allocator), kServerBaselineBytes. Container memory limits must be above it.
inline constexpr uint64_t kGrpcBufferQuotaBytes = uint64_t{64} << 20;
inline constexpr uint64_t kServerBaselineBytes = uint64_t{64} << 20;
uint64_t WorstCaseMemoryBytes(const ServerOptions& options);

struct ParsedFlags {
  ServerOptions options;
  bool help = false;     // --help given: print HelpText() and exit 0
  bool version = false;  // --version given: print the version and exit 0
};

// Parses argv (`--name=value` or `--name value`), falling back to the
// environment variable of each flag, then to its default. --metrics-host and
// --health-host win over --host for their ports, whatever the order. Hosts
// are stored unbracketed ("[::1]" becomes "::1").
// Errors: kInvalidArgument naming the flag (or variable) for an unknown flag,
// a malformed value, or TLS flags that do not go together (--tls-cert without
// --tls-key or the reverse, --tls-client-ca without --tls-cert). The files
// themselves are read and checked at startup (server/tls.h).
absl::StatusOr<ParsedFlags> ParseFlags(int argc, const char* const* argv);

// Every flag with its environment variable, default and meaning.
std::string HelpText();

// "host:port", with the host in brackets when it is an IPv6 address
// ("[::1]:50051"). Hosts are kept without brackets ("--host [::1]" = "::1").
std::string HostPort(const std::string& host, int port);

}  // namespace cdr::server

#endif  // CDR_SERVER_OPTIONS_H_
