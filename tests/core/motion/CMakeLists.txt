cdr_cc_test(NAME core_motion_test SRCS mode_dynamics_test.cc DEPS cdr::motion cdr::testing)
