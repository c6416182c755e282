cdr_cc_test(NAME core_search_test SRCS search_equivalence_test.cc synthetic_oracle_test.cc limits_test.cc
  early_stop_test.cc
  DEPS cdr::search cdr::resolver cdr::testing)
cdr_cc_test(NAME core_maneuver_options_test SRCS maneuver_options_test.cc
  DEPS cdr::search cdr::resolver cdr::testing)
