#include "server/metrics.h"

#include <prometheus/counter.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>
#include <prometheus/text_serializer.h>

#include "server/http_server.h"

namespace cdr::server {
namespace {

using prometheus::Histogram;

Histogram::BucketBoundaries SecondsBuckets() {
  return {0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10, 30};
}

Histogram::BucketBoundaries CountBuckets() {
  return {1, 2, 5, 10, 20, 50, 100, 200, 500, 1e3, 1e4, 1e5, 1e6, 1e7};
}

}  // namespace

const char* ShedMethodName(ShedMethod m) {
  switch (m) {
    case ShedMethod::kDetect: return "Detect";
    case ShedMethod::kResolve: return "Resolve";
    case ShedMethod::kResolveStream: return "ResolveStream";
  }
  return "unknown";
}

const char* ShedCodeName(ShedCode c) {
  return c == ShedCode::kUnavailable ? "UNAVAILABLE" : "RESOURCE_EXHAUSTED";
}

Metrics::Metrics(const std::string& version) : registry_(std::make_shared<prometheus::Registry>()) {
  auto& r = *registry_;
  requests_ = &prometheus::BuildCounter()
                   .Name("cdr_requests_total")
                   .Help("Requests answered, by method and status code")
                   .Register(r);
  duration_ = &prometheus::BuildHistogram()
                   .Name("cdr_request_duration_seconds")
                   .Help("Request latency from receipt to answer, seconds")
                   .Register(r);
  resolutions_ = &prometheus::BuildCounter()
                      .Name("cdr_resolutions_total")
                      .Help("Resolutions answered, by termination")
                      .Register(r);
  refusals_ = &prometheus::BuildCounter()
                   .Name("cdr_http_refusals_total")
                   .Help("REST requests and connections refused before the dispatcher, by reason")
                   .Register(r);
  queue_wait_ = &prometheus::BuildHistogram()
                     .Name("cdr_queue_wait_seconds")
                     .Help("Time a request waited for a worker, seconds")
                     .Register(r)
                     .Add({}, SecondsBuckets());
  search_depth_ = &prometheus::BuildHistogram()
                       .Name("cdr_search_depth")
                       .Help("Search depth of RESOLVED answers: the rank of the answer in "
                             "the search order")
                       .Register(r)
                       .Add({}, CountBuckets());
  pc_checks_ = &prometheus::BuildHistogram()
                    .Name("cdr_pc_checks")
                    .Help("PC checks made by the search per resolution")
                    .Register(r)
                    .Add({}, CountBuckets());
  conflicts_ = &prometheus::BuildCounter()
                    .Name("cdr_conflicts_detected_total")
                    .Help("Requests whose current plan conflicts")
                    .Register(r)
                    .Add({});
  queue_depth_ = &prometheus::BuildGauge()
                      .Name("cdr_queue_depth")
                      .Help("Requests waiting for a worker")
                      .Register(r)
                      .Add({});
  inflight_ = &prometheus::BuildGauge()
                   .Name("cdr_inflight_requests")
                   .Help("Requests accepted and not yet answered")
                   .Register(r)
                   .Add({});
  workers_ = &prometheus::BuildGauge()
                  .Name("cdr_workers")
                  .Help("Worker threads running the numerics")
                  .Register(r)
                  .Add({});
  memory_reserved_ = &prometheus::BuildGauge()
                          .Name("cdr_memory_reserved_bytes")
                          .Help("Memory admitted requests hold in the memory budget, bytes")
                          .Register(r)
                          .Add({});
  memory_budget_ = &prometheus::BuildGauge()
                        .Name("cdr_memory_budget_bytes")
                        .Help("The memory budget admitted requests share, bytes")
                        .Register(r)
                        .Add({});
  open_streams_ = &prometheus::BuildGauge()
                       .Name("cdr_open_streams")
                       .Help("ResolveStream calls open")
                       .Register(r)
                       .Add({});
  pool_jobs_ = &prometheus::BuildCounter()
                    .Name("cdr_pool_jobs_total")
                    .Help("Requests the worker pool accepted (a call shed or refused before "
                          "it is not counted)")
                    .Register(r)
                    .Add({});
  prometheus::BuildGauge()
      .Name("cdr_build_info")
      .Help("Build information; the value is always 1")
      .Register(r)
      .Add({{"version", version}})
      .Set(1);
}

Metrics::~Metrics() = default;

void Metrics::Record(const RequestRecord& rec) {
  requests_->Add({{"method", rec.method}, {"code", rec.code}}).Increment();
  duration_->Add({{"method", rec.method}}, SecondsBuckets())
      .Observe(absl::ToDoubleSeconds(rec.latency));
  if (!rec.ran) return;
  queue_wait_->Observe(absl::ToDoubleSeconds(rec.queue_wait));
  if (rec.conflict) conflicts_->Increment();
  if (!rec.termination.empty()) {
    resolutions_->Add({{"termination", rec.termination}}).Increment();
    // Only an answer has a rank; NO_SAFE_MANEUVER's count of every path
    // (up to 2^64) would swamp the histogram's sum.
    if (rec.termination == "TERMINATION_RESOLVED")
      search_depth_->Observe(static_cast<double>(rec.search_depth));
    pc_checks_->Observe(static_cast<double>(rec.pc_checks));
  }
}

void Metrics::RecordShed(ShedMethod method, ShedCode code, absl::Duration latency) {
  const int m = static_cast<int>(method), c = static_cast<int>(code);
  prometheus::Counter* requests = shed_requests_[m][c].load(std::memory_order_acquire);
  if (requests == nullptr) {  // Family::Add returns the same series for the same labels
    requests = &requests_->Add({{"method", ShedMethodName(method)}, {"code", ShedCodeName(code)}});
    shed_requests_[m][c].store(requests, std::memory_order_release);
  }
  prometheus::Histogram* duration = shed_duration_[m].load(std::memory_order_acquire);
  if (duration == nullptr) {
    duration = &duration_->Add({{"method", ShedMethodName(method)}}, SecondsBuckets());
    shed_duration_[m].store(duration, std::memory_order_release);
  }
  requests->Increment();
  duration->Observe(absl::ToDoubleSeconds(latency));
}

void Metrics::CountPoolJob() { pool_jobs_->Increment(); }

void Metrics::RecordRefusal(const std::string& method, const std::string& code,
                            const std::string& reason) {
  requests_->Add({{"method", method}, {"code", code}}).Increment();
  refusals_->Add({{"reason", reason}}).Increment();
}

void Metrics::SetQueueDepth(double n) { queue_depth_->Set(n); }
void Metrics::SetInflight(double n) { inflight_->Set(n); }
void Metrics::SetWorkers(double n) { workers_->Set(n); }
void Metrics::SetMemoryReserved(double bytes) { memory_reserved_->Set(bytes); }
void Metrics::SetMemoryBudget(double bytes) { memory_budget_->Set(bytes); }
void Metrics::SetOpenStreams(double n) { open_streams_->Set(n); }

absl::StatusOr<int> Metrics::Serve(const std::string& host, int port) {
  HttpServerOptions o;
  o.name = "metrics";
  o.host = host;
  o.port = port;
  o.threads = 1;
  o.limits.max_connections = 32;
  o.limits.max_header_bytes = 8 << 10;
  o.limits.max_header_count = 64;
  o.limits.max_body_bytes = 1024;
  std::shared_ptr<prometheus::Registry> registry = registry_;
  auto text = [](int status, std::string body) {
    HttpResponse r;
    r.status = status;
    r.content_type = "text/plain; version=0.0.4; charset=utf-8";
    r.body = std::move(body);
    return r;
  };
  http_ = std::make_unique<HttpServer>(
      o,
      [registry, text](std::shared_ptr<HttpCall> call, HttpResponder respond) {
        const HttpRequest& req = call->request;
        if (req.path != "/metrics") return respond(text(404, "only GET /metrics here\n"));
        if (req.method != "GET" && req.method != "HEAD") {
          HttpResponse r = text(405, "use GET /metrics\n");
          r.headers.emplace_back("Allow", "GET, HEAD");
          return respond(std::move(r));
        }
        respond(text(200, prometheus::TextSerializer().Serialize(registry->Collect())));
      },
      [text](const HttpRefusal& r) { return text(r.status, r.detail + "\n"); });
  absl::StatusOr<int> bound = http_->Start();
  if (!bound.ok()) http_.reset();
  return bound;
}

}  // namespace cdr::server
