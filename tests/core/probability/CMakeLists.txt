cdr_cc_test(NAME core_probability_test SRCS monte_carlo_pc_test.cc mixture_vs_trajectory_pc_test.cc
  DEPS cdr::probability cdr::prediction cdr::motion cdr::testing)
cdr_cc_test(NAME core_exact_pc_test
  SRCS gaussian_ball_test.cc ball_batch_test.cc exact_pc_test.cc binomial_bound_test.cc
  DEPS cdr::probability cdr::prediction cdr::random cdr::testing)
cdr_cc_test(NAME core_exact_resolver_test SRCS exact_resolver_test.cc
  DEPS cdr::api cdr::resolver cdr::testing)
cdr_cc_test(NAME core_cylinder_pc_test SRCS cylinder_pc_test.cc
  DEPS cdr::probability cdr::prediction cdr::motion cdr::random cdr::testing)
