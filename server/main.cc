// cdr-server: cdr.v1.ConflictResolutionService over gRPC (with health and
// reflection), REST/JSON and Prometheus metrics, numerics on a bounded
// worker pool. See --help and docs/operations.md.
//
// Startup prints one line per port; SIGTERM/SIGINT drains: readiness and
// health go false, new calls get UNAVAILABLE, in-flight calls finish within
// --grace-period-s, then exit 0. Exit 2 when the REST or health port cannot
// be bound (in use: the message names it), 1 for the other ports, 2 on bad
// flags or unreadable / invalid TLS files (--tls-cert, --tls-key, --tls-client-ca).
#include <malloc.h>
#include <signal.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>

#include "server/dispatcher.h"
#include "server/grpc_service.h"
#include "server/metrics.h"
#include "server/options.h"
#include "server/rest_gateway.h"
#include "server/tls.h"
#include "server/worker_pool.h"

#ifndef CDR_VERSION
#define CDR_VERSION "0.0.0"
#endif

namespace cdr::server {
namespace {

constexpr char kServiceName[] = "cdr.v1.ConflictResolutionService";

void Say(const std::string& line) { StderrLogSink()("cdr-server: " + line); }

bool WritePortFile(const std::string& path, int grpc, int rest, int metrics, int health) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << "grpc=" << grpc << "\nrest=" << rest << "\nmetrics=" << metrics
        << "\nhealth=" << health << "\n";
    if (!out) return false;
  }
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

// REST connections that fit the file-descriptor limit with room for gRPC,
// metrics and the process itself (half of what is left after 128).
int FitConnectionsToFdLimit(int wanted) {
  rlimit r{};
  if (getrlimit(RLIMIT_NOFILE, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return wanted;
  const int64_t fit = std::max<int64_t>(8, (static_cast<int64_t>(r.rlim_cur) - 128) / 2);
  if (wanted <= fit) return wanted;
  Say("--rest-max-connections " + std::to_string(wanted) + " lowered to " + std::to_string(fit) +
      " to leave file descriptors for gRPC (ulimit -n " + std::to_string(r.rlim_cur) + ")");
  return static_cast<int>(fit);
}

int Run(int argc, char** argv) {
  // Signals are taken by sigwait() below; every thread started later inherits the mask.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  signal(SIGPIPE, SIG_IGN);

  absl::StatusOr<ParsedFlags> flags = ParseFlags(argc, argv);
  if (!flags.ok()) {
    Say(std::string(flags.status().message()));
    return 2;
  }
  if (flags->help) {
    std::fputs(HelpText().c_str(), stdout);
    return 0;
  }
  const ServerOptions& o = flags->options;
  absl::StatusOr<TlsMaterial> tls = LoadTlsMaterial(o.tls);
  if (!tls.ok()) {
    Say(std::string(tls.status().message()));
    return 2;
  }
  const std::string security = !o.tls.enabled() ? "plaintext"
                               : o.tls.mutual() ? "mutual TLS, client certificates required"
                                                : "TLS";

  Metrics metrics(CDR_VERSION);
  WorkerPool pool(o.pool);
  metrics.SetWorkers(pool.workers());
  metrics.SetQueueDepth(0);
  metrics.SetInflight(0);
  Dispatcher dispatcher(&pool, &metrics, o.limits, StderrLogSink());
  GrpcService service(&dispatcher);

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  int grpc_port = 0;
  builder.AddListeningPort(HostPort(o.grpc.host, o.grpc.port),
                           GrpcServerCredentials(*tls), &grpc_port);
  // gRPC itself refuses (RESOURCE_EXHAUSTED) only beyond twice the cap, so that
  // a message over the cap gets the dispatcher's INVALID_ARGUMENT naming it.
  builder.SetMaxReceiveMessageSize(
      static_cast<int>(std::min<int64_t>(2LL * o.limits.max_message_bytes, INT32_MAX)));
  builder.RegisterService(&service);
  std::unique_ptr<grpc::Server> grpc_server = builder.BuildAndStart();
  if (grpc_server == nullptr || grpc_port == 0) {
    Say("cannot listen for gRPC on " + o.grpc.host + ":" + std::to_string(o.grpc.port));
    return 1;
  }
  grpc::HealthCheckServiceInterface* health = grpc_server->GetHealthCheckService();
  health->SetServingStatus(true);
  health->SetServingStatus(kServiceName, true);
  Say("gRPC (cdr.v1.ConflictResolutionService, grpc.health.v1, reflection) listening on " +
      o.grpc.host + ":" + std::to_string(grpc_port) + " (" + security + ")");

  int rest_port = -1;
  std::unique_ptr<RestGateway> rest;
  if (o.rest.port >= 0) {
    RestOptions rest_options = o.rest;
    rest_options.max_connections = FitConnectionsToFdLimit(o.rest.max_connections);
    rest = std::make_unique<RestGateway>(
        &dispatcher, &metrics, RestHttpOptions(rest_options, o.limits.max_message_bytes, *tls),
        [&dispatcher] { return !dispatcher.draining(); }, StderrLogSink(),
        RestGateway::Routes::kAll, pool.workers() + pool.queue_capacity() + 4);
    absl::StatusOr<int> port = rest->Start();
    if (!port.ok()) {
      Say(std::string(port.status().message()));
      grpc_server->Shutdown();
      return 2;
    }
    rest_port = *port;
    Say(std::string("REST (POST /v1/detect /v1/resolve, GET /healthz /readyz) listening on ") +
        (o.tls.enabled() ? "https://" : "http://") + HostPort(o.rest.host, rest_port) + " (" +
        security + ", at most " + std::to_string(rest_options.max_connections) + " connections)");
  }

  int health_port = -1;
  std::unique_ptr<RestGateway> health_http;
  if (o.health.port >= 0) {
    health_http = std::make_unique<RestGateway>(
        nullptr, &metrics, HealthHttpOptions(o.health, o.rest),
        [&dispatcher] { return !dispatcher.draining(); }, StderrLogSink(),
        RestGateway::Routes::kProbesOnly);
    absl::StatusOr<int> port = health_http->Start();
    if (!port.ok()) {
      Say(std::string(port.status().message()));
      grpc_server->Shutdown();
      return 2;
    }
    health_port = *port;
    Say("health (GET /healthz /readyz) listening on http://" +
        HostPort(o.health.host, health_port) + " (plaintext)");
  }

  int metrics_port = -1;
  if (o.metrics.port >= 0) {
    absl::StatusOr<int> port = metrics.Serve(o.metrics.host, o.metrics.port);
    if (!port.ok()) {
      Say(std::string(port.status().message()));
      grpc_server->Shutdown();
      return 1;
    }
    metrics_port = *port;
    Say("metrics listening on http://" + HostPort(o.metrics.host, metrics_port) +
        "/metrics (plaintext)");
  }
  Say("ready: " + std::to_string(pool.workers()) + " workers, queue capacity " +
      std::to_string(pool.queue_capacity()) + ", version " + CDR_VERSION);
  if (!o.port_file.empty() &&
      !WritePortFile(o.port_file, grpc_port, rest_port, metrics_port, health_port)) {
    Say("cannot write --port-file " + o.port_file);
    grpc_server->Shutdown();
    return 1;
  }

  int sig = 0;
  sigwait(&stop_signals, &sig);
  Say(std::string("received ") + (sig == SIGTERM ? "SIGTERM" : "SIGINT") +
      ": draining (not ready, refusing new calls)");
  dispatcher.StartDraining();
  health->SetServingStatus(false);
  health->SetServingStatus(kServiceName, false);
  const absl::Time give_up = absl::Now() + o.grace_period;
  const bool idle = pool.WaitIdle(o.grace_period);
  Say(idle ? "in-flight work finished" : "grace period over; cancelling what is left");
  // Calls still open past the grace period are cancelled by gRPC.
  grpc_server->Shutdown(absl::ToChronoTime(std::max(give_up, absl::Now() + absl::Milliseconds(200))));
  if (rest) rest->Stop();
  if (health_http) health_http->Stop();
  pool.Shutdown();
  Say("stopped");
  return 0;
}

}  // namespace
}  // namespace cdr::server

int main(int argc, char** argv) {
  // Each request allocates ~1 MB of sample and PC arrays. With glibc's
  // defaults those blocks are mmapped (or trimmed) and page-faulted afresh on
  // every request; fixed, generous thresholds keep them on the heap for reuse.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  try {
    return cdr::server::Run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cdr-server: internal error: %s\n", e.what());
    return 1;
  }
}
