cdr_cc_test(NAME core_simulation_test SRCS truth_test.cc closed_loop_test.cc clairvoyant_test.cc
  DEPS cdr::simulation cdr::testing)
cdr_cc_test(NAME core_sector_loop_test SRCS sector_loop_test.cc
  DEPS cdr::simulation cdr::sector cdr::testing)
