// cdr::server_pool alone (no gRPC), so it can run under TSan.
#include "server/worker_pool.h"

#include <atomic>
#include <chrono>
#include <functional>
#include <future>
#include <mutex>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/testing/status_matchers.h"

namespace cdr::server {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::StatusIs;

// A latch the test opens to let blocked jobs finish.
class Gate {
 public:
  void Open() {
    std::lock_guard<std::mutex> lock(mu_);
    open_ = true;
    cv_.notify_all();
  }
  void Wait() {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait(lock, [this] { return open_; });
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  bool open_ = false;
};

TEST(WorkerPool, RunsEveryAcceptedJob) {
  WorkerPool pool({.workers = 3, .queue_capacity = 100});
  std::atomic<int> done{0};
  for (int i = 0; i < 50; ++i) ASSERT_THAT(pool.TrySubmit([&] { done.fetch_add(1); }), IsOk());
  ASSERT_TRUE(pool.WaitIdle(absl::Seconds(10)));
  EXPECT_EQ(done.load(), 50);
  EXPECT_EQ(pool.workers(), 3);
}

TEST(WorkerPool, DefaultWorkerCountIsHardwareThreads) {
  WorkerPool pool({.workers = 0, .queue_capacity = 1});
  const int hw = static_cast<int>(std::thread::hardware_concurrency());
  EXPECT_EQ(pool.workers(), hw > 0 ? hw : 1);
}

TEST(WorkerPool, FullQueueIsResourceExhausted) {
  WorkerPool pool({.workers = 1, .queue_capacity = 1});
  Gate gate;
  std::promise<void> started;
  ASSERT_THAT(pool.TrySubmit([&] {
    started.set_value();
    gate.Wait();
  }),
              IsOk());
  started.get_future().wait();  // the worker is busy
  ASSERT_THAT(pool.TrySubmit([&] { gate.Wait(); }), IsOk());  // waits in the queue
  EXPECT_EQ(pool.queued(), 1u);
  EXPECT_EQ(pool.running(), 1u);
  EXPECT_THAT(pool.TrySubmit([] {}), StatusIs(absl::StatusCode::kResourceExhausted));
  gate.Open();
  ASSERT_TRUE(pool.WaitIdle(absl::Seconds(10)));
  EXPECT_THAT(pool.TrySubmit([] {}), IsOk());  // room again
}

TEST(WorkerPool, ZeroCapacityAcceptsOnlyWhatIdleWorkersTake) {
  WorkerPool pool({.workers = 2, .queue_capacity = 0});
  Gate gate;
  EXPECT_THAT(pool.TrySubmit([&] { gate.Wait(); }), IsOk());
  EXPECT_THAT(pool.TrySubmit([&] { gate.Wait(); }), IsOk());
  EXPECT_THAT(pool.TrySubmit([] {}), StatusIs(absl::StatusCode::kResourceExhausted));
  gate.Open();
  ASSERT_TRUE(pool.WaitIdle(absl::Seconds(10)));
}

TEST(WorkerPool, DeliverRunsOnceTheWorkerCountsAsIdle) {
  // One worker, no queue: a caller that submits again from the delivery of
  // its previous result (strictly sequential calls) is never refused.
  WorkerPool pool({.workers = 1, .queue_capacity = 0});
  std::atomic<int> delivered{0}, refused{0};
  std::function<void()> next;
  next = [&] {
    if (delivered.fetch_add(1) + 1 >= 200) return;
    if (!pool.TrySubmit([] {}, next).ok()) refused.fetch_add(1);
  };
  ASSERT_THAT(pool.TrySubmit([] {}, next), IsOk());
  for (int i = 0; i < 1000 && delivered.load() + refused.load() < 200; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(pool.WaitIdle(absl::Seconds(10)));
  EXPECT_EQ(refused.load(), 0);
  EXPECT_EQ(delivered.load(), 200);
}

TEST(WorkerPool, WouldAcceptTellsWhatTrySubmitWouldDo) {
  WorkerPool pool({.workers = 1, .queue_capacity = 1});
  Gate gate;
  EXPECT_TRUE(pool.WouldAccept());
  std::promise<void> started;
  ASSERT_THAT(pool.TrySubmit([&] {
    started.set_value();
    gate.Wait();
  }), IsOk());
  started.get_future().wait();
  EXPECT_TRUE(pool.WouldAccept());  // one may wait
  ASSERT_THAT(pool.TrySubmit([] {}), IsOk());
  EXPECT_FALSE(pool.WouldAccept());
  EXPECT_THAT(pool.TrySubmit([] {}), StatusIs(absl::StatusCode::kResourceExhausted));
  gate.Open();
  ASSERT_TRUE(pool.WaitIdle(absl::Seconds(10)));
  EXPECT_TRUE(pool.WouldAccept());
  pool.Shutdown();
  EXPECT_FALSE(pool.WouldAccept());
}

TEST(WorkerPool, JobsStartInSubmissionOrder) {
  WorkerPool pool({.workers = 1, .queue_capacity = 20});
  std::mutex mu;
  std::vector<int> order;
  Gate gate;
  ASSERT_THAT(pool.TrySubmit([&] { gate.Wait(); }), IsOk());
  for (int i = 0; i < 10; ++i)
    ASSERT_THAT(pool.TrySubmit([&, i] {
      std::lock_guard<std::mutex> lock(mu);
      order.push_back(i);
    }),
                IsOk());
  gate.Open();
  ASSERT_TRUE(pool.WaitIdle(absl::Seconds(10)));
  EXPECT_THAT(order, ::testing::ElementsAre(0, 1, 2, 3, 4, 5, 6, 7, 8, 9));
}

TEST(WorkerPool, WaitIdleTimesOutWhileBusy) {
  WorkerPool pool({.workers = 1, .queue_capacity = 1});
  Gate gate;
  ASSERT_THAT(pool.TrySubmit([&] { gate.Wait(); }), IsOk());
  EXPECT_FALSE(pool.WaitIdle(absl::Milliseconds(20)));
  gate.Open();
  EXPECT_TRUE(pool.WaitIdle(absl::Seconds(10)));
}

TEST(WorkerPool, ShutdownRefusesNewJobsAndRunsQueuedOnes) {
  std::atomic<int> done{0};
  {
    Gate gate;  // outlives the pool: its worker may still be in Wait() until joined
    WorkerPool pool({.workers = 1, .queue_capacity = 10});
    ASSERT_THAT(pool.TrySubmit([&] {
      gate.Wait();
      done.fetch_add(1);
    }),
                IsOk());
    for (int i = 0; i < 5; ++i) ASSERT_THAT(pool.TrySubmit([&] { done.fetch_add(1); }), IsOk());
    pool.Shutdown();
    EXPECT_THAT(pool.TrySubmit([] {}), StatusIs(absl::StatusCode::kUnavailable));
    gate.Open();
  }  // destructor joins after the queue drains
  EXPECT_EQ(done.load(), 6);
}

TEST(WorkerPool, ConcurrentSubmittersNeverExceedTheBound) {
  WorkerPool pool({.workers = 2, .queue_capacity = 3});
  std::atomic<int> accepted{0}, refused{0}, ran{0};
  std::vector<std::thread> submitters;
  for (int t = 0; t < 4; ++t)
    submitters.emplace_back([&] {
      for (int i = 0; i < 200; ++i) {
        const absl::Status s = pool.TrySubmit([&] {
          ran.fetch_add(1);
          std::this_thread::sleep_for(std::chrono::microseconds(50));
        });
        (s.ok() ? accepted : refused).fetch_add(1);
        EXPECT_LE(pool.queued(), 5u);  // capacity + idle workers at most
      }
    });
  for (std::thread& t : submitters) t.join();
  ASSERT_TRUE(pool.WaitIdle(absl::Seconds(10)));
  EXPECT_EQ(accepted.load() + refused.load(), 800);
  EXPECT_EQ(ran.load(), accepted.load());
  EXPECT_GT(accepted.load(), 0);
}

}  // namespace
}  // namespace cdr::server
