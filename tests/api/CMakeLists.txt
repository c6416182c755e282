cdr_cc_test(NAME api_test
  SRCS defaults_test.cc convert_test.cc bad_input_test.cc determinism_test.cc json_test.cc
  DEPS cdr::api cdr::testing)
cdr_cc_test(NAME api_richer_answers_test SRCS richer_answers_test.cc DEPS cdr::api cdr::testing)
cdr_cc_test(NAME api_geodetic_test SRCS geodetic_test.cc DEPS cdr::api cdr::testing)
cdr_cc_test(NAME api_maneuver_words_test SRCS maneuver_words_test.cc DEPS cdr::api cdr::testing)
cdr_cc_test(NAME api_sector_test SRCS sector_test.cc DEPS cdr::api cdr::sector cdr::testing)
