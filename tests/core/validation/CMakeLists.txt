cdr_cc_test(NAME core_validation_test SRCS validate_test.cc
  DEPS cdr::validation cdr::resolver cdr::trellis cdr::testing)
cdr_cc_test(NAME core_validation_caps_safety_test SRCS caps_safety_test.cc
  DEPS cdr::validation cdr::resolver cdr::testing)
