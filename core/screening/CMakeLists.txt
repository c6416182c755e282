cdr_cc_library(NAME screening
  SRCS reach.cc relevance_screen.cc screened_pc.cc
  HDRS reach.h relevance_screen.h screened_pc.h
  DEPS cdr::motion cdr::model cdr::probability)
