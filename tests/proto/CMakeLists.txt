# The wire schema's checks as a test: scripts/check-proto.sh (buf lint, buf
# breaking against the frozen v1 image, the breaking check's self-test) with
# the pinned buf of tools/buf. Reported as skipped (not passed) until that buf
# is installed (npm ci --ignore-scripts --prefix tools/buf); CI's buf stage
# installs it and runs the same script before ctest.
add_test(NAME Proto.BufLintAndBreakingAgainstFrozenV1
  COMMAND bash -c "[ -x tools/buf/node_modules/.bin/buf ] || { echo 'buf not installed (npm ci --ignore-scripts --prefix tools/buf): skipped'; exit 77; }; exec scripts/check-proto.sh"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Proto.BufLintAndBreakingAgainstFrozenV1 PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 60)
