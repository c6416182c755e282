cdr_cc_test(NAME core_random_test SRCS counter_rng_test.cc standard_draws_test.cc
  DEPS cdr::random cdr::testing)
