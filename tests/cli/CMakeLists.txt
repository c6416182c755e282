# End-to-end tests of the cdr-cli binary (exit codes, stderr, --json output).
cdr_cc_test(NAME cli_test
  SRCS cli_test.cc
  DEPS cdr::api cdr::testing)
target_compile_definitions(cli_test PRIVATE CDR_CLI_PATH="$<TARGET_FILE:cdr-cli>")
add_dependencies(cli_test cdr-cli)

# --pc-method, --confidence-level, --maneuver-options: the text report against
# the --json output of the same run, and --server against the embedded engine
# (a real cdr-server on 127.0.0.1, tests/server/server_harness.h).
cdr_cc_test(NAME cli_options_test
  SRCS cli_options_test.cc
  DEPS cdr::api cdr::proto cdr_server_test_http cdr::testing absl::strings)
target_compile_definitions(cli_options_test PRIVATE
  CDR_CLI_PATH="$<TARGET_FILE:cdr-cli>"
  CDR_SERVER_PATH="$<TARGET_FILE:cdr-server>"
  CDR_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_options_test cdr-cli cdr-server)

# The default answer re-checked by the certified method, seeds 0-9 of every
# paper scenario (two cdr-cli runs each).
cdr_cc_test(NAME cli_certified_test
  SRCS cli_certified_test.cc
  DEPS cdr::api cdr::proto cdr::testing)
target_compile_definitions(cli_certified_test PRIVATE CDR_CLI_PATH="$<TARGET_FILE:cdr-cli>")
add_dependencies(cli_certified_test cdr-cli)

# detect-sector / resolve-sector / generate-sector on the bundled sector files.
cdr_cc_test(NAME cli_sector_test
  SRCS sector_cli_test.cc
  DEPS cdr::api cdr::proto cdr::testing absl::strings)
target_compile_definitions(cli_sector_test PRIVATE
  CDR_CLI_PATH="$<TARGET_FILE:cdr-cli>" CDR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_sector_test cdr-cli)
