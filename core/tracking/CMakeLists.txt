# cdr::tracking — the interacting multiple model (IMM) filter that turns noisy
# position measurements of an intruder into the mixture estimate (eq. 8) the
# engine takes. No gRPC, no protobuf.
cdr_cc_library(NAME tracking
  SRCS imm_filter.cc
  HDRS imm_filter.h
  DEPS cdr::motion cdr::common absl::status absl::statusor absl::strings Eigen3::Eigen)
