find_package(Threads REQUIRED)
cdr_cc_library(NAME random
  SRCS standard_draws.cc box_muller.cc
  HDRS counter_rng.h standard_draws.h box_muller.h
  # mvec: glibc's vector math (box_muller.cc, on AVX2 CPUs); m for the scalar one.
  DEPS cdr::common Threads::Threads mvec m)
