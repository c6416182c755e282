// A fixed set of worker threads behind a bounded FIFO queue. The server runs
// every numeric job here so that no gRPC or HTTP I/O thread ever computes.
// Knows nothing of gRPC (unit-tested on its own, TSan-friendly).
#ifndef CDR_SERVER_WORKER_POOL_H_
#define CDR_SERVER_WORKER_POOL_H_

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "absl/status/status.h"
#include "absl/time/time.h"

namespace cdr::server {

struct PoolOptions {
  int workers = 0;         // worker threads; <= 0 = std::thread::hardware_concurrency()
  int queue_capacity = 64; // jobs that may wait beyond the idle workers; >= 0
};

class WorkerPool {
 public:
  using Job = std::function<void()>;

  // Starts the workers and returns once each waits for work.
  explicit WorkerPool(const PoolOptions& options);
  // Shutdown(), then joins the workers.
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Queues `job` unless that would leave more than queue_capacity jobs waiting
  // with no idle worker to take them. Jobs start in submission order. Never
  // blocks. A job must not throw. `deliver` (may be empty) runs on the same
  // worker right after `job`, once the worker already counts as idle: hand
  // the job's result to its caller there, so that a caller who submits again
  // as soon as it has the result finds the worker idle (keep it short).
  // Errors: kResourceExhausted when the queue is full; kUnavailable after Shutdown().
  absl::Status TrySubmit(Job job, Job deliver = nullptr);

  // False when TrySubmit would now refuse (full queue, or shut down): a cheap
  // check before a caller prepares a job. Advisory: TrySubmit decides.
  bool WouldAccept() const;

  // Waits until no job is queued or running, or `timeout` passes.
  // Returns true when idle.
  bool WaitIdle(absl::Duration timeout);

  // Refuses new jobs from now on; queued jobs still run. Idempotent.
  void Shutdown();

  int workers() const { return static_cast<int>(threads_.size()); }
  int queue_capacity() const { return capacity_; }
  size_t queued() const;   // jobs waiting for a worker
  size_t running() const;  // jobs being run

 private:
  void WorkerLoop();

  const int capacity_;
  mutable std::mutex mu_;
  std::condition_variable work_cv_;  // a job or shutdown arrived
  std::condition_variable idle_cv_;  // a job finished
  struct Entry {
    Job job, deliver;
  };
  std::deque<Entry> queue_;
  size_t idle_ = 0;
  size_t running_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace cdr::server

#endif  // CDR_SERVER_WORKER_POOL_H_
