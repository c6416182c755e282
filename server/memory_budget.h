// The process-wide memory budget that admitted requests share: each request
// reserves its estimated bytes (core/resolver/request_cost.h) at admission and
// releases them when its job ends, so the sum of what admitted requests may
// allocate never exceeds the capacity. Knows nothing of gRPC; thread-safe.
#ifndef CDR_SERVER_MEMORY_BUDGET_H_
#define CDR_SERVER_MEMORY_BUDGET_H_

#include <cstdint>
#include <mutex>

namespace cdr::server {

class MemoryBudget {
 public:
  explicit MemoryBudget(uint64_t capacity_bytes) : capacity_(capacity_bytes) {}

  // Reserves `bytes` if they fit beside what is reserved; never blocks.
  bool TryReserve(uint64_t bytes) {
    std::lock_guard<std::mutex> lock(mu_);
    if (bytes > capacity_ - in_use_) return false;
    in_use_ += bytes;
    return true;
  }
  // Gives back bytes reserved by TryReserve.
  void Release(uint64_t bytes) {
    std::lock_guard<std::mutex> lock(mu_);
    in_use_ = bytes > in_use_ ? 0 : in_use_ - bytes;
  }
  uint64_t capacity() const { return capacity_; }
  uint64_t in_use() const {
    std::lock_guard<std::mutex> lock(mu_);
    return in_use_;
  }

 private:
  const uint64_t capacity_;
  mutable std::mutex mu_;
  uint64_t in_use_ = 0;
};

}  // namespace cdr::server

#endif  // CDR_SERVER_MEMORY_BUDGET_H_
