cdr_cc_test(NAME api_test
  SRCS defaults_test.cc convert_test.cc bad_input_test.cc determinism_test.cc json_test.cc
  DEPS cdr::api cdr::testing)
