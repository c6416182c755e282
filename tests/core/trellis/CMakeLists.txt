cdr_cc_test(NAME core_trellis_test SRCS trellis_test.cc path_enumerator_test.cc
  DEPS cdr::trellis cdr::testing)
