// Status propagation helpers (Debian's Abseil 20220623 ships none).
#ifndef CDR_CORE_COMMON_STATUS_MACROS_H_
#define CDR_CORE_COMMON_STATUS_MACROS_H_

#include "absl/status/status.h"
#include "absl/status/statusor.h"

#define CDR_STATUS_CONCAT_INNER_(a, b) a##b
#define CDR_STATUS_CONCAT_(a, b) CDR_STATUS_CONCAT_INNER_(a, b)

// Returns from the enclosing function if `expr` (an absl::Status) is not OK.
#define CDR_RETURN_IF_ERROR(expr)                 \
  do {                                            \
    ::absl::Status cdr_status_ = (expr);          \
    if (!cdr_status_.ok()) return cdr_status_;    \
  } while (false)

// `CDR_ASSIGN_OR_RETURN(auto x, F());` assigns the value of an
// absl::StatusOr<T> or returns its error from the enclosing function.
#define CDR_ASSIGN_OR_RETURN(lhs, expr) \
  CDR_ASSIGN_OR_RETURN_IMPL_(CDR_STATUS_CONCAT_(cdr_statusor_, __LINE__), lhs, expr)
#define CDR_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
  auto tmp = (expr);                               \
  if (!tmp.ok()) return std::move(tmp).status();   \
  lhs = std::move(tmp).value()

#endif  // CDR_CORE_COMMON_STATUS_MACROS_H_
