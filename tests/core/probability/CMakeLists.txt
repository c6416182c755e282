cdr_cc_test(NAME core_probability_test SRCS monte_carlo_pc_test.cc mixture_vs_trajectory_pc_test.cc
  DEPS cdr::probability cdr::prediction cdr::motion cdr::testing)
