// cdr-load: a load generator for cdr-server (cdr.v1.ConflictResolutionService/Resolve,
// or in sector mode ResolveSector / DetectSector) on gRPC's asynchronous API
// (CompletionQueue).
//
//   cdr-load [--server ADDR[,ADDR...]] [--concurrency C | --rate R]
//            [--duration-s S] [--requests N] [--scenario FILE]...
//            [--sector SECTOR.json [--sector-rpc resolve|detect]]
//            [--deadline-s S] [--service-config JSON|FILE]
//            [--tls-ca CA.pem [--tls-cert C.pem --tls-key K.pem]]
//            [--capacity-first [--capacity-duration-s S]] [--server-pid PID] [--json]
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
// connection, per target and --connections-per-target). --sector (repeatable)
// sends sector files instead (ResolveSectorRequest JSON): ResolveSector, or
// DetectSector with --sector-rpc detect; the report counts their outcomes
// (SETTLED / UNRESOLVED, CONFLICT / NO_CONFLICT) where Resolve's counts its
// terminations.
//
// --capacity-first (with --rate) runs a closed-loop phase first (--concurrency
// callers: the capacity), then the open loop, and prints both and the goodput,
// the open loop's OK/s as a share of the capacity's. --server-pid adds the
// server's CPU seconds and largest thread count per phase (from /proc), and
// every phase reports cdr-load's own CPU seconds.
//
// The generator is built to cost the machine it shares with a server little:
// the scenarios are serialised once (generic stub, byte buffers), only OK
// answers are decoded, and in open loop the sending thread also handles the
// answers of its completion queue between sends (with --threads 1, the
// default, one thread does everything: no wake-up hand-over per call).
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
#include <sys/resource.h>
#include <unistd.h>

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
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/synchronization/mutex.h"
#include "api/json.h"
#include "cdr/v1/cdr.grpc.pb.h"
#include "clients/cli/remote.h"
#include "clients/flags/deprecated_flags.h"
#include "clients/flags/env_fallback.h"
#include "clients/load/histogram.h"
#include "clients/load/workload.h"
#include "core/common/json_text.h"
#include "core/common/text_file.h"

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
  std::string target = "127.0.0.1:50051";  // --server
  int concurrency = 8;
  double rate = 0;  // requests/s; > 0 = open loop
  double duration_s = 0;  // 0 = not given
  int64_t requests = 0;   // 0 = no count bound
  std::vector<std::string> scenarios;  // empty = the six paper scenarios
  std::vector<std::string> sectors;    // sector files: sector mode
  std::string sector_rpc = "resolve";
  double deadline_s = 1;
  int deadline_ms = 1000;  // deadline_s, rounded up to whole ms
  int connections_per_target = 1;
  int threads = 1;  // completion-queue threads
  double connect_timeout_s = 5;
  std::string service_config;  // JSON text, or a file holding it; empty = gRPC's default
  cli::ClientTls tls;
  bool json = false;
  bool capacity_first = false;    // a closed-loop capacity phase before the open loop
  double capacity_duration_s = 0;  // 0 = --duration-s
  int server_pid = 0;             // > 0: read its threads and CPU from /proc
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

// What one phase of a run is: closed loop (rate 0, `concurrency` callers)
// or open loop (`rate` requests/s), bounded by `duration_s` and/or `requests`.
struct Phase {
  int concurrency = 8;
  double rate = 0;
  double duration_s = 0;  // 0 = no time bound
  int64_t requests = 0;   // 0 = no count bound
  bool open_loop() const { return rate > 0; }
};

// One Resolve call in flight. The request is one of the pre-serialised
// scenarios (no encoding per call); only an OK answer is decoded.
struct Call {
  grpc::ClientContext context;
  grpc::ByteBuffer response;
  grpc::Status status;
  std::unique_ptr<grpc::GenericClientAsyncResponseReader> reader;
  Clock::time_point start;  // closed loop: the send time; open loop: the scheduled time
  size_t channel = 0;
};

// What one completion thread saw; merged at the end.
struct Stats {
  LatencyHistogram latency;
  LatencyHistogram ok_latency;  // the OK calls only
  std::map<int, uint64_t> by_code;
  std::map<std::string, uint64_t> by_outcome;  // the OK answers, Workload::outcome
  std::vector<uint64_t> by_channel;
  uint64_t answered = 0;
  Clock::time_point last_answer{};
};

// CPU seconds (user + system) of this process so far.
double OwnCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Another process seen through /proc (the server under test, --server-pid):
// its thread count and CPU seconds; -1 when it cannot be read.
int ProcThreads(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("Threads:", 0) == 0) return std::atoi(line.c_str() + 8);
  return -1;
}
double ProcCpuSeconds(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t paren = stat.rfind(')');  // the command name may hold spaces
  if (paren == std::string::npos) return -1;
  std::istringstream fields(stat.substr(paren + 2));
  std::string f;
  double utime = 0, stime = 0;
  for (int i = 3; fields >> f; ++i) {  // field 3 is the state; 14 utime, 15 stime
    if (i == 14) utime = std::atof(f.c_str());
    if (i == 15) {
      stime = std::atof(f.c_str());
      return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
    }
  }
  return -1;
}

// The results of one phase, merged over the completion threads.
struct PhaseResult {
  Phase phase;
  Stats all;
  uint64_t sent = 0;
  double elapsed_s = 0;
  int64_t max_lag_us = 0;
  double load_cpu_s = 0;        // this process
  double server_cpu_s = -1;     // --server-pid, else -1
  int server_threads_max = -1;  // --server-pid, else -1

  uint64_t ok() const { return all.by_code.count(0) ? all.by_code.at(0) : 0; }
  double ok_rps() const { return elapsed_s > 0 ? ok() / elapsed_s : 0; }
  double rps() const { return elapsed_s > 0 ? all.answered / elapsed_s : 0; }
};

class LoadRun {
 public:
  LoadRun(const Flags& flags, std::vector<std::string> targets, Workload workload,
          std::shared_ptr<grpc::ChannelCredentials> credentials, std::string service_config)
      : flags_(flags),
        targets_(std::move(targets)),
        workload_(std::move(workload)),
        scenarios_(workload_.requests.size()),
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
        stubs_.push_back(std::make_unique<grpc::GenericStub>(channel));
        channel_target_.push_back(ti);
        channels_.push_back(std::move(channel));
      }
    }
    return true;
  }

  // Runs one phase to its end (every call answered or past its deadline).
  PhaseResult Run(const Phase& phase) {
    phase_ = phase;
    sent_ = 0;
    admitted_ = 0;
    inflight_ = 0;
    max_lag_us_ = 0;
    cqs_.clear();
    stats_.clear();
    const int nthreads = std::max(1, flags_.threads);
    for (int i = 0; i < nthreads; ++i) {
      cqs_.push_back(std::make_unique<grpc::CompletionQueue>());
      stats_.emplace_back();
      stats_.back().by_channel.assign(stubs_.size(), 0);
    }
    const double cpu0 = OwnCpuSeconds();
    const double server_cpu0 = flags_.server_pid > 0 ? ProcCpuSeconds(flags_.server_pid) : -1;
    std::atomic<bool> sampling{flags_.server_pid > 0};
    std::atomic<int> threads_max{-1};
    std::thread sampler;
    if (sampling.load()) {
      sampler = std::thread([&] {
        while (sampling.load()) {
          threads_max.store(std::max(threads_max.load(), ProcThreads(flags_.server_pid)));
          std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
      });
    }
    start_ = Clock::now();
    has_end_ = phase.duration_s > 0;
    end_ = start_ + std::chrono::microseconds(static_cast<int64_t>(phase.duration_s * 1e6));
    // Open loop: the first thread sends on schedule and polls its queue in
    // between (one thread, no wake-up hand-over); the others poll.
    std::vector<std::thread> pollers;
    for (int i = phase.open_loop() ? 1 : 0; i < nthreads; ++i)
      pollers.emplace_back([this, i] { Poll(i, Clock::time_point::max()); });

    if (phase.open_loop()) {
      Schedule();
    } else {
      for (int c = 0; c < phase.concurrency; ++c) {
        if (!Admit()) break;
        Send(static_cast<size_t>(c) % cqs_.size(), Clock::now());
      }
    }
    // Every sender has stopped (closed loop: a caller stops when it may not
    // send again); wait for the calls in flight, each bounded by its deadline.
    while (inflight_.load() > 0) {
      if (phase.open_loop()) Poll(0, Clock::now() + std::chrono::milliseconds(1));
      else std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    for (auto& cq : cqs_) cq->Shutdown();
    if (phase.open_loop()) Poll(0, Clock::time_point::max());  // drains to the shutdown
    for (auto& t : pollers) t.join();

    PhaseResult r;
    r.phase = phase;
    r.all.by_channel.assign(stubs_.size(), 0);
    r.all.last_answer = start_;
    for (const Stats& s : stats_) {
      r.all.latency.Merge(s.latency);
      r.all.ok_latency.Merge(s.ok_latency);
      for (auto [k, v] : s.by_code) r.all.by_code[k] += v;
      for (const auto& [k, v] : s.by_outcome) r.all.by_outcome[k] += v;
      for (size_t i = 0; i < s.by_channel.size(); ++i) r.all.by_channel[i] += s.by_channel[i];
      r.all.answered += s.answered;
      r.all.last_answer = std::max(r.all.last_answer, s.last_answer);
    }
    r.sent = sent_.load();
    r.elapsed_s = std::chrono::duration<double>(r.all.last_answer - start_).count();
    r.max_lag_us = max_lag_us_;
    r.load_cpu_s = OwnCpuSeconds() - cpu0;
    if (sampler.joinable()) {
      sampling.store(false);
      sampler.join();
      const double server_cpu1 = ProcCpuSeconds(flags_.server_pid);
      if (server_cpu0 >= 0 && server_cpu1 >= 0) r.server_cpu_s = server_cpu1 - server_cpu0;
      r.server_threads_max = threads_max.load();
    }
    return r;
  }

  // The phase as one JSON object's members (no braces).
  std::string JsonFields(const PhaseResult& r) const {
    const Stats& all = r.all;
    const Phase& ph = r.phase;
    std::string o;
    o += absl::StrFormat("\"mode\":\"%s\",\"rpc\":\"%s\",", ph.open_loop() ? "open" : "closed",
                         workload_.rpc);
    o += absl::StrFormat("\"concurrency\":%d,\"rate\":%g,", ph.open_loop() ? 0 : ph.concurrency,
                         ph.open_loop() ? ph.rate : 0.0);
    o += absl::StrFormat("\"duration_s\":%g,\"requests_limit\":%d,\"deadline_ms\":%d,",
                         ph.duration_s, ph.requests, flags_.deadline_ms);
    o += absl::StrFormat("\"scenarios\":%d,\"sent\":%d,\"answered\":%d,\"ok\":%d,\"errors\":%d,",
                         scenarios_, r.sent, all.answered, r.ok(), all.answered - r.ok());
    o += absl::StrFormat("\"elapsed_s\":%.6f,\"throughput_rps\":%.3f,\"ok_rps\":%.3f,",
                         r.elapsed_s, r.rps(), r.ok_rps());
    o += absl::StrFormat(
        "\"latency_ms\":{\"p50\":%.3f,\"p90\":%.3f,\"p99\":%.3f,\"max\":%.3f,\"mean\":%.3f},",
        Ms(all.latency.Percentile(0.50)), Ms(all.latency.Percentile(0.90)),
        Ms(all.latency.Percentile(0.99)), Ms(all.latency.max_us()), all.latency.mean_us() / 1000.0);
    o += absl::StrFormat("\"ok_latency_ms\":{\"p50\":%.3f,\"p99\":%.3f,\"max\":%.3f},",
                         Ms(all.ok_latency.Percentile(0.50)), Ms(all.ok_latency.Percentile(0.99)),
                         Ms(all.ok_latency.max_us()));
    if (ph.open_loop()) o += absl::StrFormat("\"max_send_lag_ms\":%.3f,", r.max_lag_us / 1000.0);
    o += absl::StrFormat("\"load_cpu_s\":%.3f,", r.load_cpu_s);
    if (r.server_cpu_s >= 0) o += absl::StrFormat("\"server_cpu_s\":%.3f,", r.server_cpu_s);
    if (r.server_threads_max >= 0)
      o += absl::StrFormat("\"server_threads_max\":%d,", r.server_threads_max);
    o += "\"status\":{";
    bool first = true;
    for (auto [k, v] : all.by_code) {
      o += absl::StrFormat("%s\"%s\":%d", first ? "" : ",", CodeName(k), v);
      first = false;
    }
    o += absl::StrFormat("},\"%s\":{", workload_.outcome_label);
    first = true;
    for (const auto& [k, v] : all.by_outcome) {
      o += absl::StrFormat("%s\"%s\":%d", first ? "" : ",", k, v);
      first = false;
    }
    o += "},\"targets\":[";
    const std::vector<uint64_t> by_target = ByTarget(r);
    for (size_t i = 0; i < targets_.size(); ++i) {
      o += absl::StrFormat("%s{\"target\":%s,\"answered\":%d}", i ? "," : "",
                           JsonQuote(targets_[i]), by_target[i]);
    }
    o += "]";
    return o;
  }

  void PrintText(const PhaseResult& r) const {
    const Stats& all = r.all;
    const Phase& ph = r.phase;
    std::printf("cdr-load: %s, %s, %zu file(s), %zu target(s), deadline %d ms\n",
                workload_.rpc.c_str(),
                ph.open_loop() ? absl::StrFormat("open loop at %g requests/s", ph.rate).c_str()
                               : absl::StrFormat("closed loop, concurrency %d", ph.concurrency).c_str(),
                scenarios_, targets_.size(), flags_.deadline_ms);
    std::printf("requests:    %llu sent, %llu answered (%llu OK, %llu errors) in %.3f s\n",
                static_cast<unsigned long long>(r.sent),
                static_cast<unsigned long long>(all.answered),
                static_cast<unsigned long long>(r.ok()),
                static_cast<unsigned long long>(all.answered - r.ok()), r.elapsed_s);
    std::printf("throughput:  %.1f answered/s (%.1f OK/s)\n", r.rps(), r.ok_rps());
    std::printf("latency ms:  p50 %.3f  p90 %.3f  p99 %.3f  max %.3f  (mean %.3f)%s\n",
                Ms(all.latency.Percentile(0.50)), Ms(all.latency.Percentile(0.90)),
                Ms(all.latency.Percentile(0.99)), Ms(all.latency.max_us()),
                all.latency.mean_us() / 1000.0, ph.open_loop() ? "  from the scheduled send time" : "");
    std::printf("OK calls ms: p50 %.3f  p99 %.3f  max %.3f\n", Ms(all.ok_latency.Percentile(0.50)),
                Ms(all.ok_latency.Percentile(0.99)), Ms(all.ok_latency.max_us()));
    if (ph.open_loop()) std::printf("send lag:    max %.3f ms behind schedule\n", r.max_lag_us / 1000.0);
    std::printf("status:     ");
    for (auto [k, v] : all.by_code)
      std::printf(" %s %llu", CodeName(k).c_str(), static_cast<unsigned long long>(v));
    std::printf("\n%-12s", (workload_.outcome_label + ":").c_str());
    for (const auto& [k, v] : all.by_outcome)
      std::printf(" %s %llu", k.c_str(), static_cast<unsigned long long>(v));
    std::printf("\ntargets:    ");
    const std::vector<uint64_t> by_target = ByTarget(r);
    for (size_t i = 0; i < targets_.size(); ++i)
      std::printf(" %s %llu", targets_[i].c_str(), static_cast<unsigned long long>(by_target[i]));
    std::printf("\ncpu:         cdr-load %.2f s", r.load_cpu_s);
    if (r.server_cpu_s >= 0) std::printf(", server %.2f s", r.server_cpu_s);
    if (r.server_threads_max >= 0) std::printf("; server threads: max %d", r.server_threads_max);
    std::printf("\n");
  }

 private:
  static double Ms(uint64_t us) { return us / 1000.0; }
  static std::string CodeName(int c) {
    return absl::StatusCodeToString(static_cast<absl::StatusCode>(c));
  }
  std::vector<uint64_t> ByTarget(const PhaseResult& r) const {
    std::vector<uint64_t> by_target(targets_.size(), 0);
    for (size_t i = 0; i < r.all.by_channel.size(); ++i)
      by_target[channel_target_[i]] += r.all.by_channel[i];
    return by_target;
  }

  // Claims the right to send one more request: false once a bound is reached.
  bool Admit() {
    if (has_end_ && Clock::now() >= end_) return false;
    if (phase_.requests > 0) {
      if (admitted_.fetch_add(1) >= static_cast<uint64_t>(phase_.requests)) return false;
    }
    return true;
  }

  void Send(size_t cq_index, Clock::time_point start) {
    const uint64_t n = sent_.fetch_add(1);
    auto* call = new Call;
    call->start = start;
    // Channel n mod C; scenario (n / C) mod S, so every channel cycles through every scenario.
    call->channel = static_cast<size_t>(n % stubs_.size());
    const size_t scenario = static_cast<size_t>((n / stubs_.size()) % scenarios_);
    call->context.set_deadline(std::chrono::system_clock::now() +
                               std::chrono::milliseconds(flags_.deadline_ms));
    inflight_.fetch_add(1);
    call->reader = stubs_[call->channel]->PrepareUnaryCall(&call->context, workload_.method,
                                                           workload_.requests[scenario],
                                                           cqs_[cq_index].get());
    call->reader->StartCall();
    call->reader->Finish(&call->response, &call->status, call);
  }

  // Handles the answers on queue `i` until `until` (or its shutdown).
  void Poll(int i, Clock::time_point until) {
    grpc::CompletionQueue* cq = cqs_[i].get();
    Stats& st = stats_[i];
    void* tag = nullptr;
    bool ok = false;
    for (;;) {
      const grpc::CompletionQueue::NextStatus next =
          until == Clock::time_point::max()
              ? (cq->Next(&tag, &ok) ? grpc::CompletionQueue::GOT_EVENT
                                     : grpc::CompletionQueue::SHUTDOWN)
              : cq->AsyncNext(&tag, &ok, std::chrono::system_clock::now() + (until - Clock::now()));
      if (next != grpc::CompletionQueue::GOT_EVENT) return;
      Handle(i, static_cast<Call*>(tag), &st);
      if (until != Clock::time_point::max() && Clock::now() >= until) return;
    }
  }

  // One answer: recorded in `st` (the queue's own), then the call is freed.
  void Handle(int i, Call* call, Stats* stats) {
    Stats& st = *stats;
    const Clock::time_point now = Clock::now();
    const int64_t us =
        std::chrono::duration_cast<std::chrono::microseconds>(now - call->start).count();
    st.latency.Record(us);
    const int code = static_cast<int>(call->status.error_code());
    ++st.by_code[code];
    if (code == 0) {
      st.ok_latency.Record(us);
      ++st.by_outcome[workload_.outcome(call->response)];
    }
    ++st.by_channel[call->channel];
    ++st.answered;
    st.last_answer = now;
    delete call;
    // Closed loop: this caller sends its next request (before the in-flight
    // count drops, so the drain loop never sees a false zero).
    if (!phase_.open_loop() && Admit()) Send(static_cast<size_t>(i), Clock::now());
    inflight_.fetch_sub(1);
  }

  // Open loop: request k leaves at start + k/R; in between, this thread
  // handles the answers on its own queue (queue 0).
  void Schedule() {
    const double period_us = 1e6 / phase_.rate;
    uint64_t total = UINT64_MAX;
    if (has_end_) total = static_cast<uint64_t>(std::floor(phase_.duration_s * phase_.rate + 1e-9));
    if (phase_.requests > 0) total = std::min<uint64_t>(total, static_cast<uint64_t>(phase_.requests));
    for (uint64_t k = 0; k < total; ++k) {
      const Clock::time_point at =
          start_ + std::chrono::microseconds(static_cast<int64_t>(std::llround(k * period_us)));
      while (Clock::now() < at) Poll(0, at);
      const int64_t lag =
          std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - at).count();
      max_lag_us_ = std::max<int64_t>(max_lag_us_, lag);
      Send(static_cast<size_t>(k % cqs_.size()), at);
    }
  }

  const Flags flags_;
  const std::vector<std::string> targets_;
  const Workload workload_;  // the requests, serialised once
  const size_t scenarios_;
  const std::shared_ptr<grpc::ChannelCredentials> credentials_;
  const std::string service_config_;
  std::vector<std::shared_ptr<grpc::Channel>> channels_;
  std::vector<std::unique_ptr<grpc::GenericStub>> stubs_;
  std::vector<size_t> channel_target_;  // channel -> index into targets_
  std::vector<std::unique_ptr<grpc::CompletionQueue>> cqs_;
  std::vector<Stats> stats_;  // one per completion thread
  Phase phase_;
  Clock::time_point start_, end_;
  bool has_end_ = false;
  std::atomic<uint64_t> sent_{0}, admitted_{0};
  std::atomic<int64_t> inflight_{0};
  int64_t max_lag_us_ = 0;  // written by the scheduler only, read after it ends
};

int Main(int argc, char** argv) {
  flags::RewrittenArgv args(
      argc, argv,
      {{"--target", "--server"},
       {"--scenarios", "--scenario",
        [](const std::string& v) { return flags::RepeatFlag("--scenario", v); }},
       {"--deadline-ms", "--deadline-s",
        [](const std::string& v) {
          return std::vector<std::string>{"--deadline-s", flags::MillisecondsToSeconds(v)};
        }}},
      "cdr-load");
  argc = args.argc();
  argv = args.argv();
  Flags f;
  CLI::App app{
      "cdr-load: load generator for cdr-server (cdr.v1.ConflictResolutionService/Resolve,\n"
      "or ResolveSector / DetectSector with --sector; async gRPC).\n"
      "Closed loop by default (--concurrency callers, each sends its next request when the\n"
      "previous is answered); --rate R switches to open loop (a fixed schedule of R requests/s,\n"
      "latency measured from each scheduled send time: no coordinated omission).\n"
      "Always bounded: --duration-s (default 10 s unless --requests is given) and/or --requests.\n"
      "Prints throughput (answered/s), latency p50/p90/p99/max (ms, every answered call),\n"
      "counts by gRPC status code, terminations and calls per target; exit 0 when the run\n"
      "finished, 1 when a target does not connect, 2 on bad usage or a bad scenario file.",
      "cdr-load"};
  app.option_defaults()->always_capture_default();  // --help prints every default
  app.set_version_flag("--version", "cdr-load " CDR_VERSION, "print \"cdr-load VERSION\" and exit");
  flags::WithEnv(app.add_option("--server", f.target,
                 "server address(es): HOST:PORT, or a comma-separated list with client-side\n"
                 "round-robin, optionally with a scheme: ipv4:127.0.0.1:50051,127.0.0.1:50052\n"
                 "(one connection per address; requests spread round-robin across them)"))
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
  app.add_option("--scenario", f.scenarios,
                 "ResolveRequest JSON file (repeatable), sent round-robin (parsed once);\n"
                 "default: the six paper scenarios h1-1 h1-2 h2-1 h2-2 v-1 v-2 in\n"
                 "clients/scenarios/paper/ (relative to the working folder, else the source tree)");
  app.add_option("--sector", f.sectors,
                 "sector mode: sector file (ResolveSectorRequest JSON, e.g.\n"
                 "clients/scenarios/sector/sector-50.json; repeatable), sent round-robin as\n"
                 "ResolveSector (or DetectSector, --sector-rpc) instead of Resolve")
      ->excludes("--scenario");
  app.add_option("--sector-rpc", f.sector_rpc,
                 "with --sector: resolve (ResolveSector) or detect (DetectSector)")
      ->check(CLI::IsMember({"resolve", "detect"}))
      ->capture_default_str();
  app.add_option("--deadline-s", f.deadline_s, "deadline of each call, seconds")
      ->check(CLI::Range(0.001, 86'400.0))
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
  flags::WithEnv(
      app.add_option("--tls-ca", f.tls.ca_file, "TLS: PEM CA that signed the server's certificate"));
  flags::WithEnv(
      app.add_option("--tls-cert", f.tls.cert_file, "TLS: PEM client certificate (mutual TLS)"));
  flags::WithEnv(app.add_option("--tls-key", f.tls.key_file, "TLS: PEM private key of --tls-cert"));
  app.add_flag("--capacity-first", f.capacity_first,
               "with --rate: first a closed-loop phase of --concurrency callers for\n"
               "--capacity-duration-s (the capacity: its OK/s), then the open loop; prints both\n"
               "and \"goodput: X % of capacity\" (the open loop's OK/s over the capacity's)");
  app.add_option("--capacity-duration-s", f.capacity_duration_s,
                 "length of the --capacity-first phase (default: --duration-s)")
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--server-pid", f.server_pid,
                 "pid of the server under test (same machine): each phase also reports its\n"
                 "CPU seconds and its largest thread count (from /proc)")
      ->check(CLI::Range(1, 1 << 30));
  app.add_flag("--json", f.json, "print the results as one JSON object on stdout, nothing else");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  if (f.duration_s <= 0 && f.requests <= 0) f.duration_s = 10;
  f.deadline_ms = static_cast<int>(std::ceil(f.deadline_s * 1000 - 1e-9));
  if (f.capacity_first && f.rate <= 0)
    return Fail(kExitUsage, "--capacity-first needs --rate (the open loop measured against it)");

  const std::vector<std::string> targets = SplitTargets(f.target);
  if (targets.empty()) return Fail(kExitUsage, "--server: no address in '" + f.target + "'");
  std::vector<std::string> files = f.sectors.empty() ? f.scenarios : f.sectors;
  if (f.sector_rpc != "resolve" && f.sectors.empty())
    return Fail(kExitUsage, "--sector-rpc needs --sector (the sector files)");
  if (files.empty()) {
    const std::string dir = DefaultScenarioDir();
    for (const char* n : kPaperScenarios) files.push_back(dir + "/" + n + ".json");
  }
  absl::StatusOr<Workload> workload = f.sectors.empty()
                                          ? ResolveWorkload(files)
                                          : SectorWorkload(files, f.sector_rpc == "detect");
  if (!workload.ok()) return Fail(kExitUsage, std::string(workload.status().message()));

  std::string service_config = f.service_config;
  if (!service_config.empty() && service_config.front() != '{') {
    absl::StatusOr<std::string> text = ReadTextFile(service_config);
    if (!text.ok()) return Fail(kExitUsage, "--service-config: " + std::string(text.status().message()));
    service_config = *std::move(text);
  }
  if (!service_config.empty()) {
    google::protobuf::Struct parsed;
    if (!google::protobuf::util::JsonStringToMessage(service_config, &parsed).ok())
      return Fail(kExitUsage, "--service-config: not a JSON object");
  }
  absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> credentials =
      cli::ChannelCredentialsFor(f.tls);
  if (!credentials.ok()) return Fail(kExitUsage, std::string(credentials.status().message()));

  LoadRun run(f, targets, *std::move(workload), *std::move(credentials), std::move(service_config));
  std::string error;
  if (!run.Connect(&error)) return Fail(kExitConnect, error);
  Phase open;
  open.concurrency = f.concurrency;
  open.rate = f.rate;
  open.duration_s = f.duration_s;
  open.requests = f.requests;
  if (!f.capacity_first) {
    const PhaseResult r = run.Run(open);
    if (f.json) std::fputs(("{" + run.JsonFields(r) + "}\n").c_str(), stdout);
    else run.PrintText(r);
    return kExitOk;
  }
  Phase capacity = open;
  capacity.rate = 0;
  if (f.capacity_duration_s > 0) capacity.duration_s = f.capacity_duration_s;
  if (capacity.duration_s <= 0) capacity.duration_s = 10;
  const PhaseResult cap = run.Run(capacity);
  const PhaseResult over = run.Run(open);
  const double ratio = cap.ok_rps() > 0 ? over.ok_rps() / cap.ok_rps() : 0;
  const int threads = std::max(cap.server_threads_max, over.server_threads_max);
  if (f.json) {
    std::string o = "{" + run.JsonFields(over) + ",\"capacity\":{" + run.JsonFields(cap) + "}";
    o += absl::StrFormat(",\"capacity_ok_rps\":%.3f,\"goodput_ratio\":%.4f", cap.ok_rps(), ratio);
    std::fputs((o + "}\n").c_str(), stdout);
    return kExitOk;
  }
  std::printf("== capacity (closed loop)\n");
  run.PrintText(cap);
  std::printf("== overload (open loop)\n");
  run.PrintText(over);
  std::printf("goodput: %.1f %% of capacity (%.1f OK/s at %g requests/s; capacity %.1f OK/s)",
              100 * ratio, over.ok_rps(), f.rate, cap.ok_rps());
  if (threads >= 0) std::printf("; server threads: max %d", threads);
  std::printf("\n");
  return kExitOk;
}

}  // namespace
}  // namespace cdr::load

int main(int argc, char** argv) {
  // Debian's Abseil checks every mutex acquisition for deadlock cycles (a
  // debug feature; gRPC locks on every call): off, as in cdr-server.
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  return cdr::load::Main(argc, argv);
}
