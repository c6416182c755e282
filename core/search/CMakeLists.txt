cdr_cc_library(NAME search
  SRCS step_checker.cc brute_force.cc list_search.cc best_first.cc search.cc
       maneuver_options.cc
  HDRS search.h step_checker.h maneuver_options.h
  DEPS cdr::trellis cdr::probability cdr::screening cdr::motion absl::time absl::status absl::statusor)
