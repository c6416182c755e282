cdr_cc_test(NAME core_prediction_test SRCS mixture_prediction_test.cc intruder_samples_test.cc
  DEPS cdr::prediction cdr::testing)
