cdr_cc_library(NAME prediction
  SRCS mixture_prediction.cc intruder_samples.cc
  HDRS mixture_prediction.h intruder_samples.h
  DEPS cdr::model cdr::motion cdr::random absl::status absl::statusor)
