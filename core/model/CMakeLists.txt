cdr_cc_library(NAME model
  HDRS encounter.h
  DEPS cdr::common)
