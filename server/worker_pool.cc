#include "server/worker_pool.h"

#include <pthread.h>

#include <chrono>
#include <utility>

namespace cdr::server {

WorkerPool::WorkerPool(const PoolOptions& options)
    : capacity_(options.queue_capacity < 0 ? 0 : options.queue_capacity) {
  int n = options.workers;
  if (n <= 0) n = static_cast<int>(std::thread::hardware_concurrency());
  if (n <= 0) n = 1;
  threads_.reserve(n);
  for (int i = 0; i < n; ++i) threads_.emplace_back([this] { WorkerLoop(); });
  // Return only once every worker waits for work, so that the first
  // TrySubmit calls see the idle workers.
  std::unique_lock<std::mutex> lock(mu_);
  idle_cv_.wait(lock, [this, n] { return idle_ == static_cast<size_t>(n); });
}

WorkerPool::~WorkerPool() {
  Shutdown();
  for (std::thread& t : threads_) t.join();
}

absl::Status WorkerPool::TrySubmit(Job job, Job deliver) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (stopping_) return absl::UnavailableError("server is shutting down");
    if (queue_.size() >= static_cast<size_t>(capacity_) + idle_)
      return absl::ResourceExhaustedError("work queue full (" + std::to_string(capacity_) +
                                          " waiting, every worker busy)");
    queue_.push_back({std::move(job), std::move(deliver)});
  }
  work_cv_.notify_one();
  return absl::OkStatus();
}

bool WorkerPool::WouldAccept() const {
  std::lock_guard<std::mutex> lock(mu_);
  return !stopping_ && queue_.size() < static_cast<size_t>(capacity_) + idle_;
}

bool WorkerPool::WaitIdle(absl::Duration timeout) {
  std::unique_lock<std::mutex> lock(mu_);
  return idle_cv_.wait_for(lock, absl::ToChronoNanoseconds(timeout),
                           [this] { return queue_.empty() && running_ == 0; });
}

void WorkerPool::Shutdown() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  work_cv_.notify_all();
}

size_t WorkerPool::queued() const {
  std::lock_guard<std::mutex> lock(mu_);
  return queue_.size();
}

size_t WorkerPool::running() const {
  std::lock_guard<std::mutex> lock(mu_);
  return running_;
}

void WorkerPool::WorkerLoop() {
  pthread_setname_np(pthread_self(), "cdr-worker");  // as top -H and /proc show it
  std::unique_lock<std::mutex> lock(mu_);
  ++idle_;
  for (;;) {
    idle_cv_.notify_all();
    work_cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) {  // stopping and nothing left to run
      --idle_;
      return;
    }
    Entry e = std::move(queue_.front());
    queue_.pop_front();
    --idle_;
    ++running_;
    lock.unlock();
    e.job();
    e.job = nullptr;  // release captures outside the lock
    lock.lock();
    --running_;
    ++idle_;  // idle before the caller hears of the result
    if (e.deliver) {
      lock.unlock();
      e.deliver();
      e.deliver = nullptr;
      lock.lock();
    }
  }
}

}  // namespace cdr::server
