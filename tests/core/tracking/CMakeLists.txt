cdr_cc_test(NAME core_tracking_test SRCS imm_filter_test.cc DEPS cdr::tracking cdr::random cdr::testing)
