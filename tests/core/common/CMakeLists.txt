cdr_cc_test(NAME core_common_test SRCS chunked_vector_test.cc linalg_test.cc DEPS cdr::common cdr::testing)
