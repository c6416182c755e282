# cdr-load tests: the real cdr-load binary (--json) against real cdr-server
# processes on 127.0.0.1 with ephemeral ports (tests/server/server_harness.h),
# plus the latency histogram alone; fault_test.cc: overload burst, kill and
# restart under load with a retry policy, mutual TLS.
# LABELS capacity: these assert throughput-dependent outcomes (a rate the
# server keeps up with, fair shares, bounded latency under a burst), which an
# ASan build (tens of times slower) cannot meet; scripts/ci-asan.sh skips them.
# Without cdr-load (-DCDR_BUILD_LOAD=OFF, the ASan CI build) only the histogram.
cdr_cc_test(NAME load_histogram_test SRCS histogram_test.cc DEPS cdr::testing)
if(TARGET cdr-load)
cdr_cc_test(NAME load_test
  SRCS load_test.cc fault_test.cc
  DEPS cdr::api cdr::proto cdr_server_test_http cdr::testing
  LABELS capacity)
target_compile_definitions(load_test PRIVATE
  CDR_SERVER_PATH="$<TARGET_FILE:cdr-server>"
  CDR_LOAD_PATH="$<TARGET_FILE:cdr-load>"
  CDR_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
add_dependencies(load_test cdr-server cdr-load)

# cdr-load --sector: bounded by request counts and long deadlines, no rate
# asserts, so not LABELS capacity.
cdr_cc_test(NAME load_sector_test
  SRCS sector_load_test.cc
  DEPS cdr::api cdr::proto cdr_server_test_http cdr::testing)
target_compile_definitions(load_sector_test PRIVATE
  CDR_SERVER_PATH="$<TARGET_FILE:cdr-server>"
  CDR_LOAD_PATH="$<TARGET_FILE:cdr-load>"
  CDR_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
add_dependencies(load_sector_test cdr-server cdr-load)

# The 60 s soak at twice capacity: LABELS soak, its own CI stage (.ci/run);
# the quick run and the ASan stage leave it out.
cdr_cc_test(NAME load_soak_test
  SRCS soak_test.cc
  DEPS cdr::api cdr::proto cdr_server_test_http cdr::testing
  LABELS soak)
target_compile_definitions(load_soak_test PRIVATE
  CDR_SERVER_PATH="$<TARGET_FILE:cdr-server>"
  CDR_LOAD_PATH="$<TARGET_FILE:cdr-load>"
  CDR_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
add_dependencies(load_soak_test cdr-server cdr-load)
endif()
