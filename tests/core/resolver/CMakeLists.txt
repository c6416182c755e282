cdr_cc_test(NAME core_resolver_test SRCS resolver_test.cc DEPS cdr::resolver cdr::testing)
cdr_cc_test(NAME core_alert_levels_test SRCS alert_levels_test.cc DEPS cdr::resolver cdr::testing)
cdr_cc_test(NAME core_request_cost_test SRCS request_cost_test.cc DEPS cdr::resolver cdr::testing)
cdr_cc_test(NAME core_screen_resolver_test SRCS screen_test.cc DEPS cdr::resolver cdr::testing)
