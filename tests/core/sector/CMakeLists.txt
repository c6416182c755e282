cdr_cc_test(NAME core_sector_test SRCS sector_test.cc DEPS cdr::sector cdr::testing
  LABELS tsan-safe)
