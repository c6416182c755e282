# End-to-end tests of the cdr-cli binary (exit codes, stderr, --json output).
cdr_cc_test(NAME cli_test
  SRCS cli_test.cc
  DEPS cdr::api cdr::testing)
target_compile_definitions(cli_test PRIVATE CDR_CLI_PATH="$<TARGET_FILE:cdr-cli>")
add_dependencies(cli_test cdr-cli)
