# cdr_cc_library(NAME <name> SRCS ... HDRS ... DEPS ...)
# Defines target cdr_<name> with alias cdr::<name>; headers are included as
# "core/<folder>/<file>.h" relative to the source root.
function(cdr_cc_library)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;HDRS;DEPS" ${ARGN})
  set(target cdr_${ARG_NAME})
  if(ARG_SRCS)
    add_library(${target} STATIC ${ARG_SRCS} ${ARG_HDRS})
    target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(${target} PUBLIC ${ARG_DEPS})
  else()
    add_library(${target} INTERFACE ${ARG_HDRS})
    target_include_directories(${target} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${target} INTERFACE ${ARG_DEPS})
  endif()
  add_library(cdr::${ARG_NAME} ALIAS ${target})
endfunction()

# cdr_cc_test(NAME <name> SRCS ... DEPS ... [LABELS ...]) — one GoogleTest binary, one
# ctest entry per test case (gtest_discover_tests), so failures name the behaviour.
# LABELS go on every case (`capacity` ones also get RUN_SERIAL): `tsan-safe` marks tests free of gRPC and protobuf that
# the TSan build runs (`ctest -L tsan-safe`, cmake/CdrSanitizers.cmake); the
# target `tsan_safe_tests` builds every binary so labelled.
function(cdr_cc_test)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;DEPS;LABELS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SRCS})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS} GTest::gmock GTest::gtest_main)
  set(_labels "")
  if(ARG_LABELS)
    set(_labels LABELS "${ARG_LABELS}")
  endif()
  # `capacity` tests measure throughput: they run alone (RUN_SERIAL), not
  # beside the minute-long closed loops of ctest -j.
  if("capacity" IN_LIST ARG_LABELS)
    list(APPEND _labels RUN_SERIAL TRUE)
  endif()
  if("tsan-safe" IN_LIST ARG_LABELS)
    set_property(GLOBAL APPEND PROPERTY CDR_TSAN_SAFE_TESTS ${ARG_NAME})
  endif()
  # LABELS first: gtest_discover_tests splits the ENVIRONMENT list, so nothing
  # after it keeps its meaning.
  gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60
    PROPERTIES ${_labels}
               ENVIRONMENT "CDR_SOURCE_DIR=${PROJECT_SOURCE_DIR};CDR_BINARY_DIR=${PROJECT_BINARY_DIR}")
endfunction()

# A test (or what it needs) left out because something is missing (the
# arguments, joined, say what): a warning, or a configuration error under
# CDR_REQUIRE_ALL_TESTS.
function(cdr_test_dependency_missing)
  string(JOIN "" what ${ARGN})
  if(CDR_REQUIRE_ALL_TESTS)
    message(FATAL_ERROR "${what} (CDR_REQUIRE_ALL_TESTS: run scripts/bootstrap.sh to install it)")
  else()
    message(WARNING "${what}")
  endif()
endfunction()
