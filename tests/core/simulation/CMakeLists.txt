cdr_cc_test(NAME core_simulation_test SRCS truth_test.cc closed_loop_test.cc clairvoyant_test.cc
  DEPS cdr::simulation cdr::testing)
