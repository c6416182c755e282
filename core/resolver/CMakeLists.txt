cdr_cc_library(NAME resolver
  SRCS resolver.cc prepared_encounter.cc alert_levels.cc
  HDRS resolver.h prepared_encounter.h alert_levels.h
  DEPS cdr::validation cdr::search cdr::screening cdr::prediction cdr::probability cdr::trellis
       absl::time absl::status absl::statusor)
