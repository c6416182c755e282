# Concurrency of the core engine: cdr::Resolve from several threads at once
# (process-wide draw cache, thread-local node pools). No gRPC or protobuf, so
# the TSan build runs it (label tsan-safe, cmake/CdrSanitizers.cmake).
cdr_cc_test(NAME core_concurrency_test
  SRCS resolver_concurrency_test.cc
  DEPS cdr::resolver cdr::testing
  LABELS tsan-safe)
