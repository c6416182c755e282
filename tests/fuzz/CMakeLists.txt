# The fuzz seed files of fuzz/bad_inputs/ in the normal build (the fuzzers
# themselves need -DCDR_FUZZ=ON and clang): each is rejected as its table says.
cdr_cc_test(NAME fuzz_bad_inputs_test SRCS bad_inputs_test.cc DEPS cdr::api cdr::testing)
target_compile_definitions(fuzz_bad_inputs_test PRIVATE
  CDR_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
