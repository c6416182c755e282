// cdr-server against requests and clients that try to knock it over: memory
// bombs in small valid requests (under an address-space limit), searches that
// would grow without end, cancellation and deadlines during prediction,
// SIGTERM with work in flight, idle streams, strictly sequential calls on one
// worker, a second server on a busy port. Each test
// synchronises on observed state (answers, the log, /metrics, /proc); the
// time bounds only catch hangs, except where a call is compared with the
// same call run to completion in the same test.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <future>
#include <limits>

#include "tests/server/server_harness.h"
#include "tests/testing/sanitizers.h"

namespace cdr::server_test {
namespace {

using ::testing::AnyOf;
using ::testing::HasSubstr;
using ::testing::Not;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// An address-space limit cannot apply to a sanitizer build (ASan reserves
// terabytes of shadow memory), whose allocator also aborts on failure and
// pads every block (the budgets' arithmetic does not hold there).
#define CDR_SKIP_IF_SANITIZED()                          \
  if (::cdr::testing::kAddressSanitizer)                 \
  GTEST_SKIP() << "memory limits and budgets are not those of a sanitizer build"

constexpr uint64_t kMiB = uint64_t{1} << 20;
// The server's default --memory-budget-mb.
constexpr uint64_t kDefaultBudgetMiB = 768;

grpc::Status Resolve(const ServerProcess& s, const v1::ResolveRequest& r,
                     v1::ResolveResponse* out, int deadline_ms) {
  grpc::ClientContext ctx;
  ctx.set_deadline(In(deadline_ms));
  return s.Stub()->Resolve(&ctx, r, out);
}

grpc::Status Detect(const ServerProcess& s, const v1::DetectRequest& r, int deadline_ms) {
  grpc::ClientContext ctx;
  ctx.set_deadline(In(deadline_ms));
  v1::DetectResponse out;
  return s.Stub()->Detect(&ctx, r, &out);
}

v1::ResolveStreamRequest StreamRequest(const v1::ResolveRequest& r) {
  v1::ResolveStreamRequest in;
  *in.mutable_request() = r;
  return in;
}

// A cheap call: answered OK when a worker takes it.
grpc::Status Cheap(const ServerProcess& s) {
  v1::ResolveRequest r = LoadResolve("h2-1");
  r.mutable_options()->set_pc_method(v1::PC_METHOD_MONTE_CARLO);  // R is the cost
  r.mutable_options()->set_samples(200);
  v1::ResolveResponse out;
  return Resolve(s, r, &out, 20'000);
}

// h1-2 with its first intruder copied to `intruders`, R samples, N steps:
// 13.7 KB on the wire at 64 x 100000 x 40, ~12 GB to predict.
v1::ResolveRequest SampleBomb(int intruders, int samples, int steps) {
  v1::ResolveRequest r = LoadResolve("h1-2");
  v1::Encounter* e = r.mutable_encounter();
  const v1::Intruder first = e->intruders(0);
  e->clear_intruders();
  for (int b = 0; b < intruders; ++b) *e->add_intruders() = first;
  e->set_horizon_steps(steps);
  r.mutable_options()->set_pc_method(v1::PC_METHOD_MONTE_CARLO);  // R is the cost
  r.mutable_options()->set_samples(samples);
  return r;
}

// h1-2 with 31 ownship modes (the cap): turn rates -3..3 deg/s in steps of
// 0.2, so the search's prefix tree fans out 31 ways a step.
v1::ResolveRequest ThirtyOneModes() {
  v1::ResolveRequest r = LoadResolve("h1-2");
  v1::Ownship* own = r.mutable_encounter()->mutable_ownship();
  own->clear_mode_preset();
  for (int k = 0; k < 31; ++k) {
    v1::FlightMode* m = own->add_modes();
    m->set_turn_rate_deg_s(k == 0 ? 0.0 : (k % 2 == 1 ? 1 : -1) * 0.2 * ((k + 1) / 2));
  }
  return r;
}

// One intruder, R = 100000, N = 40: a prediction of ~300 MB and about a
// second of work, as a Detect (no search): the "long preparation". A fifth
// of that under ASan, which runs it tens of times slower.
v1::DetectRequest HeavyPrediction() {
  v1::DetectRequest d = LoadDetect("h1-1");
  d.mutable_encounter()->set_horizon_steps(40);
  d.mutable_options()->set_pc_method(v1::PC_METHOD_MONTE_CARLO);  // R is the cost
  d.mutable_options()->set_samples(::cdr::testing::kAddressSanitizer ? 20'000 : 100'000);
  return d;
}

// Half of it (~150 MB): admitted by a server with the default budgets.
v1::DetectRequest LongPrediction() {
  v1::DetectRequest d = HeavyPrediction();
  d.mutable_options()->set_samples(d.options().samples() / 2);
  return d;
}

// Time from now until a cheap call is answered OK, retrying refusals (one
// worker, queue 0: refused while the worker is busy). Hang-catching bound 60 s.
std::chrono::milliseconds TimeUntilServed(const ServerProcess& s) {
  const auto t0 = Clock::now();
  while (Clock::now() - t0 < std::chrono::seconds(60)) {
    const grpc::Status st = Cheap(s);
    if (st.ok()) break;
    EXPECT_EQ(st.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << st.error_message();
  }
  return std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - t0);
}

TEST(ServerMemory, BombsAreRefusedOrStayWithinBudgetUnderAnAddressSpaceLimit) {
  CDR_SKIP_IF_SANITIZED();
  // prlimit --as at the default memory budget + 256 MiB.
  ServerProcess server({}, {.address_space_bytes = (kDefaultBudgetMiB + 256) * kMiB});
  ASSERT_TRUE(server.started()) << server.Log();

  v1::ResolveResponse out;
  const grpc::Status bomb = Resolve(server, SampleBomb(64, 100'000, 40), &out, 30'000);
  EXPECT_EQ(bomb.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << bomb.error_message();
  for (const char* field : {"encounter.intruders", "options.samples", "encounter.horizon_steps",
                            "--request-memory-mb"})
    EXPECT_THAT(bomb.error_message(), HasSubstr(field));

  // One intruder at R = 100000, N = 40 (~1 GiB peak before): refused or answered.
  const grpc::Status one = Resolve(server, SampleBomb(1, 100'000, 40), &out, 30'000);
  EXPECT_THAT(one.error_code(), AnyOf(grpc::StatusCode::OK, grpc::StatusCode::INVALID_ARGUMENT))
      << one.error_message();

  // 31 ownship modes: the search stops at its memory cap and answers.
  const grpc::Status wide = Resolve(server, ThirtyOneModes(), &out, 60'000);
  ASSERT_TRUE(wide.ok()) << wide.error_message();
  if (out.termination() == v1::TERMINATION_LIMIT_REACHED)
    EXPECT_EQ(out.diagnostics().stop_reason(), v1::STOP_REASON_NODES);

  EXPECT_TRUE(Cheap(server).ok()) << "the server keeps serving";
  EXPECT_EQ(server.WaitExit(std::chrono::milliseconds(0)), -1) << server.Log();
}

TEST(ServerMemory, ProcessBudgetIsSharedAndReleased) {
  CDR_SKIP_IF_SANITIZED();
  // Room for one HeavyPrediction (~300 MB) at a time: 500 MiB less the two
  // workers' 32 MiB of search memory. While one runs, another is refused at
  // once; once it is done, the budget is empty again.
  ServerProcess server({"--request-memory-mb=400", "--memory-budget-mb=500",
                        "--search-memory-mb=32", "--metrics-port=0"});
  ASSERT_TRUE(server.started()) << server.Log();
  auto first =
      std::async(std::launch::async, [&] { return Detect(server, HeavyPrediction(), 60'000); });
  ASSERT_TRUE(WaitForMetricAtLeast(server, "cdr_memory_reserved_bytes", 1)) << server.Log();
  const grpc::Status second = Detect(server, HeavyPrediction(), 60'000);
  if (first.wait_for(0s) != std::future_status::ready) {  // still running: no room
    EXPECT_EQ(second.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << second.error_message();
    EXPECT_THAT(second.error_message(), HasSubstr("memory budget in use"));
  }
  EXPECT_TRUE(first.get().ok());
  EXPECT_EQ(MetricSample(server.Scrape(), "cdr_memory_reserved_bytes", {}), 0);
  EXPECT_TRUE(Detect(server, HeavyPrediction(), 60'000).ok());
  // A request whose data cannot fit the shared budget at all is bad input.
  v1::DetectRequest two = HeavyPrediction();
  *two.mutable_encounter()->add_intruders() = two.encounter().intruders(0);
  const grpc::Status never = Detect(server, two, 60'000);
  EXPECT_EQ(never.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << never.error_message();
}

TEST(ServerMemory, OutOfMemoryInAWorkerFailsThatCallNotTheProcess) {
  CDR_SKIP_IF_SANITIZED();
  // Budgets far above the address-space limit: the cost model admits a
  // request that the allocator then cannot serve.
  ServerProcess server({"--request-memory-mb=16000", "--memory-budget-mb=32000",
                        "--search-memory-mb=64"},
                       {.address_space_bytes = 1200 * kMiB});
  ASSERT_TRUE(server.started()) << server.Log();
  v1::DetectRequest big = HeavyPrediction();
  for (int b = 0; b < 7; ++b)
    *big.mutable_encounter()->add_intruders() = big.encounter().intruders(0);  // ~2.4 GB
  const grpc::Status s = Detect(server, big, 60'000);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
  EXPECT_TRUE(Cheap(server).ok()) << "the server keeps serving";
  EXPECT_EQ(server.WaitExit(std::chrono::milliseconds(0)), -1) << server.Log();
}

// The worker is held only milliseconds past a deadline or a cancel during
// prediction: the next call is served long before the prediction would have
// ended (measured in the same test by running it to completion).
TEST(ServerCancel, DeadlineAndCancelStopThePredictionAndFreeTheWorker) {
  ServerProcess server({"--workers=1", "--queue-capacity=0", "--metrics-port=0"});
  ASSERT_TRUE(server.started()) << server.Log();
  const auto t0 = Clock::now();
  ASSERT_TRUE(Detect(server, LongPrediction(), 120'000).ok());
  const auto full = Clock::now() - t0;
  ASSERT_GT(full, std::chrono::milliseconds(100)) << "the prediction must take a while";

  // Deadline: 30 ms, well inside the prediction.
  const grpc::Status late = Detect(server, LongPrediction(), 30);
  EXPECT_EQ(late.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << late.error_message();
  EXPECT_LT(TimeUntilServed(server), full / 2) << "prediction took " << (full / 1ms) << " ms";

  // Cancel, once the server runs the call (observed on /metrics).
  grpc::ClientContext ctx;
  ctx.set_deadline(In(120'000));
  auto call = std::async(std::launch::async, [&] {
    v1::DetectResponse out;
    return server.Stub()->Detect(&ctx, LongPrediction(), &out);
  });
  ASSERT_TRUE(WaitForMetricAtLeast(server, "cdr_inflight_requests", 1)) << server.Log();
  ctx.TryCancel();
  EXPECT_EQ(call.get().error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_LT(TimeUntilServed(server), full / 2) << "prediction took " << (full / 1ms) << " ms";
  EXPECT_TRUE(server.WaitForLog("method=Detect code=CANCELLED", std::chrono::seconds(10)))
      << server.Log();
}

TEST(ServerDeadline, ACallThatRanIntoItsDeadlineIsLoggedAndCountedAsDeadlineExceeded) {
  ServerProcess server({"--workers=1", "--metrics-port=0"});
  ASSERT_TRUE(server.started()) << server.Log();
  // The deadline is a quarter of the prediction's own time, measured here and
  // now (a fast idle machine predicts R = 50000 in ~150 ms, a loaded one in
  // seconds): the quicker of two probes, the first paying one-time costs. A
  // new seed each call: the draws of a seed seen before are cached, and the
  // prediction would then fit the deadline.
  int64_t fastest_ms = std::numeric_limits<int64_t>::max();
  for (uint64_t seed : {998, 999}) {
    v1::DetectRequest probe = LongPrediction();
    probe.mutable_options()->set_seed(seed);
    const auto t0 = Clock::now();
    ASSERT_TRUE(Detect(server, probe, 120'000).ok());
    fastest_ms = std::min<int64_t>(
        fastest_ms,
        std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - t0).count());
  }
  const int deadline_ms = static_cast<int>(std::max<int64_t>(20, fastest_ms / 4));
  for (int i = 0; i < 3; ++i) {
    v1::DetectRequest slow = LongPrediction();
    slow.mutable_options()->set_seed(1000 + i);
    const grpc::Status s = Detect(server, slow, deadline_ms);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << s.error_message();
  }
  ASSERT_TRUE(Cheap(server).ok());  // the line of every earlier call is written
  // A call whose deadline passed before the server took it never reaches the
  // server's code (a loaded machine): count the ones it saw.
  // The probes' lines (OK) come first.
  const std::string log = server.Log();
  const size_t first_probe = log.find("method=Detect code=OK");
  ASSERT_NE(first_probe, std::string::npos) << log;
  const size_t probe_line = log.find("method=Detect code=OK", first_probe + 1);
  ASSERT_NE(probe_line, std::string::npos) << log;
  int seen = 0;
  for (size_t at = log.find("method=Detect code=", probe_line + 1); at != std::string::npos;
       at = log.find("method=Detect code=", at + 1)) {
    ++seen;
    EXPECT_EQ(log.compare(at, 36, "method=Detect code=DEADLINE_EXCEEDED"), 0)
        << log.substr(at, 80);
  }
  EXPECT_GE(seen, 1) << log;
  const std::string scrape = server.Scrape();
  EXPECT_EQ(MetricSample(scrape, "cdr_requests_total",
                         {{"method", "Detect"}, {"code", "DEADLINE_EXCEEDED"}}),
            seen);
  EXPECT_EQ(MetricSample(scrape, "cdr_requests_total",
                         {{"method", "Detect"}, {"code", "CANCELLED"}}),
            -1);
}

TEST(ServerDeadline, ADeadlineWithTimeLeftGivesTheBestCandidateMarkedUnsafe) {
  // The same as options.timeout_s: LIMIT_REACHED with the least-risk
  // candidate, before the call's deadline.
  // R = 20000 slows each PC check down: the search would take far longer
  // than 2 s, and it fills 256 MiB only after ~3 s here (idle), so twice
  // that cap keeps it going well past the deadline on a faster machine. The
  // 2 s leave room for a slow prediction on a loaded one (0.2-0.7 s here);
  // a quarter of the samples under ASan, whose prediction is slower still.
  ServerProcess server({"--workers=1", "--search-memory-mb=512", "--request-memory-mb=600"});
  ASSERT_TRUE(server.started()) << server.Log();
  v1::ResolveRequest slow = VeryHardRequest();
  slow.mutable_options()->set_pc_method(v1::PC_METHOD_MONTE_CARLO);  // R is the cost
  slow.mutable_options()->set_samples(::cdr::testing::kAddressSanitizer ? 5'000 : 20'000);
  v1::ResolveResponse by_deadline, by_timeout;
  const grpc::Status s = Resolve(server, slow, &by_deadline, 2000);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(by_deadline.termination(), v1::TERMINATION_LIMIT_REACHED);
  EXPECT_EQ(by_deadline.diagnostics().stop_reason(), v1::STOP_REASON_DEADLINE);
  EXPECT_FALSE(by_deadline.safe());
  EXPECT_EQ(by_deadline.maneuver().mode_indices_size(), 11);
  ASSERT_EQ(by_deadline.maneuver().intruders_size(), 1);  // with its evidence
  EXPECT_EQ(by_deadline.maneuver().intruders(0).pc_size(), 11);

  v1::ResolveRequest timed = slow;
  timed.mutable_options()->set_timeout_s(0.9);
  ASSERT_TRUE(Resolve(server, timed, &by_timeout, 30'000).ok());
  EXPECT_EQ(by_timeout.termination(), v1::TERMINATION_LIMIT_REACHED);
  EXPECT_EQ(by_timeout.diagnostics().stop_reason(), v1::STOP_REASON_DEADLINE);
  EXPECT_FALSE(by_timeout.safe());
}

// Milliseconds of the day of the first server log line containing `text`
// (its RFC 3339 time stamp, "2026-12-18T07:41:36.143Z ..."); -1 if none.
int64_t LogLineMs(const std::string& log, const std::string& text) {
  const size_t at = log.find(text);
  if (at == std::string::npos) return -1;
  const size_t line = log.rfind('\n', at) == std::string::npos ? 0 : log.rfind('\n', at) + 1;
  int h = 0, m = 0, sec = 0, ms = 0;
  if (std::sscanf(log.c_str() + line, "%*4d-%*2d-%*2dT%2d:%2d:%2d.%3dZ", &h, &m, &sec, &ms) != 4)
    return -1;
  return ((h * 60 + m) * 60 + sec) * 1000 + ms;
}

TEST(ServerShutdown, SigtermExitsWithinGracePlusOneSecondCancellingWhatIsLeft) {
  // Room for the long prediction beside the search; grace 0.3 s, far shorter
  // than either call.
  ServerProcess server({"--grace-period-s=0.3", "--request-memory-mb=800",
                        "--memory-budget-mb=2000", "--search-memory-mb=64", "--metrics-port=0"});
  ASSERT_TRUE(server.started()) << server.Log();
  // One worker predicting (two intruders at R = 100000, N = 40: seconds), the
  // other searching (cslva, R = 20000: many seconds), idle streams open.
  v1::DetectRequest predict = HeavyPrediction();
  *predict.mutable_encounter()->add_intruders() = predict.encounter().intruders(0);
  predict.mutable_encounter()->mutable_intruders(1)->set_id("B2");
  v1::ResolveRequest search = VeryHardRequest();
  search.mutable_options()->set_pc_method(v1::PC_METHOD_MONTE_CARLO);  // R is the cost
  search.mutable_options()->set_samples(20'000);
  auto predicting = std::async(std::launch::async, [&] { return Detect(server, predict, 60'000); });
  auto searching = std::async(std::launch::async, [&] {
    v1::ResolveResponse out;
    return Resolve(server, search, &out, 60'000);
  });
  auto stub = server.Stub();
  std::vector<std::unique_ptr<grpc::ClientContext>> contexts;
  std::vector<std::unique_ptr<
      grpc::ClientReaderWriter<v1::ResolveStreamRequest, v1::ResolveStreamResponse>>>
      streams;
  for (int i = 0; i < 3; ++i) {
    contexts.push_back(std::make_unique<grpc::ClientContext>());
    streams.push_back(stub->ResolveStream(contexts.back().get()));
  }
  bool both_running = false;
  for (int i = 0; i < 12'000 && !both_running; ++i) {
    const std::string scrape = server.Scrape();
    both_running = MetricSample(scrape, "cdr_inflight_requests", {}) == 2 &&
                   MetricSample(scrape, "cdr_queue_depth", {}) == 0;
    if (!both_running) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(both_running) << server.Log();
  server.Signal(SIGTERM);
  EXPECT_EQ(server.WaitExit(std::chrono::seconds(20)), 0) << server.Log();
  for (auto* f : {&predicting, &searching}) {
    ASSERT_EQ(f->wait_for(std::chrono::seconds(10)), std::future_status::ready);
    EXPECT_EQ(f->get().error_code(), grpc::StatusCode::UNAVAILABLE);
  }
  // The server's own clock, from the signal to the exit: grace + 1 s at most.
  const std::string log = server.Log();
  EXPECT_THAT(log, HasSubstr("cancelling what is left"));
  const int64_t received = LogLineMs(log, "received SIGTERM");
  const int64_t stopped = LogLineMs(log, "cdr-server: stopped");
  ASSERT_GE(received, 0) << log;
  ASSERT_GE(stopped, 0) << log;
  EXPECT_LE((stopped - received + 86'400'000) % 86'400'000, 1300) << log;
}

// Calls waiting in the queue hold no server thread: 400 calls queued behind
// a long search (observed on /metrics) leave the thread count where it was.
TEST(ServerOverload, QueuedCallsHoldNoThreadEach) {
  constexpr int kCalls = 400;
  ServerProcess server({"--workers=1", "--queue-capacity=" + std::to_string(kCalls),
                        "--max-concurrent-streams=" + std::to_string(2 * kCalls),
                        "--metrics-port=0"});
  ASSERT_TRUE(server.started()) << server.Log();
  const int threads_before = server.Threads();
  auto stub = server.Stub();
  // The blocker: a search of many seconds (cslva, R = 20000), cancelled below.
  grpc::ClientContext blocker_ctx;
  blocker_ctx.set_deadline(In(120'000));
  v1::ResolveRequest slow = VeryHardRequest();
  slow.mutable_options()->set_pc_method(v1::PC_METHOD_MONTE_CARLO);  // R is the cost
  slow.mutable_options()->set_samples(20'000);
  auto blocker = std::async(std::launch::async, [&] {
    v1::ResolveResponse out;
    return stub->Resolve(&blocker_ctx, slow, &out);
  });
  ASSERT_TRUE(WaitForMetricAtLeast(server, "cdr_inflight_requests", 1)) << server.Log();

  struct Pending {
    grpc::ClientContext ctx;
    v1::ResolveResponse response;
    grpc::Status status;
    std::unique_ptr<grpc::ClientAsyncResponseReader<v1::ResolveResponse>> rpc;
  };
  grpc::CompletionQueue cq;
  std::vector<std::unique_ptr<Pending>> calls;
  v1::ResolveRequest cheap = LoadResolve("h2-1");
  cheap.mutable_options()->set_pc_method(v1::PC_METHOD_MONTE_CARLO);  // R is the cost
  cheap.mutable_options()->set_samples(200);
  for (int i = 0; i < kCalls; ++i) {
    calls.push_back(std::make_unique<Pending>());
    Pending* p = calls.back().get();
    p->ctx.set_deadline(In(120'000));
    p->rpc = stub->AsyncResolve(&p->ctx, cheap, &cq);
    p->rpc->Finish(&p->response, &p->status, p);
  }
  bool all_queued = false;
  for (int i = 0; i < 12'000 && !all_queued; ++i) {
    all_queued = MetricSample(server.Scrape(), "cdr_queue_depth", {}) == kCalls;
    if (!all_queued) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(all_queued) << server.Log();
  EXPECT_LE(server.Threads(), threads_before + 4) << "queued calls must not hold threads";

  blocker_ctx.TryCancel();
  EXPECT_EQ(blocker.get().error_code(), grpc::StatusCode::CANCELLED);
  int ok = 0;
  for (int i = 0; i < kCalls; ++i) {
    void* tag = nullptr;
    bool done = false;
    ASSERT_TRUE(cq.Next(&tag, &done));
    const grpc::Status& s = static_cast<Pending*>(tag)->status;
    if (s.ok()) ++ok;
    else ADD_FAILURE() << s.error_message();
  }
  EXPECT_EQ(ok, kCalls);
  cq.Shutdown();
}

TEST(ServerSequential, OneWorkerQueueZeroNeverRefusesStrictlySequentialCalls) {
  ServerProcess server({"--workers=1", "--queue-capacity=0"});
  ASSERT_TRUE(server.started()) << server.Log();
  v1::ResolveRequest r = LoadResolve("h2-1");
  r.mutable_options()->set_pc_method(v1::PC_METHOD_MONTE_CARLO);  // R is the cost
  r.mutable_options()->set_samples(200);
  auto stub = server.Stub();  // one connection: the next call follows at once
  int refused = 0;
  for (int i = 0; i < 300; ++i) {
    grpc::ClientContext ctx;
    ctx.set_deadline(In(20'000));
    v1::ResolveResponse out;
    const grpc::Status s = stub->Resolve(&ctx, r, &out);
    if (!s.ok()) {
      ++refused;
      EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
    }
  }
  EXPECT_EQ(refused, 0);
}

TEST(ServerStreams, IdleStreamsHoldNoThreadAndAreCappedAndCounted) {
  ServerProcess server({"--max-streams=60", "--metrics-port=0"});
  ASSERT_TRUE(server.started()) << server.Log();
  auto stub = server.Stub();
  const int threads_before = server.Threads();
  std::vector<std::unique_ptr<grpc::ClientContext>> contexts;
  std::vector<std::unique_ptr<
      grpc::ClientReaderWriter<v1::ResolveStreamRequest, v1::ResolveStreamResponse>>>
      streams;
  auto open = [&] {
    contexts.push_back(std::make_unique<grpc::ClientContext>());
    contexts.back()->set_deadline(In(60'000));
    streams.push_back(stub->ResolveStream(contexts.back().get()));
  };
  for (int i = 0; i < 60; ++i) open();
  // Until the server has every stream open (observed on /metrics).
  ASSERT_TRUE(WaitForMetricAtLeast(server, "cdr_open_streams", 60)) << server.Log();
  EXPECT_EQ(MetricSample(server.Scrape(), "cdr_open_streams", {}), 60);
  EXPECT_LT(server.Threads(), threads_before + 8) << "idle streams must not hold threads";

  // One more is refused at once, and counted.
  open();
  v1::ResolveStreamResponse resp;
  EXPECT_FALSE(streams.back()->Read(&resp));
  const grpc::Status refused = streams.back()->Finish();
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << refused.error_message();
  EXPECT_EQ(MetricSample(server.Scrape(), "cdr_requests_total",
                         {{"method", "ResolveStream"}, {"code", "RESOURCE_EXHAUSTED"}}),
            1);
  // A stream that has served a message frees its slot when it ends.
  ASSERT_TRUE(streams[0]->Write(StreamRequest(LoadResolve("h2-1"))));
  ASSERT_TRUE(streams[0]->Read(&resp));
  ASSERT_TRUE(streams[0]->WritesDone());
  EXPECT_TRUE(streams[0]->Finish().ok());
  for (int i = 0; i < 12'000 && MetricSample(server.Scrape(), "cdr_open_streams", {}) > 59; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  open();
  ASSERT_TRUE(streams.back()->Write(StreamRequest(LoadResolve("h2-1"))));
  EXPECT_TRUE(streams.back()->Read(&resp));
  EXPECT_TRUE(Cheap(server).ok());
  for (auto& c : contexts) c->TryCancel();
}

TEST(ServerMetrics, RefusalsBeforeTheEngineAreCountedAndLogged) {
  ServerProcess server({"--workers=1", "--queue-capacity=0", "--metrics-port=0"});
  ASSERT_TRUE(server.started()) << server.Log();
  // Bytes that are no request, and a method that does not exist.
  EXPECT_EQ(RawCall(server, "/cdr.v1.ConflictResolutionService/Resolve", "\x0a\x64" "abc")
                .error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(RawCall(server, "/cdr.v1.ConflictResolutionService/Nope", "").error_code(),
            grpc::StatusCode::UNIMPLEMENTED);
  // A full queue.
  grpc::ClientContext ctx;
  ctx.set_deadline(In(30'000));
  auto busy = std::async(std::launch::async, [&] {
    v1::ResolveResponse out;
    return server.Stub()->Resolve(&ctx, VeryHardRequest(), &out);
  });
  ASSERT_TRUE(WaitForMetricAtLeast(server, "cdr_inflight_requests", 1)) << server.Log();
  int shed = 0;
  for (int i = 0; i < 2000 && shed == 0; ++i) {
    const grpc::Status s = Cheap(server);
    if (s.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) ++shed;
  }
  ctx.TryCancel();
  busy.get();
  EXPECT_EQ(shed, 1);
  const std::string scrape = server.Scrape();
  EXPECT_EQ(MetricSample(scrape, "cdr_requests_total",
                         {{"method", "Resolve"}, {"code", "INVALID_ARGUMENT"}}),
            1);
  EXPECT_EQ(MetricSample(scrape, "cdr_requests_total",
                         {{"method", "unknown"}, {"code", "UNIMPLEMENTED"}}),
            1);
  EXPECT_GE(MetricSample(scrape, "cdr_requests_total",
                         {{"method", "Resolve"}, {"code", "RESOURCE_EXHAUSTED"}}),
            1);
  EXPECT_THAT(server.Log(), HasSubstr("no such method: /cdr.v1.ConflictResolutionService/Nope"));
}

TEST(ServerMetrics, NoSafeManeuverLeavesTheSearchDepthHistogramAlone) {
  ServerProcess server({"--metrics-port=0"});
  ASSERT_TRUE(server.started()) << server.Log();
  v1::ResolveRequest r = LoadResolve("unavoidable");  // every maneuver conflicts
  r.mutable_encounter()->set_horizon_steps(40);
  // Monte Carlo: EXACT over 40 steps takes minutes under ASan; the test is
  // about the search depth reported.
  r.mutable_options()->set_pc_method(v1::PC_METHOD_MONTE_CARLO);
  v1::ResolveResponse out;
  ASSERT_TRUE(Resolve(server, r, &out, 60'000).ok());
  ASSERT_EQ(out.termination(), v1::TERMINATION_NO_SAFE_MANEUVER);
  // 5^39 paths do not fit in 64 bits: not counted (0), never 2^64 - 1.
  EXPECT_EQ(out.diagnostics().search_depth(), 0u);
  ASSERT_TRUE(Resolve(server, LoadResolve("h1-1"), &out, 60'000).ok());
  ASSERT_EQ(out.termination(), v1::TERMINATION_RESOLVED);
  const std::string scrape = server.Scrape();
  EXPECT_EQ(MetricSample(scrape, "cdr_search_depth_count", {}), 1) << "RESOLVED answers only";
  EXPECT_EQ(MetricSample(scrape, "cdr_search_depth_sum", {}), out.diagnostics().search_depth());
}

TEST(ServerPorts, ASecondServerOnABusyGrpcPortExitsTwoNamingThePort) {
  ServerProcess first;
  ASSERT_TRUE(first.started()) << first.Log();
  const std::string port = std::to_string(first.grpc_port());
  ServerProcess second({"--grpc-port=" + port});
  EXPECT_FALSE(second.started()) << "started on a port in use";
  EXPECT_EQ(second.startup_exit_code(), 2) << second.Log();
  EXPECT_THAT(second.Log(), HasSubstr(":" + port));
  EXPECT_TRUE(Cheap(first).ok());
}

}  // namespace
}  // namespace cdr::server_test
