cdr_cc_library(NAME resolver
  SRCS resolver.cc prepared_encounter.cc alert_levels.cc request_cost.cc
  HDRS resolver.h prepared_encounter.h alert_levels.h request_cost.h
  DEPS cdr::validation cdr::search cdr::screening cdr::prediction cdr::probability cdr::trellis
       absl::time absl::status absl::statusor absl::str_format)
