// cdr-load: a load generator for cdr-server (cdr.v1.ConflictResolutionService/Resolve)
// on gRPC's asynchronous API (CompletionQueue).
//
//   cdr-load [--target ADDR[,ADDR...]] [--concurrency C | --rate R]
//            [--duration-s S] [--requests N] [--scenarios a.json,b.json,...]
//            [--deadline-ms MS] [--service-config JSON|FILE]
//            [--tls-ca CA.pem [--tls-cert C.pem --tls-key K.pem]] [--json]
//
// Closed loop (default): C callers, each sends its next request when its
// previous one is answered. Open loop (--rate R): requests leave on a fixed
// schedule (request i at start + i/R) whatever the answers do, and each
// latency is measured from the *scheduled* send time, so a server that stalls
// is charged for the requests it delayed (no coordinated omission).
// The run is always bounded: --duration-s (default 10 s unless --requests is
// given) and/or --requests, whichever comes first; each call has a deadline.
// Requests cycle round-robin through the scenario files (parsed once at
// start) and round-robin through the targets (one channel, i.e. one HTTP/2
// connection, per target and --connections-per-target).
//
// --service-config sets the channels' gRPC service config (e.g. a retry
// policy for UNAVAILABLE, so calls ride out a server restart); --tls-* make
// the channels TLS (mutual with a client certificate).
//
// Output: sent/answered counts, throughput (answered/s), latency
// p50/p90/p99/max in ms over every answered call (errors included) and over
// the OK ones, counts by gRPC status code, terminations of the OK answers,
// and answered calls per target. --json prints the same as one JSON object on stdout, nothing
// else. Memory is bounded: a fixed-size histogram per completion thread and
// one small record per call in flight.
// Exit codes: 0 the run finished (whatever the status codes); 1 a target did
// not connect; 2 bad usage or an unreadable / invalid scenario file.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <grpcpp/grpcpp.h>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "api/json.h"
#include "cdr/v1/cdr.grpc.pb.h"
#include "clients/cli/remote.h"
#include "clients/load/histogram.h"

#ifndef CDR_SOURCE_DIR
#define CDR_SOURCE_DIR "."
#endif

namespace cdr::load {
namespace {

using Clock = std::chrono::steady_clock;

constexpr int kExitOk = 0;
constexpr int kExitConnect = 1;
constexpr int kExitUsage = 2;

const char* const kPaperScenarios[] = {"h1-1", "h1-2", "h2-1", "h2-2", "v-1", "v-2"};

struct Flags {
  std::string target = "127.0.0.1:50051";
  int concurrency = 8;
  double rate = 0;  // requests/s; > 0 = open loop
  double duration_s = 0;  // 0 = not given
  int64_t requests = 0;   // 0 = no count bound
  std::string scenarios;  // empty = the six paper scenarios
  int deadline_ms = 1000;
  int connections_per_target = 1;
  int threads = 1;  // completion-queue threads
  double connect_timeout_s = 5;
  std::string service_config;  // JSON text, or a file holding it; empty = gRPC's default
  cli::ClientTls tls;
  bool json = false;
};

int Fail(int code, const std::string& message) {
  std::cerr << "cdr-load: " << message << "\n";
  return code;
}

// "ipv4:a:1,b:2" / "ipv6:[::1]:1,[::1]:2" / "a:1,b:2" / "dns:///host:1" ->
// one gRPC target string per address.
std::vector<std::string> SplitTargets(const std::string& spec) {
  std::string scheme, rest = spec;
  for (const char* s : {"ipv4:", "ipv6:"}) {
    if (spec.rfind(s, 0) == 0) {
      scheme = s;
      rest = spec.substr(std::string(s).size());
    }
  }
  std::vector<std::string> out;
  for (absl::string_view part : absl::StrSplit(rest, ',', absl::SkipWhitespace())) {
    std::string p(part);
    while (!p.empty() && p.front() == ' ') p.erase(p.begin());
    while (!p.empty() && p.back() == ' ') p.pop_back();
    if (!p.empty()) out.push_back(scheme + p);
  }
  return out;
}

std::string DefaultScenarioDir() {
  const std::filesystem::path local = "clients/scenarios/paper";
  if (std::filesystem::is_directory(local)) return local.string();
  return std::string(CDR_SOURCE_DIR) + "/clients/scenarios/paper";
}

absl::StatusOr<std::vector<v1::ResolveRequest>> LoadScenarios(const std::vector<std::string>& files) {
  std::vector<v1::ResolveRequest> out;
  for (const std::string& f : files) {
    std::ifstream in(f);
    if (!in) return absl::NotFoundError("cannot read scenario file " + f);
    std::ostringstream s;
    s << in.rdbuf();
    absl::StatusOr<v1::ResolveRequest> r = api::ParseResolveRequestJson(s.str());
    if (!r.ok()) return absl::InvalidArgumentError(f + ": " + std::string(r.status().message()));
    out.push_back(*std::move(r));
  }
  return out;
}

// One Resolve call in flight.
struct Call {
  grpc::ClientContext context;
  v1::ResolveResponse response;
  grpc::Status status;
  std::unique_ptr<grpc::ClientAsyncResponseReader<v1::ResolveResponse>> reader;
  Clock::time_point start;  // closed loop: the send time; open loop: the scheduled time
  size_t channel = 0;
};

// What one completion thread saw; merged at the end.
struct Stats {
  LatencyHistogram latency;
  LatencyHistogram ok_latency;  // the OK calls only
  std::map<int, uint64_t> by_code;
  std::map<int, uint64_t> by_termination;
  std::vector<uint64_t> by_channel;
  uint64_t answered = 0;
  Clock::time_point last_answer{};
};

class LoadRun {
 public:
  LoadRun(const Flags& flags, std::vector<std::string> targets,
          std::vector<v1::ResolveRequest> requests,
          std::shared_ptr<grpc::ChannelCredentials> credentials, std::string service_config)
      : flags_(flags),
        targets_(std::move(targets)),
        requests_(std::move(requests)),
        credentials_(std::move(credentials)),
        service_config_(std::move(service_config)) {}

  // Creates one channel per target and connection; false (and a message) if
  // one does not connect within the timeout.
  bool Connect(std::string* error) {
    for (size_t ti = 0; ti < targets_.size(); ++ti) {
      const std::string& t = targets_[ti];
      for (int c = 0; c < flags_.connections_per_target; ++c) {
        grpc::ChannelArguments args;
        // Own subchannel pool: each channel really opens its own connection.
        args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
        args.SetMaxReceiveMessageSize(64 << 20);
        if (!service_config_.empty()) args.SetServiceConfigJSON(service_config_);
        auto channel = grpc::CreateCustomChannel(t, credentials_, args);
        const auto until = std::chrono::system_clock::now() +
                           std::chrono::milliseconds(static_cast<int64_t>(flags_.connect_timeout_s * 1000));
        if (!channel->WaitForConnected(until)) {
          *error = "cannot connect to " + t + " within " +
                   absl::StrFormat("%g", flags_.connect_timeout_s) + " s";
          return false;
        }
        stubs_.push_back(v1::ConflictResolutionService::NewStub(channel));
        channel_target_.push_back(ti);
        channels_.push_back(std::move(channel));
      }
    }
    return true;
  }

  void Run() {
    const int nthreads = std::max(1, flags_.threads);
    for (int i = 0; i < nthreads; ++i) {
      cqs_.push_back(std::make_unique<grpc::CompletionQueue>());
      stats_.emplace_back();
      stats_.back().by_channel.assign(stubs_.size(), 0);
    }
    start_ = Clock::now();
    has_end_ = flags_.duration_s > 0;
    end_ = start_ + std::chrono::microseconds(static_cast<int64_t>(flags_.duration_s * 1e6));
    std::vector<std::thread> pollers;
    for (int i = 0; i < nthreads; ++i) pollers.emplace_back([this, i] { Poll(i); });

    if (open_loop()) {
      Schedule();
    } else {
      for (int c = 0; c < flags_.concurrency; ++c) {
        if (!Admit()) break;
        Send(static_cast<size_t>(c) % cqs_.size(), Clock::now());
      }
    }
    // Every sender has stopped (closed loop: a caller stops when it may not
    // send again); wait for the calls in flight, each bounded by its deadline.
    while (true) {
      {
        std::lock_guard<std::mutex> lock(mu_);
        if (!open_loop() || schedule_done_) {
          if (inflight_.load() == 0) break;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    for (auto& cq : cqs_) cq->Shutdown();
    for (auto& t : pollers) t.join();
  }

  void Print(bool json) const {
    Stats all;
    all.by_channel.assign(stubs_.size(), 0);
    all.last_answer = start_;
    for (const Stats& s : stats_) {
      all.latency.Merge(s.latency);
      all.ok_latency.Merge(s.ok_latency);
      for (auto [k, v] : s.by_code) all.by_code[k] += v;
      for (auto [k, v] : s.by_termination) all.by_termination[k] += v;
      for (size_t i = 0; i < s.by_channel.size(); ++i) all.by_channel[i] += s.by_channel[i];
      all.answered += s.answered;
      all.last_answer = std::max(all.last_answer, s.last_answer);
    }
    std::vector<uint64_t> by_target(targets_.size(), 0);
    for (size_t i = 0; i < all.by_channel.size(); ++i) by_target[channel_target_[i]] += all.by_channel[i];
    const double elapsed_s = std::chrono::duration<double>(all.last_answer - start_).count();
    const uint64_t ok = all.by_code.count(0) ? all.by_code.at(0) : 0;
    const double rps = elapsed_s > 0 ? all.answered / elapsed_s : 0;
    const double ok_rps = elapsed_s > 0 ? ok / elapsed_s : 0;
    auto ms = [](uint64_t us) { return us / 1000.0; };
    const double p50 = ms(all.latency.Percentile(0.50)), p90 = ms(all.latency.Percentile(0.90)),
                 p99 = ms(all.latency.Percentile(0.99)), pmax = ms(all.latency.max_us()),
                 mean = all.latency.mean_us() / 1000.0;
    const double ok_p50 = ms(all.ok_latency.Percentile(0.50)),
                 ok_p99 = ms(all.ok_latency.Percentile(0.99)), ok_max = ms(all.ok_latency.max_us());
    const uint64_t sent = sent_.load();
    const uint64_t errors = all.answered - ok;
    auto code_name = [](int c) {
      return absl::StatusCodeToString(static_cast<absl::StatusCode>(c));
    };
    auto term_name = [](int t) { return v1::Termination_Name(static_cast<v1::Termination>(t)); };

    if (json) {
      std::string o = "{";
      o += absl::StrFormat("\"mode\":\"%s\",", open_loop() ? "open" : "closed");
      o += absl::StrFormat("\"concurrency\":%d,\"rate\":%g,", open_loop() ? 0 : flags_.concurrency,
                           open_loop() ? flags_.rate : 0.0);
      o += absl::StrFormat("\"duration_s\":%g,\"requests_limit\":%d,\"deadline_ms\":%d,",
                           flags_.duration_s, flags_.requests, flags_.deadline_ms);
      o += absl::StrFormat("\"scenarios\":%d,\"sent\":%d,\"answered\":%d,\"ok\":%d,\"errors\":%d,",
                           requests_.size(), sent, all.answered, ok, errors);
      o += absl::StrFormat("\"elapsed_s\":%.6f,\"throughput_rps\":%.3f,\"ok_rps\":%.3f,", elapsed_s,
                           rps, ok_rps);
      o += absl::StrFormat(
          "\"latency_ms\":{\"p50\":%.3f,\"p90\":%.3f,\"p99\":%.3f,\"max\":%.3f,\"mean\":%.3f},",
          p50, p90, p99, pmax, mean);
      o += absl::StrFormat("\"ok_latency_ms\":{\"p50\":%.3f,\"p99\":%.3f,\"max\":%.3f},", ok_p50,
                           ok_p99, ok_max);
      if (open_loop()) o += absl::StrFormat("\"max_send_lag_ms\":%.3f,", max_lag_us_ / 1000.0);
      o += "\"status\":{";
      bool first = true;
      for (auto [k, v] : all.by_code) {
        o += absl::StrFormat("%s\"%s\":%d", first ? "" : ",", code_name(k), v);
        first = false;
      }
      o += "},\"terminations\":{";
      first = true;
      for (auto [k, v] : all.by_termination) {
        o += absl::StrFormat("%s\"%s\":%d", first ? "" : ",", term_name(k), v);
        first = false;
      }
      o += "},\"targets\":[";
      for (size_t i = 0; i < targets_.size(); ++i) {
        o += absl::StrFormat("%s{\"target\":\"%s\",\"answered\":%d}", i ? "," : "", targets_[i],
                             by_target[i]);
      }
      o += "]}\n";
      std::fputs(o.c_str(), stdout);
      return;
    }
    std::printf("cdr-load: %s, %zu scenario(s), %zu target(s), deadline %d ms\n",
                open_loop() ? absl::StrFormat("open loop at %g requests/s", flags_.rate).c_str()
                            : absl::StrFormat("closed loop, concurrency %d", flags_.concurrency).c_str(),
                requests_.size(), targets_.size(), flags_.deadline_ms);
    std::printf("requests:    %llu sent, %llu answered (%llu OK, %llu errors) in %.3f s\n",
                static_cast<unsigned long long>(sent), static_cast<unsigned long long>(all.answered),
                static_cast<unsigned long long>(ok), static_cast<unsigned long long>(errors), elapsed_s);
    std::printf("throughput:  %.1f answered/s (%.1f OK/s)\n", rps, ok_rps);
    std::printf("latency ms:  p50 %.3f  p90 %.3f  p99 %.3f  max %.3f  (mean %.3f)%s\n", p50, p90,
                p99, pmax, mean, open_loop() ? "  from the scheduled send time" : "");
    std::printf("OK calls ms: p50 %.3f  p99 %.3f  max %.3f\n", ok_p50, ok_p99, ok_max);
    if (open_loop()) std::printf("send lag:    max %.3f ms behind schedule\n", max_lag_us_ / 1000.0);
    std::printf("status:     ");
    for (auto [k, v] : all.by_code)
      std::printf(" %s %llu", code_name(k).c_str(), static_cast<unsigned long long>(v));
    std::printf("\nterminations:");
    for (auto [k, v] : all.by_termination)
      std::printf(" %s %llu", term_name(k).c_str(), static_cast<unsigned long long>(v));
    std::printf("\ntargets:    ");
    for (size_t i = 0; i < targets_.size(); ++i)
      std::printf(" %s %llu", targets_[i].c_str(), static_cast<unsigned long long>(by_target[i]));
    std::printf("\n");
  }

 private:
  bool open_loop() const { return flags_.rate > 0; }

  // Claims the right to send one more request: false once a bound is reached.
  bool Admit() {
    if (has_end_ && Clock::now() >= end_) return false;
    if (flags_.requests > 0) {
      if (admitted_.fetch_add(1) >= static_cast<uint64_t>(flags_.requests)) return false;
    }
    return true;
  }

  void Send(size_t cq_index, Clock::time_point start) {
    const uint64_t n = sent_.fetch_add(1);
    auto* call = new Call;
    call->start = start;
    // Channel n mod C; scenario (n / C) mod S, so every channel cycles through every scenario.
    call->channel = static_cast<size_t>(n % stubs_.size());
    const size_t scenario = static_cast<size_t>((n / stubs_.size()) % requests_.size());
    call->context.set_deadline(std::chrono::system_clock::now() +
                               std::chrono::milliseconds(flags_.deadline_ms));
    inflight_.fetch_add(1);
    call->reader = stubs_[call->channel]->PrepareAsyncResolve(
        &call->context, requests_[scenario], cqs_[cq_index].get());
    call->reader->StartCall();
    call->reader->Finish(&call->response, &call->status, call);
  }

  void Poll(int i) {
    grpc::CompletionQueue* cq = cqs_[i].get();
    Stats& st = stats_[i];
    void* tag = nullptr;
    bool ok = false;
    while (cq->Next(&tag, &ok)) {
      auto* call = static_cast<Call*>(tag);
      const Clock::time_point now = Clock::now();
      const int64_t us =
          std::chrono::duration_cast<std::chrono::microseconds>(now - call->start).count();
      st.latency.Record(us);
      const int code = static_cast<int>(call->status.error_code());
      if (code == 0) st.ok_latency.Record(us);
      ++st.by_code[code];
      if (code == 0) ++st.by_termination[static_cast<int>(call->response.termination())];
      ++st.by_channel[call->channel];
      ++st.answered;
      st.last_answer = now;
      delete call;
      // Closed loop: this caller sends its next request (before the in-flight
      // count drops, so the drain loop never sees a false zero).
      if (!open_loop() && Admit()) Send(static_cast<size_t>(i), Clock::now());
      inflight_.fetch_sub(1);
    }
  }

  // Open loop: request k leaves at start + k/R.
  void Schedule() {
    const double period_us = 1e6 / flags_.rate;
    uint64_t total = UINT64_MAX;
    if (has_end_) total = static_cast<uint64_t>(std::floor(flags_.duration_s * flags_.rate + 1e-9));
    if (flags_.requests > 0) total = std::min<uint64_t>(total, static_cast<uint64_t>(flags_.requests));
    for (uint64_t k = 0; k < total; ++k) {
      const Clock::time_point at =
          start_ + std::chrono::microseconds(static_cast<int64_t>(std::llround(k * period_us)));
      std::this_thread::sleep_until(at);
      const int64_t lag =
          std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - at).count();
      max_lag_us_ = std::max<int64_t>(max_lag_us_, lag);
      Send(static_cast<size_t>(k % cqs_.size()), at);
    }
    std::lock_guard<std::mutex> lock(mu_);
    schedule_done_ = true;
  }

  const Flags flags_;
  const std::vector<std::string> targets_;
  const std::vector<v1::ResolveRequest> requests_;
  const std::shared_ptr<grpc::ChannelCredentials> credentials_;
  const std::string service_config_;
  std::vector<std::shared_ptr<grpc::Channel>> channels_;
  std::vector<std::unique_ptr<v1::ConflictResolutionService::Stub>> stubs_;
  std::vector<size_t> channel_target_;  // channel -> index into targets_
  std::vector<std::unique_ptr<grpc::CompletionQueue>> cqs_;
  std::vector<Stats> stats_;  // one per completion thread
  Clock::time_point start_, end_;
  bool has_end_ = false;
  std::atomic<uint64_t> sent_{0}, admitted_{0};
  std::atomic<int64_t> inflight_{0};
  int64_t max_lag_us_ = 0;  // written by the scheduler only, read after it ends
  std::mutex mu_;
  bool schedule_done_ = false;
};

int Main(int argc, char** argv) {
  Flags f;
  CLI::App app{
      "cdr-load: load generator for cdr-server (cdr.v1.ConflictResolutionService/Resolve,\n"
      "async gRPC).\n"
      "Closed loop by default (--concurrency callers, each sends its next request when the\n"
      "previous is answered); --rate R switches to open loop (a fixed schedule of R requests/s,\n"
      "latency measured from each scheduled send time: no coordinated omission).\n"
      "Always bounded: --duration-s (default 10 s unless --requests is given) and/or --requests.\n"
      "Prints throughput (answered/s), latency p50/p90/p99/max (ms, every answered call),\n"
      "counts by gRPC status code, terminations and calls per target; exit 0 when the run\n"
      "finished, 1 when a target does not connect, 2 on bad usage or a bad scenario file.",
      "cdr-load"};
  app.set_version_flag("--version", "cdr-load " CDR_VERSION, "print \"cdr-load VERSION\" and exit");
  app.add_option("--target", f.target,
                 "server address(es): HOST:PORT, or a comma-separated list with client-side\n"
                 "round-robin, optionally with a scheme: ipv4:127.0.0.1:50051,127.0.0.1:50052\n"
                 "(one connection per address; requests spread round-robin across them)")
      ->capture_default_str();
  app.add_option("--concurrency,-c", f.concurrency,
                 "closed loop: callers, each with one request in flight")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--rate,-r", f.rate,
                 "open loop: requests per second on a fixed schedule (0 = closed loop)")
      ->check(CLI::Range(0.0, 1e7));
  app.add_option("--duration-s,-d", f.duration_s,
                 "stop sending after this many seconds (default 10 s if --requests is not given)")
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--requests,-n", f.requests, "stop after sending this many requests")
      ->check(CLI::Range(int64_t{1}, int64_t{1} << 50));
  app.add_option("--scenarios", f.scenarios,
                 "comma-separated ResolveRequest JSON files, sent round-robin (parsed once);\n"
                 "default: the six paper scenarios h1-1 h1-2 h2-1 h2-2 v-1 v-2 in\n"
                 "clients/scenarios/paper/ (relative to the working folder, else the source tree)");
  app.add_option("--deadline-ms", f.deadline_ms, "deadline of each call, ms")
      ->check(CLI::Range(1, 86'400'000))
      ->capture_default_str();
  app.add_option("--connections-per-target", f.connections_per_target,
                 "channels (HTTP/2 connections) per target address")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--threads", f.threads, "completion-queue threads of this client")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--connect-timeout-s", f.connect_timeout_s,
                 "time each connection gets to come up before the run (not measured)")
      ->check(CLI::Range(0.001, 3600.0))
      ->capture_default_str();
  app.add_option("--service-config", f.service_config,
                 "gRPC service config of the channels: JSON text, or a file holding it; e.g. a\n"
                 "retry policy: {\"methodConfig\":[{\"name\":[{\"service\":\n"
                 "\"cdr.v1.ConflictResolutionService\"}],\n"
                 "\"retryPolicy\":{\"maxAttempts\":5,\"initialBackoff\":\"0.1s\",\"maxBackoff\":\"1s\",\n"
                 "\"backoffMultiplier\":2,\"retryableStatusCodes\":[\"UNAVAILABLE\"]}}]}");
  app.add_option("--tls-ca", f.tls.ca_file, "TLS: PEM CA that signed the server's certificate");
  app.add_option("--tls-cert", f.tls.cert_file, "TLS: PEM client certificate (mutual TLS)");
  app.add_option("--tls-key", f.tls.key_file, "TLS: PEM private key of --tls-cert");
  app.add_flag("--json", f.json, "print the results as one JSON object on stdout, nothing else");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  if (f.duration_s <= 0 && f.requests <= 0) f.duration_s = 10;

  const std::vector<std::string> targets = SplitTargets(f.target);
  if (targets.empty()) return Fail(kExitUsage, "--target: no address in '" + f.target + "'");
  std::vector<std::string> files;
  if (f.scenarios.empty()) {
    const std::string dir = DefaultScenarioDir();
    for (const char* n : kPaperScenarios) files.push_back(dir + "/" + n + ".json");
  } else {
    for (absl::string_view p : absl::StrSplit(f.scenarios, ',', absl::SkipWhitespace()))
      files.emplace_back(p);
  }
  if (files.empty()) return Fail(kExitUsage, "--scenarios: no file");
  absl::StatusOr<std::vector<v1::ResolveRequest>> requests = LoadScenarios(files);
  if (!requests.ok()) return Fail(kExitUsage, std::string(requests.status().message()));

  std::string service_config = f.service_config;
  if (!service_config.empty() && service_config.front() != '{') {
    std::ifstream in(service_config);
    if (!in) return Fail(kExitUsage, "--service-config: cannot read " + service_config);
    std::ostringstream s;
    s << in.rdbuf();
    service_config = s.str();
  }
  if (!service_config.empty()) {
    google::protobuf::Struct parsed;
    if (!google::protobuf::util::JsonStringToMessage(service_config, &parsed).ok())
      return Fail(kExitUsage, "--service-config: not a JSON object");
  }
  absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> credentials =
      cli::ChannelCredentialsFor(f.tls);
  if (!credentials.ok()) return Fail(kExitUsage, std::string(credentials.status().message()));

  LoadRun run(f, targets, *std::move(requests), *std::move(credentials), std::move(service_config));
  std::string error;
  if (!run.Connect(&error)) return Fail(kExitConnect, error);
  run.Run();
  run.Print(f.json);
  return kExitOk;
}

}  // namespace
}  // namespace cdr::load

int main(int argc, char** argv) { return cdr::load::Main(argc, argv); }
