# cdr::simulation — the closed loop of docs/design.md#closed-loop (the paper's 5000 runs): true
# motion, estimates (truth-based or IMM), the engine at every step or the
# clairvoyant resolver, and the per-scenario summary; the sector closed loop
# (sector_loop.h: every aircraft flown, ResolveSector each step). No gRPC, no protobuf.
cdr_cc_library(NAME simulation
  SRCS truth.cc run_truth.cc clairvoyant.cc closed_loop.cc batch.cc sector_loop.cc
  HDRS truth.h run_truth.h clairvoyant.h closed_loop.h batch.h sector_loop.h
  DEPS cdr::resolver cdr::sector cdr::trellis cdr::tracking cdr::motion cdr::random Threads::Threads
       absl::status absl::statusor absl::strings)
