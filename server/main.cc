// cdr-server: cdr.v1.ConflictResolutionService over gRPC (with health and
// reflection), REST/JSON and Prometheus metrics, numerics on a bounded
// worker pool. See --help and docs/operations.md.
//
// Startup prints one line per port; SIGTERM/SIGINT drains: readiness and
// health go false, new calls get UNAVAILABLE, in-flight calls may finish
// within --grace-period-s; then what is left is cancelled (UNAVAILABLE) and
// the process exits 0 within the grace period + 1 s. Exit 2 on bad flags,
// unreadable / invalid TLS files (--tls-cert, --tls-key, --tls-client-ca), or
// a port that cannot be bound (in use: no port sharing; the message names it).
#include <malloc.h>
#include <signal.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>

#include "absl/synchronization/mutex.h"
#include "server/dispatcher.h"
#include "server/grpc_service.h"
#include "server/metrics.h"
#include "server/options.h"
#include "server/rest_gateway.h"
#include "server/tls.h"
#include "server/worker_pool.h"

namespace cdr::server {
namespace {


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
  if (flags->version) {
    std::fputs("cdr-server " CDR_VERSION "\n", stdout);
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
  absl::StatusOr<LimitOptions> limits = EffectiveLimits(o.limits, pool.workers());
  if (!limits.ok()) {
    Say(std::string(limits.status().message()));
    return 2;
  }
  if (limits->search_memory_mb != o.limits.search_memory_mb)
    Say("search memory per request lowered to " + std::to_string(limits->search_memory_mb) +
        " MiB so that " + std::to_string(pool.workers()) + " workers fit --memory-budget-mb " +
        std::to_string(limits->memory_budget_mb));
  metrics.SetWorkers(pool.workers());
  metrics.SetQueueDepth(0);
  metrics.SetInflight(0);
  metrics.SetMemoryBudget(static_cast<double>(limits->memory_budget_mb << 20));
  Dispatcher dispatcher(&pool, &metrics, *limits, StderrLogSink());
  GrpcService service(&dispatcher, &metrics, o.grpc.threads, o.grpc.max_streams);

  // grpc.health.v1 is served by GrpcService itself (on its completion queues).
  grpc::EnableDefaultHealthCheckService(false);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  int grpc_port = 0;
  const std::string grpc_address = HostPort(o.grpc.host, o.grpc.port);
  builder.AddListeningPort(grpc_address, GrpcServerCredentials(*tls), &grpc_port);
  // No port sharing: a second server on a port in use must fail, not split
  // the traffic with the first.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  builder.AddChannelArgument(GRPC_ARG_MAX_CONCURRENT_STREAMS, o.grpc.max_concurrent_streams);
  // gRPC's own buffers and threads are bounded (reflection is a synchronous
  // service with its own threads; everything else runs on GrpcService's
  // completion queues).
  grpc::ResourceQuota quota("cdr-server");
  quota.Resize(kGrpcBufferQuotaBytes);
  quota.SetMaxThreads(8);
  builder.SetResourceQuota(quota);
  // gRPC itself refuses (RESOURCE_EXHAUSTED) only beyond twice the cap, so that
  // a message over the cap gets the dispatcher's INVALID_ARGUMENT naming it.
  builder.SetMaxReceiveMessageSize(
      static_cast<int>(std::min<int64_t>(2LL * o.limits.max_message_bytes, INT32_MAX)));
  service.Register(&builder);
  std::unique_ptr<grpc::Server> grpc_server = builder.BuildAndStart();
  if (grpc_server == nullptr || grpc_port == 0) {
    Say("cannot listen for gRPC on " + grpc_address + " (port in use, or no such address)");
    return 2;
  }
  service.Start();
  service.SetServing(true);
  Say("gRPC (cdr.v1.ConflictResolutionService, grpc.health.v1, reflection) listening on " +
      HostPort(o.grpc.host, grpc_port) + " (" + security + ")");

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
      return 2;
    }
    metrics_port = *port;
    Say("metrics listening on http://" + HostPort(o.metrics.host, metrics_port) +
        "/metrics (plaintext)");
  }
  Say("ready: " + std::to_string(pool.workers()) + " workers, queue capacity " +
      std::to_string(pool.queue_capacity()) + ", memory budget " +
      std::to_string(limits->memory_budget_mb) + " MiB (" +
      std::to_string(limits->request_memory_mb) + " MiB a request, " +
      std::to_string(limits->search_memory_mb) + " MiB a search), version " + CDR_VERSION);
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
  service.SetServing(false);
  const absl::Time give_up = absl::Now() + o.grace_period;
  // Whatever happens below, the process is gone 1 s after the grace period.
  std::thread([give_up] {
    absl::SleepFor(give_up + absl::Milliseconds(900) - absl::Now());
    Say("stopped (forced: shutdown did not finish within the grace period + 0.9 s)");
    std::_Exit(0);
  }).detach();
  const bool idle = pool.WaitIdle(o.grace_period);
  if (!idle) {
    Say("grace period over; cancelling what is left");
    dispatcher.CancelAll();  // every stage of the engine stops within milliseconds
    pool.WaitIdle(absl::Milliseconds(300));
  } else {
    Say("in-flight work finished");
  }
  // Calls still open (idle streams) are cancelled by gRPC.
  grpc_server->Shutdown(absl::ToChronoTime(absl::Now() + absl::Milliseconds(100)));
  pool.WaitIdle(absl::Milliseconds(100));  // the last answers are handed to gRPC
  service.Stop();
  if (rest) rest->Stop();
  if (health_http) health_http->Stop();
  pool.Shutdown();
  Say("stopped");
  // Not returning: nothing is left to release, and destructors (the gRPC
  // server, jobs cancelled past the grace period still unwinding) only add time.
  std::fflush(stderr);
  std::_Exit(0);
}

}  // namespace
}  // namespace cdr::server

int main(int argc, char** argv) {
  // Debian's Abseil checks every mutex acquisition for deadlock cycles (a
  // debug feature; gRPC locks on every call): off.
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  // Each request allocates ~1 MB of sample and PC arrays. With glibc's
  // defaults those blocks are mmapped (or trimmed) and page-faulted afresh on
  // every request; fixed, generous thresholds keep them on the heap for reuse.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  // Few malloc arenas: each reserves 64 MiB of address space, which counts
  // against an address-space limit (prlimit --as, RLIMIT_AS) as much as use.
  mallopt(M_ARENA_MAX, 2);
  try {
    return cdr::server::Run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cdr-server: internal error: %s\n", e.what());
    return 1;
  }
}
