cdr_cc_test(NAME core_resolver_test SRCS resolver_test.cc DEPS cdr::resolver cdr::testing)
