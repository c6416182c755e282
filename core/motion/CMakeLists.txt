cdr_cc_library(NAME motion
  SRCS mode_dynamics.cc reach.cc
  HDRS mode_dynamics.h reach.h
  DEPS cdr::model)
