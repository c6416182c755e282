cdr_cc_library(NAME screening
  SRCS relevance_screen.cc screened_pc.cc step_screen.cc
  HDRS relevance_screen.h screened_pc.h step_screen.h
  DEPS cdr::motion cdr::model cdr::probability)
