find_package(Threads REQUIRED)
cdr_cc_library(NAME random
  SRCS standard_draws.cc
  HDRS counter_rng.h standard_draws.h
  DEPS cdr::common Threads::Threads)
