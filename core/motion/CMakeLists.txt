cdr_cc_library(NAME motion
  SRCS mode_dynamics.cc
  HDRS mode_dynamics.h
  DEPS cdr::model)
