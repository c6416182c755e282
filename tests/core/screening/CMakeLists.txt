cdr_cc_test(NAME core_screening_test SRCS reach_test.cc relevance_screen_test.cc step_screen_test.cc
  DEPS cdr::screening cdr::probability cdr::prediction cdr::random cdr::testing
  LABELS tsan-safe)
