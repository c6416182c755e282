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
};

struct RestOptions {
  std::string host = "127.0.0.1";
  int port = 8080;  // 0 = ephemeral; < 0 = no REST gateway
  int threads = 8;  // HTTP I/O threads (they only parse and wait; numerics run on the pool)
};

struct MetricsOptions {
  std::string host = "127.0.0.1";
  int port = 9090;  // 0 = ephemeral; < 0 = no metrics endpoint
};

// Request caps: over a cap is kInvalidArgument naming the field and the cap.
struct LimitOptions {
  EncounterCaps caps;                 // intruders, horizon N, modes, ...
  int max_samples = 100'000;          // Monte Carlo runs R per PC
  uint64_t max_search_depth = 10'000'000;  // options.max_search_depth, and the default limit
  // One request message: over it is kInvalidArgument; gRPC itself refuses
  // messages over twice this (RESOURCE_EXHAUSTED), REST bodies over it get 413.
  int max_message_bytes = 4 << 20;
  // Deadline applied when the caller sets none; zero = no default deadline.
  absl::Duration default_timeout = absl::Seconds(30);
};

struct ServerOptions {
  GrpcOptions grpc;
  RestOptions rest;
  MetricsOptions metrics;
  PoolOptions pool;
  LimitOptions limits;
  absl::Duration grace_period = absl::Seconds(10);  // SIGTERM: time for in-flight work
  std::string port_file;  // written once every port is listening: "grpc=P\nrest=P\nmetrics=P\n"
};

// The engine options every request starts from: caps, max_samples and the
// search-depth limit from `limits` (deadline and cancellation are per call).
ResolverOptions BaseResolverOptions(const LimitOptions& limits);

struct ParsedFlags {
  ServerOptions options;
  bool help = false;  // --help given: print HelpText() and exit 0
};

// Parses argv (`--name=value` or `--name value`), falling back to the
// environment variable of each flag, then to its default.
// Errors: kInvalidArgument naming the flag (or variable) for an unknown flag
// or a malformed value.
absl::StatusOr<ParsedFlags> ParseFlags(int argc, const char* const* argv);

// Every flag with its environment variable, default and meaning.
std::string HelpText();

}  // namespace cdr::server

#endif  // CDR_SERVER_OPTIONS_H_
