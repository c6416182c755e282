cdr_cc_test(NAME core_validation_test SRCS validate_test.cc
  DEPS cdr::validation cdr::resolver cdr::trellis cdr::testing)
