cdr_cc_library(NAME validation
  SRCS validate.cc
  HDRS validate.h
  DEPS cdr::model absl::status absl::strings)
