// A cooperative stop signal for long computations (prediction, sampling, PC
// set-up, search): a deadline and/or a cancel flag, polled by the code doing
// the work. Polling is cheap (one relaxed load; the clock only when a deadline
// is set), so loops poll it every few thousand elements of work, which keeps
// the time from a stop request to the return within a few milliseconds.
#ifndef CDR_CORE_COMMON_INTERRUPT_H_
#define CDR_CORE_COMMON_INTERRUPT_H_

#include <atomic>
#include <string>

#include "absl/status/status.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"

namespace cdr {

struct Interrupt {
  absl::Time deadline = absl::InfiniteFuture();  // InfiniteFuture = never
  const std::atomic<bool>* cancelled = nullptr;  // may be null

  // True when the work should stop now.
  bool Stopped() const {
    if (cancelled != nullptr && cancelled->load(std::memory_order_relaxed)) return true;
    return deadline != absl::InfiniteFuture() && absl::Now() >= deadline;
  }
  // OK, or why the work stopped: kCancelled (the flag) or kDeadlineExceeded,
  // with `what` (the stage that stopped) in the message.
  absl::Status Check(const char* what) const {
    if (cancelled != nullptr && cancelled->load(std::memory_order_relaxed))
      return absl::CancelledError(std::string("cancelled during ") + what);
    if (deadline != absl::InfiniteFuture() && absl::Now() >= deadline)
      return absl::DeadlineExceededError(std::string("deadline passed during ") + what);
    return absl::OkStatus();
  }
};

}  // namespace cdr

#endif  // CDR_CORE_COMMON_INTERRUPT_H_
